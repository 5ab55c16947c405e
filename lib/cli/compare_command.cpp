// `cellpotts compare`: one point per parameter set, from the set_summary.csv that
// `cellpotts analyze` writes — the paper's Fig. 6 (mean speed at Δt_opt against the mean
// polarization |Π|) and the fitted D, P, S side by side; and, from the per_cell_fits.csv
// files, permutation tests of whether two data sets' cells differ in D, P, S, Δτ_opt, Δt_opt
// (docs/analysis.md §12), with the per-cell values of every set side by side in figures.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cellpotts/analysis/population.hpp"
#include "cellpotts/io/analysis_output.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/figures.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/tracks_csv.hpp"
#include "arguments.hpp"
#include "commands.hpp"

namespace fs = std::filesystem;

namespace cellpotts::cli {

namespace {

constexpr const char* compare_usage = R"(usage:
  cellpotts compare ANALYSIS_DIR... --out DIR [--kind L-N|L-CN|C-N|CN-N|C-CN]
                    [--permutations N] [--statistic median-difference|mean-difference|log-mean-ratio] [--seed S]
Every ANALYSIS_DIR is the output of `cellpotts analyze`. compare.csv and
speed_vs_polarization_sets.png: one point per set. When the sets have per-cell fits,
population_tests.csv: a two-sided permutation test per pair of sets and per parameter
(D, P, S, tau_opt, dt_opt; 10000 relabellings, exact when fewer splits exist), and
figures/per_cell_sets_{D,P,S,tau_opt}.png.
)";

std::string set_name(const std::string& dir) {
  std::string name = fs::path(dir).lexically_normal().filename().string();
  if (name.empty() || name == ".") name = fs::path(dir).lexically_normal().parent_path().filename().string();
  return name;
}

// Pairwise permutation tests between the sets' per-cell fits, and one figure per parameter
// with every set's per-cell values in a column (x = set number, jittered deterministically).
void compare_populations(const std::vector<std::string>& sets, const fs::path& out, analysis::two_sample_statistic statistic,
                         std::size_t permutations, std::uint64_t seed) {
  std::vector<analysis::population_result> pops;
  for (const auto& dir : sets) pops.push_back(io::read_per_cell_fits(fs::path(dir) / "per_cell_fits.csv"));
  std::string t = "set_a,set_b,parameter,n_a,n_b,median_a,median_b,statistic,observed,p_value,permutations,exact\n";
  for (std::size_t i = 0; i < sets.size(); ++i)
    for (std::size_t j = i + 1; j < sets.size(); ++j)
      for (const auto& c : analysis::compare_populations(pops[i], pops[j], statistic, permutations, seed)) {
        char row[512];
        std::snprintf(row, sizeof row, ",%s,%zu,%zu,%.10g,%.10g,%s,%.10g,%.6g,%zu,%s\n", analysis::to_string(c.parameter), c.test.n_a,
                      c.test.n_b, c.median_a, c.median_b, analysis::to_string(statistic), c.test.observed, c.test.p_value,
                      c.test.permutations, c.test.exact ? "true" : "false");
        t += set_name(sets[i]) + "," + set_name(sets[j]) + row;
      }
  io::write_file_atomically(out / "population_tests.csv", t);
  const int colours[] = {9, 1, 3, 13, 8, 2, 15};
  for (auto q : {analysis::cell_parameter::D, analysis::cell_parameter::P, analysis::cell_parameter::S,
                 analysis::cell_parameter::tau_opt}) {
    const bool log = q == analysis::cell_parameter::D || q == analysis::cell_parameter::P;
    io::plot_spec fig{std::string("Per-cell ") + analysis::to_string(q) + " by data set (set numbers as given)", "data set",
                      analysis::to_string(q), false, log, {}, {}, 900, 650};
    for (std::size_t i = 0; i < pops.size(); ++i) {
      io::plot_series cells{set_name(sets[i]), {}, {}, io::plot_series::style::points, colours[i % 7]};
      const auto v = pops[i].values(q);
      for (std::size_t k = 0; k < v.size(); ++k) {
        const double jitter = 0.3 * (static_cast<double>((k * 7919) % 101) / 100.0 - 0.5);
        cells.x.push_back(static_cast<double>(i + 1) + jitter), cells.y.push_back(v[k]);
      }
      if (!v.empty()) fig.series.push_back(cells);
    }
    if (!fig.series.empty())
      io::write_plot_png(out / "figures" / ("per_cell_sets_" + std::string(analysis::to_string(q)) + ".png"), fig);
  }
  spdlog::info("per-cell permutation tests of {} sets written to {}", sets.size(), (out / "population_tests.csv").string());
}

}  // namespace

int compare_command(const std::vector<std::string>& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::fputs(compare_usage, stdout);
    return 0;
  }
  std::vector<std::string> sets;
  std::string out, kind = "CN-N";
  std::size_t permutations = 10000;
  std::uint64_t seed = 1;
  auto statistic = analysis::two_sample_statistic::median_difference;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw io::config_error(a + ": missing value");
      return args[++i];
    };
    if (a == "--out") out = next();
    else if (a == "--kind") kind = next();
    else if (a == "--permutations") {
      permutations = parse_count_at_most(a, next(), 100000000);
      if (permutations == 0) throw io::config_error("--permutations: must be >= 1");
    }
    else if (a == "--seed") seed = parse_count(a, next());
    else if (a == "--statistic") {
      try {
        statistic = analysis::two_sample_statistic_from(next());
      } catch (const analysis::analysis_error& e) {
        throw io::config_error(std::string("--statistic: ") + e.what());
      }
    }
    else if (!a.empty() && a[0] == '-') throw io::config_error("unknown option '" + a + "'\n" + compare_usage);
    else sets.push_back(a);
  }
  if (out.empty() || sets.empty()) throw io::config_error(compare_usage);
  std::string header;
  std::string table;
  io::plot_series points{"parameter sets", {}, {}, io::plot_series::style::points, 9};
  for (const auto& dir : sets) {
    const fs::path path = fs::path(dir) / "set_summary.csv";
    std::ifstream in(path);
    std::string h, row;
    if (!in || !std::getline(in, h) || !std::getline(in, row))
      throw io::config_error(path.string() + ": missing or empty (run `cellpotts analyze` into " + dir + " first)");
    if (header.empty()) header = h;
    else if (h != header) throw io::config_error(path.string() + ":1: columns differ from " + sets.front() + "/set_summary.csv");
    const auto names = io::split_csv_line(h), values = io::split_csv_line(row);
    if (names.size() != values.size()) throw io::config_error(path.string() + ":2: field count differs from the header");
    std::map<std::string, double> v;
    for (std::size_t k = 0; k < names.size(); ++k) v[names[k]] = std::strtod(values[k].c_str(), nullptr);
    if (v.count("norm_" + kind)) {
      points.x.push_back(v["norm_" + kind]);
      points.y.push_back(v["mean_speed_opt"]);
    } else {
      spdlog::warn("{}: no column 'norm_{}' (tracks without polarization): not in the speed-polarization figure", path.string(), kind);
    }
    table += set_name(dir) + "," + row + "\n";
  }
  fs::create_directories(out);
  io::write_file_atomically(fs::path(out) / "compare.csv", "set," + header + "\n" + table);
  io::plot_spec fig{"Mean speed at dt_opt against polarization, one point per set", "<|Pi_" + kind + "|>",
                    "<|u|> at dt_opt", false, false, {points}, {}, 900, 650};
  if (!points.x.empty()) io::write_plot_png(fs::path(out) / "speed_vs_polarization_sets.png", fig);
  std::size_t with_cells = 0;
  for (const auto& dir : sets) with_cells += fs::exists(fs::path(dir) / "per_cell_fits.csv") ? 1 : 0;
  if (with_cells == sets.size() && sets.size() >= 2)
    compare_populations(sets, out, statistic, permutations, seed);
  else if (with_cells > 0)
    spdlog::warn("per-cell fits in {} of {} sets only: no population tests (re-run `cellpotts analyze` without --no-per-cell)",
                 with_cells, sets.size());
  spdlog::info("{} sets compared into {}", sets.size(), out);
  return 0;
}

}  // namespace cellpotts::cli
