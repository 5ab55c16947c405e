// The driver: triggers, observer order, stops (which observer, and that later observers of the
// stopping MCS are not called), the sweeper adaptor on a real sweep, and `cellpotts run`'s MCS
// order on the crawling cell.
#include <csignal>
#include <string>
#include <vector>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "cellpotts/model/crawling_cell/output.hpp"
#include "cellpotts/model/crawling_cell/simulation.hpp"
#include "cellpotts/run/driver.hpp"
#include "cellpotts/run/trajectory.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;
namespace run = cellpotts::run;

namespace {
struct counter {
  std::uint64_t t = 0;
  void step() { ++t; }
  [[nodiscard]] std::uint64_t mcs() const { return t; }
};
struct no_count {
  void step() {}
};
}  // namespace

// What run_until accepts: the counter above, the paper's cell, a sweep; not a type without mcs().
static_assert(run::Stepper<counter>);
static_assert(run::Stepper<cp::model::simulation>);
static_assert(run::Stepper<run::sweeper<cp::metropolis<cp::lattice<2>, cp::hamiltonian<cp::volume_constraint>>, cp::rng>>);
static_assert(!run::Stepper<no_count>);

TEST_CASE("driver: triggers fire when they should", "[run][driver]") {
  CHECK(run::every{5}(10));
  CHECK_FALSE(run::every{5}(11));
  CHECK_FALSE(run::every{0}(10));  // period 0: never
  CHECK(run::at{{3, 7}}(7));
  CHECK_FALSE(run::at{{3, 7}}(5));
  CHECK(run::after{4}(5));
  CHECK_FALSE(run::after{4}(4));
  CHECK(run::always{}(1));
}

TEST_CASE("driver: observers in order, a stop ends the MCS at once", "[run][driver]") {
  counter c;
  std::vector<std::string> log;
  const auto r = run::run_until(
      c, 100, run::on(run::every{2}, [&](const counter&, std::uint64_t t) { log.push_back("even " + std::to_string(t)); }),
      run::on(run::at{{3}}, [&](const counter&, std::uint64_t t) { log.push_back("at " + std::to_string(t)); }),
      run::stop_when([](const counter& s, std::uint64_t) { return s.mcs() == 4; }),
      run::on(run::always{}, [&](const counter&, std::uint64_t t) { log.push_back("last " + std::to_string(t)); }));
  CHECK(r.mcs == 4);
  CHECK(r.stopped());
  CHECK(r.stopped_by == 2);
  CHECK(log == std::vector<std::string>{"last 1", "even 2", "last 2", "at 3", "last 3", "even 4"});  // no "last 4"

  counter d;
  const auto full = run::run_until(d, 25);  // no observer: just the steps
  CHECK(full.mcs == 25);
  CHECK_FALSE(full.stopped());
  const auto again = run::run_until(d, 10);  // already past: nothing happens
  CHECK(again.mcs == 25);
}

TEST_CASE("driver: stop_on_flag runs its action once and stops the MCS the flag is seen in", "[run][driver]") {
  counter c;
  volatile std::sig_atomic_t flag = 0;
  int saved = 0;
  std::uint64_t saved_at = 0;
  const auto r = run::run_until(c, 100, run::on(run::at{{7}}, [&](const counter&, std::uint64_t) { flag = 1; }),
                                run::stop_on_flag(flag, [&] { ++saved, saved_at = c.mcs(); }),
                                run::on(run::always{}, [&](const counter& s, std::uint64_t) { CHECK(s.mcs() < 7); }));
  CHECK(r.mcs == 7);
  CHECK(r.stopped_by == 1);
  CHECK(saved == 1);
  CHECK(saved_at == 7);
  counter d;  // never set: never stops, never acts
  flag = 0;
  const auto r2 = run::run_until(d, 20, run::stop_on_flag(flag, [&] { ++saved; }));
  CHECK(r2.mcs == 20);
  CHECK(saved == 1);
}

TEST_CASE("driver: a sweep through the driver equals a hand loop, draw for draw", "[run][driver]") {
  auto make = [] {
    cp::rng g(5);
    cp::model::cell_sorting_params p;
    p.extent = 40, p.radius = 15;
    return cp::model::make_cell_sorting<2>(p, g);
  };
  auto a = make(), b = make();
  cp::hamiltonian<decltype(a.contact), cp::volume_constraint> ha(a.contact, a.volume), hb(b.contact, b.volume);
  cp::metropolis<decltype(a.lat), decltype(ha)> ma(a.lat, ha, 10.0, 2), mb(b.lat, hb, 10.0, 2);
  cp::rng ga(9), gb(9);
  for (int t = 0; t < 50; ++t) ma.sweep(ga);
  run::sweeper s(mb, gb);
  std::uint64_t seen = 0;
  run::run_until(s, 50, run::on(run::every{10}, [&](const auto& st, std::uint64_t) { seen += st.counts().accepted > 0; }));
  CHECK(seen == 5);
  CHECK(s.mcs() == 50);
  bool same = true;
  a.lat.for_each_site([&](cp::site_index i) { same = same && a.lat[i] == b.lat[i]; });
  CHECK(same);
  CHECK(ga() == gb());
}

TEST_CASE("trajectories of named label groups: the crawling cell's rows are a special case", "[run][trajectory]") {
  cp::model::simulation_params p;
  p.cell.radius = 6;
  cp::model::simulation sim(p, 4);
  const auto& l = sim.cell().labels;
  run::trajectory_recorder rec(sim.lattice(), run::label_groups<cp::model::lattice3>{
                                                  {"nucleus", {l.nucleus}}, {"cytoplasm", {l.cytoplasm}},
                                                  {"lamellipodium", {l.lamellipodium}}, {"body", {l.cytoplasm, l.nucleus}},
                                                  {"cell", {l.cytoplasm, l.nucleus, l.lamellipodium}}});
  CHECK(rec.header() == cp::model::trajectory_header());
  std::string expected;
  run::run_until(sim, 60, run::on(run::every{20}, [&](const auto& s, std::uint64_t t) {
    rec.record(t);
    expected += cp::model::trajectory_row(s.record());
  }));
  CHECK(rec.take_rows() == expected);

  // Any lattice: one group per cell of a tissue.
  cp::rng g(2);
  cp::model::cell_sorting_params q;
  q.extent = 30, q.radius = 10;
  auto t = cp::model::make_cell_sorting<2>(q, g);
  const auto groups = run::each_cell(t.lat);
  CHECK(groups.size() == t.cells);
  run::trajectory_recorder cells(t.lat, groups);
  cells.record(0);
  const auto csv = cells.csv();
  CHECK(csv.rfind("mcs,V_cell1,x_cell1,y_cell1,V_cell2", 0) == 0);
  CHECK(csv.find("\n0,25,") != std::string::npos);
}

TEST_CASE("trajectories with surfaces: face bonds to outside the group, members or scan alike", "[run][trajectory]") {
  cp::lattice<2> lat(cp::geometry<2>({12, 12}, {cp::boundary::bounded, cp::boundary::periodic}));
  const auto t = lat.add_type("cell");
  const auto a = lat.add_compartment(lat.new_cell(), t), b = lat.add_compartment(lat.new_cell(), t);
  for (int x = 4; x < 7; ++x)
    for (int y = 4; y < 7; ++y) lat.set_label(lat.index({x, y}), a);  // a 3 × 3 square: 12 bonds
  for (int y = 4; y < 7; ++y) lat.set_label(lat.index({7, y}), b);    // a 1 × 3 bar touching it
  lat.set_label(lat.index({0, 0}), b);                                // and a site at the bounded edge x = 0
  const cp::run::label_groups<cp::lattice<2>> groups = {{"a", {a}}, {"b", {b}}, {"ab", {a, b}}};
  for (const bool members : {false, true}) {
    if (members) lat.track_members();
    cp::run::trajectory_recorder rec(lat, groups, true);
    rec.record(3);
    // a: 12 bonds (3 of them to b); b: the bar 8 (3 to a) + the edge site 3 (x = -1 is outside);
    // a + b: 12 − 3 + 8 − 3 + 3 = 17.
    CHECK(rec.csv() ==
          "mcs,V_a,x_a,y_a,S_a,V_b,x_b,y_b,S_b,V_ab,x_ab,y_ab,S_ab\n"
          "3,9,5.000000,5.000000,12,4,5.250000,3.750000,11,13,5.076923,4.615385,17\n");
  }
}
