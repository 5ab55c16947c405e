// The distributed parallel sweep (mc/parallel_sweep.hpp, sharing::distributed): each process
// keeps only the planes its blocks read (lattice plane_window) and learns of the others' copies
// as labels (lattice::receive_copy). Oracles:
//   - the one-process parallel sweep of the same decomposition: every kept site's label and
//     image, every label's volume and centre sums and the sweep's counts, bit for bit, for 2–4
//     processes (windowed ones next to one that keeps everything), 2D bounded and 3D periodic
//     (windows that wrap around the seam; cells that cross it);
//   - a checkpoint of the one-process run resumed by 3 windowed processes: the uninterrupted run;
//   - the halo exchange: nothing point to point between processes whose windows share neither
//     planes nor cells; cells that come into a window arrive with their totals;
//   - rows without the sites: gather_totals gives rank 0 every label's totals, and the contact
//     counts summed over the processes' planes are the whole lattice's, while its sites beyond
//     its window stay stale;
//   - a windowed rank 0 writes from the planes the others send it (planes_at_writer): the
//     one-process lattice's sites in order, and its checkpoint section and .vti byte for byte;
//   - the memory a window leaves out is never touched (mincore over the label array);
//   - what cannot be distributed is refused by name.
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <functional>
#include <cstdint>
#include <memory>
#include <numeric>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/io/model_state.hpp"
#include "cellpotts/io/vti.hpp"
#include "cellpotts/lattice/contacts.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/mc/parallel_sweep.hpp"
#include "cellpotts/model/initializers.hpp"
#include "support/catch.hpp"
#include "support/in_process_peers.hpp"

namespace cp = cellpotts;
using cp::boundary;

namespace {

/// CompuCell3D's cellsort energies (contact and volume: terms that keep no state of their own),
/// swept in blocks on a lattice that keeps every plane or a window of them.
template <std::size_t Dim>
struct sorting_process {
  using lattice_type = cp::lattice<Dim>;
  using energy = cp::hamiltonian<cp::interface_energy<Dim, 2>, cp::volume_constraint>;
  using sweep_type = cp::metropolis<lattice_type, energy, cp::uniform_sampler>;
  lattice_type lat;
  energy h;
  sweep_type mc;
  cp::parallel_sweep<sweep_type> sweep;
  std::uint64_t mcs = 0;

  /// From a saved state (io::save_lattice) and the terms' parameters.
  sorting_process(const cp::io::checkpoint_archive& state, const cp::geometry<Dim>& geo, cp::plane_window window,
                  const energy& terms, const cp::decomposition<Dim>& layout)
      : lat(loaded(state, geo, window)), h(terms), mc(lat, h, 10.0, 2), sweep(mc, layout, 1) {
    mcs = state.read("mcs").template get<std::uint64_t>();
  }
  static lattice_type loaded(const cp::io::checkpoint_archive& state, const cp::geometry<Dim>& geo, cp::plane_window window) {
    lattice_type l(geo, window);
    l.add_type("Condensing"), l.add_type("NonCondensing");
    cp::io::load_lattice(state, l);
    return l;
  }
  void step(std::uint64_t seed) { sweep.sweep(seed, mcs++); }
  void save(cp::io::checkpoint_archive& a) const {
    cp::io::save_lattice(a, lat);
    a.add("mcs").put(mcs);
  }
};

/// The initial state: cubes of side 4 of the two types over the box, and the terms for it.
template <std::size_t Dim>
std::pair<std::unique_ptr<cp::io::checkpoint_archive>, typename sorting_process<Dim>::energy> initial_state(const cp::geometry<Dim>& geo,
                                                                                                           cp::coord<Dim> lo, cp::coord<Dim> hi) {
  cp::lattice<Dim> lat(geo);
  const auto a = lat.add_type("Condensing"), b = lat.add_type("NonCondensing");
  cp::rng g(7);
  const auto made = cp::model::uniform_initializer(lat, cp::model::uniform_layout<Dim>{lo, hi, 4, 0, {a, b}}, g);
  cp::interface_energy<Dim, 2> contact(geo, lat.type_count());
  contact.set_external(cp::medium_type, a, 16), contact.set_external(cp::medium_type, b, 16);
  contact.set_external(a, a, 2), contact.set_external(b, b, 16), contact.set_external(a, b, 11);
  cp::volume_constraint volume;
  for (const auto l : made) volume.set(l, 2.0, 16.0);
  auto state = std::make_unique<cp::io::checkpoint_archive>("sorting");
  cp::io::save_lattice(*state, lat);
  state->add("mcs").put(std::uint64_t{0});
  return {std::move(state), typename sorting_process<Dim>::energy{contact, volume}};
}

/// Every kept site's label and image; the volume and centre sums of the environment's labels and
/// of every cell with a site in the window (the ones a process holds; a windowed process's
/// totals of the others may be stale), the sweep's counts.
template <std::size_t Dim>
void require_same(const sorting_process<Dim>& part, const sorting_process<Dim>& whole) {
  std::size_t kept = 0;
  std::vector<bool> held(whole.lat.label_count());
  whole.lat.for_each_site([&](cp::site_index s) {
    if (!part.lat.keeps(s)) return;
    ++kept;
    REQUIRE(part.lat[s] == whole.lat[s]);
    REQUIRE(part.lat.image(s) == whole.lat.image(s));
    held[whole.lat[s]] = true;
  });
  REQUIRE(kept > 0);
  REQUIRE(part.lat.label_count() == whole.lat.label_count());
  std::size_t compared = 0;
  for (std::size_t l = 0; l < whole.lat.label_count(); ++l) {
    const auto label = static_cast<std::uint16_t>(l);
    if (!held[l] && whole.lat.cell_of(label) != cp::environment) {
      // What a process keeps of a cell away from its window: its totals when it last held it
      // (or at the start), zero once it died; so exactly the living cells have a volume.
      INFO("label " << l << ", not held");
      REQUIRE((part.lat.volume(label) > 0) == (whole.lat.volume(label) > 0));
      continue;
    }
    ++compared;
    INFO("label " << l);
    REQUIRE(part.lat.stats(label) == whole.lat.stats(label));
  }
  REQUIRE(compared > 1);
}

/// `ranks` processes from `state`, each on its own thread for `steps` MCS; rank 0 keeps every
/// plane when `whole_rank0` (a mix of windowed and whole lattices), the others their windows.
/// `traffic`, when given: the words each process sent each other one point to point. At the end
/// the whole lattice is brought up to date (parallel_sweep::gather_whole) unless `gather` is false.
template <std::size_t Dim>
std::vector<std::unique_ptr<sorting_process<Dim>>> run_distributed(const cp::io::checkpoint_archive& state, const cp::geometry<Dim>& geo,
                                                                   const typename sorting_process<Dim>::energy& terms,
                                                                   const cp::decomposition<Dim>& layout, int ranks, bool whole_rank0, int steps,
                                                                   std::vector<std::vector<std::uint64_t>>* traffic = nullptr, bool gather = true,
                                                                   const std::function<void(sorting_process<Dim>&, int)>& at_end = {}) {
  const int ghost = cp::ghost_planes(cp::reach_of_order<Dim>(2));
  cp::testing::shared_exchange x(ranks);
  std::vector<cp::testing::in_process_peers> peers;
  std::vector<std::unique_ptr<sorting_process<Dim>>> procs;
  for (int r = 0; r < ranks; ++r) {
    peers.emplace_back(x, r, ranks);
    const auto window = r == 0 && whole_rank0 ? cp::plane_window{} : layout.window_of(r, ranks, ghost);
    procs.push_back(std::make_unique<sorting_process<Dim>>(state, geo, window, terms, layout));
  }
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
    threads.emplace_back([&, r] {
      auto& p = *procs[static_cast<std::size_t>(r)];
      p.sweep.spread_over(&peers[static_cast<std::size_t>(r)], cp::sharing::distributed);
      for (int t = 0; t < steps; ++t) p.step(3);
      if (gather) p.sweep.gather_whole();
      if (at_end) at_end(p, r);  // in step on every process (collectives)
    });
  for (auto& t : threads) t.join();
  if (traffic) *traffic = x.sent_words();
  return procs;
}

/// Resident pages of [p, p + bytes) (mincore), and all its pages.
std::pair<std::size_t, std::size_t> resident_pages(const void* p, std::size_t bytes) {
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto begin = reinterpret_cast<std::uintptr_t>(p) / page * page;
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes + page - 1) / page * page;
  std::vector<unsigned char> in((end - begin) / page);
  REQUIRE(::mincore(reinterpret_cast<void*>(begin), end - begin, in.data()) == 0);
  return {static_cast<std::size_t>(std::count_if(in.begin(), in.end(), [](unsigned char c) { return c & 1; })), in.size()};
}

}  // namespace

TEST_CASE("decomposition: a distributed sweep's layers and windows", "[parallel][distributed]") {
  const cp::geometry<3> geo({20, 20, 60}, {boundary::periodic, boundary::periodic, boundary::periodic});
  const cp::decomposition<3> layout(geo, {1, 2, 6}, 4);
  REQUIRE(layout.layers_of(0, 4) == std::pair{0, 1});
  REQUIRE(layout.layers_of(1, 4) == std::pair{1, 3});
  REQUIRE(layout.layers_of(3, 4) == std::pair{4, 6});
  REQUIRE(layout.layer_of(0) == 0);
  REQUIRE(layout.layer_of(1) == 0);  // the second subdomain of the first layer (axis 1)
  REQUIRE(layout.layer_of(11) == 5);
  REQUIRE(layout.window_of(0, 4, 3) == cp::plane_window{-3, 13});
  REQUIRE(layout.window_of(3, 4, 3) == cp::plane_window{37, 63});
  REQUIRE(layout.window_of(0, 1, 3).whole());
  CHECK_THROWS_WITH(layout.layers_of(0, 7), Catch::Matchers::Contains("at most the 6 layers of subdomains along the last axis"));
}

TEST_CASE("lattice: a window of planes keeps only them, and pays memory only for them", "[lattice][distributed]") {
  using lattice_type = cp::lattice<3>;
  const cp::geometry<3> geo({40, 40, 200}, {boundary::bounded, boundary::periodic, boundary::periodic});
  lattice_type whole(geo);
  const auto t = whole.add_type("A");
  // Cells across the periodic seam of the last axis (z = 0 / 199), some with images.
  for (int k = 0; k < 6; ++k) {
    const auto l = whole.add_compartment(whole.new_cell(), t);
    for (int z = -3; z < 3; ++z)
      for (int y = 5 * k; y < 5 * k + 4; ++y)
        for (int x = 1; x < 5; ++x) whole.set_label(whole.index(geo.wrap({x, y, z})), l);
  }
  cp::io::checkpoint_archive saved("window");
  cp::io::save_lattice(saved, whole);

  // A window across the seam: planes 190..209 = 190..199 and 0..9.
  lattice_type part(geo, {190, 210});
  part.add_type("A");
  cp::io::load_lattice(saved, part);
  REQUIRE(part.windowed());
  for (int z = -2; z < 202; ++z) {
    const bool kept = (z >= 190 && z < 200) || (z >= 0 && z < 10) || z == -1 || z == -2 || z == 200 || z == 201;  // halo planes mirror kept ones
    CHECK(part.keeps(geo.index({3, 3, z})) == kept);
  }
  whole.for_each_site([&](cp::site_index s) {
    if (!part.keeps(s)) return;
    REQUIRE(part[s] == whole[s]);
    REQUIRE(part.image(s) == whole.image(s));
  });
  for (std::size_t l = 0; l < whole.label_count(); ++l) REQUIRE(part.stats(static_cast<std::uint16_t>(l)) == whole.stats(static_cast<std::uint16_t>(l)));

  // A share (what rank 0 sends a process: every label's totals, then its planes' sites in pieces,
  // here of 1 000) gives the same lattice; a share of other planes, or one whose totals do not
  // add up, is refused.
  cp::io::checkpoint_archive share("window");
  cp::io::save_lattice_share(share, whole, {190, 210});
  REQUIRE(share.raw("lattice.share").size() < saved.raw("lattice").size() / 5);
  lattice_type pieced(geo, {190, 210});
  pieced.add_type("A");
  cp::io::load_lattice(share, pieced);
  for (std::size_t l = 0; l < whole.label_count(); ++l) REQUIRE(pieced.stats(static_cast<std::uint16_t>(l)) == whole.stats(static_cast<std::uint16_t>(l)));
  std::size_t sites = 0, pieces = 0;
  cp::io::emit_share_sites(whole, {190, 210}, [&](std::string_view piece) { sites += cp::io::take_share_sites(pieced, sites, piece), ++pieces; }, 1000);
  REQUIRE(sites == pieced.share_size());
  REQUIRE(pieces == (sites + 999) / 1000);
  whole.for_each_site([&](cp::site_index s) {
    if (!part.keeps(s)) return;
    REQUIRE(pieced[s] == part[s]);
    REQUIRE(pieced.image(s) == part.image(s));
  });
  lattice_type other(geo, {0, 20});
  other.add_type("A");
  CHECK_THROWS_WITH(cp::io::load_lattice(share, other), Catch::Matchers::Contains("a share of other planes than this process keeps"));
  lattice_type full(geo);
  full.add_type("A");
  CHECK_THROWS_WITH(cp::io::load_lattice(share, full), Catch::Matchers::Contains("a share of other planes"));
  CHECK_THROWS_WITH(cp::io::take_share_sites(pieced, sites, std::string(12, '\0')), Catch::Matchers::Contains("does not hold the 0 sites"));
  CHECK_THROWS_WITH(pieced.receive_share_sites(sites, std::vector<std::uint16_t>{2}, std::vector<std::array<std::int16_t, 3>>{{}}),
                    Catch::Matchers::Contains("of a share of"));
  CHECK_THROWS_WITH(pieced.receive_share_sites(0, std::vector<std::uint16_t>{9}, std::vector<std::array<std::int16_t, 3>>{{}}),
                    Catch::Matchers::Contains("a label outside the table"));
  std::vector<cp::label_info> info;
  std::vector<cp::compartment_stats<3>> totals;
  for (std::size_t l = 0; l < whole.label_count(); ++l) info.push_back(whole.info(static_cast<std::uint16_t>(l))), totals.push_back(whole.stats(static_cast<std::uint16_t>(l)));
  auto fewer = totals;
  fewer.pop_back();
  CHECK_THROWS_WITH(pieced.restore_share(info, {}, whole.last_cell(), fewer), Catch::Matchers::Contains("label totals for"));
  totals[2].volume += 1;
  CHECK_THROWS_WITH(pieced.restore_share(info, {}, whole.last_cell(), totals), Catch::Matchers::Contains("do not add up"));
  CHECK_THROWS_WITH(cp::io::save_lattice(saved, part), Catch::Matchers::Contains("keeps only a window of its planes"));

  // Sites outside the window are not this process's to paint; nor are member lists or a boundary set.
  CHECK_THROWS_WITH(part.set_label(geo.index({3, 3, 100}), 2), Catch::Matchers::Contains("outside the planes 190 to 209"));
  CHECK_THROWS_WITH(part.track_members(), Catch::Matchers::Contains("member lists need every plane"));
  CHECK_THROWS_WITH(part.track_boundary(1), Catch::Matchers::Contains("a boundary set need every plane"));
  const cp::geometry<3> bounded({10, 10, 20}, {boundary::bounded, boundary::bounded, boundary::bounded});
  CHECK_THROWS_WITH(lattice_type(bounded, {30, 40}), Catch::Matchers::Contains("planes that overlap the lattice's 0..19"));
  CHECK_THROWS_WITH(lattice_type(bounded, {5, 2}), Catch::Matchers::Contains("planes lo <= hi"));
  CHECK(lattice_type(geo, {300, 310}).keeps(geo.index({0, 0, 105})));  // a periodic axis wraps
}

TEST_CASE("lattice: a window's planes left out take no memory", "[lattice][distributed]") {
  // 60 x 60 x 400 sites of 2 bytes: 3 MB of labels, allocated as zero pages.
  const cp::geometry<3> geo({60, 60, 400}, {boundary::bounded, boundary::bounded, boundary::bounded});
  const cp::lattice<3> part(geo, {100, 140});  // 10 % of the planes
  const auto [resident, pages] = resident_pages(part.data(), geo.storage_size() * sizeof(std::uint16_t));
  INFO(resident << " of " << pages << " pages resident");
  CHECK(resident < pages / 6);
  CHECK(resident > pages / 20);
  const cp::lattice<3> whole(geo);
  const auto [all, pages_too] = resident_pages(whole.data(), geo.storage_size() * sizeof(std::uint16_t));
  CHECK(all > pages_too * 9 / 10);  // the bounded halos are written on every plane
}

TEST_CASE("parallel sweep: distributed over processes that keep their planes, the one-process sweep bit for bit", "[parallel][distributed]") {
  SECTION("2D, bounded: 100 x 100, 1 x 4 subdomains; what travels where") {
    const cp::geometry<2> geo({100, 100}, {boundary::bounded, boundary::bounded});
    auto [state, terms] = initial_state<2>(geo, {10, 10}, {90, 90});
    const cp::decomposition<2> layout(geo, {1, 4}, cp::block_separation(1));
    sorting_process<2> one(*state, geo, {}, terms, layout);
    for (int t = 0; t < 30; ++t) one.step(3);
    for (const int ranks : {2, 3, 4})
      for (const bool whole_rank0 : {false, true}) {
        INFO(ranks << " processes, rank 0 keeping every plane: " << whole_rank0);
        const auto procs = run_distributed<2>(*state, geo, terms, layout, ranks, whole_rank0, 30);
        for (const auto& p : procs) {
          require_same(*p, one);
          REQUIRE(p->sweep.distributed());
        }
        REQUIRE(procs[1]->lat.windowed());
      }
    // The halo exchange reaches only the neighbours; cells that come into a window get their
    // totals. 1 x 4 subdomains, a layer each: windows [-3, 28), [22, 53), [47, 78), [72, 103)
    // along y. Cubes of side 4 never span two windows that do not overlap, so processes 0 and 2,
    // 0 and 3, 1 and 3 have nothing to say to each other point to point.
    std::vector<std::vector<std::uint64_t>> traffic;
    const auto procs = run_distributed<2>(*state, geo, terms, layout, 4, false, 30, &traffic);
    for (const auto& p : procs) require_same(*p, one);
    for (const auto& [a, b] : {std::pair{0, 2}, std::pair{0, 3}, std::pair{1, 3}}) {
      INFO("processes " << a << " and " << b);
      CHECK(traffic[a][b] == 0);
      CHECK(traffic[b][a] == 0);
    }
    for (int r = 0; r + 1 < 4; ++r) CHECK(traffic[r][r + 1] > 0);
    // A rank 0 that keeps every plane hears of copies in its window only, until gather_whole().
    const auto stale = run_distributed<2>(*state, geo, terms, layout, 4, true, 30, &traffic, false);
    CHECK(traffic[2][0] == 0);
    CHECK(traffic[3][0] == 0);
    bool behind = false;
    one.lat.for_each_site([&](cp::site_index s) { behind |= stale[0]->lat[s] != one.lat[s]; });
    CHECK(behind);
    std::uint64_t arrivals = 0, copies = 0, sent = 0;
    for (const auto& p : procs) arrivals += p->sweep.halo().arrivals, copies += p->sweep.halo().copies, sent += p->sweep.halo().copies_sent;
    CHECK(arrivals > 0);  // cells came into windows (their totals from a holder): the path was taken
    CHECK(sent < copies);  // most copies concern their own process only
  }
  SECTION("2D: a cell squeezed out in one window is dead on every process (its volume 0 everywhere)") {
    const cp::geometry<2> geo({100, 100}, {boundary::bounded, boundary::bounded});
    auto [state, terms] = initial_state<2>(geo, {10, 10}, {90, 90});
    const cp::decomposition<2> layout(geo, {1, 4}, cp::block_separation(1));
    std::vector<std::uint16_t> doomed;  // cells well inside process 2's layer (y in [50, 75)), target volume 0
    {
      const sorting_process<2> probe(*state, geo, {}, terms, layout);
      for (std::size_t l = 2; l < probe.lat.label_count() && doomed.size() < 3; ++l)
        if (const auto c = probe.lat.center_of_mass(static_cast<std::uint16_t>(l)); c[1] > 57 && c[1] < 68) doomed.push_back(static_cast<std::uint16_t>(l));
    }
    REQUIRE(doomed.size() == 3);
    for (const auto l : doomed) terms.template term<cp::volume_constraint>().set(l, 50.0, 0.0);
    sorting_process<2> one(*state, geo, {}, terms, layout);
    for (int t = 0; t < 40; ++t) one.step(3);
    for (const auto l : doomed) REQUIRE(one.lat.volume(l) == 0);
    const auto procs = run_distributed<2>(*state, geo, terms, layout, 4, false, 40);
    for (const auto& p : procs) {
      require_same(*p, one);
      for (const auto l : doomed) CHECK(p->lat.stats(l) == one.lat.stats(l));  // processes 0 and 3 never held them
    }
  }
  SECTION("3D, periodic: 24 x 24 x 48 filled with cubes, 1 x 2 x 4 subdomains (windows across the seam)") {
    const cp::geometry<3> geo({24, 24, 48}, {boundary::periodic, boundary::periodic, boundary::periodic});
    auto [state, terms] = initial_state<3>(geo, {0, 0, 0}, {24, 24, 48});
    const cp::decomposition<3> layout(geo, {1, 2, 4}, cp::block_separation(1));
    sorting_process<3> one(*state, geo, {}, terms, layout);
    for (int t = 0; t < 12; ++t) one.step(3);
    bool crossed = false;  // some site sits in another period than its real one: images in play
    one.lat.for_each_site([&](cp::site_index s) { crossed |= one.lat.image(s) != std::array<std::int16_t, 3>{}; });
    CHECK(crossed);
    for (const int ranks : {2, 4}) {
      INFO(ranks << " processes");
      const auto procs = run_distributed<3>(*state, geo, terms, layout, ranks, false, 12);
      for (const auto& p : procs) require_same(*p, one);
    }
  }
}

TEST_CASE("parallel sweep: a distributed rank 0 gets every cell's totals and the contact counts without the sites", "[parallel][distributed]") {
  const auto check = [](const auto& one, const auto& procs, const auto& sums, const auto& whole_count) {
    const auto& rank0 = *procs[0];
    for (std::size_t l = 0; l < one.lat.label_count(); ++l) {
      INFO("label " << l);
      REQUIRE(rank0.lat.stats(static_cast<std::uint16_t>(l)) == one.lat.stats(static_cast<std::uint16_t>(l)));
    }
    bool behind = false;  // the sites beyond its window were not sent
    one.lat.for_each_site([&](cp::site_index s) { behind |= rank0.lat[s] != one.lat[s]; });
    CHECK(behind);
    REQUIRE(sums[0] == whole_count);
    for (std::size_t r = 1; r < sums.size(); ++r) CHECK(sums[r] != whole_count);  // a share of it
  };
  SECTION("2D, bounded: 1 x 4 subdomains") {
    const cp::geometry<2> geo({100, 100}, {boundary::bounded, boundary::bounded});
    auto [state, terms] = initial_state<2>(geo, {10, 10}, {90, 90});
    const cp::decomposition<2> layout(geo, {1, 4}, cp::block_separation(1));
    sorting_process<2> one(*state, geo, {}, terms, layout);
    for (int t = 0; t < 30; ++t) one.step(3);
    std::vector<std::vector<std::int64_t>> sums(4);
    const auto procs = run_distributed<2>(*state, geo, terms, layout, 4, true, 30, nullptr, false, [&](sorting_process<2>& p, int r) {
      p.sweep.gather_totals();
      sums[static_cast<std::size_t>(r)] = p.sweep.summed_over_layers([&](const cp::plane_window& w) { return cp::contact_bonds_by_type(p.lat, 1, w); });
    });
    check(one, procs, sums, cp::contact_bonds_by_type(one.lat));
  }
  SECTION("3D, periodic: 1 x 2 x 4 subdomains, windows across the seam, order-2 bonds") {
    const cp::geometry<3> geo({24, 24, 48}, {boundary::periodic, boundary::periodic, boundary::periodic});
    auto [state, terms] = initial_state<3>(geo, {0, 0, 0}, {24, 24, 48});
    const cp::decomposition<3> layout(geo, {1, 2, 4}, cp::block_separation(1));
    sorting_process<3> one(*state, geo, {}, terms, layout);
    for (int t = 0; t < 8; ++t) one.step(3);
    std::vector<std::vector<std::int64_t>> sums(3);
    const auto procs = run_distributed<3>(*state, geo, terms, layout, 3, true, 8, nullptr, false, [&](sorting_process<3>& p, int r) {
      p.sweep.gather_totals();
      sums[static_cast<std::size_t>(r)] = p.sweep.summed_over_layers([&](const cp::plane_window& w) { return cp::contact_bonds_by_type(p.lat, 2, w); });
    });
    check(one, procs, sums, cp::contact_bonds_by_type(one.lat, 2));
  }
}

TEST_CASE("parallel sweep: a windowed rank 0 writes the whole lattice from the planes the others send it", "[parallel][distributed]") {
  // Every process windowed (rank 0 too): rank 0's planes_at_writer visits every plane in order —
  // the one-process lattice's labels and images —, its totals and summed counts are the whole
  // lattice's, and a checkpoint section and a .vti written from those planes are the one-process
  // run's bytes; the others serve_writer() until writer_done().
  const auto check = [](auto dim, const auto& geo, auto lo, auto hi, const auto& layout, int ranks, int steps, int order) {
    constexpr std::size_t Dim = decltype(dim)::value;
    auto [state, terms] = initial_state<Dim>(geo, lo, hi);
    sorting_process<Dim> one(*state, geo, {}, terms, layout);
    for (int t = 0; t < steps; ++t) one.step(3);
    using label_type = std::uint16_t;
    using image_type = typename cp::lattice<Dim>::image_type;
    std::vector<label_type> labels;
    std::vector<image_type> images;
    std::vector<int> planes, some;
    std::vector<std::int64_t> sums;
    cp::io::checkpoint_archive saved("sorting");
    std::string vti;
    const auto procs = run_distributed<Dim>(*state, geo, terms, layout, ranks, false, steps, nullptr, false, [&](sorting_process<Dim>& p, int r) {
      p.sweep.gather_totals();
      auto sum = p.sweep.summed_over_layers([&](const cp::plane_window& w) { return cp::contact_bonds_by_type(p.lat, order, w); });
      if (r != 0) return p.sweep.serve_writer();
      sums = std::move(sum);
      p.sweep.planes_at_writer({}, [&](int z, std::span<const label_type> l, std::span<const image_type> i) {
        planes.push_back(z);
        labels.insert(labels.end(), l.begin(), l.end());
        images.insert(images.end(), i.begin(), i.end());
      });
      const int L = geo.extent(Dim - 1);
      p.sweep.planes_at_writer({L / 2, L / 2 + 2}, [&](int z, auto, auto) { some.push_back(z); });
      const typename cp::lattice<Dim>::planes_type source = [&](const cp::plane_window& w, const auto& visit) { p.sweep.planes_at_writer(w, visit); };
      cp::io::save_lattice(saved, p.lat, source);
      cp::io::vti_to(p.lat, source, {}, 7, "test", {}, [&](std::string_view piece) { vti += piece; });
      p.sweep.writer_done();
    });
    const auto& rank0 = procs[0]->lat;
    REQUIRE(rank0.windowed());
    std::vector<int> every(static_cast<std::size_t>(geo.extent(Dim - 1)));
    std::iota(every.begin(), every.end(), 0);
    CHECK(planes == every);
    CHECK(some == std::vector<int>{geo.extent(Dim - 1) / 2, geo.extent(Dim - 1) / 2 + 1});
    REQUIRE(labels.size() == one.lat.site_count());
    std::size_t k = 0, behind = 0;
    one.lat.for_each_site([&](cp::site_index s) {
      REQUIRE(labels[k] == one.lat[s]);
      REQUIRE(images[k] == one.lat.image(s));
      behind += !rank0.keeps(s);
      ++k;
    });
    CHECK(behind > 0);  // rank 0 kept only its window
    for (std::size_t l = 0; l < one.lat.label_count(); ++l) {
      INFO("label " << l);
      REQUIRE(rank0.stats(static_cast<label_type>(l)) == one.lat.stats(static_cast<label_type>(l)));
    }
    CHECK(sums == cp::contact_bonds_by_type(one.lat, order));
    cp::io::checkpoint_archive direct("sorting");
    cp::io::save_lattice(direct, one.lat);
    CHECK(saved.raw("lattice") == direct.raw("lattice"));
    CHECK(saved.raw("labels") == direct.raw("labels"));
    CHECK(vti == cp::io::vti_of(one.lat, {}, 7, "test"));
  };
  SECTION("2D, bounded: 1 x 4 subdomains on 4 processes") {
    const cp::geometry<2> geo({100, 100}, {boundary::bounded, boundary::bounded});
    check(std::integral_constant<std::size_t, 2>{}, geo, cp::coord<2>{10, 10}, cp::coord<2>{90, 90}, cp::decomposition<2>(geo, {1, 4}, cp::block_separation(1)),
          4, 30, 1);
  }
  SECTION("3D, periodic: 1 x 2 x 4 subdomains on 3 processes, windows across the seam, order-2 bonds") {
    const cp::geometry<3> geo({24, 24, 48}, {boundary::periodic, boundary::periodic, boundary::periodic});
    check(std::integral_constant<std::size_t, 3>{}, geo, cp::coord<3>{0, 0, 0}, cp::coord<3>{24, 24, 48},
          cp::decomposition<3>(geo, {1, 2, 4}, cp::block_separation(1)), 3, 8, 2);
  }
}

TEST_CASE("checkpoint_share: a window's share read from a checkpoint file a piece at a time is the one cut from the whole lattice", "[parallel][distributed][checkpoint]") {
  // A periodic 3D tissue after 8 MCS (cells across the seams: images), saved whole to a file; a
  // windowed lattice per process gets its share of the file (io::checkpoint_share: the totals
  // counted from the file's sites, its planes' sites): every label's totals and every kept site
  // the whole lattice's, the sections that are not the lattice's the file's.
  const cp::geometry<3> geo({24, 24, 48}, {boundary::periodic, boundary::periodic, boundary::periodic});
  auto [state, terms] = initial_state<3>(geo, {0, 0, 0}, {24, 24, 48});
  const cp::decomposition<3> layout(geo, {1, 2, 4}, cp::block_separation(1));
  sorting_process<3> one(*state, geo, {}, terms, layout);
  for (int t = 0; t < 8; ++t) one.step(3);
  bool images = false;
  one.lat.for_each_site([&](cp::site_index s) { images |= one.lat.image(s) != std::array<std::int16_t, 3>{}; });
  REQUIRE(images);
  const auto path = std::filesystem::temp_directory_path() / ("cellpotts-share-" + std::to_string(::getpid()) + ".bin");
  cp::io::checkpoint_archive saved("sorting");
  one.save(saved);
  cp::io::write_checkpoint(path, saved);
  const int ghost = cp::ghost_planes(cp::reach_of_order<3>(2));
  for (int r = 0; r < 3; ++r) {
    INFO("process " << r);
    cp::lattice<3> lat(geo, layout.window_of(r, 3, ghost));
    lat.add_type("Condensing"), lat.add_type("NonCondensing");
    const cp::io::checkpoint_share<3, std::uint16_t> share(path, "sorting", lat);
    CHECK_FALSE(share.archive().has("lattice"));
    CHECK(share.archive().raw("mcs") == saved.raw("mcs"));
    cp::io::load_lattice(share.archive(), lat);
    share.take_sites(lat);
    std::size_t kept = 0;
    one.lat.for_each_site([&](cp::site_index s) {
      if (!lat.keeps(s)) return;
      ++kept;
      REQUIRE(lat[s] == one.lat[s]);
      REQUIRE(lat.image(s) == one.lat.image(s));
    });
    CHECK(kept < one.lat.site_count());
    for (std::size_t l = 0; l < one.lat.label_count(); ++l) {
      INFO("label " << l);
      REQUIRE(lat.stats(static_cast<std::uint16_t>(l)) == one.lat.stats(static_cast<std::uint16_t>(l)));
    }
  }
  cp::lattice<3> whole(geo);
  CHECK_THROWS_WITH((cp::io::checkpoint_share<3, std::uint16_t>(path, "sorting", whole)), Catch::Matchers::Contains("keeps a window"));
  std::filesystem::remove(path);
}

TEST_CASE("parallel sweep: zones read for their cells by labels or by sites, the same run bit for bit", "[parallel][distributed]") {
  const cp::geometry<3> geo({24, 24, 48}, {boundary::periodic, boundary::periodic, boundary::periodic});
  auto [state, terms] = initial_state<3>(geo, {0, 0, 0}, {24, 24, 48});
  const cp::decomposition<3> layout(geo, {1, 2, 4}, cp::block_separation(1));
  using scan = cp::parallel_sweep<sorting_process<3>::sweep_type>::zone_scan;
  sorting_process<3> by_labels(*state, geo, {}, terms, layout), by_sites(*state, geo, {}, terms, layout);
  by_labels.sweep.set_zone_scan(scan::by_labels);
  by_sites.sweep.set_zone_scan(scan::by_sites);
  for (int t = 0; t < 12; ++t) by_labels.step(3), by_sites.step(3);
  require_same(by_sites, by_labels);
  REQUIRE(by_sites.sweep.held_back() == by_labels.sweep.held_back());
  REQUIRE(by_labels.sweep.held_back() > 0);  // cells in several zones: the lists decided owners
}

TEST_CASE("holder_table: a cell's holders, inline up to three and in the side table beyond, against a sorted list", "[parallel][distributed]") {
  cp::holder_table table;
  table.assign(5);
  std::vector<std::vector<std::uint32_t>> oracle(5);
  cp::rng g(11);
  for (int step = 0; step < 4000; ++step) {
    const auto c = static_cast<std::size_t>(cp::uniform_below(g, 5));
    const auto r = static_cast<std::uint32_t>(cp::uniform_below(g, 9));
    auto& o = oracle[c];
    const auto at = std::lower_bound(o.begin(), o.end(), r);
    if (cp::uniform_below(g, 2) == 0) {
      table.insert(c, r);
      if (at == o.end() || *at != r) o.insert(at, r);
    } else {
      table.erase(c, r);
      if (at != o.end() && *at == r) o.erase(at);
    }
    std::vector<std::uint32_t> listed;
    table.for_each(c, [&](std::uint32_t x) { listed.push_back(x); });
    REQUIRE(listed == o);
    REQUIRE(table.empty(c) == o.empty());
    if (!o.empty()) REQUIRE(table.front(c) == o.front());
    REQUIRE(table.contains(c, r) == std::binary_search(o.begin(), o.end(), r));
  }
  REQUIRE_THROWS_AS(table.insert(0, 70000), std::logic_error);
}

TEST_CASE("parallel sweep: a one-process checkpoint resumed by three windowed processes continues the same run", "[parallel][distributed]") {
  const cp::geometry<2> geo({90, 120}, {boundary::periodic, boundary::periodic});
  auto [state, terms] = initial_state<2>(geo, {0, 0}, {90, 120});
  const cp::decomposition<2> layout(geo, {1, 6}, cp::block_separation(1));
  sorting_process<2> whole(*state, geo, {}, terms, layout);
  for (int t = 0; t < 40; ++t) whole.step(3);
  sorting_process<2> first(*state, geo, {}, terms, layout);
  for (int t = 0; t < 15; ++t) first.step(3);
  cp::io::checkpoint_archive midway("sorting");
  first.save(midway);
  const auto procs = run_distributed<2>(midway, geo, terms, layout, 3, false, 25);
  for (const auto& p : procs) {
    REQUIRE(p->mcs == 40);
    require_same(*p, whole);
  }
}

TEST_CASE("parallel sweep: what a distributed sweep cannot share is refused by name", "[parallel][distributed]") {
  const cp::geometry<2> geo({60, 80}, {boundary::bounded, boundary::bounded});
  auto [state, terms] = initial_state<2>(geo, {4, 4}, {56, 76});
  const cp::decomposition<2> layout(geo, {1, 4}, cp::block_separation(1));
  cp::testing::shared_exchange x(2);
  cp::testing::in_process_peers rank1(x, 1, 2), of5(x, 0, 5);
  // A window other than the process's own.
  sorting_process<2> wrong(*state, geo, layout.window_of(0, 2, 3), terms, layout);
  CHECK_THROWS_WITH(wrong.sweep.spread_over(&rank1, cp::sharing::distributed), Catch::Matchers::Contains("the planes 37..83 of process 1 of 2"));
  CHECK_THROWS_WITH(wrong.sweep.spread_over(&rank1, cp::sharing::replicated), Catch::Matchers::Contains("can only be spread distributed"));
  // More processes than layers of subdomains (8 subdomains in 4 layers).
  sorting_process<2> whole(*state, geo, {}, terms, cp::decomposition<2>(geo, {2, 4}, cp::block_separation(1)));
  CHECK_THROWS_WITH(whole.sweep.spread_over(&of5, cp::sharing::distributed), Catch::Matchers::Contains("at most the 4 layers"));
  CHECK_NOTHROW(whole.sweep.spread_over(&of5, cp::sharing::replicated));
  // Member lists.
  whole.lat.track_members();
  CHECK_THROWS_WITH(whole.sweep.spread_over(&rank1, cp::sharing::distributed), Catch::Matchers::Contains("keeps no member lists"));

  // A term with state of its own at every copy (a surface count).
  using lattice_type = cp::lattice<2>;
  lattice_type lat(geo);
  const auto a = lat.add_type("A");
  const auto l = lat.add_compartment(lat.new_cell(), a);
  for (int y = 10; y < 20; ++y)
    for (int x = 10; x < 20; ++x) lat.set_label(lat.index({x, y}), l);
  cp::interface_energy<2, 1> contact(lat.geo(), lat.type_count());
  cp::surface_constraint<2, 1> surface(lat);
  surface.set(l, 1.0, 40);
  cp::hamiltonian<cp::interface_energy<2, 1>, cp::surface_constraint<2, 1>> h{contact, surface};
  cp::metropolis<lattice_type, decltype(h), cp::uniform_sampler> mc(lat, h, 6.0, 1);
  cp::parallel_sweep<decltype(mc)> sweep(mc, layout, 1);
  CHECK_THROWS_WITH(sweep.spread_over(&rank1, cp::sharing::distributed), Catch::Matchers::Contains("keeps state of its own at every copy"));
  CHECK_NOTHROW(sweep.spread_over(&rank1, cp::sharing::replicated));
}
