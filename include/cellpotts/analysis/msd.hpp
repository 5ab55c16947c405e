// Mean square displacement of a set of tracks at time lags k·dt (docs/analysis.md §1).
//
// Conventions (write the one used into every output):
//   pooled     every overlapping window weighs 1 (celltrackR aggregate(squareDisplacement));
//   per_track  each track's time-averaged MSD, then the plain mean over tracks (trackpy imsd, then mean);
//   weighted   trackpy emsd: per-track MSDs weighted by the effective number of independent
//              measurements N(n, k) of Qian et al. (1991), corrected for gaps as trackpy does.
// Two engines compute the same sums: a direct loop over pairs (the reference) and an
// FFT correlation over each track's frame grid with a presence mask (O(n log n), exact for
// gaps). `method::automatic` picks the FFT for long tracks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cellpotts/analysis/tracks.hpp"

namespace cellpotts::analysis {

enum class msd_convention : std::uint8_t { pooled, per_track, weighted };
[[nodiscard]] const char* to_string(msd_convention c) noexcept;
[[nodiscard]] msd_convention msd_convention_from(const std::string& name);

enum class msd_method : std::uint8_t { automatic, direct, fft };

struct msd_options {
  msd_convention convention = msd_convention::pooled;
  std::int64_t max_lag = 0;   ///< in frames; 0: the longest lag present
  double tolerance = 1e-3;    ///< times must lie on the grid within tolerance·dt
  msd_method method = msd_method::automatic;
};

struct msd_row {
  std::int64_t lag;         ///< k
  double lag_time;          ///< k·dt
  double value;             ///< MSD in the chosen convention
  std::uint64_t windows;    ///< pairs of points k·dt apart, over all tracks
  std::size_t tracks;       ///< tracks with at least one such pair
  double effective_n;       ///< Σ N(n, k) (weighted convention), else windows
};

/// MSD at every lag 1..max_lag that has at least one window. `s.dt` must be set.
[[nodiscard]] std::vector<msd_row> msd(const track_set& s, const msd_options& o = {});

/// Per-track sums for lag k (index k): Σ|Δr|² and the number of pairs. Exposed so that
/// bootstraps can resample tracks without recomputing them.
struct track_sums {
  std::vector<double> sum;          ///< Σ |Δr|² at lag k
  std::vector<std::uint64_t> count; ///< pairs at lag k
  std::int64_t frames = 0;          ///< frames spanned (last − first + 1)
  std::size_t points = 0;
};
[[nodiscard]] track_sums square_displacement_sums(const track& tr, int dims, double dt, std::int64_t max_lag,
                                                  double tolerance, msd_method method);
/// Combines per-track sums in a convention (used by msd() and by the bootstrap).
[[nodiscard]] std::vector<msd_row> combine(const std::vector<const track_sums*>& sums, msd_convention c, double dt,
                                           std::int64_t max_lag);

/// trackpy's effective number of independent MSD measurements of one track of n frames at lag k.
[[nodiscard]] double effective_measurements(double n, double k) noexcept;

/// celltrackR variants (index lags, for gap-free tracks): non-overlapping windows
/// (max.overlap = 0) and displacements from each track's first point.
[[nodiscard]] std::vector<msd_row> msd_nonoverlapping(const track_set& s, std::int64_t max_lag);
[[nodiscard]] std::vector<msd_row> msd_prefix(const track_set& s, std::int64_t max_lag);

/// Mean |Δr| over overlapping windows at each lag (celltrackR aggregate(displacement)).
[[nodiscard]] std::vector<msd_row> mean_displacement(const track_set& s, std::int64_t max_lag, double tolerance = 1e-3);
/// Mean cosine between the first and the last step of every window of k steps
/// (celltrackR aggregate(overallDot normalised)); row k has lag_time (k − 1)·dt, k = 1 gives 1.
[[nodiscard]] std::vector<msd_row> direction_autocorrelation(const track_set& s, std::int64_t max_steps);

}  // namespace cellpotts::analysis
