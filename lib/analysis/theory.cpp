#include "cellpotts/analysis/theory.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "cellpotts/analysis/tracks.hpp"

namespace cellpotts::analysis::theory {

double phi(double x) noexcept {
  if (x > 0.5) return x + std::expm1(-x);
  // Σ_{n≥2} (−x)^n / n!: alternating, converges fast for x ≤ 0.5.
  double term = x * x / 2, sum = 0;
  for (int n = 2; n < 30 && term != 0; ++n) {
    sum += term;
    term *= -x / (n + 1);
  }
  return sum;
}

double psi(double x) noexcept {
  if (x > 1.0) return 2.0 * (std::cosh(x) - 1.0) - x * x;
  // 2 Σ_{k≥2} x^{2k} / (2k)!
  const double x2 = x * x;
  double term = 2.0 * x2 * x2 / 24.0, sum = 0;
  for (int k = 2; k < 30 && term != 0; ++k) {
    sum += term;
    term *= x2 / ((2 * k + 1) * (2 * k + 2));
  }
  return sum;
}

double msd(double tau, double s) noexcept { return s * tau + (1 - s) * phi(tau); }

double slope(double tau, double s) noexcept {
  if (tau == 0) return s > 0 ? 1.0 : 2.0;
  const double dm = s - (1 - s) * std::expm1(-tau);
  return tau * dm / msd(tau, s);
}

double optimal_interval(double s) {
  if (!(s > 0 && s < 1)) throw analysis_error("optimal_interval: S must be in (0, 1), got " + std::to_string(s));
  // r(x) = ψ(x) − S φ(x): negative below the root, positive above (ψ/φ increases from 0).
  const auto r = [s](double x) { return psi(x) - s * phi(x); };
  double lo = 0.5 * std::sqrt(6 * s), hi = 2.0 * std::sqrt(6 * s) + 1.0;
  while (r(lo) > 0) lo /= 2;
  while (r(hi) < 0) hi *= 2;
  std::uintmax_t iterations = 200;
  const auto [a, b] = boost::math::tools::toms748_solve(r, lo, hi, boost::math::tools::eps_tolerance<double>(52), iterations);
  return 0.5 * (a + b);
}

double optimal_slope(double s) { return slope(optimal_interval(s), s); }

double power_law_interval(double s) noexcept { return power_law_tau_prefactor * std::pow(s, power_law_tau_exponent); }
double power_law_slope(double s) noexcept {
  return power_law_alpha_offset - power_law_alpha_prefactor * std::pow(s, power_law_alpha_exponent);
}
double small_s_interval(double s) noexcept { return std::sqrt(6 * s); }
double small_s_slope(double s) noexcept { return 2.0 - 1.633 * std::sqrt(s); }

}  // namespace cellpotts::analysis::theory
