// The complete crawling cell (docs/model.md): volumes, lamellipodium, F-actin profile,
// migration, reproducibility, checkpoint state, the restricted PDE on the real model, and
// the variant switches.
#include <cmath>
#include <vector>

#include "cellpotts/model/crawling_cell/simulation.hpp"
#include "support/catch.hpp"
#include "support/invariants.hpp"

namespace cp = cellpotts;
namespace m = cellpotts::model;

namespace {
m::simulation_params params(double radius, double lambda_f = 200.0) {
  m::simulation_params p;
  p.cell.radius = radius;
  p.lambda_factin = lambda_f;
  return p;
}

struct motion {
  double net_displacement, mean_cos, max_speed;
};

/// Net xy displacement after the first 1000 MCS, the mean cosine between successive
/// 200-MCS displacements, and the largest 200-MCS speed.
motion measure_motion(m::simulation& sim, int mcs) {
  std::vector<std::array<double, 3>> pos;
  for (int t = 1; t <= mcs; ++t) {
    sim.step();
    if (t >= 1000 && t % 200 == 0) pos.push_back(sim.record().cell.com);
  }
  double cos_sum = 0, max_speed = 0;
  int n = 0;
  for (std::size_t i = 1; i + 1 < pos.size(); ++i) {
    const double ax = pos[i][0] - pos[i - 1][0], ay = pos[i][1] - pos[i - 1][1];
    const double bx = pos[i + 1][0] - pos[i][0], by = pos[i + 1][1] - pos[i][1];
    const double na = std::hypot(ax, ay), nb = std::hypot(bx, by);
    max_speed = std::fmax(max_speed, nb / 200.0);
    if (na > 0 && nb > 0) cos_sum += (ax * bx + ay * by) / (na * nb), ++n;
  }
  return {std::hypot(pos.back()[0] - pos.front()[0], pos.back()[1] - pos.front()[1]), cos_sum / n, max_speed};
}
}  // namespace

TEST_CASE("simulation: compartment volumes stay within 1% of their targets (R = 15)", "[model][simulation]") {
  m::simulation sim(params(15), 3);
  const auto& l = sim.cell().labels;
  double err_c = 0, err_n = 0, err_l = 0;
  int n = 0;
  for (int t = 1; t <= 3000; ++t) {
    sim.step();
    if (t <= 1000) continue;
    const auto r = sim.record();
    const auto& v = sim.volume();
    err_c += std::fabs(r.cytoplasm.volume - v.target(l.cytoplasm)) / v.target(l.cytoplasm);
    err_n += std::fabs(r.nucleus.volume - v.target(l.nucleus)) / v.target(l.nucleus);
    err_l += std::fabs(r.lamellipodium.volume - v.target(l.lamellipodium)) / v.target(l.lamellipodium);
    ++n;
  }
  INFO("mean relative errors C " << err_c / n << ", N " << err_n / n << ", L " << err_l / n);
  CHECK(err_c / n < 0.01);
  CHECK(err_n / n < 0.01);
  CHECK(err_l / n < 0.01);
  CHECK(sim.first_detachment() == 0);
  cp::testing::require_invariants(sim.lattice());
}

TEST_CASE("simulation: the lamellipodium takes phi of the total target, which is conserved", "[model][simulation]") {
  m::simulation sim(params(10), 4);
  const auto& l = sim.cell().labels;
  const auto& v = sim.volume();
  const double total = v.target(l.cytoplasm) + v.target(l.nucleus) + v.target(l.lamellipodium);
  for (int t = 0; t < 300 && !sim.creation_finished(); ++t) sim.step();
  REQUIRE(sim.creation_finished());
  const double total_after = v.target(l.cytoplasm) + v.target(l.nucleus) + v.target(l.lamellipodium);
  CHECK(total_after == Approx(total).epsilon(1e-12));
  // Creation stops at the first conversion that brings V_L,t to phi·V_t,total or beyond.
  CHECK(v.target(l.lamellipodium) >= 0.1 * total);
  CHECK(v.target(l.lamellipodium) < 0.1 * total + 1.0);
  CHECK(v.target(l.nucleus) == 628.5);
}

TEST_CASE("simulation: F is about 1 on lamellipodium sites touching the substrate, about 0 elsewhere", "[model][simulation]") {
  m::simulation sim(params(10), 5);
  for (int t = 0; t < 500; ++t) sim.step();
  const auto& lat = sim.lattice();
  const auto& f = sim.factin();
  const auto lam = sim.cell().labels.lamellipodium;
  double source_sum = 0, source_min = 1e9, other_sum = 0;
  std::size_t sources = 0, others = 0;
  lat.for_each_site([&](cp::site_index s) {
    if (lat[s] == lam && lat.coordinate(s)[2] == 1) {
      source_sum += f[s];
      source_min = std::fmin(source_min, f[s]);
      ++sources;
    } else {
      other_sum += f[s];
      ++others;
    }
  });
  REQUIRE(sources > 100);
  CHECK(source_sum / sources > 0.98);
  CHECK(source_min >= 0.9 - 1e-12);  // secreted this very MCS: at least k_s
  CHECK(other_sum / others < 1e-4);
}

TEST_CASE("simulation: the cell migrates persistently, below the CPM speed limit; not with lambda_F = 0",
          "[model][simulation][migration]") {
  m::simulation driven(params(10, 200.0), 1);
  m::simulation passive(params(10, 0.0), 1);
  const motion d = measure_motion(driven, 6000), p = measure_motion(passive, 6000);
  INFO("driven: net " << d.net_displacement << ", mean cos " << d.mean_cos << ", max speed " << d.max_speed);
  INFO("passive: net " << p.net_displacement << ", mean cos " << p.mean_cos);
  CHECK(d.net_displacement > 20.0);
  CHECK(d.mean_cos > 0.5);
  CHECK(d.max_speed < 0.2);
  CHECK(p.mean_cos < 0.3);
  CHECK(p.net_displacement < 0.5 * d.net_displacement);
}

TEST_CASE("simulation: the restricted PDE equals the full-lattice solve to 1e-12 over a long run",
          "[model][simulation][restricted]") {
  m::simulation sim(params(10), 6);
  REQUIRE(sim.params().pde_region == cp::solve_region::restricted);
  cp::scalar_field<3> shadow(sim.lattice().geo());
  cp::diffusion_solver<3> full(sim.lattice().geo(), sim.pde().parameters(), cp::solve_region::full);
  double worst = 0.0;
  std::size_t restricted_sites = 0;
  sim.on_field_solved([&](const m::simulation& s) {
    full.step(s.lattice(), shadow);
    s.lattice().for_each_site([&](cp::site_index i) { worst = std::fmax(worst, std::fabs(shadow[i] - s.factin()[i])); });
    restricted_sites = s.pde().last_updated();
  });
  for (int t = 0; t < 3000; ++t) sim.step();
  INFO("restricted solve updated " << restricted_sites << " of " << sim.lattice().site_count() << " sites");
  CHECK(worst < 1e-12);
  CHECK(restricted_sites < sim.lattice().site_count() / 4);
}

TEST_CASE("simulation: same seed, same run; another seed, another run", "[model][simulation][reproducibility]") {
  auto run = [](std::uint64_t seed) {
    m::simulation sim(params(8), seed);
    std::vector<double> xs;
    for (int t = 0; t < 300; ++t) {
      sim.step();
      const auto r = sim.record();
      xs.push_back(r.cell.com[0]);
      xs.push_back(static_cast<double>(r.lamellipodium.volume));
    }
    return xs;
  };
  CHECK(run(11) == run(11));
  CHECK(run(11) != run(12));
}

TEST_CASE("simulation: saving and restoring the state continues the run exactly", "[model][simulation][checkpoint]") {
  m::simulation a(params(8), 21);
  for (int t = 0; t < 150; ++t) a.step();
  cp::io::checkpoint_archive saved(m::simulation::checkpoint_model);
  a.save(saved);
  m::simulation b(params(8), 999);  // a different seed: everything must come from the state
  b.restore(cp::io::checkpoint_archive::decode(saved.encode(), "in memory"));
  cp::testing::require_invariants(b.lattice());
  for (int t = 0; t < 200; ++t) {
    a.step();
    b.step();
    const auto ra = a.record(), rb = b.record();
    REQUIRE(ra.mcs == rb.mcs);
    REQUIRE(ra.cell.com == rb.cell.com);
    REQUIRE(ra.lamellipodium.volume == rb.lamellipodium.volume);
  }
  CHECK(a.generator() == b.generator());
}

TEST_CASE("simulation: every variant switch acts on its own", "[model][simulation][variant]") {
  SECTION("names") {
    CHECK(m::model_variant::cc3d().name() == "cc3d");
    CHECK(m::model_variant::paper().name() == "paper");
    m::model_variant v;
    v.paper_protrusion = true;
    CHECK(v.name() == "mixed");
  }
  SECTION("#2 F-actin source: every lamellipodium site") {
    auto p = params(8);
    p.variant.paper_factin_source = true;
    m::simulation sim(p, 2);
    for (int t = 0; t < 200; ++t) sim.step();
    const auto lam = sim.cell().labels.lamellipodium;
    CHECK(sim.pde().sources().size() == sim.lattice().members(lam).size());
    bool above_floor = false;
    for (auto s : sim.lattice().members(lam)) above_floor |= sim.lattice().coordinate(s)[2] > 1;
    CHECK(above_floor);
  }
  SECTION("#3 protrusion: extension only") {
    auto p = params(8);
    p.variant.paper_protrusion = true;
    m::simulation sim(p, 2);
    // Extension only: CompuCell3D's regular algorithm (the gaining cell's parameters alone).
    CHECK(sim.energy().term<cp::chemotaxis<cp::scalar_field<3>>>().algorithm() == cp::chemotaxis_algorithm::regular);
    m::simulation cc3d(params(8), 2);
    CHECK(cc3d.energy().term<cp::chemotaxis<cp::scalar_field<3>>>().algorithm() == cp::chemotaxis_algorithm::merks);
  }
  SECTION("#4 creation: the paper rule keeps fixed targets and fills the lamellipodium by volume") {
    auto p = params(8);
    p.variant.paper_creation = true;
    m::simulation sim(p, 2);
    const auto& l = sim.cell().labels;
    const double target = sim.volume().target(l.lamellipodium);
    CHECK(target == std::floor(0.1 * sim.cell().total_target) + 0.5);
    for (int t = 0; t < 400; ++t) sim.step();
    CHECK(sim.volume().target(l.lamellipodium) == target);
    CHECK(static_cast<double>(sim.lattice().volume(l.lamellipodium)) > 0.8 * target);
  }
}
