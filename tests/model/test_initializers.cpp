// Initial layouts: CompuCell3D's BlobInitializer (the cellsort demos' 193 and 2 103 cells),
// UniformInitializer, and random non-overlapping cells.
#include "cellpotts/model/cell_sorting.hpp"
#include "cellpotts/model/initializers.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;
namespace m = cellpotts::model;

TEST_CASE("initializers: CompuCell3D's blob, uniform box and random cells", "[model][initializers]") {
  cp::rng g(2);
  {
    cp::lattice<2> lat(cp::geometry<2>({100, 100}, {cp::boundary::bounded, cp::boundary::bounded}));
    const auto a = lat.add_type("A"), b = lat.add_type("B");
    const auto made = m::blob_initializer(lat, {40, 5, 0, {a, b}, {}}, g);
    CHECK(made.size() == 193);  // cellsort_2D
    std::size_t as = 0;
    for (auto l : made) {
      CHECK(lat.volume(l) == 25);
      as += lat.type_of(l) == a;
    }
    CHECK(as > 70);
    CHECK(as < 123);  // both types drawn
  }
  {
    cp::lattice<3> lat(cp::geometry<3>({20, 20, 10}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::bounded}));
    const auto a = lat.add_type("A");
    const auto made = m::uniform_initializer(lat, m::uniform_layout<3>{{2, 2, 0}, {18, 12, 8}, 4, 1, {a}}, g);
    // corners 2, 7, 12, 17 on x (4), 2, 7 on y (2), 0, 5 on z (2); cubes clipped at the box.
    CHECK(made.size() == 16);
    CHECK(lat.volume(made.front()) == 64);
    CHECK(lat.at({17, 2, 0}) != cp::lattice<3>::medium);
    CHECK(lat.at({18, 2, 0}) == cp::lattice<3>::medium);  // beyond the box
    CHECK(lat.at({6, 2, 0}) == cp::lattice<3>::medium);   // the gap
    CHECK_THROWS(m::uniform_initializer(lat, m::uniform_layout<3>{{0, 0, 0}, {30, 5, 5}, 4, 0, {a}}, g));
  }
  {
    cp::lattice<2> lat(cp::geometry<2>({40, 40}, {cp::boundary::periodic, cp::boundary::periodic}));
    const auto a = lat.add_type("A"), b = lat.add_type("B");
    const auto made = m::random_cells(lat, 30, 4, {a, b}, g);
    CHECK(made.size() == 30);
    for (auto l : made) CHECK(lat.volume(l) == 16);  // no overlap: every cube whole
    cp::lattice<2> full(cp::geometry<2>({8, 8}, {cp::boundary::periodic, cp::boundary::periodic}));
    CHECK_THROWS(m::random_cells(full, 5, 4, {full.add_type("A")}, g, 1000));  // at most 4 fit
  }
}

TEST_CASE("initializers: the cellsort demos are unchanged by the shared blob initializer", "[model][initializers]") {
  cp::rng g(17);
  CHECK(m::make_cell_sorting<2>({}, g).cells == 193);
  CHECK(m::make_cell_sorting<3>(m::cellsort_3d_params(), g).cells == 2103);
}
