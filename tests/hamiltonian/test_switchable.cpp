// The switchable set (hamiltonian/switchable.hpp) against the plain terms it holds: with a member
// on, its ΔE, total and veto are the member's own, bit for bit, over random copies; off, nothing;
// a member switched on after a recount follows the copies exactly (ΔE = E(after) − E(before));
// the members' states round-trip through save_state/load_state whether on or not.
#include <cmath>

#include "cellpotts/hamiltonian/connectivity_constraint.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/hamiltonian/switchable.hpp"
#include "cellpotts/io/checkpoint.hpp"
#include "support/catch.hpp"
#include "support/random_system.hpp"

namespace cp = cellpotts;
using cp::boundary;

TEST_CASE("switchable_set: members on are the plain terms, members off are nothing", "[hamiltonian][switchable]") {
  cp::rng g(41);
  auto sys = cp::testing::make_random_system<2>({24, 20}, {boundary::periodic, boundary::bounded}, g, 0.03, 2);
  auto& lat = sys.lat;
  cp::surface_constraint<2, 1> surface(lat);
  for (std::size_t l = 2; l < lat.label_count(); ++l) surface.set(l, 0.5 + cp::uniform01(g), 30.0 * cp::uniform01(g));
  surface.recount(lat);
  cp::connectivity_constraint<2> connectivity(lat);
  connectivity.constrain(2);
  using set_type = cp::switchable_set<cp::surface_constraint<2, 1>, cp::connectivity_constraint<2>>;
  set_type set(surface, connectivity);
  static_assert(cp::ConservativeTerm<set_type, cp::lattice<2>> && cp::HardConstraint<set_type, cp::lattice<2>> &&
                cp::CopyListener<set_type, cp::lattice<2>> && cp::CheckedTerm<set_type, cp::lattice<2>>);
  CHECK_FALSE(set.any_on());
  for (int k = 0; k < 500; ++k) {  // all off: ΔE 0, every copy allowed, total 0
    cp::copy_attempt<std::uint16_t> a{};
    REQUIRE(cp::testing::random_attempt(lat, g, 1, a));
    CHECK(set.delta(lat, a) == 0.0);
    CHECK(set.allowed(lat, a));
  }
  CHECK(set.total(lat) == 0.0);

  set.switch_on<0>();
  set.switch_on<1>();
  REQUIRE(set.on<0>());
  REQUIRE(set.on<1>());
  // On: the set is its members, copy by copy (the reference terms follow the same copies).
  double before = set.total(lat), worst = 0;
  int vetoed = 0, copied = 0;
  for (int k = 0; k < 3000; ++k) {
    cp::copy_attempt<std::uint16_t> a{};
    REQUIRE(cp::testing::random_attempt(lat, g, 1 + static_cast<int>(cp::uniform_below(g, 2)), a));
    const bool allowed = connectivity.allowed(lat, a);
    CHECK(set.allowed(lat, a) == allowed);
    CHECK(set.delta(lat, a) == surface.delta(lat, a));
    if (!allowed) {
      ++vetoed;
      continue;
    }
    const double predicted = set.delta(lat, a);
    lat.copy(a.source, a.target);
    set.after_copy(lat, a);
    surface.after_copy(lat, a);
    const double after = set.total(lat);
    worst = std::fmax(worst, std::fabs(predicted - (after - before)) / (1.0 + std::fabs(after)));
    before = after;
    ++copied;
  }
  CHECK(worst < 1e-12);
  CHECK(vetoed > 0);
  CHECK(copied > 1000);
  CHECK(set.total(lat) == surface.total(lat));
  // Only the veto off: copies that break the constrained cell are allowed again.
  set.switch_on<1>(false);
  CHECK(set.on<0>());
  CHECK_FALSE(set.on<1>());
  int allowed_now = 0;
  for (int k = 0; k < 2000; ++k) {
    cp::copy_attempt<std::uint16_t> a{};
    REQUIRE(cp::testing::random_attempt(lat, g, 1, a));
    if (!connectivity.allowed(lat, a)) allowed_now += set.allowed(lat, a);
  }
  CHECK(allowed_now > 0);

  // The members' states, one after the other, whether on or not.
  cp::io::byte_writer w;
  set.save_state(w);
  set_type restored{cp::surface_constraint<2, 1>{lat}, cp::connectivity_constraint<2>{lat}};
  cp::io::byte_reader r(w.bytes(), "test");
  restored.load_state(r, lat);
  r.finish();
  restored.switch_on<0>();
  CHECK(restored.total(lat) == set.total(lat));
  CHECK(restored.term<1>().constrained(2));
  CHECK_FALSE(restored.term<1>().constrained(3));
}
