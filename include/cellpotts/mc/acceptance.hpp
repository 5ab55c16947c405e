// The Metropolis acceptance of an uphill copy, u < exp(−x) for x = ΔE/T > 0, decided without
// the exponential whenever a cheap bound settles it. The answer is the reference's for every
// (x, u), so trajectories do not change; only the cost does.
#pragma once

#include <cmath>

namespace cellpotts {

/// The definition: accept when the uniform draw u ∈ [0, 1) falls below exp(−x).
[[nodiscard]] inline bool accepts_uphill_reference(double x, double u) noexcept { return u < std::exp(-x); }

/// Same answer as accepts_uphill_reference. For x > 0, e^x exceeds its Taylor polynomial
/// q(x) = 1 + x + x²/2 + x³/6 + x⁴/24 + x⁵/120, so exp(−x) < 1/q(x): a draw with u·q(x) ≥ 1 + 10⁻¹²
/// is above exp(−x) however the terms round (a few ulp, and libm's exp within 1 ulp, are far
/// inside the 10⁻¹² margin) and is rejected at once. Only the rest pays for std::exp. Most
/// uphill attempts of a cold tissue are rejected (x ≈ 2 ⇒ 86 % of draws take the short path).
[[nodiscard]] inline bool accepts_uphill(double x, double u) noexcept {
  const double q = 1.0 + x * (1.0 + x * (0.5 + x * (1.0 / 6.0 + x * (1.0 / 24.0 + x * (1.0 / 120.0)))));
  if (u * q >= 1.0 + 1e-12) return false;  // u = 0 with q = ∞ gives NaN: falls through, exact
  return accepts_uphill_reference(x, u);
}

}  // namespace cellpotts
