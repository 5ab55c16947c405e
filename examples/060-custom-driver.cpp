// 060 — a driver of one's own: the paper's cell (model::simulation, a stepper) advanced by
// run::run_until with observers attached by the user —
//   * a trajectory of the whole cell with its surface (run::trajectory_recorder),
//   * a user observer: the front–back polarization |Π_L−B| (lamellipodium centre minus body
//     centre) and the speed over the last `every` MCS,
//   * a stop condition: the run ends early if the lamellipodium detaches.
// Output: CSV on stdout (mcs, |Π_L−B|, speed), the trajectory in trajectory.csv.
//
//   060-custom-driver [--mcs N] [--every K] [--seed S] [--radius R]
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <cellpotts/model/crawling_cell/simulation.hpp>
#include <cellpotts/run/driver.hpp>
#include <cellpotts/run/trajectory.hpp>

#include "command_line.hpp"

namespace cp = cellpotts;

int main(int argc, char** argv) {
  long mcs = 2000, every = 100, seed = 1;
  double radius = 10;
  example::command_line cl("060-custom-driver", "the paper's cell under a driver of one's own (run::run_until)");
  cl.option("--mcs", mcs, "Monte Carlo steps").option("--every", every, "a row every K MCS").option("--seed", seed, "random seed")
      .option("--radius", radius, "cell radius R");
  if (!cl.parse(argc, argv)) return cl.exit_code();
  if (mcs < 0 || every < 1) return std::fprintf(stderr, "--mcs >= 0, --every >= 1\n"), 2;

  cp::model::simulation_params p;
  p.cell.radius = radius;
  p.cell.lx = p.cell.ly = static_cast<int>(8 * radius);
  const auto sim = std::make_unique<cp::model::simulation>(p, static_cast<std::uint64_t>(seed));
  const auto& l = sim->cell().labels;

  // The whole cell as one group, with its surface (face bonds to medium and substrate).
  cp::run::trajectory_recorder rec(sim->lattice(), {{"cell", {l.cytoplasm, l.nucleus, l.lamellipodium}}}, true);
  rec.record(0);

  std::array<double, 3> last = sim->record().cell.com;
  auto polarization = [&](const cp::model::simulation& s, std::uint64_t t) {
    const auto r = s.record();
    double pol = 0, step = 0;
    for (std::size_t a = 0; a < 3; ++a) {
      pol += std::pow(r.lamellipodium.com[a] - r.body.com[a], 2);
      step += std::pow(r.cell.com[a] - last[a], 2);
    }
    last = r.cell.com;
    std::printf("%llu,%.4f,%.5f\n", static_cast<unsigned long long>(t), std::sqrt(pol), std::sqrt(step) / static_cast<double>(every));
  };

  std::printf("mcs,polarization_LB,speed\n");
  const auto k = static_cast<std::uint64_t>(every);
  const auto end = cp::run::run_until(*sim, static_cast<std::uint64_t>(mcs),
                                      cp::run::on(cp::run::every{k}, std::ref(rec)),
                                      cp::run::on(cp::run::every{k}, polarization),
                                      cp::run::stop_when([](const auto& s, std::uint64_t) { return s.detached_now(); }));
  std::ofstream("trajectory.csv") << rec.csv();
  std::fprintf(stderr, "%s at MCS %llu\n", end.stopped() ? "stopped by a detachment" : "completed",
               static_cast<unsigned long long>(end.mcs));
  return 0;
}
