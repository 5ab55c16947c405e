// A migrating cell in 2D with the Act model (Artistoo's ActivityConstraint), analysed with the
// analysis module: its track's MSD fitted with the modified Fürth equation.
//
// The parameters are those of Artistoo 1.2.0's examples/node/run-ActModel.js: a 200×200 torus,
// T = 10, J(cell, medium) = 10, V = 500 with LAMBDA_V = 5, P = 260 with LAMBDA_P = 2 (Moore
// neighbourhood), LAMBDA_ACT = 300, MAX_ACT = 30, ACT_MEAN geometric, one cell, a burn-in of
// 500 MCS. Artistoo's conventions are set here one by one (cellpotts' defaults differ): Moore
// copy neighbourhood (copy order 2), J and perimeter over Moore neighbours. One difference
// stays: Artistoo's MCS draws its attempts from the border pixels until the running sum of
// 1/|border| reaches 1; ours is Lx·Ly uniform attempts — the same attempts per border site on
// average, not the same stream. With --lambda-act 0 the same cell only jitters.
//
// With --model persistence the cell is driven instead by a preferred direction that follows its
// recent displacement (Artistoo's PersistenceConstraint with the values of its
// CollectiveMigration example: LAMBDA_DIR = --lambda-dir (100), PERSIST 0.7, and DELTA_T 10, its default; area
// and perimeter constraints as above).
//
// usage: 040-act-cell-2d [--model act|persistence] [--mcs N] [--lambda-act X] [--lambda-dir X]
//                        [--seed S] [--out track.csv]     (--help lists them)
#include <cstdio>
#include <fstream>
#include <string>

#include "cellpotts/analysis/pipeline.hpp"
#include "cellpotts/hamiltonian/activity_constraint.hpp"
#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/persistence_constraint.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/initializers.hpp"
#include "command_line.hpp"

namespace cp = cellpotts;

int main(int argc, char** argv) {
  long mcs = 4000, seed = 1;
  double lambda_act = 300, lambda_dir = 100;
  std::string out, model = "act";
  example::command_line cl("040-act-cell-2d", "a migrating Act cell in 2D (Artistoo 1.2.0's ActModel), its MSD fitted");
  cl.option("--model", model, "act or persistence")
      .option("--mcs", mcs, "Monte Carlo steps (the track starts after 500)")
      .option("--lambda-act", lambda_act, "Artistoo's LAMBDA_ACT")
      .option("--lambda-dir", lambda_dir, "Artistoo's LAMBDA_DIR (--model persistence)")
      .option("--seed", seed, "random seed")
      .option("--out", out, "write the track as CSV here");
  if (!cl.parse(argc, argv)) return cl.exit_code();
  if (model != "act" && model != "persistence") return std::fprintf(stderr, "--model: act or persistence\n"), 2;
  if (mcs < 1000) return std::fprintf(stderr, "--mcs: at least 1000 (500 of warm-up, then the track)\n"), 2;
  cp::lattice<2> lat(cp::geometry<2>({200, 200}, {cp::boundary::periodic, cp::boundary::periodic}));
  const cp::type_id cell_type = lat.add_type("cell");
  cp::rng g(static_cast<std::uint64_t>(seed));
  // One square cell of the target area in the middle (a uniform box with one cube).
  const auto label = cp::model::uniform_initializer(lat, cp::model::uniform_layout<2>{{89, 89}, {111, 111}, 22, 0, {cell_type}}, g).front();

  cp::interface_energy<2, 2> contact(lat.geo(), lat.type_count());
  contact.set_external(cp::medium_type, cell_type, 10);
  cp::volume_constraint volume;
  volume.set(label, 5, 500);
  cp::surface_constraint<2, 2> perimeter(lat);  // Artistoo's perimeter: Moore neighbourhood
  perimeter.set(label, 2, 260);
  perimeter.recount(lat);
  cp::activity_constraint<2> act(lat, cp::activity_mean::geometric);
  act.set(cell_type, model == "act" ? lambda_act : 0.0, 30);
  cp::persistence_constraint<2> persistence(lat, static_cast<std::uint64_t>(seed) + 1);
  persistence.set(cell_type, {model == "persistence" ? lambda_dir : 0.0, 0.7, 10});
  cp::hamiltonian<cp::interface_energy<2, 2>, cp::volume_constraint, cp::surface_constraint<2, 2>, cp::activity_constraint<2>,
                  cp::persistence_constraint<2>>
      h(contact, volume, perimeter, act, persistence);
  cp::metropolis<cp::lattice<2>, decltype(h)> mc(lat, h, 10.0, 2);

  cp::analysis::track tr;
  tr.id = "act-cell";
  for (long t = 0; t <= mcs; ++t) {
    if (t > 0) mc.sweep(g);
    if (t >= 500 && t % 5 == 0) {  // after a warm-up, every 5 MCS
      const auto c = lat.center_of_mass(label);
      tr.t.push_back(static_cast<double>(t));
      tr.r.push_back({c[0], c[1], 0.0});
    }
  }
  if (!out.empty()) {
    std::ofstream f(out);
    f << "track_id,t,x,y\n";
    for (std::size_t i = 0; i < tr.size(); ++i) f << "1," << tr.t[i] << ',' << tr.r[i][0] << ',' << tr.r[i][1] << '\n';
  }
  cp::analysis::track_set set;
  set.tracks.push_back(tr);
  set.dt = 5;
  cp::analysis::pipeline_options o;
  o.bootstrap = 0;
  const auto r = cp::analysis::run_pipeline(set, {}, o);
  const double dx = tr.r.back()[0] - tr.r.front()[0], dy = tr.r.back()[1] - tr.r.front()[1];
  std::printf("%s cell (lambda_act = %g, lambda_dir = %g): volume %lld, net displacement %.1f sites in %ld MCS\n", model == "act" ? "Act" : "Persistent", model == "act" ? lambda_act : 0.0, model == "persistence" ? lambda_dir : 0.0,
              static_cast<long long>(lat.volume(label)), std::sqrt(dx * dx + dy * dy), mcs - 500);
  std::printf("modified Fürth: D = %.4g sites^2/MCS, P = %.4g MCS, S = %.4g; dt_opt = %.4g MCS\n", r.modified.D, r.modified.P,
              r.modified.S, r.dt_opt);
  return 0;
}
