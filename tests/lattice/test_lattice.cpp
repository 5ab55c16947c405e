#include <cmath>
#include <string>
#include <vector>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "support/catch.hpp"
#include "support/drift.hpp"
#include "support/invariants.hpp"
#include "support/random_system.hpp"

namespace cp = cellpotts;
using cp::boundary;

TEST_CASE("geometry: storage indices and coordinates round-trip", "[lattice]") {
  cp::geometry<3> geo({5, 6, 7}, {boundary::periodic, boundary::bounded, boundary::periodic});
  CHECK(geo.site_count() == 5 * 6 * 7);
  CHECK(geo.storage_size() == 9 * 10 * 11);
  for (std::size_t k = 0; k < geo.site_count(); ++k) {
    const auto s = geo.real_site(k);
    REQUIRE(geo.inside(geo.coordinate(s)));
    REQUIRE(geo.index(geo.coordinate(s)) == s);
  }
  CHECK(geo.wrap({-1, -1, 7}) == cp::coord<3>{4, -1, 0});
  // Every storage index, halo included, against plain division (coordinate() multiplies).
  for (cp::site_index s = 0; s < geo.storage_size(); ++s) {
    const auto c = geo.coordinate(s);
    REQUIRE(c[0] == static_cast<int>(s % 9) - 2);
    REQUIRE(c[1] == static_cast<int>(s / 9 % 10) - 2);
    REQUIRE(c[2] == static_cast<int>(s / 90) - 2);
  }
  // real_site (wide multiplies) against the plain definition, extents of 1 and large ones too.
  auto plain = [](const auto& g, std::size_t k) {
    cp::coord<3> c{};
    for (std::size_t a = 0; a < 3; ++a) c[a] = static_cast<int>(k % g.extent(a)), k /= g.extent(a);
    return g.index(c);
  };
  for (const cp::coord<3> e : {cp::coord<3>{1, 7, 1}, cp::coord<3>{13, 1, 3}, cp::coord<3>{1, 1, 9}, cp::coord<3>{997, 1009, 3}}) {
    const cp::geometry<3> g(e, {boundary::bounded, boundary::bounded, boundary::bounded});
    const std::size_t step = g.site_count() > 100000 ? 7919 : 1;
    for (std::size_t k = 0; k < g.site_count(); k += step) REQUIRE(g.real_site(k) == plain(g, k));
    REQUIRE(g.real_site(g.site_count() - 1) == plain(g, g.site_count() - 1));
  }
  CHECK_THROWS_AS(cp::geometry<2>({3, 8}, {boundary::periodic, boundary::bounded}), std::invalid_argument);
  CHECK_THROWS_AS(cp::geometry<2>({0, 8}, {boundary::bounded, boundary::bounded}), std::invalid_argument);
}

TEST_CASE("lattice: painting keeps volumes, sums, halos and the boundary set exact", "[lattice]") {
  cp::rng g(5);
  auto sys = cp::testing::make_random_system<3>({6, 7, 5}, {boundary::periodic, boundary::periodic, boundary::bounded}, g);
  sys.lat.track_boundary(1);
  sys.lat.track_members();
  cp::testing::require_invariants(sys.lat);
  for (int k = 0; k < 5000; ++k) {
    const auto s = sys.lat.geo().real_site(cp::uniform_below(g, sys.lat.site_count()));
    const auto l = sys.labels[cp::uniform_below(g, sys.labels.size())];
    const auto image = sys.lat.image(s);
    if (k % 2) {
      sys.lat.convert(s, l);
      REQUIRE(sys.lat.image(s) == image);
    } else {
      sys.lat.set_label(s, l);
    }
  }
  cp::testing::require_invariants(sys.lat);
  CHECK_THROWS_AS(sys.lat.set_label(sys.lat.index({0, 0, 0}), cp::lattice<3>::outside), std::invalid_argument);
}

TEST_CASE("lattice: long Metropolis runs keep every invariant, every copy order", "[lattice]") {
  for (int order = 1; order <= 4; ++order) {
    INFO("copy order " << order);
    cp::rng g(100 + order);
    auto sys = cp::testing::make_random_system<3>({8, 7, 6}, {boundary::periodic, boundary::periodic, boundary::bounded}, g);
    cp::hamiltonian<cp::interface_energy<3, 2>, cp::volume_constraint> h(cp::testing::random_contact<3, 2>(sys, g),
                                                                         cp::testing::random_volume<3>(sys, g));
    sys.lat.track_members();
    cp::metropolis<cp::lattice<3>, decltype(h), cp::pair_sampler> mc(sys.lat, h, 50.0, order);  // keeps the boundary set
    for (int t = 0; t < 200; ++t) mc.sweep(g);
    cp::testing::require_invariants(sys.lat);
  }
}

TEST_CASE("lattice: a cell driven across the periodic edges many times keeps a continuous centre of mass",
          "[lattice][unwrap]") {
  for (const auto bc : {boundary::periodic, boundary::bounded}) {
    INFO("y axis " << (bc == boundary::periodic ? "periodic" : "bounded"));
    cp::lattice<3> lat(cp::geometry<3>({16, 12, 8}, {boundary::periodic, bc, boundary::bounded}));
    const auto t = lat.add_type("cell");
    const auto cell = lat.new_cell();
    const auto core = lat.add_compartment(cell, t), shell = lat.add_compartment(cell, lat.add_type("shell"));
    for (int z = 1; z < 6; ++z)
      for (int y = 3; y < 9; ++y)
        for (int x = 12; x < 18; ++x)  // straddles the x edge from the start
          lat.set_label(lat.index(lat.geo().wrap({x, y, z})), (x > 13 && x < 16 && y > 4 && y < 7 && z < 4) ? core : shell);
    cp::interface_energy<3, 2> contact(lat.geo(), lat.type_count());
    contact.set_external(cp::medium_type, t, 4.0);
    contact.set_external(cp::medium_type, lat.type_of(shell), 3.0);
    contact.set_internal(t, lat.type_of(shell), 1.0);
    cp::volume_constraint volume;
    volume.set(core, 5.0, static_cast<double>(lat.volume(core)));
    volume.set(shell, 5.0, static_cast<double>(lat.volume(shell)));
    cp::hamiltonian<decltype(contact), cp::volume_constraint, cp::testing::constant_drift> h(
        contact, volume, cp::testing::constant_drift(cell, 6.0));
    cp::metropolis<cp::lattice<3>, decltype(h)> mc(lat, h, 8.0);
    cp::rng g(9);
    const cp::lattice<3>::label_type both[] = {core, shell};
    auto previous = lat.center_of_mass(both);
    const double x0 = previous[0];
    double largest_step = 0;
    for (int step = 0; step < 3000; ++step) {
      mc.sweep(g);
      const auto now = lat.center_of_mass(both);
      largest_step = std::fmax(largest_step, std::fabs(now[0] - previous[0]));
      previous = now;
    }
    cp::testing::require_invariants(lat);
    INFO("travelled " << previous[0] - x0 << " sites along x");
    CHECK(previous[0] - x0 > 4 * 16);  // crossed the x edge at least four times
    CHECK(largest_step < 2.0);         // and never jumped by a period
    // Every site of the cell sits on the image nearest to its compartment's centre of mass.
    for (auto l : both) {
      const auto com = lat.center_of_mass(l);
      double farthest = 0;
      lat.for_each_site([&](cp::site_index s) {
        if (lat[s] != l) return;
        const auto u = lat.unwrapped(s);
        farthest = std::fmax(farthest, std::fabs(static_cast<double>(u[0]) - com[0]));
      });
      CHECK(farthest < 8.0);
    }
  }
}

TEST_CASE("lattice: change listeners, one per owner, called in the order they were added", "[lattice]") {
  cp::lattice<2> lat(cp::geometry<2>({6, 6}, {cp::boundary::bounded, cp::boundary::bounded}));
  const auto a = lat.add_compartment(lat.new_cell(), lat.add_type("A"));
  std::vector<std::string> calls;
  int first = 0, second = 0;
  lat.set_change_listener(&first, [&](cp::site_index, std::uint16_t) { calls.push_back("first"); });
  lat.set_change_listener(&second, [&](cp::site_index, std::uint16_t) { calls.push_back("second"); });
  lat.set_label(lat.index({1, 1}), a);
  CHECK(calls == std::vector<std::string>{"first", "second"});
  // Registering again replaces that owner's listener in its place; an empty one removes it.
  lat.set_change_listener(&first, [&](cp::site_index, std::uint16_t old) { calls.push_back("first again, old " + std::to_string(old)); });
  calls.clear();
  lat.set_label(lat.index({2, 1}), a);
  CHECK(calls == std::vector<std::string>{"first again, old 0", "second"});
  lat.set_change_listener(&second, nullptr);
  calls.clear();
  lat.convert(lat.index({2, 1}), cp::lattice<2>::medium);
  CHECK(calls == std::vector<std::string>{"first again, old 2"});
  CHECK(lat.change_listener_count() == 1);
  // A copy of the lattice starts without listeners (they refer to the original).
  const cp::lattice<2> copy = lat;
  CHECK_FALSE(copy.has_change_listener());
}

namespace {
/// A user's term with incremental state and after_copy alone (no after_change): per-label
/// site counts, kept by every copy.
struct counting_term {
  std::vector<std::int64_t> count;
  template <class Lattice>
  double delta(const Lattice&, const cp::copy_attempt<typename Lattice::label_type>&) const noexcept { return 0.0; }
  template <class Lattice>
  void after_copy(const Lattice&, const cp::copy_attempt<typename Lattice::label_type>& a) {
    --count[a.old_label];
    ++count[a.new_label];
  }
};
}  // namespace

TEST_CASE("a term with after_copy alone is told of changes made outside the copy, as the copy onto that site", "[lattice]") {
  cp::rng g(5);
  auto sys = cp::testing::make_random_system<2>({12, 12}, {cp::boundary::periodic, cp::boundary::bounded}, g);
  auto& lat = sys.lat;
  counting_term t;
  t.count.assign(lat.label_count(), 0);
  lat.for_each_site([&](cp::site_index s) { ++t.count[lat[s]]; });
  cp::hamiltonian<counting_term> h(t);
  cp::metropolis<cp::lattice<2>, decltype(h)> mc(lat, h, 5.0);  // attaches h
  REQUIRE(lat.change_listener_count() == 1);
  for (int k = 0; k < 200; ++k) {
    mc.sweep(g);
    const auto s = lat.geo().real_site(cp::uniform_below(g, lat.site_count()));
    lat.set_label(s, sys.labels[cp::uniform_below(g, sys.labels.size())]);  // outside the copy
  }
  for (std::size_t l = 0; l < lat.label_count(); ++l) CHECK(h.term<counting_term>().count[l] == lat.volume(static_cast<std::uint16_t>(l)));
}

TEST_CASE("lattice: set_type changes a compartment's type, never its frozen-ness, and bumps the label version", "[lattice]") {
  cp::lattice<2> lat(cp::geometry<2>({8, 8}, {cp::boundary::periodic, cp::boundary::periodic}));
  const auto a = lat.add_type("A"), b = lat.add_type("B"), wall = lat.add_type("Wall", true);
  const auto l = lat.add_compartment(lat.new_cell(), a);
  lat.set_label(lat.index({2, 2}), l);
  const auto v = lat.label_version();
  lat.set_type(l, b);
  CHECK(lat.type_of(l) == b);
  CHECK(lat.label_version() > v);
  CHECK_THROWS_AS(lat.set_type(l, wall), std::invalid_argument);            // frozen-ness would change
  CHECK_THROWS_AS(lat.set_type(l, cp::medium_type), std::invalid_argument);  // reserved
  CHECK_THROWS_AS(lat.set_type(cp::lattice<2>::medium, a), std::invalid_argument);
  CHECK_THROWS_AS(lat.set_type(static_cast<cp::lattice<2>::label_type>(99), a), std::invalid_argument);
  CHECK(lat.type_of(l) == b);
}

TEST_CASE("label registry: each cell's labels, kept as lists, equal a scan of the label table", "[lattice][labels]") {
  // The registry's per-cell lists against the plain scan (every label whose cell is c, in label
  // order) through random additions, releases and reuses of labels of multi-compartment cells,
  // and after a restore from a saved table.
  cp::label_registry<std::uint16_t> r;
  const auto a = r.add_type("a"), b = r.add_type("b");
  cp::rng g(5);
  std::vector<cp::cell_id> cells;
  auto scan = [&](const cp::label_registry<std::uint16_t>& reg, cp::cell_id c) {
    std::vector<std::uint16_t> out;
    if (c == cp::environment) return out;
    for (std::size_t l = 2; l < reg.size(); ++l)
      if (reg[static_cast<std::uint16_t>(l)].cell == c) out.push_back(static_cast<std::uint16_t>(l));
    return out;
  };
  std::size_t checked = 0, multi = 0;
  for (int step = 0; step < 3000; ++step) {
    const auto u = cp::uniform_below(g, 10);
    if (u < 4 || cells.empty()) {  // a new cell of 1 to 3 compartments
      const auto c = r.new_cell();
      const auto n = 1 + cp::uniform_below(g, 3);
      for (std::uint64_t k = 0; k < n; ++k) (void)r.add(c, k % 2 ? b : a);
      cells.push_back(c);
    } else if (u < 7) {  // a compartment more for a living cell
      (void)r.add(cells[cp::uniform_below(g, cells.size())], b);
    } else {  // a cell dies: its labels are released (reused later, by other cells)
      const auto i = cp::uniform_below(g, cells.size());
      for (auto l : r.labels_of(cells[i])) r.release(l);
      cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(i));
    }
    for (std::uint32_t c = 0; c <= r.last_cell() + 1; ++c) {
      const auto listed = r.labels_of(cp::cell_id(c));
      REQUIRE(listed == scan(r, cp::cell_id(c)));
      ++checked, multi += listed.size() > 1;
    }
  }
  CHECK(checked > 100000);
  CHECK(multi > 10000);
  CHECK(!r.free_labels().empty());
  std::vector<cp::label_info> table;
  for (std::size_t l = 0; l < r.size(); ++l) table.push_back(r[static_cast<std::uint16_t>(l)]);
  cp::label_registry<std::uint16_t> restored;
  (void)restored.add_type("a"), (void)restored.add_type("b");
  restored.restore(table, r.free_labels(), r.last_cell());
  for (std::uint32_t c = 0; c <= r.last_cell(); ++c) CHECK(restored.labels_of(cp::cell_id(c)) == scan(r, cp::cell_id(c)));
}
