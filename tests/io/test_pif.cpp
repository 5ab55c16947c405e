// CompuCell3D's PIF: round trips (write → read → the same lattice, up to label numbers) in 2D
// and 3D, with compartmental cells; hand-written files in CompuCell3D's two forms; bad files
// named with their line.
#include <map>
#include <sstream>

#include "cellpotts/io/pif.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "support/catch.hpp"
#include "support/same_lattice.hpp"

namespace cp = cellpotts;
using Catch::Matchers::Contains;

namespace {

template <std::size_t Dim>
cp::lattice<Dim> empty_like(const cp::lattice<Dim>& l) {
  return cp::lattice<Dim>(l.geo());
}

}  // namespace

TEST_CASE("PIF: the cell-sorting blob round-trips in 2D and 3D", "[io][pif]") {
  cp::rng g(4);
  auto s2 = cp::model::make_cell_sorting<2>({}, g);
  std::stringstream f2;
  cp::io::write_pif(f2, s2.lat);
  auto back2 = empty_like(s2.lat);
  const auto rep = cp::io::read_pif(f2, "blob2d.piff", back2);
  CHECK(rep.cells == 193);
  CHECK(rep.compartments == 193);
  cp::testing::require_same_configuration(s2.lat, back2);

  cp::model::cell_sorting_params p3 = cp::model::cellsort_3d_params();
  p3.extent = 30, p3.radius = 12;
  auto s3 = cp::model::make_cell_sorting<3>(p3, g);
  std::stringstream f3;
  cp::io::write_pif(f3, s3.lat);
  auto back3 = empty_like(s3.lat);
  cp::io::read_pif(f3, "blob3d.piff", back3);
  cp::testing::require_same_configuration(s3.lat, back3);
  // Written again, the file is the same text.
  std::stringstream again;
  cp::io::write_pif(again, back3);
  std::stringstream first;
  cp::io::write_pif(first, s3.lat);
  CHECK(again.str() == first.str());
}

TEST_CASE("PIF: compartmental cells use the cluster form and come back as one cell", "[io][pif]") {
  cp::lattice<3> lat(cp::geometry<3>({8, 8, 4}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::bounded}));
  const auto cyt = lat.add_type("Cytoplasm"), nuc = lat.add_type("Nucleus");
  const auto cell = lat.new_cell();
  const auto c = lat.add_compartment(cell, cyt), n = lat.add_compartment(cell, nuc);
  for (int x = 2; x < 6; ++x)
    for (int y = 2; y < 6; ++y)
      for (int z = 0; z < 3; ++z) lat.set_label(lat.index({x, y, z}), (x == 3 && y == 3 && z == 1) ? n : c);
  std::stringstream f;
  cp::io::write_pif(f, lat);
  CHECK(f.str().rfind("Include Clusters\n", 0) == 0);
  auto back = empty_like(lat);
  const auto rep = cp::io::read_pif(f, "cell.piff", back);
  CHECK(rep.cells == 1);
  CHECK(rep.compartments == 2);
  cp::testing::require_same_configuration(lat, back);
}

TEST_CASE("PIF: hand-written files in CompuCell3D's forms", "[io][pif]") {
  cp::lattice<2> lat(cp::geometry<2>({10, 10}, {cp::boundary::bounded, cp::boundary::bounded}));
  std::istringstream plain("# two cells\n1 Condensing 0 2 0 2 0 0\n2 NonCondensing 3 4 0 1 0 0\n1 Condensing 0 0 3 3 0 0\n\n");
  const auto rep = cp::io::read_pif(plain, "demo.piff", lat);
  CHECK(rep.cells == 2);
  CHECK(rep.lines == 3);
  CHECK(rep.sites == 9 + 4 + 1);
  const auto a = lat.at({1, 1}), b = lat.at({4, 1});
  CHECK(lat.type_name(lat.type_of(a)) == "Condensing");
  CHECK(lat.type_name(lat.type_of(b)) == "NonCondensing");
  CHECK(lat.at({0, 3}) == a);
  CHECK(lat.volume(a) == 10);
  CHECK(lat.at({9, 9}) == cp::lattice<2>::medium);

  cp::lattice<2> walls(cp::geometry<2>({6, 6}, {cp::boundary::bounded, cp::boundary::bounded}));
  std::istringstream frozen("7 Wall 0 5 0 0 0 0\n");
  cp::io::read_pif(frozen, "wall.piff", walls, {{"Wall"}, false});
  CHECK(walls.frozen(walls.at({3, 0})));
}

TEST_CASE("PIF: bad files are errors naming the line", "[io][pif]") {
  auto message = [](const std::string& text, bool overlap = false) {
    cp::lattice<2> lat(cp::geometry<2>({10, 10}, {cp::boundary::bounded, cp::boundary::bounded}));
    std::istringstream in(text);
    try {
      cp::io::read_pif(in, "bad.piff", lat, {{}, overlap});
    } catch (const cp::io::pif_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message("1 A 0 1 0 1 0\n"), Contains("bad.piff:1: 7 fields"));
  CHECK_THAT(message("1 A 0 1 0 1 0 0\n2 B 0 x 0 1 0 0\n"), Contains("bad.piff:2: x 'x' is not an integer"));
  CHECK_THAT(message("1 A 0 10 0 1 0 0\n"), Contains("bad.piff:1: x range 0..10 outside the lattice (0..9)"));
  CHECK_THAT(message("1 A 3 1 0 1 0 0\n"), Contains("bad.piff:1: x range 3..1 is empty"));
  CHECK_THAT(message("1 A 0 0 0 0 1 1\n"), Contains("z range 1..1 outside the lattice (0..0)"));
  CHECK_THAT(message("1 A 0 2 0 2 0 0\n2 B 1 1 1 1 0 0\n"), Contains("bad.piff:2: site (1, 1, 0) already belongs to another cell"));
  CHECK(message("1 A 0 2 0 2 0 0\n2 B 1 1 1 1 0 0\n", true) == "no error");
  CHECK_THAT(message("1 A 0 0 0 0 0 0\n1 B 1 1 1 1 0 0\n"), Contains("bad.piff:2: cell 1 has type 'B' here and 'A'"));
  CHECK_THAT(message("Include Clusters\n1 A 0 0 0 0 0 0\n"), Contains("bad.piff:2: 8 fields, a PIF line with clusters has 9"));
}
