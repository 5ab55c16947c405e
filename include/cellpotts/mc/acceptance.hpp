// The Metropolis acceptance of an uphill copy, u < exp(−ΔE/T) for ΔE > 0, decided without the
// division and the exponential whenever cheap bounds on both sides settle it. The answer is the
// reference's for every (ΔE, T, u), so trajectories do not change; only the cost does.
#pragma once

#include <cmath>

namespace cellpotts {

/// The definition: accept when the uniform draw u ∈ [0, 1) falls below exp(−ΔE/T).
[[nodiscard]] inline bool accepts_uphill_reference(double de, double temperature, double u) noexcept {
  return u < std::exp(-de / temperature);
}

/// Same answer as accepts_uphill_reference, mostly without the division and std::exp. For
/// x > 0, e^x = q(x) + R with q(x) = 1 + x + x²/2 + x³/6 + x⁴/24 + x⁵/120 its Taylor polynomial
/// and 0 < R ≤ e^x·x⁶/720 (Lagrange), so (1 − x⁶/720)/q(x) ≤ exp(−x) < 1/q(x):
///  - a draw with u·q(x) ≥ 1 + 10⁻¹² lies above exp(−x): rejected at once;
///  - a draw with u·q(x) < (1 − x⁶/720)·(1 − 10⁻¹²) lies below it: accepted at once (a bound
///    that is empty, being negative, from x ≈ 3 on).
/// The margin covers every rounding on the way: x taken as ΔE·(1/T) instead of ΔE/T (2 ulp,
/// and d ln q / d ln x ≤ 5, so ≤ 10 ulp in q), the terms of q and of x⁶ (a few ulp), libm's
/// exp (< 1 ulp) — all below 10⁻¹⁴. Only the draws in the band between the bounds (of
/// relative width ≈ x⁶/720) pay for the division and std::exp.
class uphill_acceptance {
 public:
  explicit uphill_acceptance(double temperature = 1.0) noexcept
      : temperature_(temperature), inverse_(1.0 / temperature) {}
  [[nodiscard]] double temperature() const noexcept { return temperature_; }

  [[nodiscard, gnu::always_inline]] bool operator()(double de, double u) const noexcept {
    // x and u·q(x) are computed once: the two short cuts inline to the same expressions.
    if (rejects_at_once(de, u)) return false;
    if (accepts_at_once(de, u)) return true;
    return accepts_uphill_reference(de, temperature_, u);
  }

  /// The short cuts alone: true when u·q(ΔE/T) ≥ 1 + margin (u = 0 with q = ∞ gives NaN:
  /// false), and when u·q(ΔE/T) < (1 − (ΔE/T)⁶/720)·(1 − margin).
  [[nodiscard]] bool rejects_at_once(double de, double u) const noexcept { return u * taylor_bound(de * inverse_) >= 1.0 + margin; }
  [[nodiscard]] bool accepts_at_once(double de, double u) const noexcept {
    const double x = de * inverse_;
    return u * taylor_bound(x) < lower_factor(x) * (1.0 - margin);
  }
  static constexpr double margin = 1e-12;
  /// q(x) by Estrin's scheme: three levels instead of Horner's five.
  [[nodiscard]] static double taylor_bound(double x) noexcept {
    const double x2 = x * x;
    return (1.0 + x) + x2 * ((0.5 + x * (1.0 / 6.0)) + x2 * (1.0 / 24.0 + x * (1.0 / 120.0)));
  }
  /// 1 − x⁶/720: exp(−x) ≥ lower_factor(x)/q(x).
  [[nodiscard]] static double lower_factor(double x) noexcept {
    const double x2 = x * x;
    return 1.0 - x2 * x2 * x2 * (1.0 / 720.0);
  }

 private:
  double temperature_;
  double inverse_;
};

}  // namespace cellpotts
