// The C++ side of the Python tests (tests/python/test_cellpotts.py): the same computations
// through the C++ API, printed as JSON with 17 significant digits, so that the Python module
// can be compared with the library to 1e-12.
// usage: cellpotts_python_reference TESTS_DATA_DIR
#include <cstdio>
#include <string>
#include <vector>

#include "cellpotts/analysis/pipeline.hpp"
#include "cellpotts/analysis/population.hpp"
#include "cellpotts/analysis/statistics.hpp"
#include "cellpotts/analysis/theory.hpp"
#include "cellpotts/model/crawling_cell/config.hpp"
#include "cellpotts/io/tracks_csv.hpp"
#include "cellpotts/model/crawling_cell/simulation.hpp"

namespace a = cellpotts::analysis;
namespace io = cellpotts::io;

namespace {

bool first = true;
void key(const char* name) {
  std::printf("%s\n  \"%s\": ", first ? "{" : ",", name);
  first = false;
}
void number(const char* name, double v) {
  key(name);
  std::printf("%.17g", v);
}
void numbers(const char* name, const std::vector<double>& v) {
  key(name);
  std::printf("[");
  for (std::size_t i = 0; i < v.size(); ++i) std::printf("%s%.17g", i ? ", " : "", v[i]);
  std::printf("]");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s TESTS_DATA_DIR\n", argv[0]);
    return 2;
  }
  const std::string data = argv[1];
  io::csv_track_columns tc;
  tc.time_scale = 1.0 / 60.0;  // seconds → minutes
  auto tcells = io::read_tracks_csv(data + "/tracks/TCells.csv", tc);
  tcells.dt = a::infer_interval(tcells);
  for (auto c : {a::msd_convention::pooled, a::msd_convention::per_track, a::msd_convention::weighted}) {
    a::msd_options o;
    o.convention = c;
    std::vector<double> v;
    for (const auto& r : a::msd(tcells, o)) v.push_back(r.value);
    numbers((std::string("msd_") + a::to_string(c)).c_str(), v);
  }
  a::pipeline_options po;
  po.bootstrap = 100;
  po.seed = 7;
  const auto r = a::run_pipeline(tcells, {}, po);
  number("modified_D", r.modified.D);
  number("modified_P", r.modified.P);
  number("modified_S", r.modified.S);
  number("classic_D", r.classic.D);
  number("classic_P", r.classic.P);
  numbers("ci_S", {r.ci->S.low, r.ci->S.high});
  number("tau_opt", r.tau_opt);
  number("dt_opt", r.dt_opt);
  std::vector<double> speeds;
  for (const auto& s : r.speed) speeds.push_back(s.mean_speed);
  numbers("mean_speed", speeds);

  io::csv_track_columns bc;
  bc.time = "t_min";
  bc.position = {"x_um", "y_um"};
  auto bt = io::read_tracks_csv(data + "/tracks/BT549.csv", bc);
  bt.dt = a::infer_interval(bt);
  const auto pop = a::fit_per_track(bt);
  number("population_fitted", static_cast<double>(pop.fitted));
  numbers("population_D", pop.values(a::cell_parameter::D));
  number("population_S_median", pop.of(a::cell_parameter::S).median);

  const std::vector<double> x{1.3, 2.9, 0.4, 3.8, 2.2, 5.1, 0.7}, y{0.1, 0.9, -0.4, 1.7, 0.6, 1.1, 2.0, 0.2};
  const auto exact = a::permutation_test(x, y, a::two_sample_statistic::median_difference, 100000, 1);
  const auto mc = a::permutation_test(x, y, a::two_sample_statistic::mean_difference, 500, 9);
  numbers("permutation", {exact.observed, exact.p_value, static_cast<double>(exact.permutations), mc.p_value});
  number("optimal_interval", a::theory::optimal_interval(0.0946));

  cellpotts::model::run_config cfg = cellpotts::model::default_config();
  cellpotts::model::apply_preset(cfg, "R10-phi0.10-lambda200");
  cellpotts::model::apply_override(cfg, "lattice.lx=48");
  cellpotts::model::apply_override(cfg, "lattice.ly=48");
  cfg.seed = 3;
  cellpotts::model::simulation sim(cfg.model, cfg.seed);
  for (int i = 0; i < 30; ++i) sim.step();
  const auto rec = sim.record();
  numbers("sim_cell", {static_cast<double>(rec.cell.volume), rec.cell.com[0], rec.cell.com[1], rec.cell.com[2],
                       static_cast<double>(rec.lamellipodium.volume)});
  // Σ label·(k + 1) over real sites in (z, y, x) order, and Σ F.
  const auto& g = sim.lattice().geo();
  double checksum = 0, field = 0, k = 0;
  for (int z = 0; z < g.extent(2); ++z)
    for (int yy = 0; yy < g.extent(1); ++yy)
      for (int xx = 0; xx < g.extent(0); ++xx) {
        const auto s = g.index({xx, yy, z});
        checksum += static_cast<double>(sim.lattice()[s]) * (++k);
        field += sim.factin()[s];
      }
  number("sim_label_checksum", checksum);
  number("sim_field_sum", field);
  std::printf("\n}\n");
  return 0;
}
