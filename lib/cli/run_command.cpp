// `cellpotts run`: a model file of the generic tissue (model_command.cpp), or a model of a kind
// with its own schema (model_kinds.hpp), chosen by the file's `[model] kind`, by a resumed
// folder's config, or — with no model file — the kind that runs without one.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cellpotts/io/files.hpp"
#include "cellpotts/model/model_file.hpp"
#include "commands.hpp"
#include "model_kinds.hpp"

namespace fs = std::filesystem;

namespace cellpotts::cli {

namespace {

// Every option of `cellpotts run` takes one value, so the first word that neither is one nor
// follows one is the model file.
const std::string* model_file_argument(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i].rfind("--", 0) == 0) {
      ++i;
      continue;
    }
    return &args[i];
  }
  return nullptr;
}

const std::string* resumed_folder(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--resume") return &args[i + 1];
  return nullptr;
}

void print_usage() {
  std::fputs(model_run_usage(), stdout);
  for (const auto& k : model_kinds())
    std::printf("\nA model file of [model] kind = \"%s\", %s:\n%s", k.name.c_str(), k.summary.c_str(), k.run_usage.c_str());
}

}  // namespace

int run_command(const std::vector<std::string>& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    print_usage();
    return 0;
  }
  if (!args.empty() && args[0] == "--help-model-keys") return model_run_command(args);
  if (!args.empty() && args[0] == "--help-keys") {
    std::fputs(default_model_kind().describe_keys().c_str(), stdout);
    return 0;
  }
  if (const auto* dir = resumed_folder(args)) {
    if (fs::exists(fs::path(*dir) / "model.toml")) return model_run_command(args);
    const std::string kind = kind_of_run_folder(*dir);
    return (kind.empty() ? default_model_kind() : model_kind_named(kind, (fs::path(*dir) / "config.toml").string())).run(args);
  }
  if (const auto* file = model_file_argument(args); file && model::is_model_file(*file)) {
    const std::string kind = kind_of_model_file(*file);
    if (kind == "tissue") return model_run_command(args);
    return model_kind_named(kind, *file).run(args);
  }
  // No model file, or a configuration of the default kind's keys alone.
  return default_model_kind().run(args);
}

}  // namespace cellpotts::cli
