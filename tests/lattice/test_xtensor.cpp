// The opt-in xtensor views agree with direct access to the lattice and the field.
#include "cellpotts/external/xtensor.hpp"
#include "cellpotts/core/random.hpp"
#include "support/catch.hpp"
#include "support/random_system.hpp"

namespace cp = cellpotts;

TEST_CASE("xtensor views and copies index real sites as [z][y][x]", "[xtensor]") {
  cp::rng g(2);
  auto sys = cp::testing::make_random_system<3>({7, 6, 5}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::bounded}, g);
  cp::scalar_field<3> f(sys.lat.geo());
  sys.lat.for_each_site([&](cp::site_index s) { f[s] = cp::uniform01(g); });
  auto v = cp::external::view(f);
  const auto copy = cp::external::values(f);
  const auto labels = cp::external::labels(sys.lat);
  const auto types = cp::external::types(sys.lat);
  REQUIRE(v.shape()[0] == 5);
  REQUIRE(v.shape()[1] == 6);
  REQUIRE(v.shape()[2] == 7);
  for (int z = 0; z < 5; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 7; ++x) {
        REQUIRE(v(z, y, x) == f.at({x, y, z}));
        REQUIRE(copy(z, y, x) == f.at({x, y, z}));
        REQUIRE(labels(z, y, x) == sys.lat.at({x, y, z}));
        REQUIRE(types(z, y, x) == cp::index_of(sys.lat.type_of(sys.lat.at({x, y, z}))));
      }
  v(1, 2, 3) = 42.0;  // the view writes through
  CHECK(f.at({3, 2, 1}) == 42.0);
}
