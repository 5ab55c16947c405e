// Reading the trajectory.csv of `cellpotts run` back as tracks for the analysis.
#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <string>

#include "cellpotts/analysis/polarization.hpp"
#include "cellpotts/io/files.hpp"

namespace cellpotts::io {

struct run_reading {
  double warmup = 1000;  ///< MCS discarded at the start (the paper: 1000)
  double scale = 1.0;    ///< positions are divided by this (R gives the paper's units)
};

/// A run too short to analyse (fewer than 3 rows after the warm-up, e.g. it detached early).
class short_run_error : public config_error {
 public:
  using config_error::config_error;
};

/// One run as a compartment track (times in MCS). config_error naming the file, line and
/// column on a missing column, a NaN position after the warm-up, or too few rows.
[[nodiscard]] analysis::compartment_track read_run(const std::filesystem::path& run_dir, const run_reading& r);
/// The same from a trajectory.csv stream; `path` names it in errors, `id` names the track.
[[nodiscard]] analysis::compartment_track read_run_trajectory(std::istream& in, const std::filesystem::path& path,
                                                              const std::string& id, const run_reading& r);

/// cell.radius from a run's config.toml (for --scale auto).
[[nodiscard]] double run_radius(const std::filesystem::path& run_dir);

}  // namespace cellpotts::io
