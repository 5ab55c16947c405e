// The surface constraint (CompuCell3D's SurfacePlugin convention): analytic surfaces, ΔE =
// E(after) − E(before) over random copies for compartments and whole cells, every order used,
// 2D and 3D, bounded and periodic axes; the kept surfaces equal a recount.
#include <cmath>

#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "support/catch.hpp"
#include "support/invariants.hpp"
#include "support/random_system.hpp"

namespace cp = cellpotts;
using cp::boundary;

namespace {

template <std::size_t Dim, int Order>
void check_surface(const cp::coord<Dim>& extent, const std::array<boundary, Dim>& bc, cp::scope mode, std::uint64_t seed) {
  cp::rng g(seed);
  auto sys = cp::testing::make_random_system<Dim>(extent, bc, g, 0.05, 3);
  auto& lat = sys.lat;
  cp::surface_constraint<Dim, Order> term(lat, mode);
  const std::size_t keys = mode == cp::scope::cell ? 7 : lat.label_count();
  for (std::size_t k = 1; k < keys; ++k) {
    if (mode == cp::scope::compartment && lat.cell_of(static_cast<std::uint16_t>(k)) == cp::environment) continue;
    term.set(k, 0.5 + 3.0 * cp::uniform01(g), 40.0 * cp::uniform01(g));
  }
  term.recount(lat);
  double before = term.total(lat), worst = 0;
  for (int done = 0; done < 4000; ++done) {
    cp::copy_attempt<std::uint16_t> a{};
    REQUIRE(cp::testing::random_attempt(lat, g, 1 + static_cast<int>(cp::uniform_below(g, 2)), a));
    worst = std::fmax(worst, cp::testing::energy_difference_error(term, lat, a, before));
    if (done % 97 == 0) {  // repaint a site (outside the copy dynamics): the term is recounted
      const auto s = lat.geo().real_site(cp::uniform_below(g, lat.site_count()));
      lat.set_label(s, sys.labels[cp::uniform_below(g, sys.labels.size())]);
      term.recount(lat);
      before = term.total(lat);
    }
  }
  CHECK(worst < 1e-12);
  // The kept surfaces are those of a recount.
  auto fresh = term;
  fresh.recount(lat);
  for (std::size_t k = 1; k < keys; ++k) CHECK(term.surface(k) == fresh.surface(k));
}

}  // namespace

TEST_CASE("surface: analytic surfaces of small shapes", "[hamiltonian][surface]") {
  cp::lattice<3> lat(cp::geometry<3>({6, 6, 6}, {boundary::periodic, boundary::periodic, boundary::periodic}));
  const auto t = lat.add_type("A");
  const auto one = lat.add_compartment(lat.new_cell(), t);
  lat.set_label(lat.index({2, 2, 2}), one);
  cp::surface_constraint<3, 1> faces(lat);
  faces.set(one, 1.0, 0.0);
  faces.recount(lat);
  CHECK(faces.surface(one) == 6);
  cp::surface_constraint<3, 3> moore(lat);
  moore.set(one, 1.0, 0.0);
  moore.recount(lat);
  CHECK(moore.surface(one) == 26);
  for (int x = 2; x < 4; ++x)
    for (int y = 2; y < 4; ++y)
      for (int z = 2; z < 4; ++z) lat.set_label(lat.index({x, y, z}), one);
  faces.recount(lat);
  CHECK(faces.surface(one) == 24);  // a 2×2×2 cube: 6 sides of 4 faces
  CHECK(faces.total(lat) == Approx(24.0 * 24.0));

  // 2D, bounded: a site in the corner has 2 faces (nothing is counted beyond the border).
  cp::lattice<2> flat(cp::geometry<2>({5, 5}, {boundary::bounded, boundary::bounded}));
  const auto u = flat.add_compartment(flat.new_cell(), flat.add_type("A"));
  flat.set_label(flat.index({0, 0}), u);
  cp::surface_constraint<2, 1> s(flat);
  s.set(u, 1.0, 0.0);
  s.recount(flat);
  CHECK(s.surface(u) == 2);
  cp::surface_constraint<2, 2> artistoo(flat);  // Moore neighbourhood
  artistoo.set(u, 1.0, 0.0);
  artistoo.recount(flat);
  CHECK(artistoo.surface(u) == 3);
}

TEST_CASE("surface: cell mode counts no face between compartments of one cell", "[hamiltonian][surface]") {
  cp::lattice<2> lat(cp::geometry<2>({8, 8}, {boundary::periodic, boundary::periodic}));
  const auto a = lat.add_type("A"), b = lat.add_type("B");
  const auto cell = lat.new_cell();
  const auto la = lat.add_compartment(cell, a), lb = lat.add_compartment(cell, b);
  lat.set_label(lat.index({3, 3}), la);
  lat.set_label(lat.index({4, 3}), lb);
  cp::surface_constraint<2, 1> whole(lat, cp::scope::cell), parts(lat);
  whole.set(cp::index_of(cell), 1.0, 0.0);
  parts.set(la, 1.0, 0.0);
  parts.set(lb, 1.0, 0.0);
  whole.recount(lat);
  parts.recount(lat);
  CHECK(whole.surface(cp::index_of(cell)) == 6);  // a 2×1 domino
  CHECK(parts.surface(la) == 4);
  CHECK(parts.surface(lb) == 4);
  // A copy between the two compartments changes no cell surface.
  const cp::copy_attempt<std::uint16_t> inside{lat.index({3, 3}), lat.index({4, 3}), la, lb};
  CHECK(whole.delta(lat, inside) == 0.0);
  CHECK(parts.delta(lat, inside) != 0.0);
}

TEST_CASE("surface: dE equals the change of the total energy", "[hamiltonian][surface][conservation]") {
  SECTION("3D faces, compartments, periodic x y") {
    check_surface<3, 1>({7, 6, 5}, {boundary::periodic, boundary::periodic, boundary::bounded}, cp::scope::compartment, 3);
  }
  SECTION("3D order 3 (26 neighbours), cells, bounded") {
    check_surface<3, 3>({6, 5, 5}, {boundary::bounded, boundary::bounded, boundary::bounded}, cp::scope::cell, 4);
  }
  SECTION("2D faces, cells, periodic") {
    check_surface<2, 1>({12, 11}, {boundary::periodic, boundary::periodic}, cp::scope::cell, 5);
  }
  SECTION("2D Moore (Artistoo), compartments, bounded") {
    check_surface<2, 2>({12, 10}, {boundary::bounded, boundary::bounded}, cp::scope::compartment, 6);
  }
}
