// The analysis at the sizes of real simulation output.
//   msd/fft/N, msd/direct/N        one track of N points, every lag (direct: the O(N²) baseline)
//   fit_bootstrap/1000             modified Fürth fit + 1000 bootstrap resamples of 10 runs of 10⁴ points
#include <benchmark/benchmark.h>

#include "cellpotts/analysis/furth.hpp"
#include "cellpotts/analysis/msd.hpp"
#include "cellpotts/analysis/synthetic.hpp"

namespace a = cellpotts::analysis;

namespace {

void msd_all_lags(benchmark::State& state, a::msd_method method) {
  const auto s = a::generate_aou({1.0, 50.0, 0.1, 0.5, 1.0, static_cast<std::size_t>(state.range(0))}, 1, 1);
  for (auto _ : state) {
    auto sums = a::square_displacement_sums(s.tracks[0], 2, 1.0, 0, 1e-3, method);
    benchmark::DoNotOptimize(sums.sum.data());
  }
  state.counters["points"] = static_cast<double>(state.range(0));
}

void fit_bootstrap(benchmark::State& state) {
  const auto s = a::generate_aou({1.0, 50.0, 0.1, 0.5, 1.0, 10000}, 10, 2);
  std::vector<a::track_sums> sums;
  for (const auto& tr : s.tracks) sums.push_back(a::square_displacement_sums(tr, 2, 1.0, 2500, 1e-3, a::msd_method::automatic));
  std::vector<const a::track_sums*> ptr;
  for (const auto& x : sums) ptr.push_back(&x);
  const a::fit_window window{0.0, 2500.0};
  for (auto _ : state) {
    const auto rows = a::combine(ptr, a::msd_convention::pooled, 1.0, 2500);
    const auto fit = a::fit_modified(a::fit_points(rows, window, 1.0, 2), a::fit_weighting::relative);
    const auto ci = a::bootstrap_modified(sums, a::msd_convention::pooled, 1.0, 2, window, a::fit_weighting::relative, fit,
                                          static_cast<std::size_t>(state.range(0)), 7);
    benchmark::DoNotOptimize(ci.S.low);
  }
}

}  // namespace

BENCHMARK_CAPTURE(msd_all_lags, fft, a::msd_method::fft)->Name("msd/fft")->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(msd_all_lags, direct, a::msd_method::direct)->Name("msd/direct")->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(fit_bootstrap)->Name("fit_bootstrap")->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
