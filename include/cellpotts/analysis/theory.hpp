// The modified Fürth equation in natural units (docs/analysis.md §2–3, paper Eqs. 4 and 12).
//
//   m(x) = x − (1 − S)(1 − e^{−x}) = S·x + (1 − S)·φ(x),   φ(x) = x + expm1(−x)
//   α(x) = x·m′(x)/m(x),   m′(x) = S − (1 − S)·expm1(−x)
// Everything is evaluated without cancellation (series where the printed forms lose
// precision). The optimal interval maximises α; dα/dx = 0 is, after multiplying by e^x/(1−S),
//   S·φ(x) = ψ(x),   ψ(x) = 4 sinh²(x/2) − x² = 2(cosh x − 1) − x²,
// solved by bracketing root-finding (Boost.Math TOMS 748). The paper's power laws are kept
// only as documented constants.
#pragma once

namespace cellpotts::analysis::theory {

/// φ(x) = x + e^{−x} − 1 ≥ 0, accurate for every x ≥ 0.
[[nodiscard]] double phi(double x) noexcept;
/// ψ(x) = 2(cosh x − 1) − x² ≥ 0, accurate for every x ≥ 0.
[[nodiscard]] double psi(double x) noexcept;

/// Natural-unit MSD m(Δτ) = Δτ − (1 − S)(1 − e^{−Δτ}).
[[nodiscard]] double msd(double tau, double s) noexcept;
/// Its log-log slope α(Δτ) = Δτ·m′/m (→ 1 as Δτ → 0 when S > 0, → 2 when S = 0).
[[nodiscard]] double slope(double tau, double s) noexcept;

/// Δτ_opt(S): the interval of the largest log-log slope; S in (0, 1).
[[nodiscard]] double optimal_interval(double s);
/// α_opt(S) = α(Δτ_opt(S), S).
[[nodiscard]] double optimal_slope(double s);

/// The paper's fitted power laws (documented constants, not used for results).
inline constexpr double power_law_tau_prefactor = 1.932, power_law_tau_exponent = 0.455;
inline constexpr double power_law_alpha_offset = 2.022, power_law_alpha_prefactor = 1.115, power_law_alpha_exponent = 0.397;
[[nodiscard]] double power_law_interval(double s) noexcept;
[[nodiscard]] double power_law_slope(double s) noexcept;
/// Small-S limits: Δτ_opt → √(6S), α_opt → 2 − 1.633·√S (exactly 2 − 4√(2/3)·√S / … see docs).
[[nodiscard]] double small_s_interval(double s) noexcept;
[[nodiscard]] double small_s_slope(double s) noexcept;

}  // namespace cellpotts::analysis::theory
