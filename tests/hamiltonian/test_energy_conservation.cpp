// For every conservative term and for their sum: ΔE predicted before a copy equals
// E(after) − E(before) computed by brute force, over >= 10^4 random copies per lattice, on
// random lattices with several cells and compartments, periodic and bounded axes, every
// stencil order, in 2D and 3D.
#include <array>
#include <cmath>
#include <string>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "support/catch.hpp"
#include "support/invariants.hpp"
#include "support/random_system.hpp"

namespace cp = cellpotts;
using cp::boundary;

namespace {

constexpr int copies_per_lattice = 10000;

template <std::size_t Dim, int Order>
void check_conservation(const cp::coord<Dim>& extent, const std::array<boundary, Dim>& bc, std::uint64_t seed,
                        int extra_cells = 0, bool churn = false) {
  cp::rng g(seed);
  auto sys = cp::testing::make_random_system<Dim>(extent, bc, g, 0.05, extra_cells);
  auto& lat = sys.lat;
  cp::hamiltonian<cp::interface_energy<Dim, Order>, cp::volume_constraint> h(
      cp::testing::random_contact<Dim, Order>(sys, g), cp::testing::random_volume<Dim>(sys, g));
  const auto& contact = h.template term<0>();
  const auto& volume = h.template term<1>();

  double e_contact = contact.total(lat), e_volume = volume.total(lat);
  double worst_contact = 0, worst_volume = 0, worst_sum = 0;
  int done = 0;
  for (; done < copies_per_lattice; ++done) {
    cp::copy_attempt<std::uint16_t> a{};
    // Copies along any stencil order up to 2: the formulas hold for any pair of sites.
    if (!cp::testing::random_attempt(lat, g, 1 + static_cast<int>(cp::uniform_below(g, 2)), a)) break;
    const double d_contact = contact.delta(lat, a), d_volume = volume.delta(lat, a), d_sum = h.delta(lat, a);
    lat.copy(a.source, a.target);
    const double after_contact = contact.total(lat), after_volume = volume.total(lat);
    const double scale = 1.0 + std::fabs(after_contact) + std::fabs(after_volume);
    worst_contact = std::fmax(worst_contact, std::fabs(d_contact - (after_contact - e_contact)) / scale);
    worst_volume = std::fmax(worst_volume, std::fabs(d_volume - (after_volume - e_volume)) / scale);
    worst_sum = std::fmax(worst_sum,
                          std::fabs(d_sum - (after_contact + after_volume - e_contact - e_volume)) / scale);
    // Random copies alone coarsen the lattice towards one label (a voter model); repainting
    // a random site keeps every kind of neighbourhood in play.
    const auto s = lat.geo().real_site(cp::uniform_below(g, lat.site_count()));
    lat.set_label(s, sys.labels[cp::uniform_below(g, sys.labels.size())]);
    // Churn: cells are born (a new label, or a released one reused with another cell and
    // type) and die, as division and death do; the terms' per-label caches must follow.
    if (churn && done % 50 == 49) {
      const auto dying = sys.labels[cp::uniform_below(g, sys.labels.size() - 2)];  // compartments come first
      lat.for_each_site([&](cp::site_index x) { if (lat[x] == dying) lat.set_label(x, lat.medium); });
      lat.release_compartment(dying);
      const auto type = sys.types[2 + cp::uniform_below(g, sys.types.size() - 2)];
      const auto born = lat.add_compartment(lat.new_cell(), type);  // reuses `dying`
      lat.set_label(lat.geo().real_site(cp::uniform_below(g, lat.site_count())), born);
      if (done % 100 == 99) {  // and a label never seen before
        const auto fresh = lat.add_compartment(lat.new_cell(), type);
        lat.set_label(lat.geo().real_site(cp::uniform_below(g, lat.site_count())), fresh);
        sys.labels.insert(sys.labels.end() - 2, fresh);
      }
    }
    e_contact = contact.total(lat);
    e_volume = volume.total(lat);
  }
  REQUIRE(done == copies_per_lattice);
  CHECK(worst_contact < 1e-12);
  CHECK(worst_volume < 1e-12);
  CHECK(worst_sum < 1e-12);
  CHECK(h.total(lat) == Approx(e_contact + e_volume).epsilon(1e-12));
  cp::testing::require_invariants(lat);
}

template <std::size_t Dim>
void check_all_orders(const cp::coord<Dim>& extent, const std::array<boundary, Dim>& bc, std::uint64_t seed) {
  SECTION("order 1") { check_conservation<Dim, 1>(extent, bc, seed); }
  SECTION("order 2") { check_conservation<Dim, 2>(extent, bc, seed + 1); }
  SECTION("order 3") { check_conservation<Dim, 3>(extent, bc, seed + 2); }
  SECTION("order 4") { check_conservation<Dim, 4>(extent, bc, seed + 3); }
}

}  // namespace

TEST_CASE("3D: dE equals the change of the total energy", "[hamiltonian][conservation]") {
  SECTION("periodic x, y; bounded z (the paper's lattice)") {
    check_all_orders<3>({7, 6, 5}, {boundary::periodic, boundary::periodic, boundary::bounded}, 11);
  }
  SECTION("all periodic") { check_all_orders<3>({5, 6, 5}, {boundary::periodic, boundary::periodic, boundary::periodic}, 21); }
  SECTION("all bounded") { check_all_orders<3>({6, 5, 4}, {boundary::bounded, boundary::bounded, boundary::bounded}, 31); }
}

TEST_CASE("many cells: dE equals the change of the total energy beyond the dense J table", "[hamiltonian][conservation]") {
  constexpr int extra = 240;
  static_assert(extra > static_cast<int>(cp::interface_energy<3, 4>::max_dense_labels));
  check_conservation<3, 4>({9, 8, 6}, {boundary::periodic, boundary::periodic, boundary::bounded}, 71, extra);
  check_conservation<2, 4>({14, 12}, {boundary::periodic, boundary::bounded}, 72, extra);
}

TEST_CASE("cells born and dying: the dense J table follows added, released and reused labels", "[hamiltonian][conservation]") {
  // 3D: 150 labels (the dense table, past the old 128 limit), 100 new ones carry it past 224 to
  // the per-type rows; 2D: 19 labels, the new ones cross the dense table's row stride.
  check_conservation<3, 2>({9, 8, 6}, {boundary::periodic, boundary::periodic, boundary::bounded}, 73, 140, true);
  check_conservation<2, 4>({14, 12}, {boundary::periodic, boundary::bounded}, 74, 10, true);
}

TEST_CASE("2D: dE equals the change of the total energy", "[hamiltonian][conservation]") {
  SECTION("periodic") { check_all_orders<2>({9, 7}, {boundary::periodic, boundary::periodic}, 41); }
  SECTION("mixed") { check_all_orders<2>({8, 9}, {boundary::periodic, boundary::bounded}, 51); }
  SECTION("bounded") { check_all_orders<2>({7, 8}, {boundary::bounded, boundary::bounded}, 61); }
}

TEST_CASE("interface energy: with small dyadic J, ΔE summed in four parts is the stencil-order sum, bit for bit",
          "[hamiltonian]") {
  // The oracle sums J(new, n) − J(old, n) over the stencil in its order, as CC3D does. With
  // every J a multiple of 1/4 (the tissues' integers), four partial sums (the many-label
  // ΔE's) give the same double; with random J they would not (the test shows the order then
  // matters), and ΔE must keep the stencil order. Every J table: the dense one (no extra
  // cells) always sums in order; the per-type rows with cells of several compartments; the
  // differences per type pair with one label per cell (where ΔE reads no cluster groups); the
  // rows again for one-label cells of more types than the differences cover.
  using energy = cp::interface_energy<3, 4>;
  const std::array<boundary, 3> bc{boundary::periodic, boundary::periodic, boundary::bounded};
  for (const int variant : {0, 1, 2, 3}) {
    cp::rng g(91 + static_cast<std::uint64_t>(variant));
    auto sys = variant < 2 ? cp::testing::make_random_system<3>({9, 8, 6}, bc, g, 0.05, variant == 0 ? 0 : 240)
                           : cp::testing::random_system<3>{cp::lattice<3>(cp::geometry<3>({9, 8, 6}, bc)), {}, {}};
    if (variant >= 2) {  // 260 one-label cells of two types (variant 3: 20), a frozen wall, medium
      auto& lat = sys.lat;
      sys.types = {cp::medium_type, lat.add_type("wall", true)};
      for (int k = 0; k < (variant == 2 ? 2 : 20); ++k) sys.types.push_back(lat.add_type("T" + std::to_string(k)));
      for (std::size_t k = 0; k < 260; ++k) sys.labels.push_back(lat.add_compartment(lat.new_cell(), sys.types[2 + k % (sys.types.size() - 2)]));
      sys.labels.push_back(cp::lattice<3>::medium);
      sys.labels.push_back(lat.add_compartment(cp::environment, sys.types[1]));
      lat.for_each_site([&](cp::site_index s) { lat.set_label(s, sys.labels[cp::uniform_below(g, sys.labels.size())]); });
    }
    REQUIRE((variant == 0) == (sys.lat.label_count() <= energy::max_dense_labels));
    REQUIRE((variant == 3) == (sys.lat.type_count() > energy::max_difference_types));
    energy dyadic(sys.lat.geo(), sys.lat.type_count()), random(sys.lat.geo(), sys.lat.type_count());
    for (cp::type_id x : sys.types)
      for (cp::type_id y : sys.types) {
        if (cp::index_of(y) < cp::index_of(x)) continue;
        dyadic.set_external(x, y, static_cast<double>(cp::uniform_below(g, 400)) / 4.0 - 30.0);
        dyadic.set_internal(x, y, static_cast<double>(cp::uniform_below(g, 400)) / 4.0 - 30.0);
        random.set_external(x, y, -10.0 + 60.0 * cp::uniform01(g));
        random.set_internal(x, y, -10.0 + 60.0 * cp::uniform01(g));
      }
    REQUIRE(dyadic.sums_in_any_order());
    REQUIRE_FALSE(random.sums_in_any_order());
    const auto offsets = sys.lat.geo().linear_offsets(energy::offsets);
    const auto in_order = [&](const auto& e, const cp::copy_attempt<std::uint16_t>& a, int parts) {
      std::array<double, 4> part{};
      for (std::size_t i = 0; i < offsets.size(); ++i) {
        const auto n = sys.lat.data()[static_cast<std::int64_t>(a.target) + offsets[i]];
        part[i % static_cast<std::size_t>(parts)] += e.pair(sys.lat, a.new_label, n) - e.pair(sys.lat, a.old_label, n);
      }
      return parts == 1 ? part[0] : (part[0] + part[1]) + (part[2] + part[3]);
    };
    int differ_dyadic = 0, differ_random = 0, reordered_random = 0, reordered_dyadic = 0;
    for (int k = 0; k < 5000; ++k) {
      cp::copy_attempt<std::uint16_t> a{};
      REQUIRE(cp::testing::random_attempt(sys.lat, g, 2, a));
      differ_dyadic += dyadic.delta(sys.lat, a) != in_order(dyadic, a, 1);
      differ_random += random.delta(sys.lat, a) != in_order(random, a, 1);
      reordered_dyadic += in_order(dyadic, a, 4) != in_order(dyadic, a, 1);
      reordered_random += in_order(random, a, 4) != in_order(random, a, 1);
    }
    INFO("lattice " << variant << ": random J summed in four parts differ in " << reordered_random << " of 5000");
    CHECK(differ_dyadic == 0);
    CHECK(differ_random == 0);
    CHECK(reordered_dyadic == 0);
    CHECK(reordered_random > 500);
  }
  // What counts as small and dyadic.
  cp::lattice<2> lat(cp::geometry<2>({6, 6}, {boundary::periodic, boundary::periodic}));
  const auto t = lat.add_type("cell");
  cp::interface_energy<2, 2> e(lat.geo(), lat.type_count());
  CHECK(e.sums_in_any_order());  // every J 0
  e.set_external(cp::medium_type, t, 40.0 / 3.0);
  CHECK_FALSE(e.sums_in_any_order());
  e.set_external(cp::medium_type, t, -0.0);
  CHECK(e.sums_in_any_order());
  e.set_internal(t, t, 0x1p-17);
  CHECK_FALSE(e.sums_in_any_order());
  e.set_internal(t, t, 65536.0);
  CHECK(e.sums_in_any_order());
  e.set_internal(t, t, 65536.5);
  CHECK_FALSE(e.sums_in_any_order());
}

TEST_CASE("interface energy: one site in medium has the analytic energy", "[hamiltonian]") {
  // A single cell site in a periodic medium: E = (stencil size) * J(cell, medium) at every order.
  cp::lattice<3> lat(cp::geometry<3>({7, 7, 7}, {boundary::periodic, boundary::periodic, boundary::periodic}));
  const auto t = lat.add_type("cell");
  const auto l = lat.add_compartment(lat.new_cell(), t);
  lat.set_label(lat.index({3, 3, 3}), l);
  cp::interface_energy<3, 4> e32(lat.geo(), lat.type_count());
  cp::interface_energy<3, 1> e6(lat.geo(), lat.type_count());
  e32.set_external(cp::medium_type, t, 2.5);
  e6.set_external(cp::medium_type, t, 2.5);
  CHECK(e32.total(lat) == Approx(32 * 2.5));
  CHECK(e6.total(lat) == Approx(6 * 2.5));
  CHECK(e32.contact_bonds(lat, l, cp::lattice<3>::medium) == 32);
}

TEST_CASE("interface energy: neighbours beyond a bounded axis contribute nothing", "[hamiltonian]") {
  // A site at z = 0 of a bounded axis keeps the 22 offsets with dz >= 0 of its 32
  // (the 10 with dz < 0: 1 of length² 1, 4 of 2, 4 of 3, 1 of 4).
  cp::lattice<3> lat(cp::geometry<3>({7, 7, 7}, {boundary::periodic, boundary::periodic, boundary::bounded}));
  const auto t = lat.add_type("cell");
  const auto l = lat.add_compartment(lat.new_cell(), t);
  lat.set_label(lat.index({3, 3, 0}), l);
  cp::interface_energy<3, 4> e(lat.geo(), lat.type_count());
  e.set_external(cp::medium_type, t, 1.0);
  int inside = 0;
  for (const auto& o : cp::stencil<3, 4>) inside += o[2] >= 0;
  CHECK(inside == 22);
  CHECK(e.total(lat) == Approx(inside));
}

TEST_CASE("volume constraint: the CC3D increments", "[hamiltonian]") {
  cp::lattice<2> lat(cp::geometry<2>({6, 6}, {boundary::periodic, boundary::periodic}));
  const auto t = lat.add_type("cell");
  const auto l = lat.add_compartment(lat.new_cell(), t);
  for (int x = 0; x < 3; ++x) lat.set_label(lat.index({x, 0}), l);
  cp::volume_constraint v;
  v.set(l, 10.0, 2.5);
  // Gaining: λ(1 + 2(V − Vt)) = 10 (1 + 1) = 20; losing: λ(1 − 2(V − Vt)) = 10 (1 − 1) = 0.
  const cp::copy_attempt<std::uint16_t> gain{lat.index({2, 0}), lat.index({3, 0}), l, cp::lattice<2>::medium};
  const cp::copy_attempt<std::uint16_t> lose{lat.index({3, 0}), lat.index({2, 0}), cp::lattice<2>::medium, l};
  CHECK(v.delta(lat, gain) == Approx(20.0));
  CHECK(v.delta(lat, lose) == Approx(0.0).margin(1e-12));
  CHECK(v.total(lat) == Approx(10.0 * 0.25));
}
