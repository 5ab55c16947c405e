// The short-cut acceptance test against its definition u < exp(−ΔE/T): the same answer for
// every draw, including the draws next to exp(−ΔE/T) and next to the two short cuts' own
// thresholds, where a wrong bound or a margin too thin would show.
#include <cmath>
#include <limits>

#include "cellpotts/core/random.hpp"
#include "cellpotts/mc/acceptance.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;

namespace {

// Draws of the generator's grid (multiples of 2^-53 in [0, 1)) within `ulps` steps of v,
// and the doubles right beside v.
template <class F>
void around(double v, int ulps, F&& f) {
  if (!(v >= 0.0 && v < 1.0)) return;
  const double grid = std::ldexp(std::round(std::ldexp(v, 53)), -53);
  for (int k = -ulps; k <= ulps; ++k) {
    const double u = grid + k * 0x1.0p-53;
    if (u >= 0.0 && u < 1.0) f(u);
  }
  for (double w : {std::nextafter(v, 0.0), v, std::nextafter(v, 1.0)})
    if (w >= 0.0 && w < 1.0) f(w);
}

}  // namespace

TEST_CASE("uphill_acceptance gives the reference's answer for every draw", "[mc][acceptance]") {
  cp::rng g(2026);
  long mismatches = 0, short_cuts = 0, short_accepts = 0, checked = 0;
  auto check = [&](double de, double t, double u) {
    ++checked;
    const cp::uphill_acceptance accept(t);
    if (accept(de, u) != cp::accepts_uphill_reference(de, t, u)) ++mismatches;
    if (accept.rejects_at_once(de, u)) ++short_cuts;
    if (accept.accepts_at_once(de, u)) ++short_accepts;
    if (accept.accepts_at_once(de, u) && accept.rejects_at_once(de, u)) ++mismatches;
  };
  // ΔE/T over 12 decades at temperatures over 6 (T = 10 and 100 are the demos' and the paper's).
  auto draw = [&](double& de, double& t) {
    t = std::pow(10.0, -2.0 + 6.0 * cp::uniform01(g));
    de = t * std::pow(10.0, -9.0 + 12.0 * cp::uniform01(g));
  };
  SECTION("random energies, temperatures and draws") {
    for (int i = 0; i < 1'000'000; ++i) {
      double de, t;
      draw(de, t);
      check(de, t, cp::uniform01(g));
    }
    CHECK(short_cuts > 200'000);     // rejected at once: 27 % of these draws
    CHECK(short_accepts > 600'000);  // accepted at once: 73 % of them
  }
  SECTION("draws next to exp(-dE/T) and next to the short cuts' thresholds") {
    for (int i = 0; i < 200'000; ++i) {
      double de, t;
      draw(de, t);
      around(std::exp(-de / t), 3, [&](double u) { check(de, t, u); });
      const double x = de / t, q = cp::uphill_acceptance::taylor_bound(x);
      around((1.0 + cp::uphill_acceptance::margin) / q, 3, [&](double u) { check(de, t, u); });
      around(cp::uphill_acceptance::lower_factor(x) * (1.0 - cp::uphill_acceptance::margin) / q, 3, [&](double u) { check(de, t, u); });
    }
    CHECK(checked > 2'000'000);
  }
  SECTION("edges: dE/T = 0, tiny, huge, infinite; u = 0") {
    const double inf = std::numeric_limits<double>::infinity();
    for (double t : {1e-3, 1.0, 10.0, 3.0, 1e5})
      for (double de : {5e-324, 1e-300, 1e-16, 0.5, 1.0, 2.0, 745.0, 7450.0, 1e200, 1e300, inf})
        for (double u : {0.0, 0x1.0p-53, 1e-300, 0.25, 0.5, 1.0 - 0x1.0p-53}) check(de, t, u);
  }
  CHECK(mismatches == 0);
}

TEST_CASE("acceptance: at T = 0 (metropolis::quench, CompuCell3D's Anneal) every uphill copy is rejected", "[mc][acceptance]") {
  const cp::uphill_acceptance zero(0.0);
  for (double de : {5e-324, 1e-300, 1e-16, 0.5, 1.0, 745.0, 1e300, std::numeric_limits<double>::infinity()})
    for (double u : {0.0, 0x1.0p-53, 1e-300, 0.25, 0.5, 1.0 - 0x1.0p-53}) CHECK_FALSE(zero(de, u));
}
