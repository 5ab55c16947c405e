// cellpotts: the command-line driver. Parsing and I/O live in lib/io; physics in the headers.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <ios>
#include <string>
#include <vector>

#include "cellpotts/analysis/tracks.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/logging.hpp"
#include "cellpotts/version.hpp"
#include "batch.hpp"
#include "commands.hpp"
#include "model_kinds.hpp"

namespace {
constexpr const char* usage = R"(cellpotts — cellular Potts simulations of migrating cells

usage: cellpotts [--log-level LEVEL] COMMAND [ARGS]
commands:
  run        run a model file, or the model that runs without one (cellpotts run --help)
  convert    a model file (CompuCell3D XML or TOML) written out as a resolved TOML model file
  batch      many runs (presets x seeds) on many cores; repeat to resume
  analyze    analyze runs or cell tracks (cellpotts analyze --help)
  compare    one point per parameter set from several analyses (the paper's Fig. 6)
  theory     the optimal interval: theory --S VALUE | theory --table
  version    print the version
)";

// The usage with the commands of the registered kinds of model, and the kinds.
std::string full_usage() {
  std::string u = usage;
  for (const auto& k : cellpotts::cli::model_kinds())
    for (const auto& c : k.commands) u += "  " + c.name + std::string(c.name.size() < 11 ? 11 - c.name.size() : 1, ' ') + c.summary + "\n";
  u += "kinds of model (a model file's [model] kind):\n  tissue\n             any tissue of the generic pieces (cellpotts run --help-model-keys)\n";
  for (const auto& k : cellpotts::cli::model_kinds())
    u += "  " + k.name + "\n             " + k.summary + (k.runs_without_a_model_file ? ";\n             `cellpotts run` without a model file runs it" : "") + "\n";
  return u;
}
}

namespace cellpotts::cli {

int dispatch(std::vector<std::string> args) {
  std::string level = "info";
  try {
    while (!args.empty() && args[0] == "--log-level") {
      if (args.size() < 2) throw cellpotts::io::config_error("--log-level: missing value");
      level = args[1];
      args.erase(args.begin(), args.begin() + 2);
    }
    cellpotts::io::configure_logging(level);
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      std::fputs(full_usage().c_str(), args.empty() ? stderr : stdout);
      return args.empty() ? 2 : 0;
    }
    const std::string command = args[0];
    args.erase(args.begin());
    if (command == "run") return run_command(args);
    if (command == "analyze") return analyze_command(args);
    if (command == "theory") return theory_command(args);
    if (command == "compare") return compare_command(args);
    if (command == "batch") return batch_command(args);
    if (command == "convert") return convert_command(args);
    if (command == "version") {
      std::printf("cellpotts %s\n", cellpotts::version_string);
      return 0;
    }
    for (const auto& k : cellpotts::cli::model_kinds())
      for (const auto& c : k.commands)
        if (c.name == command) return c.run(args);
    throw cellpotts::io::config_error("unknown command '" + command + "'\n" + full_usage());
  } catch (const std::exception& e) {
    return report_failure(e);
  }
}

int report_failure(const std::exception& e) {
  // Bad input (a config, an option, a data file) is 2; I/O failures 4; anything else 1.
  // Messages quote outside input: printable() keeps them valid text on any terminal.
  const bool io = dynamic_cast<const cellpotts::io::io_error*>(&e) || dynamic_cast<const std::filesystem::filesystem_error*>(&e) ||
                  dynamic_cast<const std::ios_base::failure*>(&e);
  const bool bad_input = dynamic_cast<const cellpotts::io::config_error*>(&e) || dynamic_cast<const std::invalid_argument*>(&e) ||
                         dynamic_cast<const cellpotts::analysis::analysis_error*>(&e);
  std::fprintf(stderr, "cellpotts: %s%s\n", io ? "I/O error: " : "error: ", cellpotts::io::printable(e.what()).c_str());
  return io ? 4 : bad_input ? 2 : 1;
}

}  // namespace cellpotts::cli

int main(int argc, char** argv) { return cellpotts::cli::dispatch({argv + 1, argv + argc}); }
