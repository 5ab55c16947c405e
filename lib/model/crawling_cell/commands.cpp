// The paper's crawling cell as a kind of model of the command line (lib/cli/model_kinds.hpp):
// `cellpotts run` of its configuration (a thin driver over model::simulation and lib/io),
// `cellpotts presets`, what `batch` checks before it starts a run, and the run folders that
// `cellpotts analyze RUN...` reads. Compiled into the executable, which registers it.
#include <spdlog/spdlog.h>

#include <csignal>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cellpotts/run/driver.hpp"
#include "cellpotts/model/crawling_cell/config.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/progress.hpp"
#include "cellpotts/io/trajectory.hpp"
#include "cellpotts/model/crawling_cell/cell.hpp"
#include "cellpotts/model/crawling_cell/output.hpp"
#include "cellpotts/model/crawling_cell/tracks.hpp"
#include "cellpotts/version.hpp"
#include "arguments.hpp"
#include "model_kinds.hpp"

namespace fs = std::filesystem;

namespace cellpotts::cli {

namespace {

volatile std::sig_atomic_t interrupted = 0;
extern "C" void on_signal(int) { interrupted = 1; }

constexpr const char* run_usage = R"(  cellpotts run [CONFIG.toml] [--preset NAME] [--set key=value]... [--seed N] [--mcs N] --out DIR
  cellpotts run --resume DIR
  cellpotts run --help-keys        every configuration key, its default and allowed values
CONFIG is a file of kind "crawling_cell" (examples/models/crawling_cell.toml) or its keys alone.
Without CONFIG the built-in default runs: the paper's cell, R = 15, phi = 0.10, lambda_F = 200,
cc3d variant. Outputs in DIR: trajectory.csv, config.toml, summary.json, snapshots/,
checkpoint.bin (with --resume a killed run continues from it).
Exit codes: 0 completed, 2 bad input, 3 stopped by a detachment, 4 I/O error, 130 interrupted.
)";

struct run_options {
  std::optional<std::string> config_path, preset, out, resume;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed, mcs;
};

/// Applies --seed and --mcs through the schema, so that config.toml can hold them.
void apply_counts(model::run_config& cfg, const run_options& o) {
  if (o.seed) model::set_count(cfg, "seed", *o.seed, "--seed");
  if (o.mcs) model::set_count(cfg, "mcs", *o.mcs, "--mcs");
}

run_options parse(const std::vector<std::string>& args) {
  run_options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw io::config_error(a + ": missing value");
      return args[++i];
    };
    if (a == "--out") o.out = next();
    else if (a == "--resume") o.resume = next();
    else if (a == "--preset") o.preset = next();
    else if (a == "--set") o.sets.push_back(next());
    else if (a == "--seed") o.seed = parse_count(a, next());
    else if (a == "--mcs") o.mcs = parse_count(a, next());
    else if (!a.empty() && a[0] == '-') throw io::config_error("unknown option '" + a + "'\n" + run_usage);
    else if (!o.config_path) o.config_path = a;
    else throw io::config_error("more than one config file: '" + *o.config_path + "' and '" + a + "'");
  }
  if (o.resume && (o.out || o.config_path || o.preset || !o.sets.empty() || o.seed))
    throw io::config_error("--resume DIR takes no other input (only --mcs to change the length)");
  if (!o.resume && !o.out) throw io::config_error(std::string("--out DIR is required\n") + run_usage);
  if ((o.out && o.out->empty()) || (o.resume && o.resume->empty()))
    throw io::config_error(std::string(o.out ? "--out" : "--resume") + ": empty folder name");
  return o;
}

struct run_outputs {
  fs::path dir;
  fs::path trajectory_part() const { return dir / "trajectory.csv.part"; }
  fs::path trajectory() const { return dir / "trajectory.csv"; }
  fs::path checkpoint() const { return dir / "checkpoint.bin"; }
  fs::path config() const { return dir / "config.toml"; }
  fs::path summary() const { return dir / "summary.json"; }
  fs::path snapshots() const { return dir / "snapshots"; }
};

void snapshot(const run_outputs& out, const model::simulation& sim) {
  char name[64];
  std::snprintf(name, sizeof name, "mcs_%09llu", static_cast<unsigned long long>(sim.mcs()));
  model::write_vti(out.snapshots() / (std::string(name) + ".vti"), sim);
  model::write_snapshot_png(out.snapshots() / (std::string(name) + ".png"), sim);
}

std::string summary_json(const model::run_config& cfg, const model::simulation& sim, const std::string& status,
                         double wall, double wall_this_session, std::uint64_t resumed_from) {
  const auto& c = sim.counts();
  const auto r = sim.record();
  const auto& l = sim.cell().labels;
  const auto& v = sim.volume();
  std::string j = "{\n";
  j += "  \"cellpotts_version\": " + io::json_string(version_string) + ",\n";
  j += "  \"status\": " + io::json_string(status) + ",\n";
  j += "  \"mcs_done\": " + std::to_string(sim.mcs()) + ",\n";
  j += "  \"mcs_requested\": " + std::to_string(cfg.mcs) + ",\n";
  j += "  \"seed\": " + std::to_string(cfg.seed) + ",\n";
  j += "  \"variant\": " + io::json_string(cfg.model.variant.name()) + ",\n";
  j += "  \"preset\": " + io::json_string(cfg.preset) + ",\n";
  j += "  \"wall_seconds\": " + io::json_number(wall) + ",\n";
  j += "  \"mcs_per_second\": " + io::json_number(wall_this_session > 0 ? static_cast<double>(sim.mcs() - resumed_from) / wall_this_session : 0.0) + ",\n";
  j += "  \"copy_attempts\": " + std::to_string(c.attempts) + ",\n";
  j += "  \"evaluated_attempts\": " + std::to_string(c.evaluated) + ",\n";
  j += "  \"accepted_copies\": " + std::to_string(c.accepted) + ",\n";
  j += "  \"acceptance_of_evaluated\": " + io::json_number(c.evaluated ? double(c.accepted) / double(c.evaluated) : 0.0) + ",\n";
  j += "  \"acceptance_of_attempts\": " + io::json_number(c.attempts ? double(c.accepted) / double(c.attempts) : 0.0) + ",\n";
  j += "  \"final_volumes\": {\"nucleus\": " + std::to_string(r.nucleus.volume) + ", \"cytoplasm\": " +
       std::to_string(r.cytoplasm.volume) + ", \"lamellipodium\": " + std::to_string(r.lamellipodium.volume) + "},\n";
  j += "  \"final_targets\": {\"nucleus\": " + io::json_number(v.target(l.nucleus)) + ", \"cytoplasm\": " +
       io::json_number(v.target(l.cytoplasm)) + ", \"lamellipodium\": " + io::json_number(v.target(l.lamellipodium)) + "},\n";
  j += "  \"events\": [";
  bool first = true;
  if (resumed_from > 0) {
    j += "{\"type\": \"resumed\", \"mcs\": " + std::to_string(resumed_from) + "}";
    first = false;
  }
  if (sim.first_detachment() > 0) {
    j += std::string(first ? "" : ", ") + "{\"type\": \"detachment\", \"mcs\": " + std::to_string(sim.first_detachment()) +
         ", \"detail\": \"cytoplasm-lamellipodium contact area dropped to 0\"}";
  }
  j += "]\n}\n";
  return j;
}

int run_crawling_cell(const std::vector<std::string>& args) {
  const run_options opt = parse(args);
  run_outputs out;
  model::run_config cfg = model::default_config();
  std::optional<model::run_checkpoint> resume_from;
  std::optional<io::folder_lock> lock;  // held for the whole run: one process per folder

  if (opt.resume) {
    out.dir = *opt.resume;
    if (!fs::exists(out.config()))
      throw io::config_error(out.dir.string() + ": no config.toml here: not a cellpotts run folder");
    lock.emplace(out.dir);
    if (fs::exists(out.trajectory()) && !fs::exists(out.trajectory_part()))
      throw io::config_error(out.dir.string() + ": this run is already complete (trajectory.csv exists)");
    model::apply_file(cfg, out.config().string());
    if (!fs::exists(out.checkpoint()))
      throw io::config_error(out.dir.string() + ": no checkpoint.bin to resume from (the run was killed before its first checkpoint)");
    resume_from = model::read_run_checkpoint(out.checkpoint());
    if (resume_from->position.config_toml != io::read_file(out.config()))
      throw io::config_error(out.config().string() + ": changed since the checkpoint was written");
    apply_counts(cfg, opt);
  } else {
    out.dir = *opt.out;
    // The file, then the command line over it: a preset's three keys, the --set keys, the counts
    // (so that every preset is examples/models/crawling_cell.toml with its three keys changed).
    if (opt.config_path) model::apply_file(cfg, *opt.config_path);
    if (opt.preset) model::apply_preset(cfg, *opt.preset);
    for (const auto& s : opt.sets) model::apply_override(cfg, s);
    apply_counts(cfg, opt);
    model::validate(cfg);
  }

  // Built before anything is written, so that a model that cannot be made leaves nothing.
  std::unique_ptr<model::simulation> sim;
  try {
    sim = std::make_unique<model::simulation>(cfg.model, cfg.seed);
  } catch (const std::bad_alloc&) {
    throw io::config_error("not enough memory for this lattice (see docs/running.md: about 55-64 bytes per site)");
  }

  if (!opt.resume) {
    lock.emplace(out.dir);
    if (fs::exists(out.trajectory()) || fs::exists(out.trajectory_part()) || fs::exists(out.checkpoint()))
      throw io::config_error(out.dir.string() + ": already holds a run (use --resume, or another --out)");
  }
  if (const auto n = io::remove_stale_temporaries(out.dir)) spdlog::info("removed {} temporary file(s) left by a killed run", n);
  if (!opt.resume) io::write_file_atomically(out.config(), model::to_toml(cfg));
  std::error_code ec;
  fs::create_directories(out.snapshots(), ec);
  if (ec) throw io::io_error(out.snapshots().string() + ": cannot create the folder: " + ec.message());
  const std::string config_text = io::read_file(out.config());

  const auto& ext = sim->lattice().geo().extent();
  spdlog::info("cellpotts {} run: R = {}, phi = {}, lambda_F = {}, lattice {}x{}x{}, variant {}, seed {}, {} MCS -> {}",
               version_string, cfg.model.cell.radius, cfg.model.cell.phi, cfg.model.lambda_factin, ext[0], ext[1],
               ext[2], cfg.model.variant.name(), cfg.seed, cfg.mcs, out.dir.string());

  io::trajectory_file trajectory(out.trajectory_part());
  double wall_before = 0.0;
  std::uint64_t resumed_at = 0;
  if (resume_from) {
    sim->restore(resume_from->state);
    trajectory.resume(resume_from->position.trajectory_bytes, resume_from->position.trajectory_hash);
    wall_before = resume_from->position.wall_seconds;
    resumed_at = sim->mcs();
    spdlog::info("resumed at MCS {}", resumed_at);
  } else {
    trajectory.start();
    trajectory.write(model::trajectory_header() + model::trajectory_row(sim->record()));
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  io::progress_meter meter(cfg.mcs > sim->mcs() ? cfg.mcs - sim->mcs() : 0);
  auto save_checkpoint = [&] {
    trajectory.sync();  // the rows the checkpoint counts are on disk before it is
    model::write_run_checkpoint(out.checkpoint(), *sim,
                                {trajectory.bytes(), trajectory.hash(), wall_before + meter.elapsed_seconds(), config_text});
  };

  std::string status = "completed";
  bool reported_detachment = sim->first_detachment() > 0;
  // One MCS: the simulation steps, then these observers, in this order (docs/design.md).
  run::run_until(
      *sim, cfg.mcs,
      run::on(run::every{cfg.record_every}, [&](const auto& s, std::uint64_t) { trajectory.write(model::trajectory_row(s.record())); }),
      run::on(run::every{cfg.snapshot_every}, [&](const auto& s, std::uint64_t) { snapshot(out, s); }),
      run::on(run::always{},
              [&](const auto& s, std::uint64_t t) {
                if (!s.detached_now() || reported_detachment) return run::verdict::proceed;
                reported_detachment = true;
                const bool stop = cfg.on_detachment == model::detachment_policy::stop;
                spdlog::warn("MCS {}: the lamellipodium detached (cytoplasm-lamellipodium contact area 0){}", t,
                             stop ? "; stopping (on_detachment = \"stop\")" : "");
                // No extra row at the detachment MCS: the trajectory stays on its sampling grid
                // (the event and its MCS are in summary.json).
                if (stop) status = "stopped: detachment";
                return stop ? run::verdict::stop : run::verdict::proceed;
              }),
      run::on(run::every{cfg.checkpoint_every}, [&](const auto&, std::uint64_t) { save_checkpoint(); }),
      run::stop_on_flag(interrupted,
                        [&] {
                          save_checkpoint();
                          status = "interrupted";
                        }),
      run::on(run::always{}, [&](const auto&, std::uint64_t t) { meter.update(t - resumed_at); }));
  meter.finish();
  if (status != "interrupted") {
    snapshot(out, *sim);
    save_checkpoint();
  }
  if (status != "interrupted") trajectory.finish(out.trajectory());
  io::write_file_atomically(out.summary(),
                            summary_json(cfg, *sim, status, wall_before + meter.elapsed_seconds(), meter.elapsed_seconds(), resumed_at));
  spdlog::info("{} after {} MCS; outputs in {}", status, sim->mcs(), out.dir.string());
  if (status == "interrupted") return 130;
  if (status != "completed") return 3;
  return 0;
}

int presets_command(const std::vector<std::string>&) {
  std::printf("%-24s %-6s %-6s %-8s %s\n", "preset", "R", "phi", "lambda_F", "lattice");
  for (const auto& name : model::preset_names()) {
    model::run_config c = model::default_config();
    model::apply_preset(c, name);
    const auto e = model::paper_extent(c.model.cell.radius, c.model.cell.phi);
    std::printf("%-24s %-6g %-6.2f %-8g %dx%dx%d\n", name.c_str(), c.model.cell.radius, c.model.cell.phi,
                c.model.lambda_factin, e[0], e[1], e[2]);
  }
  return 0;
}

// A run of these inputs starts: the same order as run_crawling_cell (file, preset, --set, counts).
void check_run(const std::string& model_file, const std::string& preset, const std::vector<std::string>& sets, const std::string& mcs) {
  model::run_config probe = model::default_config();
  if (!model_file.empty()) model::apply_file(probe, model_file);
  if (!preset.empty()) model::apply_preset(probe, preset);
  for (const auto& s : sets) model::apply_override(probe, s);
  if (!mcs.empty()) model::set_count(probe, "mcs", parse_count("--mcs", mcs), "--mcs");
  model::validate(probe);
}

run_folder_tracks read_run_folders(const std::vector<fs::path>& dirs, const run_folder_options& o) {
  const auto point = model::followed_point_named(o.position, "--position");
  const bool body = point == model::followed_point::body;
  double scale = model::length_scale_named(o.scale, "--scale");  // 0: R from the first run's config.toml
  auto loaded = model::load_runs(dirs, o.warmup, scale, point);
  if (scale == 0) scale = model::run_radius(dirs.front());
  for (const auto& why : loaded.left_out) spdlog::warn("{} (left out)", why);
  run_folder_tracks r;
  r.tracks = std::move(loaded.tracks);
  r.polarized = std::move(loaded.polarized);
  r.length_unit = scale == 1.0 ? "sites" : "R";
  r.settings.emplace_back("runs_too_short", std::to_string(loaded.too_short));
  r.settings.emplace_back("runs", std::to_string(loaded.runs));
  r.settings.emplace_back("warmup_mcs", io::json_number(o.warmup));
  r.settings.emplace_back("length_scale", io::json_number(scale));
  r.tracks.dims = o.dimensions;
  const std::string where = o.dimensions == 3 ? "in space (x, y, z)" : "projected on the substrate plane";
  r.settings.emplace_back("position", body ? "\"centre of mass of cytoplasm + nucleus (no lamellipodium), " + where + "\""
                                           : "\"centre of mass of the whole cell, " + where + "\"");
  return r;
}

const bool registered = register_model_kind({
    .name = "crawling_cell",
    .summary = "the paper's crawling cell (nucleus, cytoplasm, lamellipodium; docs/model.md)",
    .runs_without_a_model_file = true,
    .run = run_crawling_cell,
    .run_usage = run_usage,
    .describe_keys = [] { return model::describe_keys(); },
    .preset_names = [] { return model::preset_names(); },
    .check_run = check_run,
    .completed_file = "trajectory.csv",
    .length_option = "--mcs",
    .read_run_folders = read_run_folders,
    .analyze_usage = "  --position cell|body   the whole cell's centre of mass (cell, default) or that of cytoplasm +\n"
                     "                         nucleus, without the lamellipodium (body)\n",
    .commands = {{"presets", "list the paper's 36 parameter sets", presets_command}},
});

}  // namespace

}  // namespace cellpotts::cli
