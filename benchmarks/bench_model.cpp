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
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "cellpotts/model/crawling_output.hpp"
#include "cellpotts/model/simulation.hpp"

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
  for (auto _ : state) {
    sim->step();
    if (sim->mcs() % 10 == 0) bytes += cp::model::trajectory_row(sim->record()).size();
  }
  benchmark::DoNotOptimize(bytes);
  state.counters["MCS/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void pde_step(benchmark::State& state, cp::solve_region region) {
  auto sim = warmed(m::sampler_kind::pairs, cp::solve_region::restricted);
  cp::scalar_field<3> f = sim->factin();
  cp::diffusion_solver<3> solver(sim->lattice().geo(), sim->pde().parameters(), region);
  for (auto _ : state) solver.step(sim->lattice(), f);
  state.counters["sites/step"] = static_cast<double>(solver.last_updated());
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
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

BENCHMARK_MAIN();
