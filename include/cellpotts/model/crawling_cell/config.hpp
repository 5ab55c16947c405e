// The run configuration of `cellpotts run`: every parameter of docs/model.md, with validation.
//
// Read from TOML; overridden by `--set key=value` (value in TOML syntax); written back
// resolved (every key, with provenance) into the run's config.toml. An unknown key, a
// wrong type or an out-of-range value is a config_error naming the source, the key, the
// value and what is allowed (io::config_error).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cellpotts/io/files.hpp"
#include "cellpotts/model/crawling_cell/simulation.hpp"

namespace cellpotts::model {

enum class detachment_policy : std::uint8_t { stop, go_on };

struct run_config {
  simulation_params model{};
  std::uint64_t seed = 1;
  std::uint64_t mcs = 100000;
  std::uint64_t record_every = 50;      ///< trajectory row every k MCS (and at MCS 0)
  std::uint64_t snapshot_every = 0;     ///< 0: only the final state
  std::uint64_t checkpoint_every = 10000;  ///< 0: never
  detachment_policy on_detachment = detachment_policy::stop;
  std::string preset = "default";       ///< the preset the run started from (provenance)
};

/// The built-in default: the paper's cell R = 15, φ = 0.10, λ_F = 200, cc3d variant.
[[nodiscard]] run_config default_config();

/// The paper's 36 parameter sets, named like "R15-phi0.10-lambda200".
[[nodiscard]] std::vector<std::string> preset_names();
/// Applies a preset's R, φ and λ_F to `c`; config_error for an unknown name.
void apply_preset(run_config& c, std::string_view name);

/// Applies a TOML document to `c` (only the keys it holds). `source` names it in errors.
void apply_toml(run_config& c, std::string_view toml_text, std::string_view source);
/// Reads a TOML file and applies it; config_error naming the file on any problem.
void apply_file(run_config& c, const std::string& path);
/// Applies one `key=value` override (`cell.radius=10`, `potts.sampler="uniform"`).
void apply_override(run_config& c, std::string_view assignment);
/// Sets an integer key from a command-line flag, checked against the key's range exactly as
/// a config file's value is (so that config.toml can always hold it); `source` names the flag.
void set_count(run_config& c, std::string_view key, std::uint64_t v, std::string_view source);
/// The same check without setting anything (values passed on to child runs).
void check_count(std::string_view key, std::uint64_t v, std::string_view source);
/// Checks relations between keys that no single key can (lattice large enough for the cell,
/// and small enough for this machine's available memory).
void validate(const run_config& c);

/// The resolved configuration as TOML: every key, plus a [provenance] table that
/// apply_toml accepts and ignores.
[[nodiscard]] std::string to_toml(const run_config& c);

/// Every known key with its type, default and allowed range, one per line.
[[nodiscard]] std::string describe_keys();

}  // namespace cellpotts::model
