// VTK image data of any lattice: the crawling cell's snapshots are a special case (tested
// byte for byte by the CLI runs), 2D and 3D lattices round-trip through read_vti_labels, the
// .pvd collection lists its frames, and bad files are errors naming the file.
#include "cellpotts/io/vti.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "cellpotts/model/initializers.hpp"
#include "support/catch.hpp"
#include "support/same_lattice.hpp"

namespace cp = cellpotts;
using Catch::Matchers::Contains;

TEST_CASE("vti: 2D and 3D lattices round-trip as label images", "[io][vti]") {
  cp::rng g(3);
  auto s2 = cp::model::make_cell_sorting<2>({}, g);
  const std::string file2 = cp::io::vti_of(s2.lat, {{"x", [&](cp::site_index s) { return double(s2.lat.coordinate(s)[0]); }}}, 7,
                                           "test", {true, true, true});
  CHECK_THAT(file2, Contains("WholeExtent=\"0 99 0 99 0 0\""));
  CHECK_THAT(file2, Contains("Name=\"cell\""));
  CHECK_THAT(file2, Contains("Name=\"x\""));
  cp::lattice<2> back2(s2.lat.geo());
  back2.add_type("Condensing"), back2.add_type("NonCondensing");
  const auto made = cp::io::read_vti_labels(file2, "blob.vti", back2);
  CHECK(made.size() == 193);
  cp::testing::require_same_configuration(s2.lat, back2);

  cp::lattice<3> lat(cp::geometry<3>({16, 12, 8}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::bounded}));
  const auto a = lat.add_type("A"), b = lat.add_type("B");
  cp::model::random_cells(lat, 12, 3, {a, b}, g);
  cp::lattice<3> back3(lat.geo());
  back3.add_type("A"), back3.add_type("B");
  cp::io::read_vti_labels(cp::io::vti_of(lat, {}, 0, "3d"), "cells.vti", back3);
  cp::testing::require_same_configuration(lat, back3);
}

TEST_CASE("vti: a .pvd time series, and bad files", "[io][vti]") {
  const auto pvd = cp::io::pvd_of({{0, "snapshots/mcs_0.vti"}, {100, "snapshots/mcs_100.vti"}});
  CHECK_THAT(pvd, Contains("<DataSet timestep=\"100\" part=\"0\" file=\"snapshots/mcs_100.vti\"/>"));
  cp::lattice<2> lat(cp::geometry<2>({5, 5}, {cp::boundary::bounded, cp::boundary::bounded}));
  const std::string good = cp::io::vti_of(lat, {}, 0, "");
  cp::lattice<2> other(cp::geometry<2>({6, 5}, {cp::boundary::bounded, cp::boundary::bounded}));
  CHECK_THROWS_WITH(cp::io::read_vti_labels(good, "a.vti", other), Contains("a.vti: extent does not match"));
  CHECK_THROWS_WITH(cp::io::read_vti_labels(std::string("<VTKFile/>"), "b.vti", lat), Contains("b.vti: no raw AppendedData"));
  CHECK_THROWS_WITH(cp::io::read_vti_labels(good.substr(0, good.size() - 40), "c.vti", lat), Contains("c.vti: 'label' array has the wrong size"));
  // Found by fuzz_vti: a cell of the reserved type 1 was an uncaught invalid_argument.
  cp::lattice<2> one(cp::geometry<2>({5, 5}, {cp::boundary::bounded, cp::boundary::bounded}));
  const auto c = one.add_compartment(one.new_cell(), one.add_type("A"));
  one.set_label(one.index({2, 2}), c);
  std::string bad = cp::io::vti_of(one, {}, 0, "");
  const auto type_block = bad.find('_', bad.find("<AppendedData")) + 1 + 8;  // the type array's first byte
  bad[type_block + static_cast<std::size_t>(one.geo().site_count() / 2)] = 1;  // site (2, 2) of 25
  CHECK_THROWS_WITH(cp::io::read_vti_labels(bad, "d.vti", lat), Contains("d.vti: label 2 has the reserved type 1"));
}
