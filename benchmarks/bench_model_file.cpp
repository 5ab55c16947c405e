// A model from a file against the same model written in C++ (docs/benchmarks.md, docs/models.md):
// CompuCell3D's cellsort_2D and cellsort_3D as examples/models/*.toml run by model::tissue (its
// Hamiltonian has contact + volume + surface + connectivity, the last two unused here; the sweep
// behind one virtual call per MCS), and as the hand assembly of the same pieces
// (make_cell_sorting + metropolis: contact + volume only). Both are the same Markov chain, site
// for site (tests/model/test_model_file.cpp), so the ratio is the file's whole overhead.
//
//   model_file/<2d|3d>/hand, model_file/<2d|3d>/file     MCS/s after 20 MCS of warm-up
//   model_file/2d/hand_unused_terms                       the hand assembly plus the file's unused terms
#include <benchmark/benchmark.h>

#include <string>

#include "cellpotts/hamiltonian/activity_constraint.hpp"
#include "cellpotts/hamiltonian/chemotaxis.hpp"
#include "cellpotts/hamiltonian/connectivity_constraint.hpp"
#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/hamiltonian/switchable.hpp"
#include "cellpotts/pde/field.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "cellpotts/model/model_file.hpp"
#include "cellpotts/model/tissue.hpp"

namespace cp = cellpotts;

namespace {

template <std::size_t Dim>
void hand(benchmark::State& state) {
  cp::rng g(1);
  const auto p = Dim == 2 ? cp::model::cell_sorting_params{} : cp::model::cellsort_3d_params();
  auto s = cp::model::make_cell_sorting<Dim>(p, g);
  cp::hamiltonian<decltype(s.contact), cp::volume_constraint> h(s.contact, s.volume);
  cp::metropolis<decltype(s.lat), decltype(h)> mc(s.lat, h, p.temperature, p.order);
  for (int t = 0; t < 20; ++t) mc.sweep(g);
  for (auto _ : state) benchmark::DoNotOptimize(mc.sweep(g));
  state.counters["MCS/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// The hand assembly carrying the file model's unused terms, switched off (one switchable_set,
/// as model::tissue holds them): what the terms cost apart from the rest of model::tissue.
template <std::size_t Dim>
void hand_with_unused_terms(benchmark::State& state) {
  cp::rng g(1);
  const auto p = Dim == 2 ? cp::model::cell_sorting_params{} : cp::model::cellsort_3d_params();
  auto s = cp::model::make_cell_sorting<Dim>(p, g);
  cp::scalar_field<Dim> field(s.lat.geo());
  using unused = cp::switchable_set<cp::surface_constraint<Dim, 1>, cp::connectivity_constraint<Dim>,
                                    cp::chemotaxis<cp::scalar_field<Dim>, true>, cp::activity_constraint<Dim>>;
  cp::hamiltonian<decltype(s.contact), cp::volume_constraint, unused> h(
      s.contact, s.volume,
      unused(cp::surface_constraint<Dim, 1>(s.lat), cp::connectivity_constraint<Dim>(s.lat),
             cp::chemotaxis<cp::scalar_field<Dim>, true>(field, s.lat.type_count(), cp::chemotaxis_algorithm::regular),
             cp::activity_constraint<Dim>(s.lat, cp::activity_mean::geometric)));
  cp::metropolis<decltype(s.lat), decltype(h)> mc(s.lat, h, p.temperature, p.order);
  for (int t = 0; t < 20; ++t) mc.sweep(g);
  for (auto _ : state) benchmark::DoNotOptimize(mc.sweep(g));
  state.counters["MCS/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

template <std::size_t Dim>
void file(benchmark::State& state) {
  const std::string path = std::string(CELLPOTTS_SOURCE_DIR) + "/examples/models/cellsort_" + std::to_string(Dim) + "d.toml";
  const auto m = cp::model::read_model_file(path);
  cp::model::tissue<Dim> t(m.spec);
  for (int i = 0; i < 20; ++i) t.step();
  for (auto _ : state) t.step();
  state.counters["MCS/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(hand<2>)->Name("model_file/2d/hand")->Unit(benchmark::kMicrosecond);
BENCHMARK(hand_with_unused_terms<2>)->Name("model_file/2d/hand_unused_terms")->Unit(benchmark::kMicrosecond);
BENCHMARK(file<2>)->Name("model_file/2d/file")->Unit(benchmark::kMicrosecond);
BENCHMARK(hand<3>)->Name("model_file/3d/hand")->Unit(benchmark::kMillisecond);
BENCHMARK(file<3>)->Name("model_file/3d/file")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
