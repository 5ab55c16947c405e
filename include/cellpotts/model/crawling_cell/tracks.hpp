// The paper's cell's trajectories read back for the analysis: the trajectory.csv that
// `cellpotts run` writes (model/crawling_cell/output.hpp writes it; this header is its reader, so
// the format has one owner), the five polarization vectors of Eq. 10 from its compartments,
// and run folders loaded as the analysis's track sets in one call (what `cellpotts analyze
// RUN...` does).
#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cellpotts/analysis/tracks.hpp"
#include "cellpotts/io/files.hpp"

namespace cellpotts::model {

/// The five polarization vectors of Eq. 10 from compartment centres of mass.
enum class polarization_kind : std::uint8_t { l_n, l_cn, c_n, cn_n, c_cn };
inline constexpr polarization_kind all_polarization_kinds[] = {polarization_kind::l_n, polarization_kind::l_cn,
                                                               polarization_kind::c_n, polarization_kind::cn_n,
                                                               polarization_kind::c_cn};
[[nodiscard]] const char* to_string(polarization_kind k) noexcept;

/// A simulated cell's compartments over time (from a run's trajectory.csv).
struct compartment_track {
  analysis::track cell;  ///< the whole cell's centre of mass
  std::vector<analysis::point> nucleus, cytoplasm, lamellipodium, body;
  std::vector<double> v_nucleus, v_cytoplasm;
};
/// Π_kind(τ) projected on the substrate plane, per frame.
[[nodiscard]] std::vector<analysis::point> polarization_vectors(const compartment_track& c, polarization_kind k);

struct run_reading {
  double warmup = 1000;  ///< MCS discarded at the start (the paper: 1000)
  double scale = 1.0;    ///< positions are divided by this (R gives the paper's units)
};

/// A run too short to analyse (fewer than 3 rows after the warm-up, e.g. it detached early).
class short_run_error : public io::config_error {
 public:
  using io::config_error::config_error;
};

/// One run as a compartment track (times in MCS). config_error naming the file, line and
/// column on a missing column, a NaN position after the warm-up, or too few rows.
[[nodiscard]] compartment_track read_run(const std::filesystem::path& run_dir, const run_reading& r);
/// The same from a trajectory.csv stream; `path` names it in errors, `id` names the track.
[[nodiscard]] compartment_track read_run_trajectory(std::istream& in, const std::filesystem::path& path, const std::string& id,
                                                    const run_reading& r);

/// cell.radius from a run's config.toml (for --scale auto).
[[nodiscard]] double run_radius(const std::filesystem::path& run_dir);

/// Which point of the cell is followed.
enum class followed_point : std::uint8_t { cell, body };

/// The inputs of load_runs by name, as the command line and Python give them: the followed
/// point ("cell" or "body"; "" is "cell") and the length scale ("" is 1, "auto" is 0 — R from
/// the first run's config.toml —, else a number > 0). config_error naming `key` otherwise.
[[nodiscard]] followed_point followed_point_named(std::string_view name, std::string_view key);
[[nodiscard]] double length_scale_named(std::string_view text, std::string_view key);

/// Run folders of one parameter set as the analysis's inputs: the tracks of the followed point
/// (projected on the substrate plane: dims 2) and, per polarization kind, the whole cell's
/// tracks carrying that polarization vector ("L-N", …). A run that ended before the warm-up
/// is left out and counted (config_error when it is the only one, or when none is left).
struct loaded_runs {
  analysis::track_set tracks;
  std::vector<std::pair<std::string, analysis::track_set>> polarized;
  std::size_t runs = 0, too_short = 0;
  std::vector<std::string> left_out;  ///< why each short run was left out
};
/// `scale` 0 takes R from the first run's config.toml (the paper's units).
[[nodiscard]] loaded_runs load_runs(const std::vector<std::filesystem::path>& run_dirs, double warmup, double scale,
                                    followed_point point = followed_point::cell);

}  // namespace cellpotts::model
