// The cost of the standard CPM terms per evaluated copy attempt, against contact + volume alone
// in the same run (docs/benchmarks.md): on the warmed cellsort_2D and cellsort_3D tissues, ns
// per (allowed + ΔE) of a fixed pool of valid copy attempts.
//
//   terms/<2d|3d>/base             contact + volume
//   terms/<2d|3d>/surface          + surface constraint (Order 2 in 2D, 3 in 3D)
//   terms/<2d|3d>/connectivity     + connectivity veto
//   terms/<2d|3d>/chemotaxis       + chemotaxis on a random field (merks)
#include <benchmark/benchmark.h>

#include <vector>

#include "cellpotts/hamiltonian/chemotaxis.hpp"
#include "cellpotts/hamiltonian/connectivity_constraint.hpp"
#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "cellpotts/pde/field.hpp"

namespace cp = cellpotts;

namespace {

enum class extra { none, surface, connectivity, chemotaxis };

template <std::size_t Dim>
struct tissue {
  using sorting = cp::model::cell_sorting<Dim>;
  cp::rng g{7};
  cp::model::cell_sorting_params p = Dim == 2 ? cp::model::cell_sorting_params{} : cp::model::cellsort_3d_params();
  sorting s = cp::model::make_cell_sorting<Dim>(p, g);
  std::vector<cp::copy_attempt<std::uint16_t>> pool;
  tissue() {
    cp::hamiltonian<typename sorting::contact_type, cp::volume_constraint> h(s.contact, s.volume);
    cp::metropolis<typename sorting::lattice_type, decltype(h)> mc(s.lat, h, p.temperature, p.order);
    for (int t = 0; t < 20; ++t) mc.sweep(g);
    const auto st = cp::stencil_of_order<Dim>(p.order);
    while (pool.size() < 4096) {
      const auto src = s.lat.geo().real_site(cp::uniform_below(g, s.lat.site_count()));
      const auto tgt = s.lat.canonical(static_cast<cp::site_index>(static_cast<std::int64_t>(src) +
                                                                   s.lat.geo().linear_offset(st[cp::uniform_below(g, st.size())])));
      if (s.lat[src] != s.lat[tgt] && !s.lat.frozen(s.lat[tgt])) pool.push_back({src, tgt, s.lat[src], s.lat[tgt]});
    }
  }
};

template <class H, class Lattice, class Pool>
void run(benchmark::State& state, const H& h, const Lattice& lat, const Pool& pool) {
  double sum = 0;
  for (auto _ : state) {
    for (const auto& a : pool) {
      if constexpr (H::template has_constraints<Lattice>) {
        if (!h.allowed(lat, a)) continue;
      }
      sum += h.delta(lat, a);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns/attempt"] = benchmark::Counter(static_cast<double>(state.iterations() * pool.size()) * 1e-9,
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <std::size_t Dim, extra E>
void terms(benchmark::State& state) {
  static tissue<Dim> t;  // built once per dimension
  auto& s = t.s;
  using sorting = typename tissue<Dim>::sorting;
  if constexpr (E == extra::none) {
    cp::hamiltonian<typename sorting::contact_type, cp::volume_constraint> h(s.contact, s.volume);
    run(state, h, s.lat, t.pool);
  } else if constexpr (E == extra::surface) {
    constexpr int order = Dim == 2 ? 2 : 3;
    cp::surface_constraint<Dim, order> surface(s.lat);
    for (std::size_t l = 2; l < s.lat.label_count(); ++l) surface.set(l, 1.0, Dim == 2 ? 20.0 : 100.0);
    surface.recount(s.lat);
    cp::hamiltonian<typename sorting::contact_type, cp::volume_constraint, cp::surface_constraint<Dim, order>> h(s.contact, s.volume, surface);
    run(state, h, s.lat, t.pool);
  } else if constexpr (E == extra::connectivity) {
    cp::connectivity_constraint<Dim> keep(s.lat);
    keep.constrain_all(s.lat);
    cp::hamiltonian<typename sorting::contact_type, cp::volume_constraint, cp::connectivity_constraint<Dim>> h(s.contact, s.volume, keep);
    run(state, h, s.lat, t.pool);
  } else {
    static cp::scalar_field<Dim> field(s.lat.geo());
    for (auto& v : field.storage()) v = cp::uniform01(t.g);
    cp::chemotaxis<cp::scalar_field<Dim>> chem(field, s.lat.type_count());
    chem.set(s.condensing, {10.0, cp::chemotaxis_formula::simple, 0.0, {cp::medium_type}});
    cp::hamiltonian<typename sorting::contact_type, cp::volume_constraint, cp::chemotaxis<cp::scalar_field<Dim>>> h(s.contact, s.volume, chem);
    run(state, h, s.lat, t.pool);
  }
}

}  // namespace

BENCHMARK(terms<2, extra::none>)->Name("terms/2d/base");
BENCHMARK(terms<2, extra::surface>)->Name("terms/2d/surface");
BENCHMARK(terms<2, extra::connectivity>)->Name("terms/2d/connectivity");
BENCHMARK(terms<2, extra::chemotaxis>)->Name("terms/2d/chemotaxis");
BENCHMARK(terms<3, extra::none>)->Name("terms/3d/base");
BENCHMARK(terms<3, extra::surface>)->Name("terms/3d/surface");
BENCHMARK(terms<3, extra::connectivity>)->Name("terms/3d/connectivity");
BENCHMARK(terms<3, extra::chemotaxis>)->Name("terms/3d/chemotaxis");

BENCHMARK_MAIN();
