// Microbenchmarks of the Monte Carlo sweep on the paper's cell (docs/model.md §1–4): one cell of
// radius R on its lattice, interface energy over 32 neighbours + volume, T = 100.
//
//   sweep/<sampler>/R        MCS/s and copy attempts/s of the full sweep (pairs, boundary, uniform)
//   sweep/handwritten/R      the same MCS with the hand-written Hamiltonian (baseline)
//   energy/generic/R         ns per ΔE evaluation, hamiltonian<contact32, volume_constraint>
//   energy/handwritten/R     ns per ΔE evaluation, the hand-written loop (baseline)
//   driver/hand_loop/R       100 MCS in a plain for loop over sweep()
//   driver/run_until/R       the same 100 MCS through run::run_until with no observer, and with
//   driver/observers/R       two observers that fire every MCS and do nothing
#include <benchmark/benchmark.h>

#include <vector>

#include "baseline.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/crawling_cell/cell.hpp"
#include "cellpotts/run/driver.hpp"

namespace cp = cellpotts;

namespace {

using paper_hamiltonian = cp::hamiltonian<cp::model::contact32, cp::volume_constraint>;

/// The paper cell after a warm-up, so that the boundary has its working size and shape.
struct warmed_cell {
  cp::model::crawling_cell cell;
  paper_hamiltonian h;
  explicit warmed_cell(double radius)
      : cell(cp::model::make_crawling_cell({.radius = radius})), h(cell.contact, cell.volume) {
    cp::metropolis<cp::model::lattice3, paper_hamiltonian> mc(cell.lat, h, 100.0);
    cp::rng g(12345);
    for (int t = 0; t < 300; ++t) mc.sweep(g);
  }
};

template <class Sampler>
void sweep(benchmark::State& state) {
  warmed_cell w(static_cast<double>(state.range(0)));
  cp::metropolis<cp::model::lattice3, paper_hamiltonian, Sampler> mc(w.cell.lat, w.h, 100.0);
  cp::rng g(1);
  std::uint64_t evaluated = 0;
  for (auto _ : state) evaluated += mc.sweep(g).evaluated;
  const auto mcs = static_cast<double>(state.iterations());
  state.counters["MCS/s"] = benchmark::Counter(mcs, benchmark::Counter::kIsRate);
  state.counters["attempts/s"] =
      benchmark::Counter(mcs * static_cast<double>(w.cell.lat.site_count()), benchmark::Counter::kIsRate);
  state.counters["evaluations/MCS"] = static_cast<double>(evaluated) / mcs;
}

/// The whole MCS written by hand: boundary sampling, the skips, the hand-written ΔE.
void sweep_handwritten(benchmark::State& state) {
  warmed_cell w(static_cast<double>(state.range(0)));
  auto& lat = w.cell.lat;
  const cp::bench::handwritten_energy energy(w.cell);
  lat.track_boundary(1);
  const auto faces = lat.geo().linear_offsets(cp::stencil<3, 1>);
  cp::rng g(1);
  const std::uint64_t n = lat.site_count();
  for (auto _ : state) {
    std::uint64_t done = 0;
    while (done < n) {
      const auto& b = lat.boundary_sites();
      const std::uint64_t nulls = cp::geometric_failures(g, static_cast<double>(b.size()) / static_cast<double>(n));
      if (nulls >= n - done) break;
      done += nulls + 1;
      const cp::site_index s = b.sample(g);
      const auto src = lat[s];
      const cp::site_index t = lat.canonical(static_cast<cp::site_index>(s + faces[cp::uniform_below(g, 6)]));
      const auto tgt = lat[t];
      if (tgt == src || lat.frozen(tgt)) continue;
      const double de = energy.delta(lat, t, src, tgt);
      if (de > 0.0 && !(cp::uniform01(g) < std::exp(-de / 100.0))) continue;
      lat.copy(s, t);
    }
  }
  state.counters["MCS/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// Valid copy attempts drawn from the boundary of the warmed cell (the ones a sweep evaluates).
std::vector<cp::copy_attempt<std::uint16_t>> sample_attempts(const warmed_cell& w, std::size_t count) {
  const auto& lat = w.cell.lat;
  const auto faces = lat.geo().linear_offsets(cp::stencil<3, 1>);
  const auto& boundary = lat.boundary_sites();  // tracked since the warm-up's sweep
  cp::rng g(99);
  std::vector<cp::copy_attempt<std::uint16_t>> out;
  while (out.size() < count) {
    const cp::site_index s = boundary.sample(g);
    const cp::site_index t = lat.canonical(static_cast<cp::site_index>(s + faces[cp::uniform_below(g, 6)]));
    if (lat[t] == lat[s] || lat.frozen(lat[t])) continue;
    out.push_back({s, t, lat[s], lat[t]});
  }
  return out;
}

void energy_generic(benchmark::State& state) {
  const warmed_cell w(static_cast<double>(state.range(0)));
  const auto attempts = sample_attempts(w, 4096);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(w.h.delta(w.cell.lat, attempts[k]));
    k = (k + 1) & 4095;
  }
  state.counters["ns/eval"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void energy_handwritten(benchmark::State& state) {
  const warmed_cell w(static_cast<double>(state.range(0)));
  const cp::bench::handwritten_energy energy(w.cell);
  const auto attempts = sample_attempts(w, 4096);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& a = attempts[k];
    benchmark::DoNotOptimize(energy.delta(w.cell.lat, a.target, a.new_label, a.old_label));
    k = (k + 1) & 4095;
  }
  state.counters["ns/eval"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(sweep<cp::pair_sampler>)->Name("sweep/pairs")->Arg(10)->Arg(15)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(sweep<cp::boundary_sampler>)->Name("sweep/boundary")->Arg(10)->Arg(15)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(sweep<cp::uniform_sampler>)->Name("sweep/uniform")->Arg(10)->Arg(15)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(sweep_handwritten)->Name("sweep/handwritten")->Arg(10)->Arg(15)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(energy_generic)->Name("energy/generic")->Arg(10)->Arg(15)->Arg(20);
BENCHMARK(energy_handwritten)->Name("energy/handwritten")->Arg(10)->Arg(15)->Arg(20);

namespace {

// 0: a hand loop; 1: run_until with no observer; 2: run_until with two empty observers.
template <int Mode>
void driver(benchmark::State& state) {
  warmed_cell w(static_cast<double>(state.range(0)));
  cp::metropolis<cp::model::lattice3, paper_hamiltonian> mc(w.cell.lat, w.h, 100.0);
  cp::rng g(1);
  std::uint64_t ticks = 0;
  for (auto _ : state) {
    if constexpr (Mode == 0) {
      for (int t = 0; t < 100; ++t) benchmark::DoNotOptimize(mc.sweep(g));
    } else {
      cp::run::sweeper stepper(mc, g);
      if constexpr (Mode == 1) cp::run::run_until(stepper, 100);
      else
        cp::run::run_until(stepper, 100, cp::run::on(cp::run::every{1}, [&](const auto&, std::uint64_t) { ++ticks; }),
                           cp::run::stop_when([](const auto&, std::uint64_t) { return false; }));
      benchmark::DoNotOptimize(stepper.counts());
    }
  }
  benchmark::DoNotOptimize(ticks);
  state.counters["MCS/s"] = benchmark::Counter(100.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(driver<0>)->Name("driver/hand_loop")->Arg(15)->Unit(benchmark::kMillisecond);
BENCHMARK(driver<1>)->Name("driver/run_until")->Arg(15)->Unit(benchmark::kMillisecond);
BENCHMARK(driver<2>)->Name("driver/observers")->Arg(15)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
