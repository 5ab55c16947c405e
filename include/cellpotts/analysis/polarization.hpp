// Speed over finite intervals and shape polarization against motion (docs/analysis.md §4–5).
//
// Mean speed ⟨u⟩_δ = ⟨|r(τ + δ) − r(τ)|⟩/δ over all windows of all tracks, with its
// relative error ε = σ(|u|)/⟨|u|⟩. For tracks that carry a polarization vector Π per frame
// (the `polarization` member), the angle θ between Π(τ) and the displacement over
// [τ, τ + δ] (signed, in the substrate plane), ξ = ⟨cos θ⟩/⟨|sin θ|⟩, ⟨cos θ⟩, the standard
// deviation of θ and the circular one √(−2 ln R̄), and the parallel speed
// u∥ = Π̂·(r(τ + δ) − r(τ))/δ with the unit vector Π̂. Frames with |Π| below a threshold have
// no direction and are excluded (counted).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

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
};
[[nodiscard]] std::vector<polarization_row> polarization_statistics(const track_set& s,
                                                                    const std::vector<std::int64_t>& lags,
                                                                    double threshold, double tolerance = 1e-3);

/// Per-window pairs (|Π(τ)|, |u|) at one lag: the clouds of the paper's Figs. 6–7.
struct speed_polarization_point {
  double norm_polarization, speed;
};
[[nodiscard]] std::vector<speed_polarization_point> speed_against_polarization(const track_set& s, std::int64_t lag,
                                                                               double tolerance = 1e-3);

// The paper's five polarization vectors from its compartments: model/crawling_tracks.hpp.

}  // namespace cellpotts::analysis
