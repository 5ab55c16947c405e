// The Potts lattice: a label per site, a registry of cell types and compartments
// (label_registry.hpp), and the invariants every copy must keep (compartment volumes, unwrapped centres of mass and,
// when asked for, the set of sites that can change).
//
// A *label* names one compartment of one cell, or a piece of the environment (medium,
// substrate, lid). Two sites are "the same" for the Hamiltonian exactly when their labels
// are equal. Each label knows its cell id and its compartment type; the compartments of one
// cell (same cell id, cell id != environment) form a cluster.
//
// Centres of mass are unwrapped: every site carries, per periodic axis, the number of whole
// periods its owner is displaced by. A copied site takes the image nearest to its source, so
// a compartment stays continuous as it crosses periodic edges any number of times. The sums
// are exact integers; the centre of mass is their quotient by the volume.
#pragma once

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/core/memory.hpp"
#include "cellpotts/lattice/geometry.hpp"
#include "cellpotts/lattice/boundary_set.hpp"
#include "cellpotts/lattice/label_registry.hpp"
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts {

template <std::size_t Dim>
struct compartment_stats {
  std::int64_t volume = 0;
  std::array<std::int64_t, Dim> sum{};  ///< sum of unwrapped coordinates
  /// A site at unwrapped coordinate `u` joins (sign +1) or leaves (sign −1).
  void add(const std::array<std::int64_t, Dim>& u, std::int64_t sign) noexcept {
    volume += sign;
    for (std::size_t a = 0; a < Dim; ++a) sum[a] += sign * u[a];
  }
  compartment_stats& operator+=(const compartment_stats& o) noexcept {
    volume += o.volume;
    for (std::size_t a = 0; a < Dim; ++a) sum[a] += o.sum[a];
    return *this;
  }
  friend bool operator==(const compartment_stats&, const compartment_stats&) = default;
};

/// What the copies of one block of a parallel sweep (mc/parallel_sweep.hpp) did to the
/// environment's labels (medium and walls, cell `environment`): every block may touch them at
/// once, so their volumes and centre sums are summed here, and their sites' joining and leaving
/// their member lists recorded in order, and both are made on the lattice after the block
/// (lattice::apply). No term reads an environment label's volume, centre or members during a
/// sweep (the parallel sweep checks its terms).
template <std::size_t Dim>
struct environment_changes {
  struct member_change {
    site_index site;
    std::uint32_t label;
    bool joins;  ///< joins the label's list (else leaves it)
  };
  std::vector<std::pair<std::uint32_t, compartment_stats<Dim>>> stats;  ///< (label, change), a few labels
  std::vector<member_change> members;                                  ///< in the order they happened
  [[nodiscard]] compartment_stats<Dim>& of(std::uint32_t label) {
    for (auto& [l, c] : stats)
      if (l == label) return c;
    return stats.emplace_back(label, compartment_stats<Dim>{}).second;
  }
  void clear() noexcept {
    stats.clear();
    members.clear();
  }
};

/// Planes [lo, hi) along a lattice's last axis (in real coordinates: on a periodic axis they may
/// reach beyond [0, extent) and wrap, on a bounded one they are clipped); lo == hi: every plane.
struct plane_window {
  int lo = 0, hi = 0;
  [[nodiscard]] bool whole() const noexcept { return lo == hi; }
  friend bool operator==(const plane_window&, const plane_window&) = default;
};

/// A writer's view of a lattice's sites a plane (of the last axis) at a time: visit(plane, labels,
/// images) per plane, in lattice::visit_planes's order. A plane_source(window, visit) visits the
/// real planes of `window` (empty: every plane) — a lattice's own (lattice::planes()), or those a
/// distributed run's processes send its writer (parallel_sweep::planes_at_writer), so that
/// frames and checkpoints are written of a lattice no process keeps whole.
template <class Label, class Image>
using plane_visitor = std::function<void(int, std::span<const Label>, std::span<const Image>)>;
template <class Label, class Image>
using plane_source = std::function<void(const plane_window&, const plane_visitor<Label, Image>&)>;

template <std::size_t Dim, std::unsigned_integral Label = std::uint16_t>
class lattice {
 public:
  using label_type = Label;
  using image_type = std::array<std::int16_t, Dim>;
  static constexpr std::size_t dimension = Dim;
  using registry_type = label_registry<Label>;
  static constexpr Label medium = registry_type::medium;
  static constexpr Label outside = registry_type::outside;

  /// Bytes of the per-site arrays a lattice of this geometry allocates (labels, periodic
  /// images, the canonical-site table, the seam bits), members and boundary set not included.
  [[nodiscard]] static std::uint64_t bytes_needed(const geometry<Dim>& geo) noexcept {
    return static_cast<std::uint64_t>(geo.storage_size()) * (sizeof(Label) + sizeof(image_type) + sizeof(site_index)) +
           geo.storage_size() / 8 + 8;
  }

  explicit lattice(const geometry<Dim>& geo) : lattice(geo, plane_window{}) {}
  /// A lattice of which this process keeps only the planes of `window` along the last (slowest)
  /// axis — one process's share of a distributed sweep (mc/parallel_sweep.hpp): every label's
  /// volume and centre stay those of the whole lattice, but the sites of other planes are neither
  /// stored nor read (their memory pages are never touched). An empty window keeps every plane.
  lattice(const geometry<Dim>& geo, plane_window window) : geo_(geo) {
    stats_.resize(registry_.size());
    try {
      // Zeroed storage (label 0 is medium, image 0 the real one): the planes a window leaves out
      // are never written, so they take no memory.
      labels_.resize(geo.storage_size());
      image_.resize(geo.storage_size());
      canonical_.resize(geo.storage_size());
      seam_bits_.assign(geo.storage_size() / 64 + 1, 0);
    } catch (const std::bad_alloc&) {
      throw std::length_error("lattice: " + geo.describe() + " needs " + std::to_string(bytes_needed(geo) >> 20) +
                              " MiB for its per-site arrays (" +
                              std::to_string(sizeof(Label) + sizeof(image_type) + sizeof(site_index)) +
                              " bytes per storage site, halo included); the allocation failed with " +
                              available_memory_text() + " available");
    }
    keep_planes(window);
    for (std::size_t a = 0; a < Dim; ++a) periodic_ |= geo.periodic(a);
    for (site_index s = 0; s < geo.storage_size(); ++s) {
      const coord<Dim> c = geo.coordinate(s);
      bool seam = false;  // a stencil neighbour of s may be a periodic halo site
      for (std::size_t a = 0; a < Dim; ++a)
        seam |= geo.periodic(a) && (c[a] < stencil_reach || c[a] >= geo.extent(a) - stencil_reach);
      if (seam) seam_bits_[s >> 6] |= std::uint64_t{1} << (s & 63);
      if (!keeps(s)) continue;
      const coord<Dim> w = geo.wrap(c);
      canonical_[s] = geo.inside(w) ? geo.index(w) : s;
      // Beyond a bounded axis: outside. A periodic halo site mirrors its real site (medium).
      if (!geo.inside(w)) labels_[s] = outside;
    }
    stats_[medium].volume = static_cast<std::int64_t>(geo.site_count());
    for_each_site([&](site_index s) {
      const coord<Dim> c = geo_.coordinate(s);
      for (std::size_t a = 0; a < Dim; ++a) stats_[medium].sum[a] += c[a];
    });
  }

  // ----- the planes this process keeps (a distributed sweep) ---------------------------------
  /// True unless the lattice keeps a window and `s` lies in a plane outside it.
  [[nodiscard]] bool keeps(site_index s) const noexcept {
    return kept_planes_.empty() || kept_planes_[static_cast<std::size_t>(s / static_cast<site_index>(geo_.stride(Dim - 1)))];
  }
  [[nodiscard]] bool windowed() const noexcept { return !kept_planes_.empty(); }
  /// From now on (until called with false) set_label follows paints beyond the window in the
  /// totals (set_label); std::logic_error on a lattice that keeps every plane.
  void follow_paints_beyond_window(bool on) {
    if (on && !windowed()) throw std::logic_error("follow_paints_beyond_window: this lattice keeps every plane");
    following_paints_ = on;
  }
  /// Some axis is periodic (else every image is 0, and a saved state carries none).
  [[nodiscard]] bool has_periodic_axis() const noexcept { return periodic_; }
  [[nodiscard]] const plane_window& window() const noexcept { return window_; }
  /// Calls f(site) for every real site in the planes of `w` (wrapped or clipped as a lattice
  /// keeps them), plane by plane from w.lo, axis 0 fastest within a plane: the order of a share
  /// (restore_share). The whole lattice for an empty window, in for_each_site's order.
  template <class F>
  void for_each_site_of(const plane_window& w, F&& f) const {
    const std::size_t per_plane = sites_per_plane();
    for (const int r : planes_of(w))
      for (std::size_t k = 0; k < per_plane; ++k) f(geo_.real_site(static_cast<std::size_t>(r) * per_plane + k));
  }
  /// Calls visit(plane, labels, images) for each real plane of `w` in planes_of's order: the
  /// plane's labels and images (all 0 without a periodic axis) in for_each_site_of's order —
  /// what a writer streams (io::vti_to, io::save_lattice) and a process of a distributed run
  /// sends the writer (parallel_sweep::planes_at_writer). The planes must be kept.
  template <class Visit>
  void visit_planes(const plane_window& w, Visit&& visit) const {
    const std::size_t per_plane = sites_per_plane();
    std::vector<Label> labels(per_plane);
    std::vector<image_type> images(per_plane);
    for (const int r : planes_of(w)) {
      const std::size_t first = static_cast<std::size_t>(r) * per_plane;
      if (!keeps(geo_.real_site(first))) throw std::logic_error("visit_planes: a plane this lattice does not keep");
      for (std::size_t k = 0; k < per_plane; ++k) {
        const site_index s = geo_.real_site(first + k);
        labels[k] = labels_[s];
        images[k] = periodic_ ? image_[s] : image_type{};
      }
      visit(r, std::span<const Label>(labels), std::span<const image_type>(images));
    }
  }
  using planes_type = plane_source<Label, image_type>;
  /// This lattice's own planes as a plane_source (visit_planes); valid while the lattice is.
  [[nodiscard]] planes_type planes() const {
    return [this](const plane_window& w, const plane_visitor<Label, image_type>& visit) { visit_planes(w, visit); };
  }
  /// The real planes of `w` in for_each_site_of's order (each once, however wide the window).
  [[nodiscard]] std::vector<int> planes_of(const plane_window& w) const {
    constexpr std::size_t z = Dim - 1;
    const int L = geo_.extent(z);
    std::vector<int> planes;
    if (w.whole()) {
      for (int r = 0; r < L; ++r) planes.push_back(r);
      return planes;
    }
    for (int p = w.lo; p < w.hi && p - w.lo < L; ++p) {
      const int r = geo_.periodic(z) ? ((p % L) + L) % L : p;
      if (r >= 0 && r < L) planes.push_back(r);
    }
    return planes;
  }
  [[nodiscard]] std::size_t sites_per_plane() const noexcept { return geo_.site_count() / static_cast<std::size_t>(geo_.extent(Dim - 1)); }
  /// The real sites of `w`'s planes (what for_each_site_of visits).
  [[nodiscard]] std::size_t site_count_of(const plane_window& w) const { return planes_of(w).size() * sites_per_plane(); }

  // ----- registry (label_registry.hpp; the lattice keeps its per-label arrays in step) ----
  [[nodiscard]] const registry_type& registry() const noexcept { return registry_; }
  type_id add_type(std::string name, bool frozen = false) { return registry_.add_type(std::move(name), frozen); }
  [[nodiscard]] std::size_t type_count() const noexcept { return registry_.type_count(); }
  [[nodiscard]] const std::string& type_name(type_id t) const { return registry_.type_name(t); }
  [[nodiscard]] bool type_frozen(type_id t) const { return registry_.type_frozen(t); }

  cell_id new_cell() noexcept { return registry_.new_cell(); }

  /// A new label: compartment `type` of `cell` (or, with `environment`, a piece of the
  /// surroundings such as a frozen wall). Frozen-ness follows the type.
  /// A label released by release_compartment() is reused first (the most recent one), so
  /// that a long run with division and death neither exhausts the label type nor grows the
  /// per-label tables of the terms.
  Label add_compartment(cell_id cell, type_id type) {
    const Label l = registry_.add(cell, type);
    if (l == stats_.size()) {
      stats_.emplace_back();
      if (tracking_members_) members_.emplace_back();
    }
    return l;
  }
  /// Gives back a label whose volume is 0 (a dead cell's compartment) for add_compartment to
  /// reuse. Terms keep their per-label parameters: set them again when the label is reused.
  void release_compartment(Label l) {
    registry_.require_releasable(l);
    if (stats_[l].volume != 0) throw std::logic_error("release_compartment: the label still has sites");
    registry_.release(l);
    stats_[l] = {};
  }
  /// Gives compartment `l` another type of the same frozen-ness (CompuCell3D's cell.type = …);
  /// terms that read types see it at once, sweeps re-check the terms (label_version changes).
  void set_type(Label l, type_id t) { registry_.set_type(l, t); }
  /// Changes whenever sites change other than by copies (painted, converted, assigned, restored):
  /// a distributed sweep recounts what its window holds then.
  [[nodiscard]] std::uint64_t painted_version() const noexcept { return painted_; }
  /// Changes whenever a label is added, released, reused or retyped: the key of terms' per-label caches.
  [[nodiscard]] std::uint64_t label_version() const noexcept { return registry_.version(); }
  /// Labels waiting to be reused.
  [[nodiscard]] std::size_t free_label_count() const noexcept { return registry_.free_labels().size(); }
  /// Labels waiting to be reused, in reuse order (the last is taken first).
  [[nodiscard]] const std::vector<Label>& free_labels() const noexcept { return registry_.free_labels(); }
  /// The highest cell number handed out by new_cell().
  [[nodiscard]] std::uint32_t last_cell() const noexcept { return registry_.last_cell(); }
  [[nodiscard]] std::size_t label_count() const noexcept { return registry_.size(); }
  [[nodiscard]] const label_info& info(Label l) const noexcept { return registry_[l]; }
  /// Contiguous per-label records, for hot loops.
  [[nodiscard]] const label_info* info_data() const noexcept { return registry_.data(); }
  [[nodiscard]] bool frozen(Label l) const noexcept { return registry_[l].frozen; }
  [[nodiscard]] cell_id cell_of(Label l) const noexcept { return registry_[l].cell; }
  [[nodiscard]] type_id type_of(Label l) const noexcept { return registry_[l].type; }
  /// True when a and b are different compartments of one cell (the internal J applies).
  [[nodiscard]] bool same_cluster(Label a, Label b) const noexcept {
    return registry_[a].cell == registry_[b].cell && registry_[a].cell != environment;
  }

  // ----- geometry and sites ----------------------------------------------------------
  [[nodiscard]] const geometry<Dim>& geo() const noexcept { return geo_; }
  [[nodiscard]] std::size_t site_count() const noexcept { return geo_.site_count(); }
  [[nodiscard]] site_index index(const coord<Dim>& c) const noexcept { return geo_.index(c); }
  [[nodiscard]] coord<Dim> coordinate(site_index s) const noexcept { return geo_.coordinate(s); }
  /// The real site a (possibly halo) storage index stands for; halo beyond a bounded axis
  /// maps to itself and holds `outside`.
  [[nodiscard]] site_index canonical(site_index s) const noexcept { return canonical_[s]; }
  /// The real site at linear offset d (|d| within the stencil reach) of real site s: s + d,
  /// mapped through canonical() only near a periodic edge (a bit per site, so the large
  /// canonical table stays out of the cache for the many sites away from the seams).
  [[nodiscard]] site_index neighbour(site_index s, std::int32_t d) const noexcept {
    const auto n = static_cast<site_index>(static_cast<std::int64_t>(s) + d);
    return near_seam(s) ? canonical_[n] : n;
  }
  /// True when a stencil neighbour of s may lie across a periodic edge (never without a
  /// periodic axis: then not even the bit is loaded).
  [[nodiscard]] bool near_seam(site_index s) const noexcept { return periodic_ && (seam_bits_[s >> 6] >> (s & 63) & 1u); }
  [[nodiscard]] Label operator[](site_index s) const noexcept {
    CELLPOTTS_ASSERT(s < labels_.size(), "a storage index of this lattice");
    return labels_[s];
  }
  [[nodiscard]] Label at(const coord<Dim>& c) const noexcept { return labels_[geo_.index(c)]; }
  /// The padded label array (halo included), for hot loops.
  [[nodiscard]] const Label* data() const noexcept { return labels_.data(); }
  [[nodiscard]] const image_type& image(site_index s) const noexcept { return image_[s]; }

  /// Unwrapped coordinate of a real site.
  [[nodiscard]] std::array<std::int64_t, Dim> unwrapped(site_index s) const noexcept {
    return unwrapped_at(geo_.coordinate(s), image_[s]);
  }

  /// Calls f(site) for every real site, axis 0 fastest.
  template <class F>
  void for_each_site(F&& f) const {
    for (std::size_t k = 0; k < geo_.site_count(); ++k) f(geo_.real_site(k));
  }

  // ----- invariants ------------------------------------------------------------------
  [[nodiscard]] const compartment_stats<Dim>& stats(Label l) const noexcept {
    require_label(l);
    return stats_[l];
  }
  [[nodiscard]] std::int64_t volume(Label l) const noexcept {
    require_label(l);
    return stats_[l].volume;
  }

  /// Unwrapped centre of mass of one label (NaN-free: an empty label gives the origin).
  [[nodiscard]] std::array<double, Dim> center_of_mass(Label l) const noexcept {
    return center_of_mass(std::span<const Label>(&l, 1));
  }
  /// Unwrapped centre of mass of a union of labels (e.g. cytoplasm + nucleus).
  [[nodiscard]] std::array<double, Dim> center_of_mass(std::span<const Label> ls) const noexcept {
    std::array<double, Dim> com{};
    std::int64_t v = 0;
    std::array<std::int64_t, Dim> sum{};
    for (Label l : ls) {
      v += stats_[l].volume;
      for (std::size_t a = 0; a < Dim; ++a) sum[a] += stats_[l].sum[a];
    }
    if (v == 0) return com;
    for (std::size_t a = 0; a < Dim; ++a) com[a] = static_cast<double>(sum[a]) / static_cast<double>(v);
    return com;
  }

  // ----- changes made outside the copy ----------------------------------------------------
  /// Called as f(site, old_label) after set_label, convert or assign changed a site — not
  /// after copy (the sweep tells the terms itself) nor restore (terms load their own state).
  /// hamiltonian::attach registers one (metropolis does so for its lattice and Hamiltonian), so
  /// that a term with incremental state cannot go stale whichever way a site is changed. A
  /// copied or moved-from lattice starts without any (they would refer to the original).
  /// Listeners are kept per owner (a Hamiltonian, an observer), called in the order their
  /// owners first registered; registering again replaces that owner's listener, and an empty
  /// function removes it.
  using change_listener = std::function<void(site_index, Label)>;
  void set_change_listener(const void* owner, change_listener f) {
    auto& list = listeners_.list;
    const auto it = std::find_if(list.begin(), list.end(), [&](const auto& e) { return e.first == owner; });
    if (!f) {
      if (it != list.end()) list.erase(it);
    } else if (it != list.end()) {
      it->second = std::move(f);
    } else {
      list.emplace_back(owner, std::move(f));
    }
  }
  /// The listener without an owner (one of its own; nullptr removes it).
  void set_change_listener(change_listener f) { set_change_listener(nullptr, std::move(f)); }
  [[nodiscard]] bool has_change_listener() const noexcept { return !listeners_.list.empty(); }
  [[nodiscard]] std::size_t change_listener_count() const noexcept { return listeners_.list.size(); }

  /// Paints label `l` onto real site `s` (set-up and model rules such as conversions).
  /// The site takes the periodic image nearest to l's current centre of mass.
  /// A windowed lattice paints only the planes it keeps — but while it follows paints beyond its
  /// window (follow_paints_beyond_window: a process of a distributed run setting itself up, every
  /// process painting every site in the same order) a site beyond it changes the totals only, so
  /// each process has every label's whole volume and centre, and the images of its sites, as
  /// one whole lattice painted so would. That holds while each site is painted at most once,
  /// over medium (an initialiser's cubes on a fresh lattice): painting again a kept site that is
  /// not medium is then a std::logic_error, since no process knows such a site's old label
  /// beyond its window.
  void set_label(site_index s, Label l) {
    ++painted_;
    if (!following_paints_ || keeps(s) || s >= geo_.storage_size()) require_real_site("set_label", s);
    else require_real_coordinate("set_label", s);  // beyond the window: no canonical record
    if (l == outside || !registry_.contains(l)) throw std::invalid_argument("set_label: bad label");
    const Label old = labels_[s];  // medium on a plane beyond the window (never written)
    if (old == l) return;
    if (following_paints_ && old != medium)
      throw std::logic_error("set_label: a lattice that follows paints beyond its window paints each site once, over medium");
    image_type img{};
    if (stats_[l].volume > 0) {
      const auto com = center_of_mass(l);
      std::array<std::int64_t, Dim> near{};
      for (std::size_t a = 0; a < Dim; ++a) near[a] = static_cast<std::int64_t>(com[a] >= 0 ? com[a] + 0.5 : com[a] - 0.5);
      img = nearest_image(geo_.coordinate(s), near);
    }
    if (!keeps(s)) {  // another process's site: only the totals follow
      if (!listeners_.list.empty()) throw std::logic_error("set_label: a site beyond this lattice's window, with terms listening");
      const coord<Dim> c = geo_.coordinate(s);
      stats_[old].add(unwrapped_at(c, image_type{}), -1);
      stats_[l].add(unwrapped_at(c, img), 1);
      return;
    }
    move_site(s, old, l, img);
    notify(s, old);
  }

  /// A hint that copy(source, target) may follow: starts loading the per-site records it
  /// touches beyond the labels (the images, the target's member position), which on a large
  /// lattice are out of cache while the energy of the attempt is computed. (The target's
  /// boundary-set record too measured slower.)
  void prefetch_copy(site_index source, site_index target) const noexcept {
    if (periodic_) {
      __builtin_prefetch(&image_[source]);
      __builtin_prefetch(&image_[target]);
    }
    if (tracking_members_) __builtin_prefetch(&member_pos_[target]);
  }

  /// Changes the label of real site `s` keeping its periodic image: a compartment switch
  /// inside one cell (e.g. cytoplasm to lamellipodium), where the site does not move.
  void convert(site_index s, Label l) {
    ++painted_;
    require_real_site("convert", s);
    if (l == outside || !registry_.contains(l)) throw std::invalid_argument("convert: bad label");
    const Label old = labels_[s];
    if (old == l) return;
    move_site(s, old, l, image_[s]);
    notify(s, old);
  }

  /// Places label `l` on real site `s` at an explicit periodic image (restoring a saved
  /// state). Every invariant is kept.
  void assign(site_index s, Label l, const image_type& img) {
    ++painted_;
    require_real_site("assign", s);
    if (l == outside || !registry_.contains(l)) throw std::invalid_argument("assign: bad label");
    for (std::size_t a = 0; a < Dim; ++a)
      if (!geo_.periodic(a) && img[a] != 0) throw std::invalid_argument("assign: an image offset on a bounded axis");
    const Label old = labels_[s];
    move_site(s, old, l, img);
    if (old != l) notify(s, old);
  }

  /// Copies the label of real site `source` onto its neighbour, real site `target`
  /// (the Potts copy). The target takes the image nearest to the source's.
  void copy(site_index source, site_index target) { copy_deferring<false>(source, target, nullptr); }
  /// The copy of a block of a parallel sweep: the environment's share of it goes to `env`
  /// (environment_changes). Requires no boundary set (a parallel sweep stops it).
  void copy(site_index source, site_index target, environment_changes<Dim>& env) { copy_deferring<true>(source, target, &env); }
  /// Makes a block's environment changes (volumes, centre sums, then its member changes in
  /// their order); `env` is then cleared. Blocks applied in the same order give the same lists.
  void apply(environment_changes<Dim>& env) {
    for (const auto& [l, c] : env.stats) stats_[l] += c;
    for (const auto& m : env.members) {
      if (m.joins) add_member(m.site, static_cast<Label>(m.label));
      else remove_member(m.site, static_cast<Label>(m.label));
    }
    env.clear();
  }
  /// A copy made by another process of a distributed sweep (mc/parallel_sweep.hpp): real site
  /// `target` went from label `was` at image `was_image` to `now` at `now_image`. The cells'
  /// volumes and centres change as the copy changed them — those of `was` and `now` unless told
  /// not to (a process keeps the totals of the cells its window holds only); the environment's
  /// labels' come summed per block, apply() — and the site itself only where its plane is kept.
  /// Neither members, the boundary set nor listeners are involved (a distributed sweep has none:
  /// a windowed lattice refuses them, and its terms keep no state of their own).
  void receive_copy(site_index target, Label was, const image_type& was_image, Label now, const image_type& now_image, bool count_was = true,
                    bool count_now = true) {
    CELLPOTTS_ASSERT(target < geo_.storage_size() && registry_.contains(was) && registry_.contains(now), "a copy of this lattice");
    const coord<Dim> c = geo_.coordinate(target);
    if (count_was && registry_[was].cell != environment) stats_[was].add(unwrapped_at(c, was_image), -1);
    if (count_now && registry_[now].cell != environment) stats_[now].add(unwrapped_at(c, now_image), 1);
    if (!keeps(target)) return;
    if (periodic_) image_[target] = now_image;
    write(target, now, c);
  }

  /// Before copies that defer the environment's member changes (copy(s, t, env)), when members
  /// are kept: the environment labels' sites get list positions of their own, so that a site
  /// that leaves the environment for a cell during a block (and joins the cell's list at once)
  /// keeps its place in the environment's list until apply(). One more u32 per site from then on.
  void separate_environment_positions() {
    if (!tracking_members_ || !environment_pos_.empty()) return;
    environment_pos_.assign(geo_.storage_size(), 0);
    for (std::size_t l = 0; l < members_.size(); ++l)
      if (registry_[static_cast<Label>(l)].cell == environment)
        for (std::size_t i = 0; i < members_[l].size(); ++i) environment_pos_[members_[l][i]] = static_cast<std::uint32_t>(i);
  }

 private:
  template <bool Deferring>
  void copy_deferring(site_index source, site_index target, environment_changes<Dim>* env) {
    const coord<Dim> ct = geo_.coordinate(target);
    // Neighbours: per periodic axis the target's image differs from the source's by the
    // wrap between them (−1, 0 or +1), no division needed; away from the seams, by nothing.
    image_type img = periodic_ ? image_[source] : image_type{};  // all 0 without a periodic axis
    if (near_seam(source)) {
      const coord<Dim> cs = geo_.coordinate(source);
      for (std::size_t a = 0; a < Dim; ++a) {
        if (!geo_.periodic(a)) continue;
        const int half = geo_.extent(a) / 2, d = ct[a] - cs[a];
        img[a] = static_cast<std::int16_t>(img[a] + (d < -half) - (d > half));
      }
    }
    move_site<Deferring>(target, labels_[target], labels_[source], img, ct, env);
  }

 public:

  // ----- a saved state (checkpoints) -----------------------------------------------------
  /// Replaces the label table and every real site by a saved state: `info` per label, the
  /// labels waiting for reuse, the last cell number, and per real site (geometry order) its
  /// label and image. Volumes, centres, members and the boundary set are rebuilt from them;
  /// restore_member_order() and restore_boundary_order() then give back the saved orders.
  /// Types are configuration: they must be registered already. Everything is checked
  /// before anything changes; std::invalid_argument names what does not fit.
  void restore(std::vector<label_info> info, std::vector<Label> free, std::uint32_t last_cell,
               std::span<const Label> labels, std::span<const image_type> images) {
    ++painted_;
    auto invalid = [](const std::string& what) { throw std::invalid_argument(what); };
    const auto is_free = registry_.check_saved(info, free, last_cell);
    if (labels.size() != site_count() || images.size() != site_count())
      invalid("it holds " + std::to_string(labels.size()) + " labels and " + std::to_string(images.size()) +
              " images, the lattice " + std::to_string(site_count()) + " sites");
    for (std::size_t k = 0; k < labels.size(); ++k) {
      if (labels[k] < info.size() && is_free[labels[k]]) invalid("site " + std::to_string(k) + " has a label outside the table");
      require_saved_site("site", k, labels[k], images[k], info.size());
    }
    registry_.restore(std::move(info), std::move(free), last_cell);
    stats_.assign(registry_.size(), {});
    std::size_t k = 0;
    for_each_site([&](site_index s) {
      const coord<Dim> c = geo_.coordinate(s);
      if (keeps(s)) {
        write(s, labels[k], c);
        image_[s] = images[k];
      }
      stats_[labels[k]].add(unwrapped_at(c, images[k]), 1);
      ++k;
    });
    if (tracking_members_) track_members();
    if (tracking_) {
      boundary_ = boundary_set(geo_.storage_size());
      for_each_site([&](site_index s) { assign_directions(s); });
    }
  }
  /// A process's share of a saved state (a distributed sweep's start), first part: the label
  /// table as for restore and every label's volume and centre sums as they are on the whole
  /// lattice (checked before anything changes: std::invalid_argument). The window's sites then
  /// come in pieces, receive_share_sites.
  void restore_share(std::vector<label_info> info, std::vector<Label> free, std::uint32_t last_cell,
                     std::span<const compartment_stats<Dim>> stats) {
    ++painted_;
    auto invalid = [](const std::string& what) { throw std::invalid_argument(what); };
    const auto is_free = registry_.check_saved(info, free, last_cell);
    if (stats.size() != info.size())
      invalid("it holds " + std::to_string(stats.size()) + " label totals for " + std::to_string(info.size()) + " labels");
    std::int64_t volume = 0;
    for (std::size_t l = 0; l < stats.size(); ++l) {
      if (stats[l].volume < 0 || (is_free[l] && stats[l].volume != 0)) invalid("label " + std::to_string(l) + " has a volume that cannot be");
      if (l != outside) volume += stats[l].volume;
    }
    if (volume != static_cast<std::int64_t>(site_count())) invalid("the labels' volumes do not add up to the lattice's sites");
    registry_.restore(std::move(info), std::move(free), last_cell);
    stats_.assign(stats.begin(), stats.end());
  }
  /// Label `l`'s volume and centre sums as another process of a distributed sweep has them (this
  /// process's window has just come to hold the label's cell; mc/parallel_sweep.hpp).
  void receive_totals(Label l, const compartment_stats<Dim>& st) {
    require_label(l);
    if (st.volume < 0) throw std::invalid_argument("receive_totals: a negative volume");
    stats_[l] = st;
  }
  /// Real plane `plane`'s sites (along the last axis; for_each_site_of's order) as another process
  /// of a distributed sweep has them: labels and images written, totals left to recount_totals().
  /// Checked like a share's sites (std::invalid_argument).
  void receive_plane(int plane, std::span<const Label> labels, std::span<const image_type> images) {
    const std::size_t per_plane = sites_per_plane();
    if (plane < 0 || plane >= geo_.extent(Dim - 1) || labels.size() != per_plane || images.size() != per_plane)
      throw std::invalid_argument("receive_plane: plane " + std::to_string(plane) + " with " + std::to_string(labels.size()) + " sites, of a lattice of " +
                                  std::to_string(geo_.extent(Dim - 1)) + " planes of " + std::to_string(per_plane));
    if (!keeps(geo_.real_site(static_cast<std::size_t>(plane) * per_plane))) throw std::logic_error("receive_plane: a plane this lattice does not keep");
    write_saved_sites("plane site", {plane}, 0, labels, images);
  }
  /// Every label's volume and centre sums counted again from the sites (after receive_plane).
  void recount_totals() {
    require_whole("recount_totals");
    for (auto& st : stats_) st = {};
    for_each_site([&](site_index s) { stats_[labels_[s]].add(unwrapped(s), 1); });
  }
  /// The sites of this lattice's share.
  [[nodiscard]] std::size_t share_size() const { return site_count_of(window_); }
  /// Sites [first, first + labels.size()) of the share, in for_each_site_of's order: their labels
  /// and images (std::invalid_argument for a label outside the table, an image on a bounded axis,
  /// or sites beyond the share).
  void receive_share_sites(std::size_t first, std::span<const Label> labels, std::span<const image_type> images) {
    ++painted_;
    const auto planes = planes_of(window_);
    if (images.size() != labels.size() || first + labels.size() > planes.size() * sites_per_plane())
      throw std::invalid_argument("sites " + std::to_string(first) + " to " + std::to_string(first + labels.size()) + " of a share of " +
                                  std::to_string(planes.size() * sites_per_plane()));
    write_saved_sites("share site", planes, first, labels, images);
  }

  /// The per-label lists of members (label 0 first), concatenated: what restore_member_order takes.
  [[nodiscard]] std::vector<site_index> member_order() const {
    std::vector<site_index> out;
    out.reserve(site_count());
    for (const auto& m : members_) out.insert(out.end(), m.begin(), m.end());
    return out;
  }
  /// Gives every label's member list a saved order; `order` must hold exactly the current
  /// members, label by label (std::invalid_argument otherwise).
  void restore_member_order(std::span<const site_index> order) {
    if (!tracking_members_ || order.size() != site_count()) throw std::invalid_argument("restore_member_order: not the current members");
    std::vector<std::uint8_t> seen(geo_.storage_size(), 0);
    std::size_t at = 0;
    for (std::size_t l = 0; l < members_.size(); ++l) {
      const std::size_t n = members_[l].size();
      for (std::size_t i = at; i < at + n; ++i) {
        const site_index s = order[i];
        if (s >= geo_.storage_size() || seen[s] || labels_[s] != l || canonical_[s] != s)
          throw std::invalid_argument("restore_member_order: not the current members of label " + std::to_string(l));
        seen[s] = 1;
      }
      at += n;
    }
    at = 0;
    for (std::size_t l = 0; l < members_.size(); ++l) {
      auto& m = members_[l];
      auto& pos = positions_of(static_cast<Label>(l));
      for (std::size_t i = 0; i < m.size(); ++i) m[i] = order[at + i], pos[m[i]] = static_cast<std::uint32_t>(i);
      at += m.size();
    }
  }

  // ----- the sites of each label ---------------------------------------------------------
  /// Starts keeping, for every label, the list of its sites (O(1) per copy; order is an
  /// implementation detail but deterministic). Needed by field sources and model rules.
  void track_members() {
    require_whole("member lists");
    members_.assign(registry_.size(), {});
    // Each list at its size and a little more (the medium's holds most of the lattice: grown by
    // doubling it would hold up to its size again, and copy itself whenever it grows).
    for (std::size_t l = 0; l < members_.size(); ++l) {
      const auto v = static_cast<std::size_t>(volume(static_cast<Label>(l)));
      members_[l].reserve(v + v / 16 + 64);
    }
    member_pos_.assign(geo_.storage_size(), 0);
    if (!environment_pos_.empty()) environment_pos_.assign(geo_.storage_size(), 0);
    for_each_site([&](site_index s) { add_member(s, labels_[s]); });
    tracking_members_ = true;
  }
  [[nodiscard]] bool tracks_members() const noexcept { return tracking_members_; }
  /// Sites of label l (requires track_members()).
  [[nodiscard]] std::span<const site_index> members(Label l) const noexcept {
    if (l >= members_.size()) return {};
    return members_[l];
  }

  // ----- the set of sites that can change ----------------------------------------------
  /// Starts tracking the sites from which a copy along `copy_order`'s stencil can change
  /// the lattice: not frozen, with a neighbour that is inside, not frozen, and differently
  /// labelled. Every later copy keeps the set exact.
  void track_boundary(int copy_order) {
    const auto st = stencil_of_order<Dim>(copy_order);
    if (st.empty()) throw std::invalid_argument("track_boundary: order must be 1..4");
    copy_offsets_.clear();
    for (const auto& o : st) copy_offsets_.push_back(static_cast<std::int32_t>(geo_.linear_offset(o)));
    opposite_.assign(st.size(), 0);
    for (std::size_t k = 0; k < st.size(); ++k)
      for (std::size_t j = 0; j < st.size(); ++j)
        if (copy_offsets_[j] == -copy_offsets_[k]) opposite_[k] = static_cast<int>(j);
    require_whole("a boundary set");
    boundary_ = boundary_set(geo_.storage_size());
    tracking_ = true;
    for_each_site([&](site_index s) { assign_directions(s); });
  }
  [[nodiscard]] bool tracks_boundary() const noexcept { return tracking_; }
  /// Stops keeping the boundary set (a sampler that does not need it saves the bookkeeping).
  void stop_tracking_boundary() noexcept {
    boundary_.clear();
    tracking_ = false;
  }
  [[nodiscard]] const boundary_set& boundary_sites() const noexcept { return boundary_; }
  /// The copy stencil's linear offsets, in stencil order (what boundary weights count).
  [[nodiscard]] const std::vector<std::int32_t>& copy_offsets() const noexcept { return copy_offsets_; }
  /// Restores the boundary set's internal order (sampling depends on it), e.g. from a
  /// checkpoint. `items` must be exactly the current boundary sites.
  void restore_boundary_order(const std::vector<site_index>& items) {
    if (!tracking_ || items.size() != boundary_.size())
      throw std::invalid_argument("restore_boundary_order: not the current boundary set");
    std::vector<bool> seen(geo_.storage_size());
    for (site_index s : items) {
      if (s >= geo_.storage_size() || seen[s] || !boundary_.contains(s))
        throw std::invalid_argument("restore_boundary_order: not the current boundary set");
      seen[s] = true;
    }
    boundary_.clear();
    for (site_index s : items) assign_directions(s);
  }
  [[nodiscard]] int boundary_order() const noexcept {
    for (int k = 1; k <= max_stencil_order; ++k)
      if (stencil_of_order<Dim>(k).size() == copy_offsets_.size()) return k;
    return 0;
  }

  /// Reference definition of the boundary weight (what the tracked set must equal): the
  /// number of copy directions from s that are not null (0 for a frozen s).
  [[nodiscard]] int copy_weight(site_index s) const noexcept { return copy_weight(s, copy_offsets_); }
  /// The same as a mask of the tracked copy directions (bit k: direction k is not null) and
  /// their number.
  [[nodiscard]] std::pair<std::uint32_t, int> copy_directions(site_index s) const noexcept {
    const Label l = labels_[s];
    if (registry_[l].frozen) return {0, 0};
    std::uint32_t m = 0;
    int w = 0;
    for (std::size_t k = 0; k < copy_offsets_.size(); ++k) {
      const Label n = labels_[static_cast<site_index>(static_cast<std::int64_t>(s) + copy_offsets_[k])];
      const bool live = n != l && !registry_[n].frozen;
      m |= static_cast<std::uint32_t>(live) << k;
      w += live;
    }
    return {m, w};
  }
  /// The weight for any set of copy directions (linear offsets), tracked or not.
  template <class Offsets>
  [[nodiscard]] int copy_weight(site_index s, const Offsets& offsets) const noexcept {
    const Label l = labels_[s];
    if (registry_[l].frozen) return 0;
    int w = 0;
    for (std::int32_t d : offsets) {
      const Label n = labels_[static_cast<site_index>(static_cast<std::int64_t>(s) + d)];
      w += n != l && !registry_[n].frozen;
    }
    return w;
  }
  [[nodiscard]] bool can_change(site_index s) const noexcept { return copy_weight(s) > 0; }

 private:
  /// Model rules and set-up pass storage indices: one that is no real site is an error.
  /// A site of a plane this lattice does not keep: real when its coordinate lies in the lattice.
  void require_real_coordinate(const char* what, site_index s) const {
    const coord<Dim> c = geo_.coordinate(s);
    for (std::size_t a = 0; a < Dim; ++a)
      if (c[a] < 0 || c[a] >= geo_.extent(a))
        throw std::invalid_argument(std::string("lattice::") + what + ": site " + std::to_string(s) +
                                    " is not a real site of this " + geo_.describe() + " lattice (storage indices: geometry::index)");
  }
  void require_real_site(const char* what, site_index s) const {
    if (s < geo_.storage_size() && !keeps(s))
      throw std::invalid_argument(std::string("lattice::") + what + ": site " + std::to_string(s) + " lies outside the planes " +
                                  std::to_string(window_.lo) + " to " + std::to_string(window_.hi - 1) + " that this process keeps");
    if (s >= geo_.storage_size() || canonical_[s] != s || labels_[s] == outside)
      throw std::invalid_argument(std::string("lattice::") + what + ": site " + std::to_string(s) +
                                  " is not a real site of this " + geo_.describe() + " lattice (storage indices: geometry::index)");
  }

  /// Sites [first, first + labels.size()) of `planes` (for_each_site_of's order) given their saved
  /// labels and images, each checked (require_saved_site) as it is written; totals untouched.
  void write_saved_sites(const char* what, const std::vector<int>& planes, std::size_t first, std::span<const Label> labels,
                         std::span<const image_type> images) {
    const std::size_t per_plane = sites_per_plane();
    for (std::size_t k = 0; k < labels.size(); ++k) {
      const std::size_t at = first + k;
      require_saved_site(what, at, labels[k], images[k], registry_.size());
      const site_index s = geo_.real_site(static_cast<std::size_t>(planes[at / per_plane]) * per_plane + at % per_plane);
      write(s, labels[k]);
      image_[s] = images[k];
    }
  }
  /// A saved site's label (of a table of `labels`, not `outside`) and image (none on a bounded
  /// axis), named `what` k in the error (std::invalid_argument).
  void require_saved_site(const char* what, std::size_t k, Label l, const image_type& img, std::size_t labels) const {
    if (l == outside || l >= labels) throw std::invalid_argument(std::string(what) + " " + std::to_string(k) + " has a label outside the table");
    for (std::size_t a = 0; a < Dim; ++a)
      if (!geo_.periodic(a) && img[a] != 0)
        throw std::invalid_argument(std::string(what) + " " + std::to_string(k) + " has an image offset on a bounded axis");
  }
  void require_whole(const char* what) const {
    if (windowed()) throw std::logic_error(std::string("lattice: ") + what + " need every plane; this lattice keeps a window of them (a distributed sweep)");
  }
  void require_label([[maybe_unused]] Label l) const noexcept { CELLPOTTS_ASSERT(registry_.contains(l), "a label of this lattice"); }

  /// Marks the storage planes a window keeps: its real planes (wrapped or clipped) and the halo
  /// planes next to them (a periodic halo plane mirrors a kept plane; a bounded one borders one).
  void keep_planes(const plane_window& w) {
    constexpr std::size_t z = Dim - 1;
    const int L = geo_.extent(z);
    if (w.lo > w.hi) invalid_parameter("lattice", "window", std::to_string(w.lo) + ".." + std::to_string(w.hi), "planes lo <= hi");
    if (w.whole() || w.hi - w.lo >= L) return;  // every plane
    const auto planes = planes_of(w);
    if (planes.empty())
      invalid_parameter("lattice", "window", std::to_string(w.lo) + ".." + std::to_string(w.hi),
                        "planes that overlap the lattice's 0.." + std::to_string(L - 1));
    kept_planes_.assign(static_cast<std::size_t>(geo_.padded_extent(z)), 0);
    for (const int r : planes) kept_planes_[static_cast<std::size_t>(r + halo_width)] = 1;
    for (int h = 1; h <= halo_width; ++h) {
      const bool periodic = geo_.periodic(z);
      kept_planes_[static_cast<std::size_t>(halo_width - h)] = kept_planes_[static_cast<std::size_t>(periodic ? L - h + halo_width : halo_width)];
      kept_planes_[static_cast<std::size_t>(L - 1 + h + halo_width)] =
          kept_planes_[static_cast<std::size_t>(periodic ? h - 1 + halo_width : L - 1 + halo_width)];
    }
    window_ = w;
  }
  static constexpr int halo_width = geometry<Dim>::halo;

  std::array<std::int64_t, Dim> unwrapped_at(const coord<Dim>& c, const image_type& img) const noexcept {
    std::array<std::int64_t, Dim> u{};
    for (std::size_t a = 0; a < Dim; ++a) u[a] = c[a] + static_cast<std::int64_t>(geo_.extent(a)) * img[a];
    return u;
  }

  /// The image of the site at coordinate c nearest to the unwrapped point `near`.
  image_type nearest_image(const coord<Dim>& c, const std::array<std::int64_t, Dim>& near) const noexcept {
    image_type img{};
    for (std::size_t a = 0; a < Dim; ++a) {
      if (!geo_.periodic(a)) continue;
      const std::int64_t L = geo_.extent(a);
      const std::int64_t diff = near[a] - c[a] + L / 2;
      const std::int64_t k = diff >= 0 ? diff / L : -((-diff + L - 1) / L);
      img[a] = static_cast<std::int16_t>(k);
    }
    return img;
  }

  void move_site(site_index s, Label old_label, Label new_label, const image_type& img) {
    move_site(s, old_label, new_label, img, geo_.coordinate(s));
  }
  /// Deferring: a copy of a parallel block, whose environment labels' stats go to `env` and
  /// whose environment member lists are left to lattice::apply.
  template <bool Deferring = false>
  void move_site(site_index s, Label old_label, Label new_label, const image_type& img, const coord<Dim>& c,
                 environment_changes<Dim>* env = nullptr) {
    // Without a periodic axis every image is 0 (and an image on a bounded axis is refused),
    // so the per-site image array, the largest one, is neither read nor written.
    const auto before = unwrapped_at(c, periodic_ ? image_[s] : image_type{});
    [[maybe_unused]] const bool old_shared = Deferring && registry_[old_label].cell == environment;
    [[maybe_unused]] const bool new_shared = Deferring && registry_[new_label].cell == environment;
    (Deferring && old_shared ? env->of(old_label) : stats_[old_label]).add(before, -1);
    if (periodic_) image_[s] = img;
    (Deferring && new_shared ? env->of(new_label) : stats_[new_label]).add(unwrapped_at(c, img), 1);
    write(s, new_label, c);
    if (tracking_members_) {
      if constexpr (Deferring) {
        if (old_shared) env->members.push_back({s, old_label, false});
        else remove_member(s, old_label);
        if (new_shared) env->members.push_back({s, new_label, true});
        else add_member(s, new_label);
      } else {
        remove_member(s, old_label);
        add_member(s, new_label);
      }
    }
    if (!Deferring && tracking_) {
      // The directions that can change: s's own (recounted), and those of the sites that
      // reach s (the copy stencil is symmetric, so they are s's copy neighbours), each only
      // in its one direction towards s.
      // First find the neighbours whose direction flips (labels only) and start loading
      // their records, then update them: the records' loads overlap.
      const bool was_open = !registry_[old_label].frozen, is_open = !registry_[new_label].frozen;
      std::array<site_index, boundary_set::max_weight> flips;
      std::array<std::uint8_t, boundary_set::max_weight> flip_k, flip_live;
      std::size_t n = 0;
      for (std::size_t k = 0; k < copy_offsets_.size(); ++k) {
        const site_index nb = neighbour(s, copy_offsets_[k]);
        const Label u = labels_[nb];
        // Outside and frozen sites have no live direction.
        const bool was_live = was_open && old_label != u, is_live = is_open && new_label != u;
        flips[n] = nb;
        flip_k[n] = static_cast<std::uint8_t>(opposite_[k]);
        flip_live[n] = is_live;
        n += was_live != is_live && !registry_[u].frozen;
        boundary_.prefetch(nb);
      }
      assign_directions(s);
      for (std::size_t i = 0; i < n; ++i) boundary_.flip_direction(flips[i], flip_k[i], flip_live[i]);
    }
  }

  void assign_directions(site_index s) {
    const auto [mask, weight] = copy_directions(s);
    boundary_.assign(s, mask, weight);
  }

  /// Where a site of label l stands in l's list: the environment's labels have positions of
  /// their own once a parallel sweep has asked for them (separate_environment_positions).
  [[nodiscard, gnu::always_inline]] std::vector<std::uint32_t>& positions_of(Label l) noexcept {
    return !environment_pos_.empty() && registry_[l].cell == environment ? environment_pos_ : member_pos_;
  }
  // Always inlined: a copy's bookkeeping (GCC outlined add_member once positions_of was added).
  [[gnu::always_inline]] void add_member(site_index s, Label l) {
    if (l >= members_.size()) members_.resize(registry_.size());
    positions_of(l)[s] = static_cast<std::uint32_t>(members_[l].size());
    members_[l].push_back(s);
  }
  [[gnu::always_inline]] void remove_member(site_index s, Label l) noexcept {
    auto& list = members_[l];
    auto& pos = positions_of(l);
    const std::uint32_t p = pos[s];
    const site_index last = list.back();
    list[p] = last;
    pos[last] = p;
    list.pop_back();
  }

  /// Writes a label to a real site and to every halo copy of it.
  void write(site_index s, Label l) { write(s, l, geo_.coordinate(s)); }
  void write(site_index s, Label l, const coord<Dim>& c) {
    labels_[s] = l;
    bool mirrored = false;  // most sites have no halo copy: skip the enumeration
    for (std::size_t a = 0; a < Dim; ++a)
      mirrored |= geo_.periodic(a) && (c[a] < stencil_reach || c[a] >= geo_.extent(a) - stencil_reach);
    if (!mirrored) return;
    std::array<std::array<int, 3>, Dim> shifts{};
    std::array<int, Dim> count{};
    for (std::size_t a = 0; a < Dim; ++a) {
      shifts[a][count[a]++] = 0;
      if (!geo_.periodic(a)) continue;
      const int L = geo_.extent(a);
      if (c[a] < stencil_reach) shifts[a][count[a]++] = L;
      if (c[a] >= L - stencil_reach) shifts[a][count[a]++] = -L;
    }
    std::array<int, Dim> k{};
    for (;;) {
      std::size_t a = 0;
      while (a < Dim && ++k[a] == count[a]) k[a++] = 0;
      if (a == Dim) break;
      coord<Dim> g = c;
      for (std::size_t b = 0; b < Dim; ++b) g[b] += shifts[b][k[b]];
      labels_[geo_.index(g)] = l;
    }
  }

  void notify(site_index s, Label old) {
    for (const auto& [owner, f] : listeners_.list) f(s, old);
  }

  // A listener refers to one lattice object: copies and moves start without any; assignment
  // keeps the target's own.
  struct listener_list {
    std::vector<std::pair<const void*, change_listener>> list;
    listener_list() = default;
    listener_list(const listener_list&) noexcept {}
    listener_list& operator=(const listener_list&) noexcept { return *this; }
  };

  geometry<Dim> geo_;
  listener_list listeners_;
  registry_type registry_;
  std::vector<compartment_stats<Dim>> stats_;
  std::vector<Label, zeroed_allocator<Label>> labels_;
  std::vector<image_type, zeroed_allocator<image_type>> image_;
  std::vector<site_index, zeroed_allocator<site_index>> canonical_;
  plane_window window_;
  std::vector<std::uint8_t> kept_planes_;  ///< per storage plane of the last axis; empty: every plane
  std::vector<std::uint64_t> seam_bits_;  ///< sites within stencil reach of a periodic edge
  bool periodic_ = false;                 ///< some axis is periodic (else every image is 0)
  bool tracking_ = false;
  bool tracking_members_ = false;
  std::vector<std::vector<site_index>> members_;
  std::vector<std::uint32_t> member_pos_;
  std::uint64_t painted_ = 0;  ///< painted_version()
  bool following_paints_ = false;  ///< follow_paints_beyond_window
  std::vector<std::uint32_t> environment_pos_;  ///< the environment labels' positions (empty: in member_pos_)
  std::vector<std::int32_t> copy_offsets_;
  std::vector<int> opposite_;  ///< copy direction k's reverse, by index
  boundary_set boundary_;
};

}  // namespace cellpotts
