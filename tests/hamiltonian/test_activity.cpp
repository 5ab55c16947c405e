// The Act model (Artistoo's ActivityConstraint): activities set by copies and decaying by one
// per MCS, local geometric and arithmetic means over same-cell Moore neighbours, and ΔE with
// the source's parameters (the target's for a retraction).
#include <cmath>

#include "cellpotts/hamiltonian/activity_constraint.hpp"
#include "cellpotts/io/checkpoint.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;
using Catch::Matchers::WithinRel;

TEST_CASE("activity: Artistoo's Act model on a hand-made cell", "[hamiltonian][activity]") {
  cp::lattice<2> lat(cp::geometry<2>({8, 8}, {cp::boundary::periodic, cp::boundary::periodic}));
  const auto t = lat.add_type("cell");
  const auto c = lat.add_compartment(lat.new_cell(), t);
  // A 3×1 bar at y = 4: x = 2, 3, 4.
  for (int x = 2; x <= 4; ++x) lat.set_label(lat.index({x, 4}), c);
  for (auto mean : {cp::activity_mean::geometric, cp::activity_mean::arithmetic}) {
    cp::activity_constraint<2> act(lat, mean);
    act.set(t, 200, 80);
    // The cell takes (4, 4) and then (3, 4) by copies; (2, 4) was painted: activity 0.
    const cp::copy_attempt<std::uint16_t> first{lat.index({3, 4}), lat.index({4, 4}), c, cp::lattice<2>::medium};
    act.after_copy(lat, first);
    act.after_sweep(lat);  // 79
    const cp::copy_attempt<std::uint16_t> second{lat.index({2, 4}), lat.index({3, 4}), c, cp::lattice<2>::medium};
    act.after_copy(lat, second);  // 80
    CHECK(act.activity(lat.index({4, 4})) == 79);
    CHECK(act.activity(lat.index({3, 4})) == 80);
    CHECK(act.activity(lat.index({2, 4})) == 0);
    // Local activity at (4, 4): itself 79 and its same-cell neighbour (3, 4) 80.
    const double a44 = mean == cp::activity_mean::geometric ? std::sqrt(79.0 * 80.0) : (79.0 + 80.0) / 2;
    CHECK_THAT(act.local(lat, lat.index({4, 4})), WithinRel(a44, 1e-14));
    // At (3, 4): 80, 79 and 0 → the geometric mean is 0, the arithmetic 53.
    CHECK(act.local(lat, lat.index({3, 4})) == (mean == cp::activity_mean::geometric ? 0.0 : 53.0));
    CHECK(act.local(lat, lat.index({6, 6})) == 0.0);  // medium
    // Extension from (4, 4) into medium (5, 4): λ (A(target) − A(source)) / max_act, A(medium) = 0.
    const cp::copy_attempt<std::uint16_t> extend{lat.index({4, 4}), lat.index({5, 4}), c, cp::lattice<2>::medium};
    CHECK_THAT(act.delta(lat, extend), WithinRel(200.0 * (0.0 - a44) / 80.0, 1e-14));
    // Retraction: medium (5, 4) takes (4, 4): the target cell's parameters, A(source) = 0.
    const cp::copy_attempt<std::uint16_t> retract{lat.index({5, 4}), lat.index({4, 4}), cp::lattice<2>::medium, c};
    CHECK_THAT(act.delta(lat, retract), WithinRel(200.0 * a44 / 80.0, 1e-14));
    // Activities decay to 0 and stay there.
    for (int k = 0; k < 100; ++k) act.after_sweep(lat);
    CHECK(act.activity(lat.index({3, 4})) == 0);
    CHECK(act.delta(lat, extend) == 0.0);
    // Medium taking a site gives it no activity.
    act.after_copy(lat, retract);
    CHECK(act.activity(lat.index({4, 4})) == 0);
  }
}

TEST_CASE("activity: no per-site arrays until a type is active; a term left so changes nothing", "[hamiltonian][activity]") {
  cp::lattice<2> lat(cp::geometry<2>({8, 8}, {cp::boundary::periodic, cp::boundary::periodic}));
  const auto t = lat.add_type("cell");
  const auto c = lat.add_compartment(lat.new_cell(), t);
  for (int x = 2; x <= 4; ++x) lat.set_label(lat.index({x, 4}), c);
  cp::activity_constraint<2> idle(lat);
  CHECK(idle.site_bytes() == 0);
  idle.set(t, 200, 0);  // λ without max_act: no activity can arise
  CHECK(idle.site_bytes() == 0);
  const cp::copy_attempt<std::uint16_t> extend{lat.index({4, 4}), lat.index({5, 4}), c, cp::lattice<2>::medium};
  CHECK(idle.delta(lat, extend) == 0.0);
  idle.after_copy(lat, extend);
  idle.begin_blocks();
  idle.after_sweep(lat);
  CHECK(idle.activity(lat.index({5, 4})) == 0.0);
  CHECK(idle.local(lat, lat.index({4, 4})) == 0.0);
  cp::io::checkpoint_archive archive("test");
  idle.save_state(archive.add("idle"));
  cp::activity_constraint<2> loaded(lat);
  auto idle_state = archive.read("idle");
  loaded.load_state(idle_state, lat);
  CHECK(loaded.site_bytes() == 0);  // nothing active was saved: nothing allocated
  cp::activity_constraint<2> active(lat);
  active.set(t, 200, 80);
  CHECK(active.site_bytes() == lat.geo().storage_size() * 9);
  active.after_copy(lat, extend);
  CHECK(active.activity(lat.index({5, 4})) == 80);
  active.save_state(archive.add("active"));
  auto active_state = archive.read("active");
  loaded.load_state(active_state, lat);  // a saved activity: the arrays come back with it
  CHECK(loaded.site_bytes() == lat.geo().storage_size() * 9);
  CHECK(loaded.activity(lat.index({5, 4})) == 80);
}
