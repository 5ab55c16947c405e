// Pictures of any lattice (io/lattice_image.hpp): every site's pixels carry its type's (or
// cell's) colour, y runs upwards, borders separate labels, the legend lists the types shown;
// 3D sections pick their plane and the top view each column's highest cell site.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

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

TEST_CASE("lattice image: the vertical section, a periodic offset, the model's colours, stacked views", "[io][image]") {
  // 6 x 6 x 4, periodic in x and y: one site of A at (1, 2, 3), one of B at (5, 0, 0).
  cp::lattice<3> lat(cp::geometry<3>({6, 6, 4}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::bounded}));
  const auto a = lat.add_type("A"), b = lat.add_type("B");
  const auto la = lat.add_compartment(lat.new_cell(), a), lb = lat.add_compartment(lat.new_cell(), b);
  lat.set_label(lat.index({1, 2, 3}), la);
  lat.set_label(lat.index({5, 0, 0}), lb);
  const std::vector<io::rgb> colours{{255, 255, 255}, {0, 0, 0}, {10, 20, 30}, {40, 50, 60}};
  io::view_options o{io::view_kind::vertical_section, 2, io::colour_mode::type, 1, false, false, {0, 0}, colours};
  const auto front = io::render(lat, o);
  REQUIRE(front.width == 6);
  REQUIRE(front.height == 4);                   // z up: row 0 is z = 3
  CHECK(front.at(1, 0) == colours[2]);          // (1, 2, 3)
  CHECK(front.at(1, 3) == colours[0]);          // (1, 2, 0): medium
  o.level = 0;
  CHECK(io::render(lat, o).at(5, 3) == colours[3]);  // (5, 0, 0)
  // Offset (2, 1): picture column x shows lattice column x + 2, wrapped; the vertical section's
  // default plane is the picture's middle row, y = 6/2 + 1 = 4.
  o.offset = {2, 1};
  o.level = -1;
  lat.set_label(lat.index({0, 4, 1}), lb);
  CHECK(io::render(lat, o).at(4, 2) == colours[3]);  // x = 4 + 2 = 6 → 0, z = 1 → row 2
  o.kind = io::view_kind::top;
  const auto top = io::render(lat, o);
  CHECK(top.at(5, 6 - 1 - 1) == colours[2]);  // lattice (1, 2) at picture (5, 1): row 6 − 1 − 1
  CHECK(top.at(3, 0) == colours[3]);          // lattice (5, 0) at picture (3, 5): row 0
  // centred_offset puts a point in the middle; a non-finite centre gives no offset.
  CHECK(io::centred_offset(lat.geo(), std::array<double, 3>{1.2, 5.0, 2.0}) == std::array<int, 2>{-2, 2});
  CHECK(io::centred_offset(lat.geo(), std::array<double, 3>{std::nan(""), 5.0, 2.0}) == std::array<int, 2>{0, 2});
  // Misuse: too few colours, an offset along a bounded axis.
  o.type_colours.pop_back();
  CHECK_THROWS_AS(io::render(lat, o), std::invalid_argument);
  cp::lattice<2> bounded(cp::geometry<2>({5, 5}, {cp::boundary::bounded, cp::boundary::bounded}));
  CHECK_THROWS_AS(io::render(bounded, {io::view_kind::frame, -1, io::colour_mode::type, 1, false, false, {1, 0}}),
                  std::invalid_argument);
  // Two views stacked: widths 6 and 4, a gap of 3 rows with a 1-row black line at its middle.
  io::rgb_image small{4, 2, std::vector<std::uint8_t>(4 * 2 * 3, 7)};
  const auto both = io::stack_vertically({top, small}, 3, 1);
  REQUIRE(both.width == 6);
  REQUIRE(both.height == 6 + 3 + 2);
  CHECK(both.at(5, 4) == colours[2]);
  CHECK(both.at(0, 6) == io::rgb{255, 255, 255});
  CHECK(both.at(5, 7) == io::rgb{0, 0, 0});
  CHECK(both.at(0, 8) == io::rgb{255, 255, 255});
  CHECK(both.at(3, 10) == io::rgb{7, 7, 7});
  CHECK(both.at(4, 10) == io::rgb{255, 255, 255});  // beyond the narrower image
  CHECK_THROWS_AS(io::stack_vertically({top}, 1, 2), std::invalid_argument);
}
