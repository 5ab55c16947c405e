// Artistoo's PersistenceConstraint: ΔE = −(x_t − x_s)·b across periodic borders, the random
// start direction, and the update of b from the displacement over delta_t MCS.
#include <cmath>

#include "cellpotts/hamiltonian/persistence_constraint.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;
using Catch::Matchers::WithinAbs;

TEST_CASE("persistence: dE along the preferred direction, and its update", "[hamiltonian][persistence]") {
  cp::lattice<2> lat(cp::geometry<2>({10, 10}, {cp::boundary::periodic, cp::boundary::periodic}));
  const auto t = lat.add_type("cell");
  const auto c = lat.add_compartment(lat.new_cell(), t);
  for (int x = 0; x < 3; ++x) lat.set_label(lat.index({x, 4}), c);
  cp::persistence_constraint<2> p(lat, 5);
  p.set(t, {2.0, 0.5, 3});
  // No direction before the first MCS.
  const cp::copy_attempt<std::uint16_t> right{lat.index({2, 4}), lat.index({3, 4}), c, cp::lattice<2>::medium};
  CHECK(p.delta(lat, right) == 0.0);
  p.after_sweep(lat);
  const auto b0 = p.direction(c);
  CHECK_THAT(std::hypot(b0[0], b0[1]), WithinAbs(1.0, 1e-14));  // a random unit vector to start
  p.set_direction(c, {2.0, 0.0});
  CHECK(p.delta(lat, right) == -2.0);  // one site along +x
  const cp::copy_attempt<std::uint16_t> across{lat.index({0, 4}), lat.index({9, 4}), c, cp::lattice<2>::medium};
  CHECK(p.delta(lat, across) == 2.0);  // −x, the short way across the border
  const cp::copy_attempt<std::uint16_t> medium{lat.index({3, 4}), lat.index({2, 4}), cp::lattice<2>::medium, c};
  CHECK(p.delta(lat, medium) == 0.0);  // medium does not migrate
  // Move the cell by +y one site per MCS: after delta_t = 3 records, b turns towards +y:
  // b = 2·normalize(0.5·(0, 1) + 0.5·(1, 0)).
  for (int step = 1; step <= 2; ++step) {
    for (int x = 0; x < 3; ++x) lat.set_label(lat.index({x, 4 + step}), c), lat.set_label(lat.index({x, 3 + step}), cp::lattice<2>::medium);
    p.after_sweep(lat);
  }
  const auto b = p.direction(c);
  CHECK_THAT(b[0], WithinAbs(2.0 / std::sqrt(2.0), 1e-12));
  CHECK_THAT(b[1], WithinAbs(2.0 / std::sqrt(2.0), 1e-12));
  // Same seed, same start direction.
  cp::persistence_constraint<2> q(lat, 5);
  q.set(t, {2.0, 0.5, 3});
  cp::lattice<2> other(cp::geometry<2>({10, 10}, {cp::boundary::periodic, cp::boundary::periodic}));
  const auto t2 = other.add_type("cell");
  const auto c2 = other.add_compartment(other.new_cell(), t2);
  other.set_label(other.index({1, 1}), c2);
  cp::persistence_constraint<2> r(other, 5);
  r.set(t2, {2.0, 0.5, 3});
  r.after_sweep(other);
  CHECK(r.direction(c2) == b0);
}
