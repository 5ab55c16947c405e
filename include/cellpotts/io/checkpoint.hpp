// Checkpoints of `cellpotts run`: the complete state of a simulation (lattice, field,
// targets, counters, random-generator state, boundary-set order) plus what the driver needs
// to continue its outputs byte for byte. Binary, versioned, checksummed, written atomically.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "cellpotts/model/simulation.hpp"

namespace cellpotts::io {

struct checkpoint {
  model::simulation::state state;
  std::uint64_t trajectory_bytes = 0;  ///< size of the trajectory file when the state was taken
  std::uint64_t trajectory_hash = 0;   ///< content_hash of those bytes
  double wall_seconds = 0.0;           ///< run time spent before the state was taken
  std::string config_toml;             ///< the resolved configuration of the run
};

void write_checkpoint(const std::filesystem::path& path, const checkpoint& c);
/// io_error naming the file when it is missing, truncated, corrupt, of another version, or
/// when a field is out of its range (the state's consistency with a lattice is checked by
/// model::simulation::restore).
[[nodiscard]] checkpoint read_checkpoint(const std::filesystem::path& path);
/// The same from the bytes of a checkpoint file; `path` names it in errors.
[[nodiscard]] checkpoint parse_checkpoint(std::string_view bytes, const std::filesystem::path& path);

}  // namespace cellpotts::io
