// The checkpoint sections every CPM has, for any lattice<Dim, Label>, any hamiltonian<...>
// and any fields — header-only, so a model of one's own checkpoints with a few calls:
//
//   io::checkpoint_archive a("my-model");
//   io::save_sweep(a, mc);                    // "sweep": temperature, the sampler's state
//   io::save_lattice(a, lat);                 // "lattice", "labels", "members", "boundary"
//   io::save_terms(a, h);                     // "term.<i>" for every term with state
//   io::save_field(a, "field.chemokine", lat, c);
//   io::save_observer(a, "observer.contacts", table);  // outputs that continue after a resume
//   io::save_generator(a, "rng", g);
//   io::save_counters(a, mcs, counts);        // "counters"
//   io::write_checkpoint(path, a);
//   ...  and the same with load_* after building the model afresh from its configuration,
//   load_sweep first (it decides whether the lattice keeps a boundary set), then
//   load_lattice, then load_terms (terms that recount count the restored sites).
//
// What is saved is what changes during a run; what is configuration (types, J tables, the
// lattice's extent, the copy order) is rebuilt by the model and only checked against. A term
// has state when it has save_state(Writer&) and load_state(Reader&, const Lattice&)
// (volume, surface, persistence, activity and connectivity constraints); terms without
// (contact energy, chemotaxis) hold nothing a run changes. Every load checks what it
// reads against the model before changing anything it cannot undo, and names file and
// section in its io_error.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts::io {

template <class Term, class Lattice>
concept StatefulTerm = requires(const Term& ct, Term& t, byte_writer& w, byte_reader& r, const Lattice& lat) {
  ct.save_state(w);
  t.load_state(r, lat);
};

namespace detail {
/// Runs `f`, turning a model's std::invalid_argument into an io_error naming the section.
template <class F>
void checked(const byte_reader& r, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("does not fit this model: ") + e.what());
  } catch (const std::length_error& e) {
    r.fail(std::string("does not fit this model: ") + e.what());
  }
}
/// An order section ("members", "boundary") is there exactly when the lattice keeps that order.
template <class Restore>
void load_order(const checkpoint_archive& a, const std::string& name, const std::string& what, bool kept,
                const byte_reader& lattice_section, Restore&& restore) {
  if (kept != a.has(name)) lattice_section.fail("saved with " + what + (a.has(name) ? "" : " not") + " tracked");
  if (!kept) return;
  auto r = a.read(name);
  const auto order = r.template get_vector<site_index>();
  r.finish();
  checked(r, [&] { restore(order); });
}
}  // namespace detail

// ----- the lattice: sites, label table, member and boundary orders -----------------------------
namespace detail {
template <std::size_t Dim, class Label>
void save_label_table(checkpoint_archive& a, const lattice<Dim, Label>& lat) {
  auto& t = a.add("labels");
  // Field by field (label_info has padding, whose bytes would make files differ).
  std::vector<std::uint32_t> cells;
  std::vector<std::uint8_t> types, frozen;
  for (std::size_t l = 0; l < lat.label_count(); ++l) {
    const auto& i = lat.info(static_cast<Label>(l));
    cells.push_back(index_of(i.cell));
    types.push_back(static_cast<std::uint8_t>(index_of(i.type)));
    frozen.push_back(i.frozen ? 1 : 0);
  }
  t.put(static_cast<std::uint32_t>(lat.type_count()));
  t.put_vector(cells);
  t.put_vector(types);
  t.put_vector(frozen);
  t.put_vector(lat.free_labels());
  t.put(lat.last_cell());
}
template <class Label>
struct label_table {
  std::vector<label_info> info;
  std::vector<Label> free;
  std::uint32_t last_cell = 0;
};
template <std::size_t Dim, class Label>
label_table<Label> load_label_table(const lattice<Dim, Label>& lat, byte_reader& t) {
  if (t.template get<std::uint32_t>() != lat.type_count()) t.fail("another number of cell types");
  const auto cells = t.template get_vector<std::uint32_t>();
  const auto types = t.template get_vector<std::uint8_t>();
  const auto frozen = t.template get_vector<std::uint8_t>();
  label_table<Label> out;
  out.free = t.template get_vector<Label>();
  out.last_cell = t.template get<std::uint32_t>();
  t.finish();
  if (types.size() != cells.size() || frozen.size() != cells.size()) t.fail("per-label tables differ in length");
  for (std::size_t l = 0; l < cells.size(); ++l) {
    if (frozen[l] > 1) t.fail("a frozen flag that is neither 0 nor 1");
    out.info.push_back({cell_id(cells[l]), type_id(types[l]), frozen[l] == 1});
  }
  return out;
}
/// The head of a lattice section: dimension, label width, extents.
template <std::size_t Dim, class Label>
void put_lattice_head(byte_writer& w, const lattice<Dim, Label>& lat) {
  w.put(static_cast<std::uint32_t>(Dim));
  w.put(static_cast<std::uint32_t>(sizeof(Label)));
  for (std::size_t d = 0; d < Dim; ++d) w.put(static_cast<std::int32_t>(lat.geo().extent(d)));
}
/// Section "lattice.share": the lattice's head, the window, every label's totals.
template <std::size_t Dim, class Label>
void put_share(checkpoint_archive& a, const lattice<Dim, Label>& lat, const plane_window& window, const std::vector<compartment_stats<Dim>>& stats) {
  auto& w = a.add("lattice.share");
  put_lattice_head(w, lat);
  w.put(static_cast<std::int32_t>(window.lo));
  w.put(static_cast<std::int32_t>(window.hi));
  w.put_vector(stats);
}
template <std::size_t Dim, class Label>
void check_lattice_head(byte_reader& r, const lattice<Dim, Label>& lat) {
  if (r.template get<std::uint32_t>() != Dim || r.template get<std::uint32_t>() != sizeof(Label))
    r.fail("a lattice of another dimension or label type");
  for (std::size_t d = 0; d < Dim; ++d)
    if (r.template get<std::int32_t>() != lat.geo().extent(d)) r.fail("a lattice of another extent");
}
}  // namespace detail

/// Section "lattice" (with "labels", and "members" / "boundary" where the lattice tracks them)
/// of the sites `planes` gives — `lat`'s own, or a distributed run's sent to its writer
/// (parallel_sweep::planes_at_writer: `lat` then gives the label table) — labels, then images,
/// in site order (one pass of the planes each, and none in a checkpoint's count pass).
template <std::size_t Dim, class Label>
void save_lattice(checkpoint_archive& a, const lattice<Dim, Label>& lat, const typename lattice<Dim, Label>::planes_type& planes) {
  using image_type = typename lattice<Dim, Label>::image_type;
  auto& w = a.add("lattice");
  detail::put_lattice_head(w, lat);
  // Written in place (put_vector's layout): no per-site temporaries at the checkpoint's peak.
  w.reserve(2 * sizeof(std::uint64_t) + lat.site_count() * (sizeof(Label) + sizeof(image_type)) + 64);
  w.put_sequence<Label>(lat.site_count(), [&](auto&& emit) {
    planes({}, [&](int, std::span<const Label> labels, std::span<const image_type>) {
      for (const Label l : labels) emit(l);
    });
  });
  w.put_sequence<image_type>(lat.site_count(), [&](auto&& emit) {
    planes({}, [&](int, std::span<const Label>, std::span<const image_type> images) {
      for (const image_type& i : images) emit(i);
    });
  });
  detail::save_label_table(a, lat);
  if (lat.tracks_members()) a.add("members").put_vector(lat.member_order());
  if (lat.tracks_boundary()) a.add("boundary").put_vector(lat.boundary_sites().items());
}
template <std::size_t Dim, class Label>
void save_lattice(checkpoint_archive& a, const lattice<Dim, Label>& lat) {
  if (lat.windowed())
    throw std::logic_error("save_lattice: this lattice keeps only a window of its planes (a process of a distributed sweep); "
                           "its writer saves the run from the planes every process sends it");
  save_lattice(a, lat, lat.planes());
}

/// What one process of a distributed sweep needs of a whole lattice (lattice::restore_share),
/// but for its sites: every label's totals and the label table, as section "lattice.share" (and
/// "labels") in place of save_lattice's "lattice", which load_lattice reads instead. The sites of
/// `window`'s planes follow in pieces (emit_share_sites, take_share_sites), so that a process
/// never holds its whole share at once.
template <std::size_t Dim, class Label>
void save_lattice_share(checkpoint_archive& a, const lattice<Dim, Label>& lat, const plane_window& window) {
  if (lat.windowed() || lat.tracks_members() || lat.tracks_boundary())
    throw std::logic_error("save_lattice_share: a share is cut from a whole lattice without member lists or a boundary set");
  std::vector<compartment_stats<Dim>> stats;
  for (std::size_t l = 0; l < lat.label_count(); ++l) stats.push_back(lat.stats(static_cast<Label>(l)));
  detail::put_share(a, lat, window, stats);
  detail::save_label_table(a, lat);
}

/// The sites of `window`'s share of `lat`, to emit(std::string_view) in pieces of at most
/// `per_piece` sites, each [count: u64][labels][images] (take_share_sites reads one).
template <std::size_t Dim, class Label, class Emit>
void emit_share_sites(const lattice<Dim, Label>& lat, const plane_window& window, Emit&& emit, std::size_t per_piece = std::size_t{1} << 18) {
  using image_type = typename lattice<Dim, Label>::image_type;
  std::vector<Label> labels;
  std::vector<image_type> images;
  std::string piece;
  const auto flush = [&] {
    const std::uint64_t n = labels.size();
    piece.assign(reinterpret_cast<const char*>(&n), sizeof n);
    piece.append(reinterpret_cast<const char*>(labels.data()), n * sizeof(Label));
    piece.append(reinterpret_cast<const char*>(images.data()), n * sizeof(image_type));
    emit(std::string_view(piece));
    labels.clear(), images.clear();
  };
  lat.for_each_site_of(window, [&](site_index s) {
    labels.push_back(lat[s]), images.push_back(lat.image(s));
    if (labels.size() == per_piece) flush();
  });
  if (!labels.empty()) flush();
}
/// One of emit_share_sites' pieces onto `lat` (restoring its share: load_lattice of the share
/// first), as sites [first, …); returns how many it held. std::invalid_argument for
/// a piece that is not one.
template <std::size_t Dim, class Label>
std::size_t take_share_sites(lattice<Dim, Label>& lat, std::size_t first, std::string_view piece) {
  using image_type = typename lattice<Dim, Label>::image_type;
  std::uint64_t n = 0;
  if (piece.size() < sizeof n) throw std::invalid_argument("a share's piece without its count");
  std::memcpy(&n, piece.data(), sizeof n);
  if (n > (piece.size() - sizeof n) / (sizeof(Label) + sizeof(image_type)) || piece.size() != sizeof n + n * (sizeof(Label) + sizeof(image_type)))
    throw std::invalid_argument("a share's piece of " + std::to_string(piece.size()) + " bytes does not hold the " + std::to_string(n) + " sites it says");
  std::vector<Label> labels(n);
  std::vector<image_type> images(n);
  std::memcpy(labels.data(), piece.data() + sizeof n, n * sizeof(Label));
  std::memcpy(images.data(), piece.data() + sizeof n + n * sizeof(Label), n * sizeof(image_type));
  lat.receive_share_sites(first, labels, images);
  return static_cast<std::size_t>(n);
}

/// One process's share of the checkpoint at `path` for a lattice that keeps a window of planes,
/// read a piece at a time — no process of a distributed run resuming holds the whole lattice:
/// archive() has every section but "lattice" (the checksum checked over the whole file), with
/// save_lattice_share's "lattice.share" for the window in its place — every label's totals
/// counted from the file's sites — for load_lattice; take_sites(lat) then gives the window's
/// sites to that lattice (after load_lattice), a plane at a time. The lattice section is read
/// three times (the checksum, the totals, the window's planes).
template <std::size_t Dim, class Label>
class checkpoint_share {
 public:
  using image_type = typename lattice<Dim, Label>::image_type;
  checkpoint_share(const std::filesystem::path& path, std::string_view expected_model, const lattice<Dim, Label>& lat) : path_(path) {
    if (!lat.windowed()) throw std::logic_error("checkpoint_share: a share is read for a lattice that keeps a window of planes");
    std::map<std::string, checkpoint_archive::file_extent> skipped;
    archive_ = checkpoint_archive::read_skipping(path, expected_model, {"lattice"}, skipped);
    if (!skipped.count("lattice")) throw io_error(path.string() + ": checkpoint has no section 'lattice' (a share of another run?)");
    const auto extent = skipped.at("lattice");
    // The section: the head, then the labels and the images as put_sequence lays them out.
    std::ifstream in(path, std::ios::binary);
    const std::size_t head_bytes = 8 + 4 * Dim, n = lat.site_count();
    std::string head(head_bytes + 8, '\0');
    in.seekg(static_cast<std::streamoff>(extent.offset));
    if (!in.read(head.data(), static_cast<std::streamsize>(head.size()))) fail("its lattice section is shorter than its head");
    byte_reader r(head, path.string() + ": checkpoint section 'lattice'");
    detail::check_lattice_head(r, lat);
    if (r.template get<std::uint64_t>() != n) fail("its lattice holds another number of sites");
    labels_at_ = extent.offset + head_bytes + 8;
    images_at_ = labels_at_ + n * sizeof(Label) + 8;
    if (images_at_ + n * sizeof(image_type) != extent.offset + extent.size) fail("its lattice section is not the size of its sites");
    // Every label's totals: labels and images in step, a chunk at a time.
    auto t = archive_.read("labels");
    (void)t.template get<std::uint32_t>();                // save_label_table: the type count, then the labels' cells
    const auto labels = t.template get<std::uint64_t>();
    // (Its cells, types and frozen flags take 6 bytes a label: a table the section cannot hold is
    // refused before anything is allocated for it.)
    if (labels > std::uint64_t{std::numeric_limits<Label>::max()} + 1 || labels > archive_.raw("labels").size() / 6)
      fail("its label table is longer than its labels can say, or than its section");
    std::vector<compartment_stats<Dim>> stats(static_cast<std::size_t>(labels));
    const auto& geo = lat.geo();
    each_site(0, n, [&](std::size_t k, Label l, const image_type& img) {
      if (l >= stats.size() || l == lattice<Dim, Label>::outside) fail("a site has a label outside the table");
      std::array<std::int64_t, Dim> u{};
      std::size_t rest = k;
      for (std::size_t a = 0; a < Dim; ++a) {
        const auto e = static_cast<std::size_t>(geo.extent(a));
        u[a] = static_cast<std::int64_t>(rest % e) + static_cast<std::int64_t>(geo.extent(a)) * img[a];
        rest /= e;
      }
      stats[l].add(u, 1);
    });
    detail::put_share(archive_, lat, lat.window(), stats);
  }
  [[nodiscard]] const checkpoint_archive& archive() const noexcept { return archive_; }
  /// The window's sites onto `lat` (load_lattice of archive() first), a plane at a time.
  void take_sites(lattice<Dim, Label>& lat) const {
    const std::size_t per_plane = lat.sites_per_plane();
    std::vector<Label> labels;
    std::vector<image_type> images;
    std::size_t first = 0;
    for (const int z : lat.planes_of(lat.window())) {
      labels.clear(), images.clear();
      each_site(static_cast<std::size_t>(z) * per_plane, per_plane, [&](std::size_t, Label l, const image_type& img) {
        labels.push_back(l), images.push_back(img);
      });
      lat.receive_share_sites(first, labels, images);
      first += per_plane;
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw io_error(path_.string() + ": checkpoint " + what); }
  /// visit(k, label, image) for the sites [from, from + count) of the file's lattice section.
  template <class Visit>
  void each_site(std::size_t from, std::size_t count, Visit&& visit) const {
    std::ifstream labels(path_, std::ios::binary), images(path_, std::ios::binary);
    labels.seekg(static_cast<std::streamoff>(labels_at_ + from * sizeof(Label)));
    images.seekg(static_cast<std::streamoff>(images_at_ + from * sizeof(image_type)));
    constexpr std::size_t chunk = std::size_t{1} << 16;
    std::vector<Label> l(chunk);
    std::vector<image_type> i(chunk);
    for (std::size_t k = 0; k < count;) {
      const std::size_t m = std::min(chunk, count - k);
      if (!labels.read(reinterpret_cast<char*>(l.data()), static_cast<std::streamsize>(m * sizeof(Label))) ||
          !images.read(reinterpret_cast<char*>(i.data()), static_cast<std::streamsize>(m * sizeof(image_type))))
        fail("read error in its lattice section");
      for (std::size_t j = 0; j < m; ++j) visit(from + k + j, l[j], i[j]);
      k += m;
    }
  }
  std::filesystem::path path_;
  checkpoint_archive archive_{""};
  std::uint64_t labels_at_ = 0, images_at_ = 0;
};

/// Restores onto a lattice built by the model's set-up (same geometry, types registered,
/// members and boundary tracked as when saved), from save_lattice's sections, or onto a
/// lattice that keeps a window of planes from save_lattice_share's for that window (its sites
/// then still to come: take_share_sites).
template <std::size_t Dim, class Label>
void load_lattice(const checkpoint_archive& a, lattice<Dim, Label>& lat) {
  using image_type = typename lattice<Dim, Label>::image_type;
  if (a.has("lattice.share")) {
    auto r = a.read("lattice.share");
    detail::check_lattice_head(r, lat);
    const plane_window window{r.template get<std::int32_t>(), r.template get<std::int32_t>()};
    if (!(window == lat.window())) r.fail("a share of other planes than this process keeps");
    const auto stats = r.template get_vector<compartment_stats<Dim>>();
    r.finish();
    auto t = a.read("labels");
    auto table = detail::load_label_table(lat, t);
    detail::checked(t, [&] { lat.restore_share(std::move(table.info), std::move(table.free), table.last_cell, stats); });
    return;
  }
  auto r = a.read("lattice");
  detail::check_lattice_head(r, lat);
  const auto labels = r.template get_vector<Label>();
  const auto images = r.template get_vector<image_type>();
  r.finish();
  auto t = a.read("labels");
  auto table = detail::load_label_table(lat, t);
  detail::checked(t, [&] { lat.restore(std::move(table.info), std::move(table.free), table.last_cell, labels, images); });

  detail::load_order(a, "members", "member lists", lat.tracks_members(), r, [&](const auto& o) { lat.restore_member_order(o); });
  detail::load_order(a, "boundary", "the boundary set", lat.tracks_boundary(), r, [&](const auto& o) { lat.restore_boundary_order(o); });
}

// ----- the sweep: temperature and sampler (load it before the lattice) ------------------------
template <class Sweep>
void save_sweep(checkpoint_archive& a, const Sweep& sweep) {
  sweep.save_state(a.add("sweep"));
}
template <class Sweep>
void load_sweep(const checkpoint_archive& a, Sweep& sweep) {
  auto r = a.read("sweep");
  detail::checked(r, [&] { sweep.load_state(r); });
  r.finish();
}

// ----- the terms' state --------------------------------------------------------------------
/// Saves "term.<i>" for every term with save_state(Writer&) (what load_terms reads back).
template <class Hamiltonian>
void save_terms(checkpoint_archive& a, const Hamiltonian& h) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ([&] {
      using term = std::decay_t<decltype(h.template term<I>())>;
      if constexpr (requires(const term& t, byte_writer& w) { t.save_state(w); })
        h.template term<I>().save_state(a.add("term." + std::to_string(I)));
    }(), ...);
  }(std::make_index_sequence<Hamiltonian::term_count>{});
}
/// The same; the lattice is not needed to save (kept for the calls that pass it).
template <class Hamiltonian, class Lattice>
void save_terms(checkpoint_archive& a, const Hamiltonian& h, const Lattice&) {
  save_terms(a, h);
}

/// Call after load_lattice: terms that recount (the surface constraint) count the restored sites.
template <class Hamiltonian, class Lattice>
void load_terms(const checkpoint_archive& a, Hamiltonian& h, const Lattice& lat) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ([&] {
      using term = std::decay_t<decltype(h.template term<I>())>;
      const std::string name = "term." + std::to_string(I);
      if constexpr (StatefulTerm<term, Lattice>) {
        auto r = a.read(name);
        detail::checked(r, [&] { h.template term<I>().load_state(r, lat); });
        r.finish();
      } else if (a.has(name)) {
        throw io_error(a.where() + ": checkpoint section '" + name + "' holds state for a term that has none here (another model?)");
      }
    }(), ...);
  }(std::make_index_sequence<Hamiltonian::term_count>{});
}

// ----- resumable observers: outputs that grow as the run goes ----------------------------------
/// An observer whose output continues after a resume (a table written row by row, as
/// io::trajectory_file): save_state(Writer&) and load_state(Reader&).
template <class Observer>
concept ResumableObserver = requires(Observer& o, byte_writer& w, byte_reader& r) {
  o.save_state(w);
  o.load_state(r);
};
/// Section `name` ("observer.contacts", …) holds the observer's state.
template <ResumableObserver Observer>
void save_observer(checkpoint_archive& a, const std::string& name, Observer& o) {
  o.save_state(a.add(name));
}
template <ResumableObserver Observer>
void load_observer(const checkpoint_archive& a, const std::string& name, Observer& o) {
  auto r = a.read(name);
  detail::checked(r, [&] { o.load_state(r); });
  r.finish();
}

// ----- fields, generators, counters --------------------------------------------------------
/// A field's values at the real sites (geometry order); halos are the solver's to refill.
template <class Lattice, class Field>
void save_field(checkpoint_archive& a, const std::string& name, const Lattice& lat, const Field& f) {
  a.add(name).put_sequence<double>(lat.site_count(), [&](auto&& emit) { lat.for_each_site([&](site_index s) { emit(f[s]); }); });
}
template <class Lattice, class Field>
void load_field(const checkpoint_archive& a, const std::string& name, const Lattice& lat, Field& f) {
  auto r = a.read(name);
  const auto v = r.template get_vector<double>();
  r.finish();
  if (v.size() != lat.site_count()) r.fail("holds " + std::to_string(v.size()) + " values for " + std::to_string(lat.site_count()) + " sites");
  for (double x : v)
    if (!std::isfinite(x)) r.fail("a value is not finite");
  std::size_t k = 0;
  lat.for_each_site([&](site_index s) { f[s] = v[k++]; });
}

inline void save_generator(checkpoint_archive& a, const std::string& name, const rng& g) { a.add(name).put(g.state()); }
inline void load_generator(const checkpoint_archive& a, const std::string& name, rng& g) {
  auto r = a.read(name);
  const auto s = r.get<rng::state_type>();
  r.finish();
  if (s == rng::state_type{}) r.fail("the generator state is all zero");
  g.set_state(s);
}

/// The MCS count and the sweep's counters (any trivially copyable counter type).
template <class Counts>
void save_counters(checkpoint_archive& a, std::uint64_t mcs, const Counts& counts) {
  auto& w = a.add("counters");
  w.put(mcs);
  w.put(counts);
}
template <class Counts>
std::pair<std::uint64_t, Counts> load_counters(const checkpoint_archive& a) {
  auto r = a.read("counters");
  const auto mcs = r.get<std::uint64_t>();
  const auto counts = r.get<Counts>();
  r.finish();
  return {mcs, counts};
}

}  // namespace cellpotts::io
