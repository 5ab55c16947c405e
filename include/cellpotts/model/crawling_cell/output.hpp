// What `cellpotts run` writes for the crawling cell, on top of the generic writers:
// trajectory.csv rows of its five compartments (through run/trajectory.hpp's format), the
// snapshots (a .vti with the F-actin field; a PNG like the paper's Fig. 2: a top view above a
// vertical section through the cell, coloured by compartment, centred on the cell), and the
// run's checkpoint (the simulation's sections plus "run": where the trajectory stood, the wall
// time, the resolved configuration).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/model/crawling_cell/simulation.hpp"

namespace cellpotts::model {

/// trajectory.csv: `mcs`, then V_, x_, y_, z_ for each of these (unwrapped centres of mass
/// in lattice units; `nan` for an empty compartment).
inline constexpr const char* trajectory_compartments[] = {"nucleus", "cytoplasm", "lamellipodium", "body", "cell"};
[[nodiscard]] std::string trajectory_header();
[[nodiscard]] std::string trajectory_row(const cell_record& r);

void write_vti(const std::filesystem::path& path, const simulation& sim);
void write_snapshot_png(const std::filesystem::path& path, const simulation& sim, int scale = 3);

/// Where a run's outputs stood when its checkpoint was taken.
struct run_position {
  std::uint64_t trajectory_bytes = 0;                     ///< size of the trajectory file
  std::uint64_t trajectory_hash = io::content_hash_basis;  ///< content_hash of those bytes
  double wall_seconds = 0.0;                              ///< run time spent before
  std::string config_toml;                                ///< the resolved configuration
};
struct run_checkpoint {
  io::checkpoint_archive state;  ///< for simulation::restore
  run_position position;
};

void write_run_checkpoint(const std::filesystem::path& path, const simulation& sim, const run_position& at);
/// io_error naming the file when it is missing, corrupt, of another format or model, or a
/// section is malformed (the state's fit to a model is checked by simulation::restore).
[[nodiscard]] run_checkpoint read_run_checkpoint(const std::filesystem::path& path);

}  // namespace cellpotts::model
