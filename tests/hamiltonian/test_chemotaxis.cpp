// Chemotaxis in CompuCell3D's conventions: the three formulas and the three algorithms on
// hand-made copies, the ChemotactTowards lists, and the crawling cell's F-actin protrusion
// (λ_F (F_t − F_s) on extension, and on retraction in the cc3d variant) number for number.
#include "cellpotts/hamiltonian/chemotaxis.hpp"
#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/model/crawling_cell/simulation.hpp"
#include "cellpotts/pde/field.hpp"
#include "support/catch.hpp"
#include "support/random_system.hpp"

namespace cp = cellpotts;
using Catch::Matchers::WithinRel;

namespace {

struct two_cells {
  cp::lattice<2> lat{cp::geometry<2>({4, 1}, {cp::boundary::bounded, cp::boundary::bounded})};
  cp::type_id a = lat.add_type("A"), b = lat.add_type("B");
  std::uint16_t la = lat.add_compartment(lat.new_cell(), a), lb = lat.add_compartment(lat.new_cell(), b);
  cp::scalar_field<2> c{lat.geo()};
  two_cells() {
    // sites x = 0..3: A, A, B, medium; concentrations 1, 2, 5, 7
    lat.set_label(lat.index({0, 0}), la);
    lat.set_label(lat.index({1, 0}), la);
    lat.set_label(lat.index({2, 0}), lb);
    const double v[] = {1, 2, 5, 7};
    for (int x = 0; x < 4; ++x) c.at({x, 0}) = v[x];
  }
  cp::copy_attempt<std::uint16_t> copy(int from, int to) const {
    const auto s = lat.index({from, 0}), t = lat.index({to, 0});
    return {s, t, lat[s], lat[t]};
  }
};

}  // namespace

TEST_CASE("chemotaxis: CC3D's formulas (lambda > 0 attracts up the gradient)", "[hamiltonian][chemotaxis]") {
  two_cells w;
  cp::chemotaxis<cp::scalar_field<2>> simple(w.c, w.lat.type_count(), cp::chemotaxis_algorithm::regular);
  simple.set(w.b, {3.0, cp::chemotaxis_formula::simple, 0.0, {}});
  // B (c = 5) copies into medium (c = 7): lambda (c_s - c_t) = 3 (5 - 7) = -6, favoured.
  CHECK(simple.delta(w.lat, w.copy(2, 3)) == -6.0);
  // B copies into A (c = 2): 3 (5 - 2) = 9, disfavoured.
  CHECK(simple.delta(w.lat, w.copy(2, 1)) == 9.0);
  // A does not chemotax; medium never does under "regular".
  CHECK(simple.delta(w.lat, w.copy(1, 2)) == 0.0);
  CHECK(simple.delta(w.lat, w.copy(3, 2)) == 0.0);

  cp::chemotaxis<cp::scalar_field<2>> sat(w.c, w.lat.type_count(), cp::chemotaxis_algorithm::regular);
  sat.set(w.b, {3.0, cp::chemotaxis_formula::saturation, 2.0, {}});
  CHECK_THAT(sat.delta(w.lat, w.copy(2, 3)), WithinRel(3.0 * (5.0 / 7.0 - 7.0 / 9.0), 1e-15));
  cp::chemotaxis<cp::scalar_field<2>> lin(w.c, w.lat.type_count(), cp::chemotaxis_algorithm::regular);
  lin.set(w.b, {3.0, cp::chemotaxis_formula::saturation_linear, 0.5, {}});
  CHECK_THAT(lin.delta(w.lat, w.copy(2, 3)), WithinRel(3.0 * (5.0 / 3.5 - 7.0 / 4.5), 1e-15));
}

TEST_CASE("chemotaxis: regular, merks and reciprocated; ChemotactTowards", "[hamiltonian][chemotaxis]") {
  two_cells w;
  const cp::chemotaxis_parameters b_to_medium{2.0, cp::chemotaxis_formula::simple, 0.0, {cp::medium_type}};
  const cp::chemotaxis_parameters a_any{5.0, cp::chemotaxis_formula::simple, 0.0, {}};
  for (auto alg : {cp::chemotaxis_algorithm::regular, cp::chemotaxis_algorithm::merks, cp::chemotaxis_algorithm::reciprocated}) {
    cp::chemotaxis<cp::scalar_field<2>> t(w.c, w.lat.type_count(), alg);
    t.set(w.b, b_to_medium);
    t.set(w.a, a_any);
    // B into medium: B's lambda (towards medium) in every algorithm: 2 (5 - 7).
    CHECK(t.delta(w.lat, w.copy(2, 3)) == -4.0);
    // B into A: not towards A. merks falls back to the losing cell A, which chemotaxes towards any
    // type: 5 (c_s - c_t) = 5 (5 - 2); reciprocated adds both (B's part is 0); regular gives 0.
    const double into_a = t.delta(w.lat, w.copy(2, 1));
    if (alg == cp::chemotaxis_algorithm::regular) CHECK(into_a == 0.0);
    else CHECK(into_a == 15.0);
    // Medium into B (retraction of B): medium has no parameters; merks and reciprocated use the
    // losing B, towards medium: 2 (7 - 5).
    const double retract = t.delta(w.lat, w.copy(3, 2));
    if (alg == cp::chemotaxis_algorithm::regular) CHECK(retract == 0.0);
    else CHECK(retract == 4.0);
    // A into B: A's (towards any) 5 (2 - 5); reciprocated adds B's, but B is towards medium only.
    CHECK(t.delta(w.lat, w.copy(1, 2)) == -15.0);
  }
}

TEST_CASE("chemotaxis: a cell's own lambda replaces its type's; the by-type path is the oracle", "[hamiltonian][chemotaxis]") {
  two_cells w;
  const cp::chemotaxis_parameters b_to_medium{2.0, cp::chemotaxis_formula::saturation, 0.5, {cp::medium_type}};
  const cp::chemotaxis_parameters a_any{5.0, cp::chemotaxis_formula::simple, 0.0, {}};
  const int copies[][2] = {{2, 3}, {2, 1}, {3, 2}, {1, 2}, {0, 1}, {1, 0}};
  for (auto alg : {cp::chemotaxis_algorithm::regular, cp::chemotaxis_algorithm::merks, cp::chemotaxis_algorithm::reciprocated}) {
    cp::chemotaxis<cp::scalar_field<2>> by_type(w.c, w.lat.type_count(), alg);
    cp::chemotaxis<cp::scalar_field<2>, true> own(w.c, w.lat.type_count(), alg);
    for (auto* t : {&own}) t->set(w.b, b_to_medium), t->set(w.a, a_any);
    by_type.set(w.b, b_to_medium), by_type.set(w.a, a_any);
    // Every cell given its type's own lambda: the per-copy path equals the table, bit for bit.
    own.set_cell_lambda(w.la, 5.0), own.set_cell_lambda(w.lb, 2.0);
    for (const auto& c : copies) CHECK(own.delta(w.lat, w.copy(c[0], c[1])) == by_type.delta(w.lat, w.copy(c[0], c[1])));
    // B's own lambda 7: the type's formula (saturation 0.5) and towards (medium only) stay.
    own.set_cell_lambda(w.lb, 7.0);
    CHECK_THAT(own.delta(w.lat, w.copy(2, 3)), WithinRel(7.0 * (5.0 / 5.5 - 7.0 / 7.5), 1e-15));
    CHECK(own.delta(w.lat, w.copy(1, 2)) == by_type.delta(w.lat, w.copy(1, 2)));  // A's copy into B: A's lambda
    // Back to the types (NaN): the table again; the count of own lambdas is kept exactly.
    own.set_cell_lambda(w.lb, NAN), own.set_cell_lambda(w.la, NAN), own.set_cell_lambda(w.la, NAN);
    for (const auto& c : copies) CHECK(own.delta(w.lat, w.copy(c[0], c[1])) == by_type.delta(w.lat, w.copy(c[0], c[1])));
  }
  // A type without chemotaxis: a cell of it with its own lambda chemotaxes (simple, towards every type).
  cp::chemotaxis<cp::scalar_field<2>, true> t(w.c, w.lat.type_count(), cp::chemotaxis_algorithm::regular);
  t.set_cell_lambda(w.la, -1.0);
  CHECK(t.delta(w.lat, w.copy(1, 2)) == -1.0 * (2.0 - 5.0));
  CHECK_THROWS_AS(t.set_cell_lambda(w.la, INFINITY), std::invalid_argument);
  // Its state round-trips through a checkpoint section.
  cp::io::byte_writer out;
  t.save_state(out);
  cp::chemotaxis<cp::scalar_field<2>, true> back(w.c, w.lat.type_count(), cp::chemotaxis_algorithm::regular);
  cp::io::byte_reader in(out.bytes(), "test");
  back.load_state(in, w.lat);
  CHECK(back.cell_lambda(w.la) == -1.0);
  CHECK(back.delta(w.lat, w.copy(1, 2)) == t.delta(w.lat, w.copy(1, 2)));
}

TEST_CASE("chemotaxis: the crawling cell's F-actin protrusion, number for number", "[hamiltonian][chemotaxis]") {
  // The paper's protrusion term, written out as the oracle: ΔE = λ_F (F_t − F_s) when the
  // lamellipodium extends into medium, and (cc3d variant only) when medium retracts it.
  for (bool paper : {false, true}) {
    INFO((paper ? "paper" : "cc3d") << " variant");
    cp::model::simulation_params p;
    p.cell.radius = 8;
    p.variant.paper_protrusion = paper;
    cp::model::simulation sim(p, 3);
    for (int t = 0; t < 60; ++t) sim.step();
    const auto& lat = sim.lattice();
    const auto& protrusion = sim.energy().term<2>();
    const auto lam = sim.cell().types.lamellipodium;
    const auto& f = sim.factin();
    cp::rng g(9);
    std::size_t nonzero = 0;
    for (int k = 0; k < 200000; ++k) {
      cp::copy_attempt<std::uint16_t> a{};
      if (!cp::testing::random_attempt(lat, g, 1, a)) continue;
      const auto tn = lat.type_of(a.new_label), to = lat.type_of(a.old_label);
      const bool extension = tn == lam && to == cp::medium_type, retraction = tn == cp::medium_type && to == lam;
      const double expected = extension || (retraction && !paper) ? p.lambda_factin * (f[a.target] - f[a.source]) : 0.0;
      const double got = protrusion.delta(lat, a);
      if (got != expected) FAIL("attempt " << k << ": the formula " << expected << ", the term " << got);
      nonzero += got != 0.0;
    }
    CHECK(nonzero > 100);
  }
}
