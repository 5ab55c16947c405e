// Pictures of any lattice (io/lattice_image.hpp): every site's pixels carry its type's (or
// cell's) colour, y runs upwards, borders separate labels, the legend lists the types shown;
// 3D sections pick their plane and the top view each column's highest cell site.
#include <cstdint>

#include "cellpotts/io/lattice_image.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;
namespace io = cellpotts::io;

TEST_CASE("lattice image: a 2D frame, pixel by pixel", "[io][image]") {
  cp::lattice<2> lat(cp::geometry<2>({6, 4}, {cp::boundary::bounded, cp::boundary::bounded}));
  const auto a = lat.add_type("A"), b = lat.add_type("B");
  const auto la = lat.add_compartment(lat.new_cell(), a), lb = lat.add_compartment(lat.new_cell(), b);
  lat.set_label(lat.index({0, 0}), la);  // bottom left
  lat.set_label(lat.index({5, 3}), lb);  // top right
  const auto img = io::render(lat, {io::view_kind::frame, -1, io::colour_mode::type, 1, false, false});
  REQUIRE(img.width == 6);
  REQUIRE(img.height == 4);
  CHECK(img.at(0, 3) == io::type_colour(a, false));  // y = 0 is the bottom row
  CHECK(img.at(5, 0) == io::type_colour(b, false));
  CHECK(img.at(2, 2) == io::rgb{255, 255, 255});  // medium
  CHECK(io::type_colour(a, false) != io::type_colour(b, false));
  // Scaled with borders: the pixel column at the left edge of the B site is black.
  const auto big = io::render(lat, {io::view_kind::frame, -1, io::colour_mode::type, 4, true, false});
  CHECK(big.width == 24);
  CHECK(big.at(20, 1) == io::rgb{0, 0, 0});
  CHECK(big.at(22, 2) == io::type_colour(b, false));
  // A legend adds a row per type shown (medium, A, B) below the picture, with the swatch colours.
  const auto legend = io::render(lat, {io::view_kind::frame, -1, io::colour_mode::type, 4, true, true});
  CHECK(legend.height == 16 + 4 + 3 * 18);
  CHECK(legend.at(5, 16 + 4 + 18 + 4) == io::type_colour(a, false));
  CHECK(legend.at(5, 16 + 4 + 2 * 18 + 4) == io::type_colour(b, false));
  bool text = false;  // the names are drawn in black right of the swatches
  for (int x = 20; x < legend.width; ++x) text |= legend.at(x, 16 + 4 + 18 + 2) == io::rgb{0, 0, 0};
  CHECK(text);
  CHECK_THROWS_AS(io::render(lat, {io::view_kind::top}), std::invalid_argument);
}

TEST_CASE("lattice image: by cell, two cells of one type differ", "[io][image]") {
  cp::lattice<2> lat(cp::geometry<2>({5, 1}, {cp::boundary::periodic, cp::boundary::bounded}));
  const auto t = lat.add_type("T");
  const auto l1 = lat.add_compartment(lat.new_cell(), t), l2 = lat.add_compartment(lat.new_cell(), t);
  lat.set_label(lat.index({0, 0}), l1);
  lat.set_label(lat.index({1, 0}), l2);
  const auto by_type = io::render(lat, {io::view_kind::frame, -1, io::colour_mode::type, 1, false, false});
  const auto by_cell = io::render(lat, {io::view_kind::frame, -1, io::colour_mode::cell, 1, false, false});
  CHECK(by_type.at(0, 0) == by_type.at(1, 0));
  CHECK(by_cell.at(0, 0) != by_cell.at(1, 0));
  CHECK(by_cell.at(0, 0) == io::cell_colour(lat.cell_of(l1)));
}

TEST_CASE("lattice image: 3D section and top view", "[io][image]") {
  cp::lattice<3> lat(cp::geometry<3>({3, 3, 5}, {cp::boundary::bounded, cp::boundary::bounded, cp::boundary::bounded}));
  const auto floor = lat.add_type("floor", true), a = lat.add_type("A"), b = lat.add_type("B");
  const auto lf = lat.add_compartment(cp::environment, floor);
  const auto cell = lat.new_cell();
  const auto la = lat.add_compartment(cell, a), lb = lat.add_compartment(cell, b);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) lat.set_label(lat.index({x, y, 0}), lf);
  lat.set_label(lat.index({1, 1, 1}), la);
  lat.set_label(lat.index({1, 1, 3}), lb);  // above the A site: the top view shows B there
  lat.set_label(lat.index({0, 2, 1}), la);
  const auto top = io::render(lat, {io::view_kind::top, -1, io::colour_mode::type, 1, false, false});
  CHECK(top.at(1, 1) == io::type_colour(b, false));
  CHECK(top.at(0, 0) == io::type_colour(a, false));  // (0, 2): row 0
  CHECK(top.at(2, 2) == io::type_colour(floor, true));  // no cell in the column: its lowest site
  const auto section = io::render(lat, {io::view_kind::section, 1, io::colour_mode::type, 1, false, false});
  CHECK(section.at(1, 1) == io::type_colour(a, false));
  CHECK(section.at(2, 2) == io::rgb{255, 255, 255});
  CHECK_THROWS_AS(io::render(lat, {io::view_kind::section, 5}), std::invalid_argument);
}
