// `cellpotts compare`: one point per parameter set, from the set_summary.csv that
// `cellpotts analyze` writes — the paper's Fig. 6 (mean speed at Δt_opt against the mean
// polarization |Π|) and the fitted D, P, S side by side.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cellpotts/io/config.hpp"
#include "cellpotts/io/figures.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/tracks_csv.hpp"
#include "commands.hpp"

namespace fs = std::filesystem;

namespace cellpotts::cli {

int compare_command(const std::vector<std::string>& args) {
  std::vector<std::string> sets;
  std::string out, kind = "CN-N";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out" && i + 1 < args.size()) out = args[++i];
    else if (args[i] == "--kind" && i + 1 < args.size()) kind = args[++i];
    else if (!args[i].empty() && args[i][0] == '-') throw io::config_error("unknown option '" + args[i] + "'");
    else sets.push_back(args[i]);
  }
  if (out.empty() || sets.empty())
    throw io::config_error("usage: cellpotts compare ANALYSIS_DIR... --out DIR [--kind L-N|L-CN|C-N|CN-N|C-CN]");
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
    if (!v.count("norm_" + kind))
      throw io::config_error(path.string() + ":1: no column 'norm_" + kind + "' (no polarization of that kind)");
    points.x.push_back(v["norm_" + kind]);
    points.y.push_back(v["mean_speed_opt"]);
    std::string name = fs::path(dir).lexically_normal().filename().string();
    if (name.empty() || name == ".") name = fs::path(dir).lexically_normal().parent_path().filename().string();
    table += name + "," + row + "\n";
  }
  fs::create_directories(out);
  io::write_file_atomically(fs::path(out) / "compare.csv", "set," + header + "\n" + table);
  io::plot_spec fig{"Mean speed at dt_opt against polarization, one point per set", "<|Pi_" + kind + "|>",
                    "<|u|> at dt_opt", false, false, {points}, {}, 900, 650};
  io::write_plot_png(fs::path(out) / "speed_vs_polarization_sets.png", fig);
  spdlog::info("{} sets compared into {}", sets.size(), out);
  return 0;
}

}  // namespace cellpotts::cli
