// The short-cut acceptance test against its definition u < exp(−x): the same answer for every
// draw, including the draws next to exp(−x) and next to the short cut's own threshold, where a
// wrong bound or a margin too thin would show.
#include <cmath>
#include <limits>

#include "cellpotts/core/random.hpp"
#include "cellpotts/mc/acceptance.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;

namespace {

double q_of(double x) {  // the Taylor polynomial of e^x the short cut divides by
  return 1.0 + x * (1.0 + x * (0.5 + x * (1.0 / 6.0 + x * (1.0 / 24.0 + x * (1.0 / 120.0)))));
}

// Draws of the generator's grid (multiples of 2^-53 in [0, 1)) within `ulps` steps of v.
template <class F>
void around(double v, int ulps, F&& f) {
  if (!(v >= 0.0 && v < 1.0)) return;
  const double grid = std::ldexp(std::round(std::ldexp(v, 53)), -53);
  for (int k = -ulps; k <= ulps; ++k) {
    const double u = grid + k * 0x1.0p-53;
    if (u >= 0.0 && u < 1.0) f(u);
    const double w = std::nextafter(v, k < 0 ? 0.0 : 1.0);  // and the exact neighbours of v
    if (w >= 0.0 && w < 1.0) f(w);
  }
}

}  // namespace

TEST_CASE("accepts_uphill gives the reference's answer for every draw", "[mc][acceptance]") {
  cp::rng g(2026);
  long mismatches = 0, short_cuts = 0, checked = 0;
  auto check = [&](double x, double u) {
    ++checked;
    if (cp::accepts_uphill(x, u) != cp::accepts_uphill_reference(x, u)) ++mismatches;
    if (u * q_of(x) >= 1.0 + 1e-12) ++short_cuts;
  };
  SECTION("random x over 12 decades and random draws") {
    for (int i = 0; i < 1'000'000; ++i) {
      const double x = std::pow(10.0, -9.0 + 12.0 * cp::uniform01(g));  // 1e-9 … 1e3
      check(x, cp::uniform01(g));
    }
    CHECK(short_cuts > 200'000);  // the short cut is taken (27 % of these draws)
  }
  SECTION("draws next to exp(-x) and next to the short cut's threshold") {
    for (int i = 0; i < 200'000; ++i) {
      const double x = std::pow(10.0, -9.0 + 12.0 * cp::uniform01(g));
      around(std::exp(-x), 3, [&](double u) { check(x, u); });
      around((1.0 + 1e-12) / q_of(x), 3, [&](double u) { check(x, u); });
    }
    CHECK(checked > 2'000'000);
  }
  SECTION("edges: x = 0, tiny, huge, infinite; u = 0") {
    const double inf = std::numeric_limits<double>::infinity();
    for (double x : {0.0, 5e-324, 1e-300, 1e-16, 0.5, 1.0, 2.0, 745.0, 746.0, 1e200, 1e300, inf})
      for (double u : {0.0, 0x1.0p-53, 1e-300, 0.25, 0.5, 1.0 - 0x1.0p-53}) check(x, u);
  }
  CHECK(mismatches == 0);
}
