// Speed over finite intervals and shape polarization against motion (docs/analysis.md §4–5).
//
// Mean speed ⟨u⟩_δ = ⟨|r(τ + δ) − r(τ)|⟩/δ over all windows of all tracks, with its
// relative error ε = σ(|u|)/⟨|u|⟩. For tracks that carry a polarization vector Π per frame
// (the `polarization` member), the angle θ between Π(τ) and the displacement over
// [τ, τ + δ] (signed, in the substrate plane), ξ = ⟨cos θ⟩/⟨|sin θ|⟩, ⟨cos θ⟩, the standard
// deviation of θ and the circular one √(−2 ln R̄), and the parallel speed
// u∥ = Π̂·(r(τ + δ) − r(τ))/δ with the unit vector Π̂. Frames with |Π| below a threshold have
// no direction and are excluded (counted). Every statistic is a ratio of sums over windows,
// kept per track (`speed_sums`, `polarization_sums`) so that a bootstrap over tracks
// (`bootstrap_motion`) recombines resampled tracks without revisiting their windows; the
// statistics of all tracks are the same combination with every track once.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cellpotts/analysis/furth.hpp"
#include "cellpotts/analysis/tracks.hpp"

namespace cellpotts::analysis {

struct speed_row {
  std::int64_t lag;
  double delta;            ///< lag·dt
  double mean_speed;       ///< ⟨|u|⟩_δ
  double sd_speed;         ///< σ(|u|)
  double relative_error;   ///< ε = σ/⟨|u|⟩
  std::uint64_t windows;
};
[[nodiscard]] std::vector<speed_row> mean_speed(const track_set& s, const std::vector<std::int64_t>& lags,
                                                double tolerance = 1e-3);

struct polarization_row {
  std::int64_t lag;
  double delta;
  double mean_cos, mean_abs_sin, xi;     ///< ξ = ⟨cos θ⟩/⟨|sin θ|⟩
  double sd_angle, circular_sd;          ///< of the signed angle, and √(−2 ln R̄)
  double mean_parallel_speed;            ///< ⟨u∥⟩ with the unit vector Π̂
  double rms_parallel_speed;             ///< √⟨u∥²⟩ (sign-free: converges as δ → 0)
  double mean_norm;                      ///< ⟨|Π|⟩ over the windows used
  std::uint64_t windows, excluded;       ///< used; dropped (|Π| < threshold or no displacement)
  double speed_norm_r;                   ///< Pearson r of (|Π(τ)|, |u|) over the windows with a finite Π
  std::uint64_t pairs;                   ///< those windows (|Π| = 0 included: the clouds of Figs. 6–7)
};
[[nodiscard]] std::vector<polarization_row> polarization_statistics(const track_set& s,
                                                                    const std::vector<std::int64_t>& lags,
                                                                    double threshold, double tolerance = 1e-3);

/// Sums over one track's windows at one lag.
struct speed_sums {
  std::uint64_t windows = 0;
  double u = 0, u2 = 0;  ///< Σ|u|, Σ|u|²
};
struct polarization_sums {
  std::uint64_t windows = 0, excluded = 0;
  double cos = 0, abs_sin = 0, sin = 0, theta = 0, theta2 = 0, parallel = 0, parallel2 = 0, norm = 0;
  std::uint64_t pairs = 0;                            ///< windows with a finite |Π|
  double pn = 0, pn2 = 0, pu = 0, pu2 = 0, pnu = 0;   ///< Σ|Π|, Σ|Π|², Σ|u|, Σ|u|², Σ|Π||u| over them
};
/// [track][lag index] for the lags given.
using speed_sums_table = std::vector<std::vector<speed_sums>>;
using polarization_sums_table = std::vector<std::vector<polarization_sums>>;
[[nodiscard]] speed_sums_table speed_sums_per_track(const track_set& s, const std::vector<std::int64_t>& lags,
                                                    double tolerance = 1e-3);
[[nodiscard]] polarization_sums_table polarization_sums_per_track(const track_set& s, const std::vector<std::int64_t>& lags,
                                                                  double threshold, double tolerance = 1e-3);
/// 0, 1, …, n − 1: every track of `s` once (the picks of the plain statistics).
[[nodiscard]] std::vector<std::size_t> every_track_of(const track_set& s);
/// The rows of the tracks `picks` (indices into the table, repeats allowed: a resample), at
/// the lags the table was made for; lags without a window are left out.
[[nodiscard]] std::vector<speed_row> combine_speed(const speed_sums_table& t, const std::vector<std::size_t>& picks,
                                                   const std::vector<std::int64_t>& lags, double dt);
[[nodiscard]] std::vector<polarization_row> combine_polarization(const polarization_sums_table& t,
                                                                 const std::vector<std::size_t>& picks,
                                                                 const std::vector<std::int64_t>& lags, double dt);

/// Percentile intervals of the speed and polarization statistics over whole tracks (runs),
/// with the resamples of `bootstrap_modified` (same seed: the same tracks drawn), at the fixed
/// lags of the point estimate — conditional on its δ grid and Δt_opt. Per kind, also the δ at
/// which ξ peaks over the grid (the position argument of the paper's Fig. 4).
struct speed_interval_row {
  std::int64_t lag = 0;
  interval mean_speed, relative_error;
};
struct polarization_interval_row {
  std::int64_t lag = 0;
  interval xi, sd_angle, mean_norm, mean_parallel_speed, speed_norm_r;
};
struct motion_bootstrap {
  std::vector<speed_interval_row> speed;
  std::vector<std::pair<std::string, std::vector<polarization_interval_row>>> polarization;
  std::vector<std::pair<std::string, interval>> xi_peak_delta;
  std::size_t resamples = 0;
  double confidence = 0.95;
  std::uint64_t seed = 0;
};
[[nodiscard]] motion_bootstrap bootstrap_motion(const speed_sums_table& speed,
                                                const std::vector<std::pair<std::string, polarization_sums_table>>& kinds,
                                                const std::vector<std::int64_t>& lags, double dt, std::size_t resamples,
                                                std::uint64_t seed, double confidence = 0.95);
/// The δ of the grid at which ξ is largest (finite values only; NaN without one).
[[nodiscard]] double xi_peak_delta(const std::vector<polarization_row>& rows) noexcept;

/// Per-window (|Π(τ)|, |u|, θ) at one lag: the clouds of the paper's Figs. 6D and 7A.
struct speed_polarization_point {
  double norm_polarization, speed;
  double angle;  ///< signed θ from Π(τ) to the displacement (NaN when either is zero or Π is NaN)
};
[[nodiscard]] std::vector<speed_polarization_point> speed_against_polarization(const track_set& s, std::int64_t lag,
                                                                               double tolerance = 1e-3);

// The paper's five polarization vectors from its compartments: model/crawling_cell/tracks.hpp.

}  // namespace cellpotts::analysis
