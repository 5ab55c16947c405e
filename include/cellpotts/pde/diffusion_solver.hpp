// Reaction–diffusion of one field on the Potts lattice with CompuCell3D's DiffusionSolverFE
// semantics (docs/model.md §5):
//   explicit forward Euler, dt = dx = 1, 7-point (2·Dim-point) Laplacian;
//   n = max(1, ceil(D / D_max)) substeps per call (D_max: 0.14 in 3D, 0.23 in 2D, as CC3D), with D, the decay and the secretion
//   rates divided by n; in every substep
//     1. diffusion + decay:  F ← F + D (Σ_faces F_n − 2·Dim·F) − k_d F
//     2. secretion:          F ← F + k_s on the source sites;
//     3. uptake:             F ← F − min(u_max, u_rel · F_before) on the sites of an uptaking type
//        (CompuCell3D's <Uptake MaxUptake RelativeUptakeRate>, both divided by n; F_before is the
//        site's value at the start of the substep, as CC3D reads it before its secretion pass);
//   periodic axes wrap, bounded axes are no-flux (a missing neighbour counts as F itself).
// Sources are given by compartment type, optionally only on sites with a face neighbour of
// another given type (the F-actin source: lamellipodium touching the substrate). The full
// region finds its secreting and uptaking sites per step from the lattice's members, or, when
// its rows are shared among threads and those sites are many, by their labels in the row pass
// (source_pass); the restricted one lists its source sites from the members.
//
// Two regions, one kernel. `full` updates every site (the reference). `restricted` updates
// only where F can be non-negligible: the sites with |F| > `negligible`, the sources, and
// their face neighbours, found row by row along axis 0 as one span per row (the span's other
// sites are 0 with 0 neighbours, so they compute to exactly 0); everything else is exactly 0
// and stays 0, and a site whose |F| falls to `negligible` or below is set to 0. Each
// restricted substep is the full one with that cut, bit for bit (tested); over many steps
// the two agree to within a small multiple of `negligible` (default 1e-15; tested to 1e-12
// on the real model).
//
// Face halos of the field are kept valid (wrapped value on periodic axes, the edge value on
// bounded ones), so the Laplacian is branch-free. Changing the field by hand between steps
// needs invalidate().
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/core/worker_team.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/stencil.hpp"
#include "cellpotts/pde/field.hpp"
#include "cellpotts/pde/row_kernel.hpp"

namespace cellpotts {

struct secretion {
  type_id type;                         ///< sites of this compartment type secrete
  double rate;                          ///< amount added per MCS
  std::optional<type_id> only_touching; ///< if set: only sites with a face neighbour of this type
};

/// Uptake by every site of a type (CompuCell3D's SecretionData <Uptake>): per MCS,
/// min(max_uptake, relative_rate · F) is removed from the site.
struct uptake {
  type_id type;
  double max_uptake;     ///< amount per site per MCS, >= 0
  double relative_rate;  ///< fraction of the site's value per MCS, in [0, 1]
};

struct diffusion_parameters {
  double diffusion = 0.0;
  double decay = 0.0;
  std::vector<secretion> sources;
  /// The largest D of one substep: larger D is substepped. Unset: CompuCell3D's
  /// DiffusionSolverFE bound on a square lattice, 0.23 in 2D and 0.14 in 3D; if set, it must
  /// lie in (0, 1/(2·Dim)], the explicit scheme's stability limit.
  std::optional<double> max_stable_diffusion = std::nullopt;
  std::vector<uptake> sinks = {};  ///< the full region only
};

enum class solve_region : std::uint8_t { full, restricted };

/// How the full region finds its secreting and uptaking sites: from the lattice's member lists
/// after the rows (`listed`: cheap when they are few, as in a single cell's model, but on the
/// caller's thread) or by reading every site's label in the row pass (`by_row`: shared among a
/// team's threads; what a tissue on threads needs). `automatic`: by rows when those sites are
/// more than 1/8 of the lattice and a team of several threads shares the rows, or when the
/// lattice keeps no member lists (on one thread the list measured faster). The field is the
/// same bits either way (tested).
enum class source_pass : std::uint8_t { automatic, listed, by_row };

template <std::size_t Dim>
class diffusion_solver {
 public:
  /// CompuCell3D's DiffusionSolverFE on a square lattice: maxStableDiffConstant.
  static constexpr double cc3d_max_stable_diffusion = Dim == 3 ? 0.14 : 0.23;
  /// Substeps per MCS beyond which D is refused rather than run for ever.
  static constexpr double max_substeps = 1e6;

  diffusion_solver(const geometry<Dim>& geo, diffusion_parameters p, solve_region region = solve_region::full,
                   double negligible = 1e-15)
      : p_(std::move(p)), region_(region), negligible_(negligible),
        faces_(geo.linear_offsets(stencil<Dim, 1>)), next_(geo.storage_size()),
        edge_(geo.storage_size(), 0), geo_(geo) {
    constexpr std::string_view piece = "diffusion_solver";
    require_non_negative(piece, "diffusion", p_.diffusion);
    require_in(piece, "decay", p_.decay, 0.0, 1.0);
    require_non_negative(piece, "negligible", negligible_);
    for (const secretion& src : p_.sources) {
      require_finite(piece, "secretion rate", src.rate);
      if (src.type == outside_type) invalid_parameter(piece, "secretion type", "outside", "a type of the lattice's cells or medium");
    }
    for (const uptake& u : p_.sinks) {
      require_non_negative(piece, "uptake max_uptake", u.max_uptake);
      require_in(piece, "uptake relative_rate", u.relative_rate, 0.0, 1.0);
      if (u.type == outside_type) invalid_parameter(piece, "uptake type", "outside", "a type of the lattice's cells or medium");
    }
    // The restricted region skips sites at 0 and cuts small values: uptake there would need
    // its own bookkeeping, and only tissues (full region) take it up.
    if (!p_.sinks.empty() && region_ == solve_region::restricted)
      invalid_parameter(piece, "uptake", "given with the restricted region", "uptake with solve_region::full only");
    for (const secretion& src : p_.sources) mark_acting(src.type);
    for (const uptake& u : p_.sinks) mark_acting(u.type);
    const double bound = p_.max_stable_diffusion.value_or(cc3d_max_stable_diffusion);
    require_in(piece, "max_stable_diffusion", bound, std::nextafter(0.0, 1.0), 1.0 / (2 * Dim));
    const double n = std::ceil(p_.diffusion / bound);
    if (!(n <= max_substeps))
      invalid_parameter(piece, "diffusion", p_.diffusion,
                        "at most " + format_value(max_substeps * bound) + " (D / max_stable_diffusion = " + format_value(n) +
                            " substeps per MCS; at most " + format_value(max_substeps) + ")");
    substeps_ = std::max(1, static_cast<int>(n));
    // Face halos hold what the Laplacian must see beyond an edge: the wrapped value on a
    // periodic axis, the edge site's own value on a bounded one (no flux).
    for (std::size_t a = 0; a < Dim; ++a) {
      offset<Dim> unit{};
      unit[a] = 1;
      const std::int64_t stride = geo.linear_offset(unit), l = geo.extent(a);
      mirror_[2 * a] = static_cast<std::int32_t>(geo.periodic(a) ? l * stride : -stride);
      mirror_[2 * a + 1] = static_cast<std::int32_t>(geo.periodic(a) ? -l * stride : stride);
    }
    for (std::size_t k = 0; k < geo.site_count(); ++k) {
      const site_index s = geo.real_site(k);
      const auto c = geo.coordinate(s);
      std::uint8_t bits = 0;
      for (std::size_t a = 0; a < Dim; ++a) {
        if (c[a] == 0) bits |= static_cast<std::uint8_t>(1u << (2 * a));
        if (c[a] == geo.extent(a) - 1) bits |= static_cast<std::uint8_t>(1u << (2 * a + 1));
      }
      edge_[s] = bits;
      if (bits) edge_sites_.push_back(s);
    }
    // Rows along axis 0, numbered by their other coordinates (axis 1 fastest), with their
    // face-neighbour rows: wrapped on a periodic axis, none beyond a bounded edge.
    std::size_t rows = 1;
    for (std::size_t a = 1; a < Dim; ++a) rows *= static_cast<std::size_t>(geo.extent(a));
    row_start_.resize(rows);
    row_mirrors_.resize(rows);
    row_neighbours_.resize(rows);
    for (std::size_t r = 0; r < rows; ++r) {
      coord<Dim> c{};
      std::size_t rest = r;
      for (std::size_t a = 1; a < Dim; ++a) {
        c[a] = static_cast<int>(rest % static_cast<std::size_t>(geo.extent(a)));
        rest /= static_cast<std::size_t>(geo.extent(a));
      }
      row_start_[r] = geo.index(c);
      std::size_t unit = 1;  // the row number's step along axis a
      for (std::size_t a = 1; a < Dim; ++a) {
        const int l = geo.extent(a);
        // A row on an edge of axis a is mirrored whole into the halo row beyond it.
        row_mirrors_[r][2 * (a - 1)] = c[a] == 0 ? mirror_[2 * a] : 0;
        row_mirrors_[r][2 * (a - 1) + 1] = c[a] == l - 1 ? mirror_[2 * a + 1] : 0;
        for (int side = 0; side < 2; ++side) {
          const int to = c[a] + (side ? 1 : -1);
          std::int64_t q = -1;
          if (to >= 0 && to < l) q = static_cast<std::int64_t>(r) + (side ? 1 : -1) * static_cast<std::int64_t>(unit);
          else if (geo.periodic(a) && l > 1) q = static_cast<std::int64_t>(r) + (side ? 1 - l : l - 1) * static_cast<std::int64_t>(unit);
          row_neighbours_[r][2 * (a - 1) + static_cast<std::size_t>(side)] = static_cast<std::int32_t>(q);
        }
        unit *= static_cast<std::size_t>(l);
      }
    }
    live_.resize(rows);
    fresh_.resize(rows);
    stale_.resize(rows);
    candidates_.resize(rows);
  }

  [[nodiscard]] int substeps() const noexcept { return substeps_; }
  [[nodiscard]] solve_region region() const noexcept { return region_; }
  [[nodiscard]] const diffusion_parameters& parameters() const noexcept { return p_; }
  /// Sites updated by the last substep (all real sites for the full region).
  [[nodiscard]] std::size_t last_updated() const noexcept { return last_updated_; }
  /// Call after changing the field by hand between steps: the next step re-reads it whole.
  void invalidate() noexcept { primed_ = false; }
  /// The row kernel's version (row_kernel.hpp: chosen from the CPU, or CELLPOTTS_ISA); every
  /// version gives the same values. use_kernel() picks one (std::invalid_argument when the CPU
  /// lacks it), for tests and benchmarks.
  [[nodiscard]] kernel_isa kernel() const noexcept { return isa_; }
  void use_kernel(kernel_isa isa) {
    if (!cpu_supports(isa)) throw std::invalid_argument("diffusion_solver: this CPU has no " + std::string(name_of(isa)));
    isa_ = isa;
    cut_kernel_ = diffuse_span_kernel<2 * Dim, true>(isa);
    full_kernel_ = diffuse_span_kernel<2 * Dim, false>(isa);
  }

  /// How the full region finds its secreting and uptaking sites (source_pass): for tests and
  /// benchmarks; the field is the same bits either way.
  void use_source_pass(source_pass pass) noexcept { pass_ = pass; }

  /// One MCS of the PDE on `f`, with the sources read from `lat` (which must track members for
  /// the restricted region).
  /// With a `team`, the full region's rows are shared out among its threads: each site's new
  /// value reads only the old buffer, so the field is the same bits on any number of threads
  /// (the restricted region, a single cell's neighbourhood, stays on the caller's thread).
  template <class Lattice>
  void step(const Lattice& lat, scalar_field<Dim>& f, worker_team* team = nullptr) {
    if (&f.values() != primed_for_ || !primed_) prime(f);
    if (region_ == solve_region::restricted) {
      collect_sources(lat);
      gather_secretion();
    } else {
      note_acting_labels(lat, team != nullptr && team->size() > 1);
    }
    const double d = p_.diffusion / substeps_, k = p_.decay / substeps_;
    for (int n = 0; n < substeps_; ++n) {
      if (region_ == solve_region::full) full_substep(lat, f, d, k, team);
      else restricted_substep(f, d, k);
    }
  }

  /// The restricted region's source sites of the last step() with their rates per MCS (not
  /// divided by substeps); the full region keeps none (source_pass).
  [[nodiscard]] const std::vector<std::pair<site_index, double>>& sources() const noexcept { return source_sites_; }

 private:
  /// Sites x = lo … hi (empty when lo > hi); also used for ranges of row numbers.
  struct span {
    std::int32_t lo = std::numeric_limits<std::int32_t>::max(), hi = std::numeric_limits<std::int32_t>::min();
    [[nodiscard]] bool empty() const noexcept { return lo > hi; }
    void cover(std::int32_t a, std::int32_t b) noexcept {
      lo = std::min(lo, a);
      hi = std::max(hi, b);
    }
  };

  void prime(scalar_field<Dim>& f) {
    field_storage& cur = f.values();
    for (site_index s : edge_sites_) write(cur, s, cur[s]);
    for (auto* spans : {&live_, &fresh_, &stale_, &candidates_}) std::fill(spans->begin(), spans->end(), span{});
    next_ = field_storage(next_.size());  // the second buffer: exactly 0 off the live set (untouched zero pages)
    live_rows_ = stale_rows_ = span{};
    if (region_ == solve_region::restricted) {  // the full region keeps no spans
      for (std::size_t r = 0; r < row_start_.size(); ++r)
        for (int x = 0; x < geo_.extent(0); ++x) {
          const site_index s = row_start_[r] + static_cast<site_index>(x);
          if (std::fabs(cur[s]) <= negligible_) {
            // The restricted solve's rule from the start: otherwise a tiny value left here
            // would sit in a buffer that no later substep updates or clears.
            if (cur[s] != 0.0) write(cur, s, 0.0);
            continue;
          }
          live_[r].cover(x, x);
          live_rows_.cover(static_cast<std::int32_t>(r), static_cast<std::int32_t>(r));
        }
    }
    primed_ = true;
    primed_for_ = &f.values();
  }

  template <class Lattice>
  void collect_sources(const Lattice& lat) {
    if (!lat.tracks_members()) throw std::logic_error("diffusion solver: the lattice must track members");
    source_sites_.clear();
    for (const secretion& src : p_.sources) {
      for (std::size_t l = 0; l < lat.label_count(); ++l) {
        const auto label = static_cast<typename Lattice::label_type>(l);
        if (lat.type_of(label) != src.type) continue;
        for (site_index s : lat.members(label)) {
          if (src.only_touching && !touches(lat, s, *src.only_touching)) continue;
          source_sites_.emplace_back(s, src.rate);
        }
      }
    }
  }

  /// The sources with their row, x and total secretion per substep: the rates of a site
  /// named by several secretions are added in the order they were collected.
  void gather_secretion() {
    secreting_.clear();
    for (const auto& [s, rate] : source_sites_) {
      const coord<Dim> c = geo_.coordinate(s);
      secreting_.push_back({s, row_of(c), c[0], rate / substeps_});
    }
    if (p_.sources.size() < 2) return;  // one secretion: a site is a member of one label only
    std::stable_sort(secreting_.begin(), secreting_.end(), [](const secreting& a, const secreting& b) { return a.site < b.site; });
    std::size_t out = 0;
    for (std::size_t i = 0; i < secreting_.size(); ++i) {
      if (out > 0 && secreting_[out - 1].site == secreting_[i].site) secreting_[out - 1].rate += secreting_[i].rate;
      else secreting_[out++] = secreting_[i];
    }
    secreting_.resize(out);
  }

  template <class Lattice>
  bool touches(const Lattice& lat, site_index s, type_id t) const noexcept {
    for (std::int32_t d : faces_)
      if (lat.type_of(lat[static_cast<site_index>(static_cast<std::int64_t>(s) + d)]) == t) return true;
    return false;
  }

  /// F + D·Laplacian − k·F at one real site, reading current values (halos valid): the row
  /// kernel's arithmetic (row_kernel.hpp) at a single site.
  double updated(const field_storage& cur, site_index s, double d, double k) const noexcept {
    double v;
    detail::diffuse_span_body<2 * Dim, false>(cur.data() + s, &v, 0, 0, faces_, d, k, 0.0);
    return v;
  }

  /// updated(), cut at `negligible`, into the second buffer for the sites x = lo..hi of row
  /// r: consecutive sites, a loop the compiler vectorises (each site's arithmetic in
  /// updated()'s order, so the values are those of a site-by-site loop). Sources are redone
  /// with their secretion afterwards. Returns the kept sites' span: a kept value is never 0
  /// (its size exceeds `negligible`).
  span update_row(const field_storage& cur, std::size_t r, span c, double d, double k) noexcept {
    const site_index base = row_start_[r];
    const double* p = cur.data() + base;
    double* o = next_.data() + base;
    cut_kernel_(p, o, c.lo, c.hi, faces_, d, k, negligible_);
    store_halos(r, c);
    span kept = c;
    while (kept.lo <= kept.hi && o[kept.lo] == 0.0) ++kept.lo;
    while (kept.hi >= kept.lo && o[kept.hi] == 0.0) --kept.hi;
    return kept.empty() ? span{} : kept;
  }
  /// Sets sites x = lo..hi of row r in the second buffer to 0 (halos too).
  void clear_row(std::size_t r, std::int32_t lo, std::int32_t hi) noexcept {
    if (lo > hi) return;
    double* o = next_.data() + row_start_[r];
    std::fill(o + lo, o + hi + 1, 0.0);
    store_halos(r, {lo, hi});
  }
  /// Copies the second buffer's values of row r's sites in `c` into the face halos that
  /// mirror them: the whole span into the halo row beyond an edge of another axis, and the
  /// row's end sites into their halos along axis 0.
  void store_halos(std::size_t r, span c) noexcept {
    double* row = next_.data() + row_start_[r];
    for (std::int32_t m : row_mirrors_[r])
      if (m) std::copy(row + c.lo, row + c.hi + 1, row + m + c.lo);
    const std::int32_t last = geo_.extent(0) - 1;
    if (c.lo == 0) row[mirror_[0]] = row[0];
    if (c.hi == last) row[last + mirror_[1]] = row[last];
  }

  /// Stores v at real site s and in the face halos that mirror it.
  void write(field_storage& v, site_index s, double value) const noexcept {
    v[s] = value;
    for (std::uint8_t bits = edge_[s]; bits; bits &= static_cast<std::uint8_t>(bits - 1)) {
      const int b = std::countr_zero(bits);
      v[static_cast<site_index>(static_cast<std::int64_t>(s) + mirror_[b])] = value;
    }
  }

  template <class Lattice>
  void full_substep(const Lattice& lat, scalar_field<Dim>& f, double d, double k, worker_team* team) {
    field_storage& cur = f.values();
    const auto& geo = lat.geo();
    const std::int32_t last = geo.extent(0) - 1;
    // A row writes only its own sites of the second buffer (the halos follow below, serially).
    for_each_range(team, row_start_.size(), [&](std::size_t lo, std::size_t hi) {
      for (std::size_t r = lo; r < hi; ++r) {
        full_kernel_(cur.data() + row_start_[r], next_.data() + row_start_[r], 0, last, faces_, d, k, 0.0);
        if (by_row_) secrete_and_take_up(lat, cur, row_start_[r], last);
      }
    });
    for (site_index s : acting_sites_) secrete_and_take_up(lat, cur, s);
    for (site_index s : edge_sites_) write(next_, s, next_[s]);
    f.swap_storage(next_);
    primed_for_ = &f.values();
    last_updated_ = geo.site_count();
  }

  /// Which labels secrete or take up, by their types now (labels and types change between
  /// steps), and how their sites are found this step (source_pass): listed here from the
  /// members, or left to the row pass.
  template <class Lattice>
  void note_acting_labels(const Lattice& lat, bool shared_rows) {
    using label = typename Lattice::label_type;
    acting_labels_.assign(lat.label_count(), 0);
    std::int64_t sites = 0;
    for (std::size_t l = 0; l < lat.label_count(); ++l) {
      const std::size_t t = index_of(lat.type_of(static_cast<label>(l)));
      acting_labels_[l] = t < acting_types_.size() ? acting_types_[t] : 0;
      if (acting_labels_[l]) sites += lat.volume(static_cast<label>(l));
    }
    const bool many = static_cast<std::size_t>(sites) > lat.site_count() / 8;
    by_row_ = sites > 0 && (pass_ == source_pass::by_row || !lat.tracks_members() || (pass_ == source_pass::automatic && many && shared_rows));
    acting_sites_.clear();
    if (sites == 0 || by_row_) return;
    for (std::size_t l = 0; l < lat.label_count(); ++l)
      if (acting_labels_[l])
        for (site_index s : lat.members(static_cast<label>(l))) acting_sites_.push_back(s);
  }

  /// The full region's secretion and uptake at the sites x = 0..last of the row from `row`, by
  /// their type: every secretion of it in the order given, then every uptake (read from the
  /// substep's start), each divided by the substeps — per site the same additions in the same
  /// order as a pass over a list of source sites would make.
  template <class Lattice>
  void secrete_and_take_up(const Lattice& lat, const field_storage& cur, site_index row, std::int32_t last) noexcept {
    const auto* labels = lat.data() + row;
    const std::uint8_t* acting = acting_labels_.data();
    for (std::int32_t x = 0; x <= last; ++x)
      if (acting[labels[x]]) secrete_and_take_up(lat, cur, row + static_cast<site_index>(x));
  }
  /// ... at one site of a secreting or uptaking type.
  template <class Lattice>
  void secrete_and_take_up(const Lattice& lat, const field_storage& cur, site_index s) noexcept {
    const std::size_t t = index_of(lat.type_of(lat[s]));
    double v = next_[s];
    for (const secretion& src : p_.sources)
      if (index_of(src.type) == t && (!src.only_touching || touches(lat, s, *src.only_touching))) v += src.rate / substeps_;
    for (const uptake& u : p_.sinks)
      if (index_of(u.type) == t) v -= std::min(u.max_uptake / substeps_, u.relative_rate / substeps_ * cur[s]);
    next_[s] = v;
  }

  void restricted_substep(scalar_field<Dim>& f, double d, double k) {
    const field_storage& cur = f.values();
    // Candidates = (live sites ∪ sources) and their face neighbours, row by row along
    // axis 0: each row's span of possibly nonzero sites, one site wider (the whole row when
    // that wraps a periodic axis 0), and the spans of its face-neighbour rows. A candidate
    // span may hold sites that are none; their value and all six neighbours' are exactly 0,
    // so they compute to exactly +0 — what not updating them would leave.
    for (const secreting& src : secreting_) {
      live_[static_cast<std::size_t>(src.row)].cover(src.x, src.x);
      live_rows_.cover(src.row, src.row);
    }
    if (live_rows_.empty()) {
      last_updated_ = 0;
      return;
    }
    const std::int32_t last = geo_.extent(0) - 1;
    span candidate_rows;
    for (std::int32_t r = live_rows_.lo; r <= live_rows_.hi; ++r) {
      const span live = live_[static_cast<std::size_t>(r)];
      if (live.empty()) continue;
      span wide{live.lo - 1, live.hi + 1};
      if (wide.lo < 0 || wide.hi > last) {
        if (geo_.periodic(0)) wide = {0, last};
        else wide = {std::max(wide.lo, 0), std::min(wide.hi, last)};
      }
      candidates_[static_cast<std::size_t>(r)].cover(wide.lo, wide.hi);
      candidate_rows.cover(r, r);
      for (std::int32_t q : row_neighbours_[static_cast<std::size_t>(r)]) {
        if (q < 0) continue;
        candidates_[static_cast<std::size_t>(q)].cover(live.lo, live.hi);
        candidate_rows.cover(q, q);
      }
    }
    // One pass: the new value of every candidate goes straight into the other buffer, cut at
    // `negligible` (the sources get their secretion below); the two buffers are swapped at
    // the end. That buffer still holds the values of two substeps ago: those outside the
    // candidates are set to 0, so that it is exactly 0 off the new live set.
    std::size_t updated_sites = 0;
    span fresh_rows;
    for (std::int32_t r = candidate_rows.lo; r <= candidate_rows.hi; ++r) {
      const auto row = static_cast<std::size_t>(r);
      span& c = candidates_[row];
      if (c.empty()) continue;
      const span kept = update_row(cur, row, c, d, k);
      updated_sites += static_cast<std::size_t>(c.hi - c.lo + 1);
      if (!kept.empty()) {
        fresh_[row] = kept;
        fresh_rows.cover(r, r);
      }
      span& old = stale_[row];
      if (!old.empty()) {
        clear_row(row, old.lo, std::min(old.hi, c.lo - 1));
        clear_row(row, std::max(old.lo, c.hi + 1), old.hi);
        old = span{};
      }
      c = span{};
    }
    for (std::int32_t r = stale_rows_.lo; r <= stale_rows_.hi; ++r) {
      span& old = stale_[static_cast<std::size_t>(r)];
      if (old.empty()) continue;
      clear_row(static_cast<std::size_t>(r), old.lo, old.hi);
      old = span{};
    }
    // The sources again, now with their secretion: F + D·Laplacian − k·F + k_s, then the cut
    // (a site without secretion adds nothing: v + 0 is v, and a −0 is cut to 0 anyway).
    for (const secreting& src : secreting_) {
      const double v = negligible_cut(updated(cur, src.site, d, k) + src.rate, negligible_);
      write(next_, src.site, v);
      if (v != 0.0) {
        fresh_[static_cast<std::size_t>(src.row)].cover(src.x, src.x);
        fresh_rows.cover(src.row, src.row);
      }
    }
    // Rotate: the input's nonzero spans become the stale spans of the buffer it turns into.
    std::swap(stale_, live_);
    stale_rows_ = live_rows_;
    std::swap(live_, fresh_);
    live_rows_ = fresh_rows;
    f.swap_storage(next_);
    last_updated_ = updated_sites;
  }

  void mark_acting(type_id t) {
    if (acting_types_.size() <= index_of(t)) acting_types_.resize(index_of(t) + 1, 0);
    acting_types_[index_of(t)] = 1;
  }

  /// The row (along axis 0) of a real coordinate.
  [[nodiscard]] std::int32_t row_of(const coord<Dim>& c) const noexcept {
    std::int32_t r = 0;
    for (std::size_t a = Dim; a-- > 1;) r = r * geo_.extent(a) + c[a];
    return r;
  }

  diffusion_parameters p_;
  solve_region region_;
  double negligible_;
  int substeps_ = 1;
  std::array<std::int32_t, 2 * Dim> faces_;
  field_storage next_;
  kernel_isa isa_ = chosen_kernel_isa();
  diffuse_span_fn<2 * Dim, true> cut_kernel_ = diffuse_span_kernel<2 * Dim, true>(isa_);
  diffuse_span_fn<2 * Dim, false> full_kernel_ = diffuse_span_kernel<2 * Dim, false>(isa_);
  bool primed_ = false;
  std::vector<std::uint8_t> edge_;     ///< per real site: bit 2a low edge of axis a, 2a+1 high edge
  std::array<std::int32_t, 2 * Dim> mirror_{};
  std::vector<site_index> edge_sites_;
  const field_storage* primed_for_ = nullptr;
  struct secreting {
    site_index site;
    std::int32_t row, x;
    double rate;  ///< per substep
  };
  std::vector<secreting> secreting_;      ///< the restricted region's sources (gather_secretion)
  std::vector<std::uint8_t> acting_types_;   ///< by type: 1 if a secretion or an uptake names it (the full region)
  std::vector<std::uint8_t> acting_labels_;  ///< the same by label, for the current step
  std::vector<site_index> acting_sites_;     ///< their sites, when listed this step
  bool by_row_ = false;                      ///< found by the row pass this step
  source_pass pass_ = source_pass::automatic;
  geometry<Dim> geo_;
  // The restricted region, by rows along axis 0 (row r holds the sites row_start_[r] + x,
  // x = 0 … extent(0) − 1). Each span covers every nonzero site of its row (it may cover
  // zeros too); a range of row numbers covers every row with a non-empty span.
  std::vector<site_index> row_start_;
  std::vector<std::array<std::int32_t, 2 * (Dim - 1)>> row_mirrors_;  ///< offsets to the halo rows mirroring it (0: none)
  std::vector<std::array<std::int32_t, 2 * (Dim - 1)>> row_neighbours_;  ///< face-neighbour rows (−1: none)
  std::vector<span> live_;                ///< the field's nonzero sites (and this substep's sources)
  std::vector<span> fresh_;               ///< the new live set, built by the current substep
  std::vector<span> stale_;               ///< the second buffer's nonzero sites
  std::vector<span> candidates_;          ///< the current substep's candidates (empty between substeps)
  span live_rows_, stale_rows_;
  std::vector<std::pair<site_index, double>> source_sites_;
  std::size_t last_updated_ = 0;
};

}  // namespace cellpotts
