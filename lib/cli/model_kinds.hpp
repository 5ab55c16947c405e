// The kinds of model the commands run besides the generic tissue of model files
// (model_command.cpp): a model with its own schema, outputs and commands — `[model] kind =
// "NAME"` in a model file — registers itself here from its own folder, so that run, batch,
// analyze and the usage text name none of them. The registration is a static object in a
// source file compiled into the executable (a static library would drop it).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "cellpotts/analysis/tracks.hpp"

namespace cellpotts::cli {

/// What `cellpotts analyze RUN...` reads from run folders of a kind.
struct run_folder_options {
  double warmup = 1000;    ///< MCS discarded at the start
  std::string scale;       ///< "" (1), a number, or "auto"
  std::string position;    ///< the point followed ("" the kind's default)
  int dimensions = 2;      ///< 2: positions projected on the substrate plane; 3: in space
};
struct run_folder_tracks {
  analysis::track_set tracks;  ///< with dims set; dt left to the analysis
  std::vector<std::pair<std::string, analysis::track_set>> polarized;  ///< tracks carrying each polarization
  std::vector<std::pair<std::string, std::string>> settings;           ///< for summary.json (JSON values)
  std::string length_unit = "sites";
};

struct model_kind {
  std::string name;     ///< its `[model] kind`
  std::string summary;  ///< one line of `cellpotts --help`
  /// `cellpotts run` without a model file runs this kind (one kind at most).
  bool runs_without_a_model_file = false;
  /// `cellpotts run ARGS` (ARGS as given: the model file, --preset, --set, --seed, --out, --resume...).
  std::function<int(const std::vector<std::string>&)> run;
  std::string run_usage;                      ///< its lines of `cellpotts run --help`
  std::function<std::string()> describe_keys;  ///< `cellpotts run --help-keys`

  // cellpotts batch
  std::function<std::vector<std::string>()> preset_names;  ///< --all-presets (empty: none)
  /// Throws config_error when a run of these inputs would not start: the model file (or ""),
  /// the preset (or ""), the --set values, --mcs (or "").
  std::function<void(const std::string& model_file, const std::string& preset, const std::vector<std::string>& sets,
                     const std::string& mcs)>
      check_run;
  std::string completed_file;  ///< what a completed run leaves in its folder
  std::string length_option;   ///< the `run` option that sets a run's length

  /// `cellpotts analyze RUN...` (null: this kind's runs are analysed from their track files).
  std::function<run_folder_tracks(const std::vector<std::filesystem::path>&, const run_folder_options&)> read_run_folders;
  std::string analyze_usage;  ///< its lines of `cellpotts analyze --help` (--position's values)

  /// Further commands of the kind (`cellpotts NAME ARGS`), with their one-line summaries.
  struct command {
    std::string name, summary;
    std::function<int(const std::vector<std::string>&)> run;
  };
  std::vector<command> commands;
};

/// Adds a kind (at static initialisation); a second kind of the same name, or a second
/// default, is a programming error (std::logic_error).
bool register_model_kind(model_kind k);
[[nodiscard]] const std::vector<model_kind>& model_kinds();
/// A model file's kind, checked against the registered kinds (error naming file and line).
[[nodiscard]] std::string kind_of_model_file(const std::filesystem::path& path);
/// The kind named by a model file's `[model] kind`; config_error naming the allowed kinds.
[[nodiscard]] const model_kind& model_kind_named(const std::string& name, const std::string& where);
/// The kind `cellpotts run` runs without a model file; config_error when none is registered.
[[nodiscard]] const model_kind& default_model_kind();
/// The kind of a run folder: "tissue" (it holds model.toml), its config.toml's `[model] kind`,
/// or "" (a config.toml without one: the default kind's).
[[nodiscard]] std::string kind_of_run_folder(const std::filesystem::path& dir);

}  // namespace cellpotts::cli
