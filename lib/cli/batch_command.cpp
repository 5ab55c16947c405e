// `cellpotts batch`: many runs (presets × seeds) on many cores. Each run is `cellpotts run …`
// in OUT/<preset>/seed-<n>; finished runs are skipped and killed ones resumed, so the same
// command can be repeated until everything is done. Locally every run is a child process;
// started by mpirun or srun (and built with MPI), the runs are spread over the ranks by
// lib/cli/batch_mpi.cpp; `--shard i/n` takes every n-th run for job arrays (docs/cluster.md).
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>

#include <csignal>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cellpotts/model/model_file.hpp"
#include "cellpotts/io/files.hpp"
#include "arguments.hpp"
#include "batch.hpp"
#include "model_kinds.hpp"
#include "commands.hpp"

namespace fs = std::filesystem;

namespace cellpotts::cli {

namespace {

/// More runs than any sweep needs: a typo such as 1-1000000000 is an error, not a hang.
constexpr std::uint64_t max_batch_runs = 100000;

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> out;
  std::stringstream ss(text);
  std::string item;
  auto number = [](const std::string& s) {
    const auto v = parse_count("--seeds", s);
    if (static_cast<double>(v) > 9.2e18)  // the range a TOML integer (a run's config) holds
      throw io::config_error("--seeds: " + s + ": out of range (allowed: 0 to 9.2e18)");
    return v;
  };
  while (std::getline(ss, item, ',')) {
    const auto dash = item.find('-');
    if (dash == std::string::npos) {
      out.push_back(number(item));
    } else {
      const auto a = number(item.substr(0, dash)), b = number(item.substr(dash + 1));
      if (b < a) throw io::config_error("--seeds: empty range '" + item + "'");
      if (b - a >= max_batch_runs) throw io::config_error("--seeds: range '" + item + "' holds more than " + std::to_string(max_batch_runs) + " seeds");
      for (auto s = a;; ++s) {  // no wrap-around at the top of the range
        out.push_back(s);
        if (s == b) break;
      }
    }
    if (out.size() > max_batch_runs) throw io::config_error("--seeds: more than " + std::to_string(max_batch_runs) + " seeds");
  }
  if (out.empty()) throw io::config_error("--seeds: no seed given");
  return out;
}

volatile std::sig_atomic_t stop_requested = 0;
extern "C" void on_stop_signal(int) { stop_requested = 1; }

// "i/n" with 1 <= i <= n.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw io::config_error("--shard: '" + text + "' is not i/n (e.g. 3/8)");
  const auto i = parse_count("--shard", text.substr(0, slash)), n = parse_count("--shard", text.substr(slash + 1));
  if (n < 1 || i < 1 || i > n || n > max_batch_runs)
    throw io::config_error("--shard: '" + text + "' needs 1 <= i <= n <= " + std::to_string(max_batch_runs));
  return {static_cast<std::size_t>(i), static_cast<std::size_t>(n)};
}

}  // namespace

namespace {

/// Plans the run in `dir` (named `name`): left to another process holding it, skipped when its
/// `finished` file exists, resumed when its checkpoint and `part` file do, else started afresh with
/// `fresh` (a folder killed before its first checkpoint is cleared).
void plan_run(batch_plan& plan, const fs::path& dir, const std::string& name, const std::string& finished, const std::string& part,
              const std::vector<std::string>& fresh) {
  if (io::folder_lock::held_by_another(dir)) {  // a live run (of another batch) owns it
    ++plan.busy;
    spdlog::warn("batch: {} is in use by another process; left to it", dir.string());
    return;
  }
  if (fs::exists(dir / finished) && !fs::exists(dir / part)) {
    ++plan.skipped;
    return;
  }
  batch_job j{name, {"--log-level", "warn", "run"}};
  if (fs::exists(dir / "checkpoint.bin") && fs::exists(dir / part)) {
    j.args.insert(j.args.end(), {"--resume", dir.string()});
  } else {
    if (fs::exists(dir)) fs::remove_all(dir);  // killed before its first checkpoint: start again
    j.args.insert(j.args.end(), fresh.begin(), fresh.end());
  }
  plan.todo.push_back(std::move(j));
}

/// Runs the plan over MPI ranks when started by mpirun/srun, else as child processes.
batch_outcome execute(const std::function<batch_plan()>& make_plan, unsigned jobs, batch_plan& plan) {
  if (launched_by_mpi()) return run_jobs_mpi([&] { return plan = make_plan(); });
  plan = make_plan();
  return run_jobs_locally(plan, jobs);
}

int model_batch(const std::string& model_path, const std::vector<std::string>& varies, const std::vector<std::string>& sets,
                const std::vector<std::uint64_t>& seeds, const std::string& mcs, const std::string& out,
                std::pair<std::size_t, std::size_t> shard, unsigned jobs);

/// The grid of --vary KEY=A,B,C options: every combination, as --set assignments.
std::vector<std::vector<std::string>> grid_of(const std::vector<std::string>& varies) {
  std::vector<std::vector<std::string>> grid{{}};
  for (const auto& v : varies) {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
      throw io::config_error("--vary '" + v + "': expected key=value,value,... (e.g. potts.temperature=5,10,20)");
    std::vector<std::string> values;
    std::stringstream list(v.substr(eq + 1));
    for (std::string x; std::getline(list, x, ',');) {
      if (x.empty()) throw io::config_error("--vary '" + v + "': an empty value");
      values.push_back(x);
    }
    std::vector<std::vector<std::string>> next;
    for (const auto& point : grid)
      for (const auto& x : values) {
        auto p = point;
        p.push_back(v.substr(0, eq + 1) + x);
        next.push_back(std::move(p));
      }
    grid = std::move(next);
    if (grid.size() > max_batch_runs) throw io::config_error("--vary: more than " + std::to_string(max_batch_runs) + " points");
  }
  return grid;
}

/// A grid point's folder name: its assignments joined by '_' ("potts.temperature=5"), or "model".
std::string point_name(const std::vector<std::string>& point) {
  std::string n;
  for (const auto& a : point) n += (n.empty() ? "" : "_") + a;
  for (char& c : n)
    if (c == '/' || c == ' ' || c == '"' || c == '\\') c = '-';
  return n.empty() ? "model" : n;
}

}  // namespace

constexpr const char* batch_usage = R"(usage:
  cellpotts batch --preset NAME... | --all-presets [--seeds 1-10] [--jobs N] [--mcs N] [--set key=value]...
                  [--shard i/n] --out DIR
  cellpotts batch --model MODEL [--vary key=a,b,c]... [--seeds 1-10] [--set key=value]... [--jobs N] [--shard i/n] --out DIR
  mpirun -np N cellpotts batch ...   (the same, the runs spread over the ranks)
Runs every (preset or variation) x seed into DIR/<name>/seed-<n>/, resumable: finished runs are kept,
interrupted ones resume from their checkpoints. Exit 3 when some runs stopped at a detachment.
)";

int batch_command(const std::vector<std::string>& args) {
  if (printed_help(args, batch_usage)) return 0;
  std::vector<std::string> presets, sets, varies;
  std::string model_path;
  std::vector<std::uint64_t> seeds{1};
  std::string out, mcs;
  std::pair<std::size_t, std::size_t> shard{1, 1};
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw io::config_error(a + ": missing value");
      return args[++i];
    };
    if (a == "--preset") presets.push_back(next());
    else if (a == "--all-presets") {
      const auto& presetting = default_model_kind();
      if (!presetting.preset_names) throw io::config_error("--all-presets: the kind \"" + presetting.name + "\" has no presets");
      presets = presetting.preset_names();
    }
    else if (a == "--seeds") seeds = parse_seeds(next());
    else if (a == "--jobs") jobs = static_cast<unsigned>(std::max<std::uint64_t>(1, parse_count(a, next())));
    else if (a == "--mcs") {
      mcs = next();
      (void)parse_count(a, mcs);  // its range: the kind's check below
    }
    else if (a == "--set") sets.push_back(next());
    else if (a == "--model") model_path = next();
    else if (a == "--vary") varies.push_back(next());
    else if (a == "--out") out = next();
    else if (a == "--shard") shard = parse_shard(next());
    else throw io::config_error("unknown option '" + a + "'\n" + batch_usage);
  }
  if (!model_path.empty()) return model_batch(model_path, varies, sets, seeds, mcs, out, shard, jobs);
  if (!varies.empty()) throw io::config_error("--vary goes with --model (a model file); presets take --set");
  if (out.empty() || presets.empty()) throw io::config_error("cellpotts batch needs --out DIR and --preset NAME (or --all-presets)");
  if (presets.size() * seeds.size() > max_batch_runs)
    throw io::config_error("batch: " + std::to_string(presets.size() * seeds.size()) + " runs, more than " + std::to_string(max_batch_runs));
  // Presets are the kind's that runs without a model file; every combination is valid before
  // any child starts.
  const model_kind& kind = default_model_kind();
  if (!kind.check_run) throw io::config_error("--preset: the kind \"" + kind.name + "\" has no presets");
  for (const auto& p : presets) kind.check_run("", p, sets, mcs);
  auto make_plan = [&] {
    batch_plan plan;
    std::size_t position = 0;
    for (const auto& p : presets)
      for (auto seed : seeds) {
        // A shard takes every n-th run of the whole list: its runs never change between submissions.
        if (position++ % shard.second != shard.first - 1) continue;
        const fs::path dir = fs::path(out) / p / ("seed-" + std::to_string(seed));
        std::vector<std::string> fresh{"--preset", p, "--seed", std::to_string(seed), "--out", dir.string()};
        if (!mcs.empty()) fresh.insert(fresh.end(), {kind.length_option, mcs});
        for (const auto& s : sets) fresh.insert(fresh.end(), {"--set", s});
        plan_run(plan, dir, p + " seed " + std::to_string(seed), kind.completed_file, kind.completed_file + ".part", fresh);
      }
    if (shard.second > 1) spdlog::info("batch: shard {}/{}", shard.first, shard.second);
    return plan;
  };
  batch_plan plan;
  const batch_outcome done = execute(make_plan, jobs, plan);
  if (!done.reporter) return 0;
  spdlog::info("batch: {} completed, {} stopped by a detachment, {} failed, {} skipped, {} in use elsewhere", done.completed,
               done.stopped, done.failed, plan.skipped, plan.busy);
  if (done.interrupted) return 130;
  return done.failed || plan.busy ? 1 : (done.stopped ? 3 : 0);
}

namespace {

// `cellpotts batch --model MODEL`: every grid point × seed is `cellpotts run MODEL --set ... --seed
// N --out OUT/<point>/seed-<N>`; a run is complete when its cells.csv (a kind of its own: the
// kind's completed file) exists, resumed when its checkpoint and the .part file do.
int model_batch(const std::string& model_path, const std::vector<std::string>& varies, const std::vector<std::string>& sets,
                const std::vector<std::uint64_t>& seeds, const std::string& mcs, const std::string& out,
                std::pair<std::size_t, std::size_t> shard, unsigned jobs) {
  if (out.empty()) throw io::config_error("cellpotts batch --model needs --out DIR");
  const auto grid = grid_of(varies);
  if (grid.size() * seeds.size() > max_batch_runs)
    throw io::config_error("batch: " + std::to_string(grid.size() * seeds.size()) + " runs, more than " + std::to_string(max_batch_runs));
  const std::string model_abs = fs::absolute(model_path).string();
  if (!model::is_model_file(model_abs)) throw io::config_error(model_path + ": not a model file (a .xml, or a .toml with a [model] table)");
  // A kind of its own (model_kinds.hpp) runs with its own schema, counts and outputs.
  const std::string kind_name = kind_of_model_file(model_abs);
  const model_kind* kind = kind_name == "tissue" ? nullptr : &model_kind_named(kind_name, model_path);
  if (kind && !kind->check_run) throw io::config_error(model_path + ": the kind \"" + kind_name + "\" cannot be run by batch");
  for (const auto& point : grid) {  // every point is a valid model before any child starts
    auto all = sets;
    all.insert(all.end(), point.begin(), point.end());
    if (kind) {
      kind->check_run(model_abs, "", all, mcs);
      continue;
    }
    if (!mcs.empty()) all.push_back("potts.steps=" + mcs);
    (void)model::read_model_file(model_abs, all);
  }
  const std::string done_file = kind ? kind->completed_file : "cells.csv";
  const std::string part_file = done_file + ".part";
  const std::string length_option = kind ? kind->length_option : "--steps";
  auto make_plan = [&] {
    batch_plan plan;
    std::size_t position = 0;
    for (const auto& point : grid)
      for (auto seed : seeds) {
        if (position++ % shard.second != shard.first - 1) continue;
        const fs::path dir = fs::path(out) / point_name(point) / ("seed-" + std::to_string(seed));
        std::vector<std::string> fresh{model_abs, "--seed", std::to_string(seed), "--out", dir.string()};
        if (!mcs.empty()) fresh.insert(fresh.end(), {length_option, mcs});
        for (const auto& s : sets) fresh.insert(fresh.end(), {"--set", s});
        for (const auto& s : point) fresh.insert(fresh.end(), {"--set", s});
        plan_run(plan, dir, point_name(point) + " seed " + std::to_string(seed), done_file, part_file, fresh);
      }
    if (shard.second > 1) spdlog::info("batch: shard {}/{}", shard.first, shard.second);
    return plan;
  };
  batch_plan plan;
  const batch_outcome done = execute(make_plan, jobs, plan);
  if (!done.reporter) return 0;
  spdlog::info("batch: {} completed, {} stopped by a detachment, {} failed, {} skipped, {} in use elsewhere", done.completed,
               done.stopped, done.failed, plan.skipped, plan.busy);
  if (done.interrupted) return 130;
  return done.failed || plan.busy ? 1 : (done.stopped ? 3 : 0);
}

}  // namespace

batch_outcome run_jobs_locally(const batch_plan& plan, unsigned jobs) {
  const auto& todo = plan.todo;
  spdlog::info("batch: {} runs to do, {} already complete, {} at a time", todo.size(), plan.skipped, jobs);
  std::map<pid_t, std::string> running;
  std::size_t next_job = 0, completed = 0, stopped = 0, failed = 0;
  auto reap = [&] {
    int status = 0;
    const pid_t pid = ::wait(&status);
    if (pid <= 0) return;  // EINTR: a stop was requested
    if (stop_requested && WIFEXITED(status) && WEXITSTATUS(status) == 130) {
      running.erase(pid);
      return;
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const std::string name = running[pid];
    running.erase(pid);
    if (code == 0) ++completed;
    else if (code == 3) ++stopped, spdlog::warn("batch: {} stopped by a detachment", name);
    else ++failed, spdlog::error("batch: {} failed with exit code {}", name, code);
  };
  // SIGINT/SIGTERM: start nothing more, pass the signal on (each run checkpoints and exits
  // 130), wait for them, exit 130. No SA_RESTART, so that wait() returns to look at the flag.
  struct sigaction on_stop {};
  on_stop.sa_handler = on_stop_signal;
  sigemptyset(&on_stop.sa_mask);
  ::sigaction(SIGINT, &on_stop, nullptr);
  ::sigaction(SIGTERM, &on_stop, nullptr);
  bool forwarded = false;
  while ((next_job < todo.size() && !stop_requested) || !running.empty()) {
    if (stop_requested && !forwarded) {
      for (const auto& [pid, name] : running) ::kill(pid, SIGTERM);
      forwarded = true;
      spdlog::warn("batch: interrupted; stopping {} running run(s) (they checkpoint; repeat the command to resume)", running.size());
    }
    if (!stop_requested && next_job < todo.size() && running.size() < jobs) {
      const batch_job& j = todo[next_job++];
      std::vector<char*> argv;
      std::string self = "/proc/self/exe";
      argv.push_back(self.data());
      std::vector<std::string> copy = j.args;
      for (auto& s : copy) argv.push_back(s.data());
      argv.push_back(nullptr);
      const pid_t parent = ::getpid();
      const pid_t pid = ::fork();
      if (pid == 0) {
        // A run must not outlive its batch: SIGTERM when the parent dies (the run then
        // checkpoints and exits 130, and the next batch resumes it). If the parent died
        // before prctl took effect, stop now.
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (::getppid() != parent) _exit(130);
        ::execv("/proc/self/exe", argv.data());
        _exit(127);
      }
      if (pid < 0) throw io::io_error("batch: cannot start a run (fork failed)");
      running[pid] = j.name;
      continue;
    }
    reap();
  }
  batch_outcome o;
  o.completed = completed, o.stopped = stopped, o.failed = failed, o.interrupted = stop_requested != 0;
  return o;
}

}  // namespace cellpotts::cli
