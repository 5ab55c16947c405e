// Cell tracks: positions over time, one track per cell (or per simulation run).
//
// Times are real numbers on a regular sampling grid t = t0 + k·dt; a missing frame is a
// gap. Lags are keyed by the integer k of Δt = k·dt (within a tolerance), never by row
// offsets, so a gap is never merged into the next lag.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace cellpotts::analysis {

class analysis_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using point = std::array<double, 3>;

struct track {
  std::string id;
  std::vector<double> t;      ///< strictly increasing
  std::vector<point> r;       ///< positions (unused components 0)
  /// Optional per-frame polarization vectors (e.g. Π_L−N), same length as t, else empty.
  std::vector<point> polarization;
  [[nodiscard]] std::size_t size() const noexcept { return t.size(); }
};

struct track_set {
  std::vector<track> tracks;
  int dims = 2;       ///< 2: displacements in the (x, y) plane; 3: in space
  double dt = 0.0;    ///< sampling interval; 0: infer it
};

/// The sampling interval, inferred robustly: the smallest positive time step of any track,
/// accepted when it is within 1 % of the median step (clock jitter) or divides the median
/// an integer number of times, up to 16 (partly subsampled data). A step shorter than that
/// (a near-duplicate time stamp) is an analysis_error naming the track and the two times;
/// so is a set with no step at all. docs/analysis.md §11.
[[nodiscard]] double infer_interval(const track_set& s);

/// Integer frame of every point of a track: round((t − t0)/dt), checked to lie on the grid
/// within `tolerance`·dt; analysis_error naming the track and time otherwise.
[[nodiscard]] std::vector<std::int64_t> frames_of(const track& tr, double dt, double tolerance);

enum class gap_policy : std::uint8_t {
  time_lags,    ///< keep gaps: pairs count by their time difference (the default)
  split,        ///< cut tracks at gaps into separate tracks (celltrackR repairGaps "split")
  drop,         ///< drop tracks that have a gap
  interpolate,  ///< fill missing frames by linear interpolation
};

[[nodiscard]] const char* to_string(gap_policy g) noexcept;
[[nodiscard]] gap_policy gap_policy_from(const std::string& name);

/// Applies a gap policy; returns the new set and reports how many gaps were found.
struct gap_report {
  std::size_t gaps = 0, tracks_with_gaps = 0, tracks_dropped = 0, frames_interpolated = 0, tracks_after = 0;
};
[[nodiscard]] track_set apply_gap_policy(const track_set& s, gap_policy policy, double tolerance, gap_report* report = nullptr);

}  // namespace cellpotts::analysis
