// The packed (SSE2) neighbour counts against the plain loop over the stencil, on every real
// site of random lattices: 2D orders 1–2 and 3D orders 1–3 (the boxed stencils), periodic and
// bounded axes (halo sites hold `outside` or mirror the wrapped site), few labels so that
// every count from 0 to the stencil size occurs.
#include <cstdint>

#include "cellpotts/core/random.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/neighbour_counts.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;

namespace {

template <std::size_t Dim, int Order>
void compare_on(const cp::geometry<Dim>& geo, std::uint64_t seed) {
  cp::lattice<Dim> lat(geo);
  const cp::type_id t = lat.add_type("cell");
  const auto a = lat.add_compartment(lat.new_cell(), t), b = lat.add_compartment(lat.new_cell(), t);
  cp::rng g(seed);
  lat.for_each_site([&](cp::site_index s) {
    const auto r = cp::uniform_below(g, 3);
    if (r) lat.set_label(s, r == 1 ? a : b);
  });
  const cp::neighbour_counter<Dim, Order> count(geo);
  static_assert(cp::neighbour_counter<Dim, Order>::boxed);
  std::size_t sites = 0, mismatches = 0;
  lat.for_each_site([&](cp::site_index s) {
    const auto* site = lat.data() + s;
    for (auto [x, y, z] : {std::array<std::uint16_t, 3>{1, a, b}, {lat[s], a, 0}, {b, 1, a}}) {
      const auto packed = count(site, x, y, z), plain = count.reference(site, x, y, z);
      mismatches += !(packed == plain);
    }
    ++sites;
  });
  CHECK(sites == geo.site_count());
  CHECK(mismatches == 0);
}

}  // namespace

TEST_CASE("packed neighbour counts equal the plain stencil loop", "[lattice][stencil]") {
  using B = cp::boundary;
  compare_on<2, 1>(cp::geometry<2>({17, 9}, {B::periodic, B::bounded}), 1);
  compare_on<2, 2>(cp::geometry<2>({17, 9}, {B::periodic, B::bounded}), 2);
  compare_on<2, 2>(cp::geometry<2>({6, 11}, {B::bounded, B::periodic}), 3);
  compare_on<3, 1>(cp::geometry<3>({7, 6, 5}, {B::periodic, B::periodic, B::bounded}), 4);
  compare_on<3, 2>(cp::geometry<3>({7, 6, 5}, {B::bounded, B::periodic, B::periodic}), 5);
  compare_on<3, 3>(cp::geometry<3>({9, 6, 5}, {B::periodic, B::bounded, B::bounded}), 6);
  compare_on<3, 3>(cp::geometry<3>({5, 5, 5}, {B::periodic, B::periodic, B::periodic}), 7);
}

TEST_CASE("the packed counts see each row lane of the stencil (hand-made neighbourhood)", "[lattice][stencil]") {
  cp::lattice<3> lat(cp::geometry<3>({8, 8, 8}, {cp::boundary::bounded, cp::boundary::bounded, cp::boundary::bounded}));
  const auto l = lat.add_compartment(lat.new_cell(), lat.add_type("cell"));
  const cp::neighbour_counter<3, 3> count(lat.geo());
  const auto centre = lat.index({4, 4, 4});
  int placed = 0;
  for (const auto& o : cp::stencil<3, 3>) {
    lat.set_label(lat.index({4 + o[0], 4 + o[1], 4 + o[2]}), l);
    ++placed;
    const auto n = count(lat.data() + centre, l, std::uint16_t{0}, std::uint16_t{1});
    REQUIRE(n.a == placed);
    REQUIRE(n.b == 26 - placed);
    REQUIRE(n.c == 0);
  }
  // x + 2 lies outside the stencil but inside the 64-bit load: it must not count.
  lat.set_label(lat.index({6, 4, 4}), l);
  CHECK(count(lat.data() + centre, l, std::uint16_t{0}, std::uint16_t{1}).a == 26);
  // A corner site: the bounded edges' halo holds `outside`.
  const auto corner = count(lat.data() + lat.index({0, 0, 0}), std::uint16_t{1}, l, std::uint16_t{0});
  CHECK(corner.a == 26 - 7);
}
