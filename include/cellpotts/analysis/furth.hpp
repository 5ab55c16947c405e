// Fitting the classic (Eq. 1) and modified (Eq. 3) Fürth equations to an MSD curve, the
// authors' second-derivative recipe, and bootstrap confidence intervals over whole tracks.
//
//   classic  (Eq. 1): MSD = 2·d·D₁ [Δt − P(1 − e^{−Δt/P})]        (d = dimensions; 4D₁ in 2D)
//   modified (Eq. 3): MSD = 2D [Δt − P(1 − e^{−Δt/P})] + 2DS/(1 − S)·Δt
// Note the conventions: with S = 0, Eq. 3's D is twice Eq. 1's in 2D. Every modified fit
// also reports the plain long-time 2D diffusion coefficient D/(2(1 − S)).
// Least squares: Levenberg–Marquardt with D > 0, P > 0, 0 ≤ S < 1 enforced by projection,
// started from a profiled grid (D is linear given P and S); covariance σ²(JᵀWJ)⁻¹.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "cellpotts/analysis/msd.hpp"

namespace cellpotts::analysis {

enum class fit_weighting : std::uint8_t {
  none,      ///< ordinary least squares
  relative,  ///< weights 1/MSD² (every decade of lag counts alike)
  windows,   ///< weights ∝ number of windows behind each point
};
[[nodiscard]] const char* to_string(fit_weighting w) noexcept;
[[nodiscard]] fit_weighting fit_weighting_from(const std::string& name);

struct fit_window {
  double min_lag = 0.0;                                      ///< inclusive, time units
  double max_lag = std::numeric_limits<double>::infinity();  ///< inclusive
};

struct fit_input {
  std::vector<double> lag, value, windows;
  double sampling = 0.0;  ///< dt, for the identifiability flags
  int dims = 2;
};
/// The rows of an MSD table inside a window.
[[nodiscard]] fit_input fit_points(const std::vector<msd_row>& rows, const fit_window& w, double dt, int dims);

struct classic_fit {
  double D = 0, P = 0;            ///< Eq. 1 convention
  double se_D = 0, se_P = 0;      ///< naive (least-squares) standard errors
  double rss = 0;
  std::size_t points = 0;
  bool converged = false;
};

struct modified_fit {
  double D = 0, P = 0, S = 0;                  ///< Eq. 3 convention
  std::array<std::array<double, 3>, 3> covariance{};  ///< naive, of (D, P, S)
  double se_D = 0, se_P = 0, se_S = 0;
  double rss = 0;
  std::size_t points = 0;
  bool converged = false;
  std::vector<std::string> flags;  ///< identifiability warnings
  [[nodiscard]] double diffusion_2d() const noexcept { return D / (2 * (1 - S)); }
};

[[nodiscard]] classic_fit fit_classic(const fit_input& in, fit_weighting w = fit_weighting::none);
/// Starts from `start` if given (bootstrap), else from a classic fit and a profiled grid.
[[nodiscard]] modified_fit fit_modified(const fit_input& in, fit_weighting w = fit_weighting::none,
                                        const modified_fit* start = nullptr);

/// The authors' recipe: a line through log MSD″ (finite differences) gives D and P;
/// then a zero-intercept line through MSD − 2D[Δt − P(1 − e^{−Δt/P})] at the first
/// `short_points` lags gives 2DS/(1 − S).
struct second_derivative_fit {
  double D = 0, P = 0, S = 0;
  std::size_t points_used = 0;
  bool ok = false;
};
[[nodiscard]] second_derivative_fit fit_second_derivative(const std::vector<msd_row>& rows, const fit_window& w,
                                                          std::size_t short_points = 5);

/// Model values.
[[nodiscard]] double classic_model(double t, double d, double p, int dims) noexcept;
[[nodiscard]] double modified_model(double t, double d, double p, double s) noexcept;

/// Percentile bootstrap over whole tracks: resample tracks with replacement, recompute the
/// MSD in the same convention, refit. Deterministic for a seed.
struct interval {
  double low = 0, high = 0;
};
/// The tracks of resample `b` of `n` (indices, with replacement): one definition for every
/// bootstrap over tracks, so that the same seed draws the same tracks for every statistic.
[[nodiscard]] std::vector<std::size_t> bootstrap_picks(std::uint64_t seed, std::size_t b, std::size_t n);
/// The two-sided percentile interval of the finite values (sorts them; NaN for none).
[[nodiscard]] interval percentile_interval(std::vector<double>& values, double confidence);

struct bootstrap_result {
  interval D, P, S, diffusion_2d;
  std::size_t resamples = 0, failed = 0;
  double confidence = 0.95;
  std::uint64_t seed = 0;
};
[[nodiscard]] bootstrap_result bootstrap_modified(const std::vector<track_sums>& per_track, msd_convention c, double dt,
                                                  int dims, const fit_window& window, fit_weighting w,
                                                  const modified_fit& point, std::size_t resamples, std::uint64_t seed,
                                                  double confidence = 0.95);

}  // namespace cellpotts::analysis
