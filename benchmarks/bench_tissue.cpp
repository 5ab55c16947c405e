// Tissues: CompuCell3D's demos cellsort_2D (100², 193 cells) and cellsort_3D (100³, 2 103
// cells) rebuilt with the public API (model/cell_sorting.hpp: same J, neighbour orders, T,
// V, λ, borders and BlobInitializer), swept with each sampler after a 20-MCS warm-up.
//
//   tissue/2d/<sampler>, tissue/3d/<sampler>
//     MCS/s, attempts/s, ns per evaluated attempt (whole sweep time / evaluations),
//     evaluated and accepted attempts per MCS
//   floor/2d/<part>, floor/3d/<part>
//     the uniform sweep's draws, and draws + null test, alone (floor_part)
//   energy/2d, energy/3d
//     ns per ΔE of random valid attempts
//   parallel/3d/<side>/<subdomains>/<threads>, serial/3d/<side>
//     cellsort_3D at side 100 (2 103 cells) or 200 (radius 80: 16 786 cells): the parallel
//     sweep (mc/parallel_sweep.hpp) and, as its baseline in the same run, the serial uniform sweep
//   field/3d/<side>/<threads>
//     one MCS of a diffusing field (full region, secretion by the condensing cells, one
//     substep) on that lattice, its rows shared out among a worker_team (1: the caller alone)
//   parallel_field/3d/<side>/<subdomains>/<threads>
//     a tissue with a field as model::tissue runs it: the parallel sweep with member lists, then
//     the field's MCS on the sweep's threads
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/mc/parallel_sweep.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "cellpotts/model/initializers.hpp"
#include "cellpotts/pde/diffusion_solver.hpp"

namespace cp = cellpotts;

namespace {

/// The demo of dimension Dim, freshly built, with its Hamiltonian.
template <std::size_t Dim>
cp::model::cell_sorting_params demo_params(int side) {
  auto p = Dim == 2 ? cp::model::cell_sorting_params{} : cp::model::cellsort_3d_params();
  p.extent = side, p.radius = 0.4 * side;
  return p;
}

template <std::size_t Dim>
struct demo {
  using tissue_type = cp::model::cell_sorting<Dim>;
  using lattice_type = typename tissue_type::lattice_type;
  explicit demo(int side = 100) : p(demo_params<Dim>(side)) {}
  cp::rng g{2024};
  cp::model::cell_sorting_params p;
  tissue_type s = cp::model::make_cell_sorting<Dim>(p, g);
  cp::hamiltonian<typename tissue_type::contact_type, cp::volume_constraint> h{s.contact, s.volume};

  /// The benchmarks' warm-up: 20 MCS with `Sampler`.
  template <class Sampler>
  void warm_up() {
    cp::metropolis<lattice_type, decltype(h), Sampler> mc(s.lat, h, p.temperature, p.order);
    for (int t = 0; t < 20; ++t) mc.sweep(g);
  }
};

template <std::size_t Dim, class Sampler>
void tissue(benchmark::State& state) {
  demo<Dim> d;
  auto& [g, p, s, h] = d;
  using lattice_type = typename demo<Dim>::lattice_type;
  cp::metropolis<lattice_type, decltype(h), Sampler> mc(s.lat, h, p.temperature, p.order);
  for (int t = 0; t < 20; ++t) mc.sweep(g);
  std::uint64_t evaluated = 0, accepted = 0;
  for (auto _ : state) {
    const auto c = mc.sweep(g);
    evaluated += c.evaluated, accepted += c.accepted;
  }
  const auto mcs = static_cast<double>(state.iterations());
  state.counters["cells"] = static_cast<double>(s.cells);
  state.counters["MCS/s"] = benchmark::Counter(mcs, benchmark::Counter::kIsRate);
  state.counters["attempts/s"] = benchmark::Counter(mcs * static_cast<double>(s.lat.site_count()), benchmark::Counter::kIsRate);
  state.counters["ns/evaluated"] = benchmark::Counter(static_cast<double>(evaluated) * 1e-9,
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["evaluated/MCS"] = static_cast<double>(evaluated) / mcs;
  state.counters["accepted/MCS"] = static_cast<double>(accepted) / mcs;
  const double pairs = static_cast<double>(s.lat.site_count()) * static_cast<double>(s.lat.copy_offsets().size());
  if (s.lat.tracks_boundary()) state.counters["live_pair_share"] = static_cast<double>(s.lat.boundary_sites().total_weight()) / pairs;
}

/// ns per ΔE (contact + volume) of valid copy attempts drawn on the warmed tissue.
template <std::size_t Dim>
void energy(benchmark::State& state) {
  demo<Dim> d;
  d.template warm_up<cp::pair_sampler>();
  auto& [g, p, s, h] = d;
  using lattice_type = typename demo<Dim>::lattice_type;
  const auto offsets = s.lat.geo().linear_offsets(cp::stencil<Dim, 2>);
  std::vector<cp::copy_attempt<typename lattice_type::label_type>> attempts;
  while (attempts.size() < 4096) {
    const cp::site_index src = s.lat.geo().real_site(cp::uniform_below(g, s.lat.site_count()));
    const cp::site_index t = s.lat.canonical(static_cast<cp::site_index>(static_cast<std::int64_t>(src) + offsets[cp::uniform_below(g, offsets.size())]));
    if (s.lat[t] == s.lat[src]) continue;
    attempts.push_back({src, t, s.lat[src], s.lat[t]});
  }
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(h.delta(s.lat, attempts[k]));
    k = (k + 1) & 4095;
  }
  state.counters["ns/eval"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// Floors of the uniform sweep's parts on the warmed tissue, one MCS of N attempts each:
///   floor/<d>/draws      the N (site, direction) draws alone;
///   floor/<d>/null_test  the draws and the null test (two label loads each), in blocks of 256
///                        with each pair's labels requested as it is drawn — the sampler's
///                        own pattern for lattices beyond the caches, without any visit.
/// What the sweep takes beyond these is the evaluated attempts' work (docs/benchmarks.md).
template <std::size_t Dim, bool NullTest>
void floor_part(benchmark::State& state) {
  demo<Dim> d;
  d.template warm_up<cp::uniform_sampler>();
  auto& [g, p, s, h] = d;
  const auto& lat = s.lat;
  const auto offsets = lat.geo().linear_offsets(cp::stencil<Dim, 2>);
  const cp::uniform_pair_draw<Dim> draw(lat.geo(), offsets.size());
  const auto* labels = lat.data();
  constexpr std::size_t block = cp::uniform_sampler::block;
  std::array<cp::site_index, block> source{}, target{};
  cp::rng local = g;  // in registers, as the sampler's draws
  for (auto _ : state) {
    std::uint64_t live = 0;
    for (std::size_t done = 0, n = lat.site_count(); done < n; done += block) {
      const std::size_t m = std::min(block, n - done);
      for (std::size_t i = 0; i < m; ++i) {
        const auto [site, direction] = draw(local);
        source[i] = site;
        target[i] = static_cast<cp::site_index>(static_cast<std::int64_t>(site) + offsets[direction]);
        if constexpr (NullTest) {
          __builtin_prefetch(labels + source[i]);
          __builtin_prefetch(labels + target[i]);
        }
      }
      if constexpr (NullTest)
        for (std::size_t i = 0; i < m; ++i) live += labels[source[i]] != labels[target[i]];
      else
        for (std::size_t i = 0; i < m; ++i) live += source[i] ^ target[i];
    }
    benchmark::DoNotOptimize(live);
  }
  state.counters["ns/attempt"] = benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(lat.site_count()),
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// cellsort_3D of side range(0) swept by the parallel sweep: range(1) subdomains on range(2) threads.
void parallel(benchmark::State& state) {
  demo<3> d(static_cast<int>(state.range(0)));
  auto& [g, p, s, h] = d;
  using lattice_type = typename demo<3>::lattice_type;
  cp::metropolis<lattice_type, decltype(h), cp::uniform_sampler> mc(s.lat, h, p.temperature, p.order);
  cp::parallel_sweep<decltype(mc)> sweep(mc, static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  std::uint64_t t = 0;
  for (; t < 20; ++t) sweep.sweep(7, t);
  for (auto _ : state) sweep.sweep(7, t++);
  state.counters["cells"] = static_cast<double>(s.cells);
  state.counters["MCS/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(sweep.layout().describe());
}
/// The same lattice swept serially (uniform sampler): the parallel sweep's baseline.
void serial(benchmark::State& state) {
  demo<3> d(static_cast<int>(state.range(0)));
  auto& [g, p, s, h] = d;
  using lattice_type = typename demo<3>::lattice_type;
  cp::metropolis<lattice_type, decltype(h), cp::uniform_sampler> mc(s.lat, h, p.temperature, p.order);
  for (int t = 0; t < 20; ++t) mc.sweep(g);
  for (auto _ : state) mc.sweep(g);
  state.counters["cells"] = static_cast<double>(s.cells);
  state.counters["MCS/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// The benchmarks' field: secreted by the condensing cells, one substep.
cp::diffusion_parameters secreted_field(const demo<3>& d) { return {0.1, 0.01, {{d.s.condensing, 1.0, std::nullopt}}}; }

/// One MCS of a field on cellsort_3D's lattice of side range(0), on range(1) threads.
void field(benchmark::State& state) {
  demo<3> d(static_cast<int>(state.range(0)));
  auto& lat = d.s.lat;
  lat.track_members();
  cp::diffusion_solver<3> solver(lat.geo(), secreted_field(d));
  cp::scalar_field<3> f(lat.geo());
  cp::worker_team team(static_cast<int>(state.range(1)));
  for (int t = 0; t < 5; ++t) solver.step(lat, f, &team);
  for (auto _ : state) solver.step(lat, f, &team);
  state.counters["sites/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(lat.site_count()),
                                                 benchmark::Counter::kIsRate);
}

/// cellsort_3D of side range(0) with a secreted field: range(1) subdomains on range(2) threads.
void parallel_field(benchmark::State& state) {
  demo<3> d(static_cast<int>(state.range(0)));
  auto& [g, p, s, h] = d;
  s.lat.track_members();
  using lattice_type = typename demo<3>::lattice_type;
  cp::metropolis<lattice_type, decltype(h), cp::uniform_sampler> mc(s.lat, h, p.temperature, p.order);
  cp::parallel_sweep<decltype(mc)> sweep(mc, static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  cp::diffusion_solver<3> solver(s.lat.geo(), secreted_field(d));
  cp::scalar_field<3> f(s.lat.geo());
  std::uint64_t t = 0;
  const auto mcs = [&] {
    sweep.sweep(7, t++);
    solver.step(s.lat, f, &sweep.team());
  };
  for (int k = 0; k < 20; ++k) mcs();
  for (auto _ : state) mcs();
  state.counters["MCS/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(sweep.layout().describe());
}

/// How a process learns of another's copy, per copy: as labels (lattice::receive_copy, the
/// distributed sweep: two labels' volume and centre sums, and the site where the window keeps it)
/// or replayed through the copy's own code (metropolis::replay_copy, the replicated sweep: the
/// lattice's and the terms' bookkeeping). 4 096 copies of the warmed 3D tissue (cellsort_3D),
/// made and unmade: each iteration applies 8 192 copies.
template <bool AsLabels>
void learn_copy(benchmark::State& state) {
  demo<3> d;
  d.template warm_up<cp::uniform_sampler>();
  auto& [g, p, s, h] = d;
  using lattice_type = typename demo<3>::lattice_type;
  using image_type = typename lattice_type::image_type;
  cp::metropolis<lattice_type, decltype(h), cp::uniform_sampler> mc(s.lat, h, p.temperature, p.order);
  const auto offsets = s.lat.geo().linear_offsets(cp::stencil<3, 2>);
  struct record {
    cp::site_index source, target;
    std::uint16_t was, now;
    image_type was_image, now_image;
  };
  std::vector<record> copies;
  std::vector<std::uint8_t> used(s.lat.geo().storage_size(), 0);  // each target once: the list undoes in reverse
  while (copies.size() < 4096) {
    const cp::site_index src = s.lat.geo().real_site(cp::uniform_below(g, s.lat.site_count()));
    const cp::site_index t = s.lat.canonical(static_cast<cp::site_index>(static_cast<std::int64_t>(src) + offsets[cp::uniform_below(g, offsets.size())]));
    if (s.lat[t] == s.lat[src] || s.lat[t] == lattice_type::outside || used[t] || used[src]) continue;
    used[t] = used[src] = 1;
    const auto was = s.lat[t];
    const auto was_image = s.lat.image(t);
    s.lat.copy(src, t);
    copies.push_back({src, t, was, s.lat[t], was_image, s.lat.image(t)});
  }
  for (auto it = copies.rbegin(); it != copies.rend(); ++it) s.lat.receive_copy(it->target, it->now, it->now_image, it->was, it->was_image);
  for (auto _ : state) {
    if constexpr (AsLabels) {
      for (const auto& c : copies) s.lat.receive_copy(c.target, c.was, c.was_image, c.now, c.now_image);
    } else {
      for (const auto& c : copies) mc.replay_copy(c.source, c.target);
    }
    for (auto it = copies.rbegin(); it != copies.rend(); ++it) s.lat.receive_copy(it->target, it->now, it->now_image, it->was, it->was_image);
  }
  state.counters["ns/copy"] = benchmark::Counter(static_cast<double>(state.iterations()) * 2.0 * static_cast<double>(copies.size()) * 1e-9,
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

/// A periodic box of side range(0) packed with cubes of side 4 (CompuCell3D's cellsort energies),
/// swept in range(1)³ subdomains on one thread, its zones read for their cells by labels
/// (range(2) == 0: O(labels) per block and phase) or by sites (parallel_sweep::zone_scan).
void zone_scan(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const cp::geometry<3> geo({side, side, side}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::periodic});
  cp::lattice<3> lat(geo);
  const auto a = lat.add_type("Condensing"), b = lat.add_type("NonCondensing");
  cp::rng g(7);
  const auto made = cp::model::uniform_initializer(lat, cp::model::uniform_layout<3>{{0, 0, 0}, {side, side, side}, 4, 0, {a, b}}, g);
  cp::interface_energy<3, 2> contact(geo, lat.type_count());
  contact.set_external(cp::medium_type, a, 16), contact.set_external(cp::medium_type, b, 16);
  contact.set_external(a, a, 2), contact.set_external(b, b, 16), contact.set_external(a, b, 11);
  cp::volume_constraint volume;
  for (const auto l : made) volume.set(l, 2.0, 64.0);
  cp::hamiltonian<cp::interface_energy<3, 2>, cp::volume_constraint> h{contact, volume};
  cp::metropolis<cp::lattice<3>, decltype(h), cp::uniform_sampler> mc(lat, h, 10.0, 2);
  cp::parallel_sweep<decltype(mc)> sweep(mc, cp::decomposition<3>(geo, {n, n, n}, cp::block_separation(mc.copy_reach())), 1);
  using scan = cp::parallel_sweep<decltype(mc)>::zone_scan;
  sweep.set_zone_scan(state.range(2) == 0 ? scan::by_labels : scan::by_sites);
  std::uint64_t t = 0;
  for (; t < 5; ++t) sweep.sweep(7, t);
  for (auto _ : state) sweep.sweep(7, t++);
  state.counters["cells"] = static_cast<double>(made.size());
  state.SetLabel(std::string(state.range(2) == 0 ? "by labels, " : "by sites, ") + sweep.layout().describe());
}

BENCHMARK(floor_part<2, false>)->Name("floor/2d/draws")->Unit(benchmark::kMicrosecond);
BENCHMARK(floor_part<2, true>)->Name("floor/2d/null_test")->Unit(benchmark::kMicrosecond);
BENCHMARK(floor_part<3, false>)->Name("floor/3d/draws")->Unit(benchmark::kMillisecond);
BENCHMARK(floor_part<3, true>)->Name("floor/3d/null_test")->Unit(benchmark::kMillisecond);
BENCHMARK(energy<2>)->Name("energy/2d");
BENCHMARK(energy<3>)->Name("energy/3d");
BENCHMARK(tissue<2, cp::pair_sampler>)->Name("tissue/2d/pairs")->Unit(benchmark::kMicrosecond);
BENCHMARK(tissue<2, cp::uniform_sampler>)->Name("tissue/2d/uniform")->Unit(benchmark::kMicrosecond);
BENCHMARK(tissue<2, cp::uniform_lanes_sampler>)->Name("tissue/2d/lanes")->Unit(benchmark::kMicrosecond);
BENCHMARK(tissue<2, cp::boundary_sampler>)->Name("tissue/2d/boundary")->Unit(benchmark::kMicrosecond);
BENCHMARK(tissue<2, cp::auto_sampler>)->Name("tissue/2d/auto")->Unit(benchmark::kMicrosecond);
BENCHMARK(tissue<3, cp::pair_sampler>)->Name("tissue/3d/pairs")->Unit(benchmark::kMillisecond);
BENCHMARK(tissue<3, cp::uniform_sampler>)->Name("tissue/3d/uniform")->Unit(benchmark::kMillisecond);
BENCHMARK(tissue<3, cp::uniform_lanes_sampler>)->Name("tissue/3d/lanes")->Unit(benchmark::kMillisecond);
BENCHMARK(tissue<3, cp::boundary_sampler>)->Name("tissue/3d/boundary")->Unit(benchmark::kMillisecond);
BENCHMARK(tissue<3, cp::auto_sampler>)->Name("tissue/3d/auto")->Unit(benchmark::kMillisecond);

BENCHMARK(serial)->Name("serial/3d")->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(parallel)->Name("parallel/3d")->ArgsProduct({{100, 200}, {2, 4, 8}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(field)->Name("field/3d")->ArgsProduct({{100, 200}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(learn_copy<true>)->Name("distributed/receive_copy")->Unit(benchmark::kMicrosecond);
BENCHMARK(learn_copy<false>)->Name("distributed/replay_copy")->Unit(benchmark::kMicrosecond);
BENCHMARK(zone_scan)->Name("parallel/zone_scan")->ArgsProduct({{96}, {2, 4, 6}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(parallel_field)->Name("parallel_field/3d")->ArgsProduct({{200}, {8}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
