// Division and death: the plane through the centre of mass (random, along the major axis,
// along the minor axis), across a periodic border, compartmental cells, label recycling over
// long turnover, and every incremental quantity of the lattice against a recount.
#include <algorithm>
#include <array>
#include <cmath>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/life_cycle.hpp"
#include "cellpotts/testing/conformance.hpp"
#include "support/catch.hpp"
#include "support/invariants.hpp"

namespace cp = cellpotts;
namespace m = cellpotts::model;

namespace {

cp::lattice<2> rectangle(int x0, int w, int h, cp::cell_id& cell, std::uint16_t& label) {
  cp::lattice<2> lat(cp::geometry<2>({20, 20}, {cp::boundary::periodic, cp::boundary::periodic}));
  const auto t = lat.add_type("A");
  cell = lat.new_cell();
  label = lat.add_compartment(cell, t);
  for (int x = x0; x < x0 + w; ++x)
    for (int y = 5; y < 5 + h; ++y) lat.set_label(lat.index({(x + 20) % 20, y}), label);
  return lat;
}

/// Nine square cells of `side` sites on a periodic `extent`² lattice (a 3 × 3 grid of step `step`
/// from `corner`, wrapping), J 10 to the medium and 6 between cells, the volume term at the
/// squares' size, and the default sweep at T = 8: the set-up of the long life-cycle runs.
struct nine_cells {
  nine_cells(int extent, int side, int step, int corner, bool members)
      : lat(painted(extent, side, step, corner, members, cells)), target(side * side) {
    auto& contact = h.term<cp::interface_energy<2, 2>>();
    contact.set_external(cp::medium_type, type, 10);
    contact.set_external(type, type, 6);
    for (std::size_t l = 2; l < lat.label_count(); ++l) h.term<cp::volume_constraint>().set(l, 2, target);
  }
  /// A daughter's compartments get the volume term too.
  void adopt(const m::division<std::uint16_t>& d) {
    for (const auto& [mom, kid] : d.compartments) h.term<cp::volume_constraint>().set(kid, 2, target);
  }
  static cp::lattice<2> painted(int extent, int side, int step, int corner, bool members, std::vector<cp::cell_id>& cells) {
    cp::lattice<2> lat(cp::geometry<2>({extent, extent}, {cp::boundary::periodic, cp::boundary::periodic}));
    const auto t = lat.add_type("A");
    if (members) lat.track_members();
    for (int k = 0; k < 9; ++k) {
      const auto cell = lat.new_cell();
      const auto l = lat.add_compartment(cell, t);
      for (int x = 0; x < side; ++x)
        for (int y = 0; y < side; ++y)
          lat.set_label(lat.index({(corner + step * (k % 3) + x) % extent, (corner + step * (k / 3) + y) % extent}), l);
      cells.push_back(cell);
    }
    return lat;
  }
  std::vector<cp::cell_id> cells;  // before lat: painted() fills it
  cp::lattice<2> lat;
  static constexpr cp::type_id type{2};  // the one type, "A"
  double target;
  cp::hamiltonian<cp::interface_energy<2, 2>, cp::volume_constraint> h{cp::interface_energy<2, 2>(lat.geo(), lat.type_count()),
                                                                       cp::volume_constraint{}};
  cp::metropolis<cp::lattice<2>, decltype(h)> mc{lat, h, 8.0, 2};
};

}  // namespace

TEST_CASE("division: along and across the major axis of a rectangle", "[model][life-cycle]") {
  cp::rng g(1);
  cp::cell_id cell;
  std::uint16_t label;
  auto lat = rectangle(4, 10, 4, cell, label);  // 10 × 4: the major axis is x
  const auto across = m::division_normal(lat, cell, m::division_axis::minor, g);  // cuts the long axis: normal ±x
  CHECK(std::fabs(std::fabs(across[0]) - 1) < 1e-12);
  const auto along = m::division_normal(lat, cell, m::division_axis::major, g);  // lengthwise: normal ±y
  CHECK(std::fabs(std::fabs(along[1]) - 1) < 1e-12);
  const auto d = m::divide_cell(lat, cell, m::division_axis::minor, g);
  REQUIRE(d);
  const auto child = d->compartments.front().second;
  CHECK(lat.volume(label) == 20);
  CHECK(lat.volume(child) == 20);
  CHECK(lat.type_of(child) == lat.type_of(label));
  CHECK(lat.cell_of(child) == d->daughter);
  // The halves are the left and right 5 × 4 blocks.
  const auto left = lat.at({4, 5}), right = lat.at({13, 5});
  CHECK(left != right);
  for (int x = 4; x < 9; ++x) CHECK(lat.at({x, 6}) == left);
  for (int x = 9; x < 14; ++x) CHECK(lat.at({x, 6}) == right);
  cp::testing::require_invariants(lat);
}

TEST_CASE("division: a cell across the periodic border is cut by its unwrapped centre", "[model][life-cycle]") {
  cp::rng g(2);
  cp::cell_id cell;
  std::uint16_t label;
  auto lat = rectangle(15, 10, 4, cell, label);  // x = 15..19 and 0..4: wraps
  const auto d = m::divide_cell(lat, cell, std::array<double, 2>{1.0, 0.0});
  REQUIRE(d);
  CHECK(lat.volume(label) == 20);
  CHECK(lat.volume(d->compartments.front().second) == 20);
  CHECK(lat.at({16, 6}) != lat.at({2, 6}));  // the two halves, on either side of the border
  CHECK(lat.at({16, 6}) == lat.at({19, 6}));
  CHECK(lat.at({0, 6}) == lat.at({4, 6}));
  cp::testing::require_invariants(lat);
}

TEST_CASE("division: a compartmental cell is cut compartment by compartment into a new cell", "[model][life-cycle]") {
  cp::rng g(3);
  cp::lattice<3> lat(cp::geometry<3>({12, 12, 8}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::bounded}));
  const auto cyt = lat.add_type("C"), nuc = lat.add_type("N");
  const auto cell = lat.new_cell();
  const auto c = lat.add_compartment(cell, cyt), n = lat.add_compartment(cell, nuc);
  lat.track_members();
  for (int x = 2; x < 10; ++x)
    for (int y = 3; y < 9; ++y)
      for (int z = 0; z < 4; ++z) lat.set_label(lat.index({x, y, z}), (x >= 5 && x < 7 && y >= 5 && y < 7 && z >= 1 && z < 3) ? n : c);
  const auto before_c = lat.volume(c), before_n = lat.volume(n);
  const auto d = m::divide_cell(lat, cell, m::division_axis::minor, g);  // across x
  REQUIRE(d);
  REQUIRE(d->compartments.size() == 2);
  for (const auto& [mom, kid] : d->compartments) {
    CHECK(lat.type_of(kid) == lat.type_of(mom));
    CHECK(lat.cell_of(kid) == d->daughter);
    CHECK(lat.volume(mom) + lat.volume(kid) == (mom == c ? before_c : before_n));
    CHECK(lat.volume(kid) > 0);
    CHECK(static_cast<std::size_t>(lat.volume(kid)) == lat.members(kid).size());
  }
  cp::testing::require_invariants(lat);
}

TEST_CASE("life cycle: divisions and deaths over a long run recycle labels; everything recounts", "[model][life-cycle]") {
  cp::rng g(4);
  nine_cells sys(40, 6, 12, 4, true);
  auto& lat = sys.lat;
  auto& cells = sys.cells;
  auto& mc = sys.mc;
  std::size_t divisions = 0, deaths = 0, largest_label_count = 0;
  for (int round = 0; round < 300; ++round) {
    for (int s = 0; s < 3; ++s) mc.sweep(g);
    // Kill one cell at random when there are many, divide one at random otherwise.
    const auto i = cp::uniform_below(g, cells.size());
    if (cells.size() > 12) {
      m::remove_cell(lat, cells[i]);
      cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(i));
      ++deaths;
    } else if (auto d = m::divide_cell(lat, cells[i], m::division_axis::random, g)) {
      sys.adopt(*d);
      cells.push_back(d->daughter);
      ++divisions;
    }
    largest_label_count = std::max(largest_label_count, lat.label_count());
  }
  CHECK(divisions > 50);
  CHECK(deaths > 50);
  CHECK(largest_label_count <= 2 + 14);  // labels are reused: never more than the live cells need
  cp::testing::require_invariants(lat);
  for (std::size_t l = 2; l < lat.label_count(); ++l) {
    const auto label = static_cast<std::uint16_t>(l);
    CHECK(static_cast<std::size_t>(lat.volume(label)) == lat.members(label).size());
  }
  // The interface term's caches follow reused labels: ΔE equals the recount.
  const auto check = cp::testing::check_energy_differences(sys.h.term<cp::interface_energy<2, 2>>(), lat, g, 2000, 1);
  CHECK(check.copies == 2000);
  CHECK(check.worst < 1e-12);
}

TEST_CASE("life cycle: terms with incremental state follow divisions, deaths and paints through the lattice's listener",
          "[model][life-cycle]") {
  for (bool notify : {true, false}) {
    INFO((notify ? "with" : "without") << " the listener the sweep attaches");
    cp::rng g(8);
    cp::lattice<2> lat(cp::geometry<2>({30, 30}, {cp::boundary::periodic, cp::boundary::periodic}));
    const auto t = lat.add_type("A");
    std::vector<cp::cell_id> cells;
    for (int k = 0; k < 4; ++k) {
      const auto cell = lat.new_cell();
      const auto l = lat.add_compartment(cell, t);
      for (int x = 0; x < 6; ++x)
        for (int y = 0; y < 6; ++y) lat.set_label(lat.index({3 + 14 * (k % 2) + x, 3 + 14 * (k / 2) + y}), l);
      cells.push_back(cell);
    }
    cp::interface_energy<2, 2> contact(lat.geo(), lat.type_count());
    contact.set_external(cp::medium_type, t, 10);
    cp::surface_constraint<2, 1> surface(lat);
    for (std::size_t l = 2; l < 40; ++l) surface.set(l, 1, 20);  // every label a division may use
    surface.recount(lat);
    cp::hamiltonian<cp::interface_energy<2, 2>, cp::surface_constraint<2, 1>> h(contact, surface);
    cp::metropolis<cp::lattice<2>, decltype(h)> mc(lat, h, 8.0, 2);
    REQUIRE(lat.change_listener_count() == 1);  // the sweep attached its Hamiltonian, once
    cp::metropolis<cp::lattice<2>, decltype(h)> again(lat, h, 8.0, 2);
    REQUIRE(lat.change_listener_count() == 1);  // a second sweep of the same Hamiltonian: still once
    if (!notify) lat.set_change_listener(&h, nullptr);
    for (int round = 0; round < 40; ++round) {
      mc.sweep(g);
      const auto i = cp::uniform_below(g, cells.size());
      if (cells.size() > 6) {
        m::remove_cell(lat, cells[i]);
        cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(i));
      } else if (auto d = m::divide_cell(lat, cells[i], m::division_axis::random, g)) {
        cells.push_back(d->daughter);
      }
      lat.set_label(lat.index({0, 0}), round % 2 ? m::labels_of(lat, cells.front()).front() : cp::lattice<2>::medium);
    }
    auto fresh = h.term<cp::surface_constraint<2, 1>>();
    fresh.recount(lat);
    std::size_t stale = 0;
    for (std::size_t l = 2; l < 40; ++l) stale += h.term<cp::surface_constraint<2, 1>>().surface(l) != fresh.surface(l);
    if (notify) CHECK(stale == 0);
    else CHECK(stale > 0);  // the stale path the listener closes
  }
}

TEST_CASE("life cycle: divisions and deaths are the same with and without member lists (sites in storage order)", "[model][life-cycle]") {
  // Two copies of one run, one keeping member lists (whose order is the copies' history, not
  // the storage order): every division plane (major, minor, random), daughter and death alike.
  auto run = [](bool members) {
    cp::rng g(9);
    nine_cells sys(48, 7, 16, 45, members);
    auto& lat = sys.lat;
    auto& cells = sys.cells;
    std::vector<std::uint16_t> trace;
    for (int round = 0; round < 150; ++round) {
      for (int s = 0; s < 2; ++s) sys.mc.sweep(g);
      const auto i = cp::uniform_below(g, cells.size());
      if (cells.size() > 12) {
        m::remove_cell(lat, cells[i]);
        cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        const auto axis = std::array{m::division_axis::major, m::division_axis::minor, m::division_axis::random}[round % 3];
        if (auto d = m::divide_cell(lat, cells[i], axis, g)) {
          sys.adopt(*d);
          cells.push_back(d->daughter);
        }
      }
    }
    lat.for_each_site([&](cp::site_index s) { trace.push_back(lat[s]); });
    return trace;
  };
  const auto with = run(true), without = run(false);
  CHECK(with == without);
  CHECK(std::count(with.begin(), with.end(), 0) < static_cast<std::ptrdiff_t>(with.size()));
}
