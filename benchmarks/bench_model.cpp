// The complete crawling-cell model at R = 15 (docs/model.md): copy sweep + F-actin PDE +
// lamellipodium creation + a trajectory row every 10 MCS, as `cellpotts run` does it.
//
//   model/fast             pair sampler + restricted PDE (the default)
//   model/boundary         boundary-site sampler + restricted PDE
//   model/full_pde         pair sampler + full-lattice PDE
//   model/uniform          uniform sampler + restricted PDE
//   model/baseline         uniform sampler + full-lattice PDE (the reference paths)
//   pde/restricted, pde/full   one PDE step alone, on the warmed cell
//   model/R10, model/R20, model/R20_200   the default at R = 10 (80×80×21) and R = 20 on its
//                          two lattices (160×160×42, and 200×200×42 as the paper's φ ≥ 0.2 sets)
//   part/draw, part/delta, part/copy   the sweep's parts alone on the warmed cell (R = 15),
//                          per event: the floors of docs/benchmarks.md (part())
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cellpotts/model/crawling_cell/output.hpp"
#include "cellpotts/model/crawling_cell/simulation.hpp"

namespace cp = cellpotts;
namespace m = cellpotts::model;

namespace {

std::unique_ptr<m::simulation> warmed(m::sampler_kind sampler, cp::solve_region region, double radius = 15.0,
                                      int lateral = 0) {
  m::simulation_params p;  // R = 15, phi = 0.10, lambda_F = 200, cc3d
  p.cell.radius = radius;
  if (lateral) p.cell.lx = p.cell.ly = lateral;
  p.sampler = sampler;
  p.pde_region = region;
  auto sim = std::make_unique<m::simulation>(p, 2024);
  for (int t = 0; t < 1000; ++t) sim->step();  // creation is over, the cell crawls
  return sim;
}

void model(benchmark::State& state, m::sampler_kind sampler, cp::solve_region region, double radius = 15.0,
           int lateral = 0) {
  auto sim = warmed(sampler, region, radius, lateral);
  std::size_t bytes = 0;
  const auto before = sim->counts();
  for (auto _ : state) {
    sim->step();
    if (sim->mcs() % 10 == 0) bytes += cp::model::trajectory_row(sim->record()).size();
  }
  benchmark::DoNotOptimize(bytes);
  const auto mcs = static_cast<double>(state.iterations());
  state.counters["MCS/s"] = benchmark::Counter(mcs, benchmark::Counter::kIsRate);
  state.counters["evaluated/MCS"] = static_cast<double>(sim->counts().evaluated - before.evaluated) / mcs;
  state.counters["accepted/MCS"] = static_cast<double>(sim->counts().accepted - before.accepted) / mcs;
}

void pde_step(benchmark::State& state, cp::solve_region region) {
  auto sim = warmed(m::sampler_kind::pairs, cp::solve_region::restricted);
  cp::scalar_field<3> f = sim->factin();
  cp::diffusion_solver<3> solver(sim->lattice().geo(), sim->pde().parameters(), region);
  for (auto _ : state) solver.step(sim->lattice(), f);
  state.counters["sites/step"] = static_cast<double>(solver.last_updated());
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// The default sweep's parts alone, on the warmed cell (R = 15), each per event:
///   part/draw   one hit of the pair sampler: its geometric gap and its (site, direction) draw;
///   part/delta  ΔE (interface + volume + F-actin bias) of a live pair so drawn (4 096 of them,
///               drawn before timing);
///   part/copy   one accepted copy's bookkeeping (lattice::copy: label, image, centroid sums,
///               members, boundary set) of a live pair drawn in the loop, on a copy of the
///               lattice renewed every 4 096 copies (renewal not timed): part/copy − the draw's
///               share of part/draw is the bookkeeping.
/// Times the events per MCS of model/fast (its counters) give the floor of each part.
enum class part_kind { draw, delta, copy };
void part(benchmark::State& state, part_kind kind) {
  auto sim = warmed(m::sampler_kind::pairs, cp::solve_region::restricted);
  const auto& warm = sim->lattice();
  const auto& offsets = warm.copy_offsets();
  cp::rng g(7);
  const auto live_pair = [&](const m::lattice3& lat) {
    const auto [source, direction] = lat.boundary_sites().sample_pair(g);
    const cp::site_index target = lat.neighbour(source, offsets[static_cast<std::size_t>(direction)]);
    return cp::copy_attempt<m::lattice3::label_type>{source, target, lat[source], lat[target]};
  };
  constexpr std::size_t batch = 4096;
  std::uint64_t sink = 0;
  double sink_energy = 0;
  if (kind == part_kind::draw) {
    cp::geometric_gaps gaps;
    gaps.prepare(warm.site_count() * offsets.size());
    for (auto _ : state)
      for (std::size_t i = 0; i < batch; ++i) {
        sink += gaps(g, warm.boundary_sites().total_weight());
        const auto [source, direction] = warm.boundary_sites().sample_pair(g);
        sink += source + static_cast<std::uint64_t>(direction);
      }
  } else if (kind == part_kind::delta) {
    std::vector<cp::copy_attempt<m::lattice3::label_type>> attempts;
    for (std::size_t i = 0; i < batch; ++i) attempts.push_back(live_pair(warm));
    for (auto _ : state)
      for (const auto& a : attempts) sink_energy += sim->energy().delta(warm, a);
  } else {
    auto lat = warm;
    for (auto _ : state) {
      for (std::size_t i = 0; i < batch; ++i) {
        const auto a = live_pair(lat);
        lat.copy(a.source, a.target);
      }
      state.PauseTiming();
      lat = warm;
      state.ResumeTiming();
    }
    sink = lat.boundary_sites().total_weight();
  }
  benchmark::DoNotOptimize(sink);
  benchmark::DoNotOptimize(sink_energy);
  state.counters["ns/event"] = benchmark::Counter(static_cast<double>(state.iterations() * batch) * 1e-9,
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK_CAPTURE(model, fast, m::sampler_kind::pairs, cp::solve_region::restricted)->Name("model/fast")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(model, boundary, m::sampler_kind::boundary, cp::solve_region::restricted)->Name("model/boundary")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(model, full_pde, m::sampler_kind::pairs, cp::solve_region::full)->Name("model/full_pde")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(model, uniform, m::sampler_kind::uniform, cp::solve_region::restricted)->Name("model/uniform")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(model, baseline, m::sampler_kind::uniform, cp::solve_region::full)->Name("model/baseline")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(model, R10, m::sampler_kind::pairs, cp::solve_region::restricted, 10.0, 0)->Name("model/R10")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(model, R20, m::sampler_kind::pairs, cp::solve_region::restricted, 20.0, 0)->Name("model/R20")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(model, R20_200, m::sampler_kind::pairs, cp::solve_region::restricted, 20.0, 200)->Name("model/R20_200")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(pde_step, restricted, cp::solve_region::restricted)->Name("pde/restricted")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(pde_step, full, cp::solve_region::full)->Name("pde/full")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(part, draw, part_kind::draw)->Name("part/draw")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(part, delta, part_kind::delta)->Name("part/delta")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(part, copy, part_kind::copy)->Name("part/copy")->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
