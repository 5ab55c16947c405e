// `cellpotts analyze`: runs of one parameter set, or a CSV of cell tracks, through the
// analysis pipeline (lib/analysis) into tables, summary.json and figures (lib/io).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cellpotts/analysis/pipeline.hpp"
#include "cellpotts/analysis/population.hpp"
#include "cellpotts/io/analysis_output.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/tracks_csv.hpp"
#include "cellpotts/io/tracks_trackmate.hpp"
#include "arguments.hpp"
#include "commands.hpp"
#include "model_kinds.hpp"

namespace fs = std::filesystem;

namespace cellpotts::cli {

namespace {

constexpr const char* analyze_usage = R"(usage:
  cellpotts analyze RUN_DIR... --out DIR [--warmup MCS] [--scale R|auto] [--position P] [options]
  cellpotts analyze --tracks FILE.csv [--id COL] [--time COL] [--pos COL,COL[,COL]]
                    [--polarization COL,COL] [--time-scale X] --out DIR [options]
  cellpotts analyze --tracks FILE.xml [--time-scale X] --out DIR [options]    (TrackMate)
A TrackMate spots CSV export is recognised by its header; a TrackMate .xml model file is
read whole (units and frame interval from the file; tracks cut at splits and merges).
options:
  --convention pooled|per-track|weighted   MSD convention (pooled)
  --gap-policy time-lags|split|drop|interpolate   (time-lags: pairs count by time difference)
  --max-lag K            longest MSD lag in frames (half the longest track)
  --interval DT          the sampling interval (inferred from the time steps)
  --fit-max-lag T        fit window [0, T] in time units (a quarter of the longest track)
  --fit-weighting none|relative|windows    (relative)
  --dimensions 2|3       runs: displacements in the substrate plane (2, as the paper) or in space;
                         tracks: given by the number of --pos columns
  --bootstrap N          resamples over whole tracks/runs for confidence intervals (1000)
  --confidence C         (0.95)     --seed S   (1)
  --threshold X          |Pi| below X has no direction (1e-9)
  --one-point drop|error what to do with one-point tracks in a CSV (drop, reported)
per-cell fits (per_cell_fits.csv, population.csv, figures/per_cell_*.png):
  --no-per-cell          skip them
  --per-cell-min-points N   tracks with fewer points are counted, not fitted (50)
  --per-cell-window K    fit each track on [0, min(K·P_pooled, a quarter of it)] (4)
  --per-cell-include-flagged   fits with identifiability flags enter the distributions too
Runs are the tracks: several runs of one parameter set give the bootstrap its samples.
--position: the point followed in a run (its values: the runs' kind, below).
)";

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

int analyze_command(const std::vector<std::string>& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::fputs(analyze_usage, stdout);
    for (const auto& k : model_kinds())
      if (k.read_run_folders) std::printf("Runs of kind \"%s\":\n%s", k.name.c_str(), k.analyze_usage.c_str());
    return 0;
  }
  std::vector<std::string> runs;
  std::optional<std::string> tracks_file, out, scale_text;
  io::csv_track_columns cols;
  double warmup = 1000;
  std::string position;  // "": the kind's default
  int run_dimensions = 0;  // 0: not given (runs: 2)
  double interval = 0;  // 0: inferred from the time steps
  analysis::pipeline_options o;
  bool per_cell = true;
  analysis::per_track_options cell_options;
  std::vector<std::pair<std::string, std::string>> settings;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw io::config_error(a + ": missing value");
      return args[++i];
    };
    if (a == "--out") out = next();
    else if (a == "--tracks") tracks_file = next();
    else if (a == "--id") cols.id = next();
    else if (a == "--time") cols.time = next();
    else if (a == "--pos") cols.position = split_commas(next());
    else if (a == "--polarization") cols.polarization = split_commas(next());
    else if (a == "--time-scale") cols.time_scale = parse_number(a, next());
    else if (a == "--warmup") warmup = parse_number(a, next());
    else if (a == "--scale") scale_text = next();
    else if (a == "--position") position = next();  // its values: the runs' kind
    else if (a == "--dimensions") {
      const std::string v = next();
      if (v != "2" && v != "3") throw io::config_error("--dimensions: '" + v + "' (allowed: 2, 3)");
      run_dimensions = v == "2" ? 2 : 3;
    }
    else if (a == "--convention") o.msd.convention = analysis::msd_convention_from(next());
    else if (a == "--gap-policy") o.gaps = analysis::gap_policy_from(next());
    else if (a == "--max-lag") o.msd.max_lag = static_cast<std::int64_t>(parse_count_at_most(a, next(), 10000000));
    else if (a == "--fit-max-lag") o.fit_max_lag = parse_number(a, next());
    else if (a == "--fit-weighting") o.weighting = analysis::fit_weighting_from(next());
    else if (a == "--bootstrap") o.bootstrap = static_cast<std::size_t>(parse_count_at_most(a, next(), 1000000));
    else if (a == "--confidence") o.confidence = parse_number(a, next());
    else if (a == "--seed") o.seed = parse_count(a, next());
    else if (a == "--interval") {
      interval = parse_number(a, next());
      if (!(interval > 0)) throw io::config_error("--interval: must be > 0");
    }
    else if (a == "--threshold") o.polarization_threshold = parse_number(a, next());
    else if (a == "--no-per-cell") per_cell = false;
    else if (a == "--per-cell-min-points") cell_options.min_points = parse_count_at_most(a, next(), 100000000);
    else if (a == "--per-cell-window") {
      cell_options.window_persistences = parse_number(a, next());
      if (!(cell_options.window_persistences > 0 && cell_options.window_persistences <= 1e6))
        throw io::config_error("--per-cell-window: must be in (0, 1e6] persistence times");
    }
    else if (a == "--per-cell-include-flagged") cell_options.include_flagged = true;
    else if (a == "--one-point") {
      const std::string v = next();
      if (v != "drop" && v != "error") throw io::config_error("--one-point: '" + v + "' (allowed: drop, error)");
      cols.drop_one_point_tracks = v == "drop";
    } else if (!a.empty() && a[0] == '-') throw io::config_error("unknown option '" + a + "'\n" + analyze_usage);
    else runs.push_back(a);
  }
  if (!out) throw io::config_error(std::string("--out DIR is required\n") + analyze_usage);
  if (out->empty()) throw io::config_error("--out: empty folder name");
  if (tracks_file && !runs.empty()) throw io::config_error("give either run folders or --tracks FILE, not both");
  if (tracks_file && !position.empty()) throw io::config_error("--position applies to run folders, not to --tracks");
  if (tracks_file && run_dimensions) throw io::config_error("--dimensions applies to run folders; for --tracks give two or three --pos columns");
  if (!tracks_file && runs.empty()) throw io::config_error(std::string("nothing to analyze\n") + analyze_usage);
  if (!(o.confidence > 0 && o.confidence < 1)) throw io::config_error("--confidence must be in (0, 1)");
  if (o.msd.max_lag < 0) throw io::config_error("--max-lag must be >= 0");

  analysis::track_set data;
  std::vector<std::pair<std::string, analysis::track_set>> polarized;
  io::analysis_settings s;
  const bool trackmate_xml = tracks_file && tracks_file->size() > 4 &&
                             tracks_file->compare(tracks_file->size() - 4, 4, ".xml") == 0;
  if (trackmate_xml) {
    io::trackmate_report rep;
    data = io::read_trackmate_xml(*tracks_file, &rep);
    for (auto& tr : data.tracks)
      for (auto& t : tr.t) t *= cols.time_scale;
    spdlog::info("{}: TrackMate, {} spots, {} tracks cut into {} linear segments ({} splits, {} merges; {} one-point segments dropped)",
                 *tracks_file, rep.spots, rep.tracks, rep.segments, rep.splits, rep.merges, rep.one_point_segments_dropped);
    s.time_unit = rep.time_units.empty() ? "time" : rep.time_units;
    s.length_unit = rep.spatial_units.empty() ? "length" : rep.spatial_units;
    if (interval == 0 && rep.frame_interval > 0) interval = rep.frame_interval * cols.time_scale;
    settings.emplace_back("input", io::json_string(*tracks_file));
    settings.emplace_back("format", "\"TrackMate XML\"");
    settings.emplace_back("trackmate", "{\"spots\": " + std::to_string(rep.spots) + ", \"tracks\": " + std::to_string(rep.tracks) +
                                           ", \"segments\": " + std::to_string(rep.segments) + ", \"splits\": " +
                                           std::to_string(rep.splits) + ", \"merges\": " + std::to_string(rep.merges) +
                                           ", \"rule\": \"branch points cut: every linear segment is a track\"" +
                                           ", \"spatial_units\": " + io::json_string(rep.spatial_units) +
                                           ", \"time_units\": " + io::json_string(rep.time_units) +
                                           ", \"frame_interval\": " + io::json_number(rep.frame_interval) + "}");
    settings.emplace_back("time_scale", io::json_number(cols.time_scale));
  } else if (tracks_file) {
    io::csv_read_report rep;
    data = io::read_tracks_csv(*tracks_file, cols, &rep);
    spdlog::info("{}: {} rows, {} tracks ({} one-point tracks dropped)", *tracks_file, rep.rows, rep.tracks,
                 rep.one_point_tracks_dropped);
    if (!cols.polarization.empty()) polarized.emplace_back("given", data);
    s.time_unit = "time";
    s.length_unit = "length";
    settings.emplace_back("input", io::json_string(*tracks_file));
    settings.emplace_back("one_point_tracks_dropped", std::to_string(rep.one_point_tracks_dropped));
    if (rep.unlinked_spots_dropped) settings.emplace_back("unlinked_spots_dropped", std::to_string(rep.unlinked_spots_dropped));
    settings.emplace_back("time_scale", io::json_number(cols.time_scale));
  } else {
    // The runs' kind reads its folders (all of one kind: the first run's).
    std::vector<std::filesystem::path> dirs(runs.begin(), runs.end());
    const std::string kind_name = kind_of_run_folder(dirs.front());
    if (kind_name == "tissue")
      throw io::config_error(runs.front() + ": a tissue run: analyze its cells' tracks with --tracks (cells.csv)");
    const model_kind& kind = kind_name.empty() ? default_model_kind() : model_kind_named(kind_name, runs.front() + "/config.toml");
    if (!kind.read_run_folders) throw io::config_error(runs.front() + ": runs of kind \"" + kind.name + "\" are analysed with --tracks");
    run_folder_options ro;
    ro.warmup = warmup;
    ro.scale = scale_text.value_or("");
    ro.position = position;
    ro.dimensions = run_dimensions == 3 ? 3 : 2;
    auto loaded = kind.read_run_folders(dirs, ro);
    data = std::move(loaded.tracks);
    for (auto& p : loaded.polarized) polarized.push_back(std::move(p));
    s.time_unit = "MCS";
    s.length_unit = loaded.length_unit;
    for (auto& e : loaded.settings) settings.push_back(std::move(e));
  }
  data.dt = interval > 0 ? interval : analysis::infer_interval(data);
  for (auto& [name, set] : polarized) set.dt = data.dt, set.dims = data.dims;
  settings.emplace_back("msd_convention", io::json_string(analysis::to_string(o.msd.convention)));
  settings.emplace_back("gap_policy", io::json_string(analysis::to_string(o.gaps)));
  settings.emplace_back("fit_weighting", io::json_string(analysis::to_string(o.weighting)));
  settings.emplace_back("bootstrap_resamples", std::to_string(o.bootstrap));
  settings.emplace_back("seed", std::to_string(o.seed));
  settings.emplace_back("polarization_threshold", io::json_number(o.polarization_threshold));
  settings.emplace_back("dimensions", std::to_string(data.dims));
  s.entries = settings;

  const auto result = analysis::run_pipeline(data, polarized, o);
  const io::folder_lock lock(*out);  // one writer per output folder
  io::remove_stale_temporaries(*out);
  io::write_analysis(*out, result, s);
  if (per_cell) {
    cell_options.weighting = o.weighting;
    cell_options.tolerance = o.msd.tolerance;
    cell_options.method = o.msd.method;
    const auto population = analysis::fit_per_track(result.data, cell_options);
    io::write_population(*out, population, s, &result.modified);
    const auto& d = population.of(analysis::cell_parameter::D);
    spdlog::info("per-cell fits: {} of {} tracks usable ({} flagged, {} not converged, {} too short); median D = {:.4g}, "
                 "median S = {:.4g}",
                 d.n, population.cells.size(), population.flagged, population.not_converged, population.too_short, d.median,
                 population.of(analysis::cell_parameter::S).median);
  }
  const auto& m = result.modified;
  spdlog::info("modified Fürth: D = {:.6g}, P = {:.6g}, S = {:.6g} (D_2d = {:.6g}); dtau_opt = {:.4g}, dt_opt = {:.4g}",
               m.D, m.P, m.S, m.diffusion_2d(), result.tau_opt, result.dt_opt);
  for (const auto& n : result.notes) spdlog::warn("{}", n);
  spdlog::info("analysis written to {}", *out);
  return 0;
}

}  // namespace cellpotts::cli
