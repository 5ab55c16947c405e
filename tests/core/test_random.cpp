#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;

TEST_CASE("rng: fixed reference values make the stream portable", "[random]") {
  // xoshiro256** seeded through SplitMix64, values from an independent Python
  // implementation of both algorithms: any change of the generator or its seeding fails here.
  cp::rng g(0);
  CHECK(g() == 11091344671253066420ULL);
  CHECK(g() == 13793997310169335082ULL);
  cp::rng h(12345);
  for (int i = 0; i < 999; ++i) h();
  CHECK(h() == 4376237175366653112ULL);
  CHECK(cp::rng::stream(5, 0)() != cp::rng::stream(5, 1)());
  cp::rng saved(42);
  const auto state = saved.state();
  const auto a = saved();
  saved.set_state(state);
  CHECK(saved() == a);
}

TEST_CASE("uniform_below is uniform and in range", "[random]") {
  cp::rng g(1);
  constexpr int bins = 7, draws = 70000;
  std::vector<double> count(bins, 0);
  for (int i = 0; i < draws; ++i) {
    const auto k = cp::uniform_below(g, bins);
    REQUIRE(k < bins);
    count[k] += 1;
  }
  double chi2 = 0;
  for (double c : count) chi2 += (c - draws / bins) * (c - draws / bins) / (draws / bins);
  CHECK(chi2 < 22.5);  // chi-square with 6 dof: P(> 22.5) = 0.001
  for (int i = 0; i < 1000; ++i) REQUIRE(cp::uniform_below(g, 1) == 0);
}

TEST_CASE("uniform_digits: the digits of uniform_below over their product, from the same draws", "[random]") {
  // The oracle is uniform_below(g, n) itself: its result, cut into mixed-radix digits by
  // division, must be what uniform_digits returns, and both must consume the same draws.
  // {3, 5, 2^59} rejects one draw in 16 (2^64 mod n = 2^60), so the rare branch is exercised.
  auto check = [](const auto& radix, int draws, std::uint64_t seed) {
    std::uint64_t n = 1;
    for (auto r : radix) n *= r;
    cp::rng a(seed), b(seed);
    int mismatches = 0;
    for (int i = 0; i < draws; ++i) {
      auto m = cp::uniform_below(a, n);
      const auto d = cp::uniform_digits(b, radix, n);
      for (std::size_t k = radix.size(); k-- > 0;) {
        mismatches += d[k] != m % radix[k];
        m /= radix[k];
      }
      mismatches += !(a == b);
    }
    return mismatches;
  };
  CHECK(check(std::array<std::uint64_t, 3>{100, 100, 8}, 200000, 1) == 0);
  CHECK(check(std::array<std::uint64_t, 4>{120, 120, 31, 18}, 200000, 2) == 0);
  CHECK(check(std::array<std::uint64_t, 3>{3, 5, std::uint64_t{1} << 59}, 200000, 3) == 0);
  CHECK(check(std::array<std::uint64_t, 2>{1, 7}, 1000, 4) == 0);
  // Jointly uniform: chi-square over the 60 cells of {3, 4, 5}.
  cp::rng g(9);
  constexpr int cells = 60, draws = 120000;
  std::vector<double> count(cells, 0);
  for (int i = 0; i < draws; ++i) {
    const auto d = cp::uniform_digits(g, std::array<std::uint64_t, 3>{3, 4, 5}, 60);
    count[(d[0] * 4 + d[1]) * 5 + d[2]] += 1;
  }
  double chi2 = 0;
  for (double c : count) chi2 += (c - draws / cells) * (c - draws / cells) / (draws / cells);
  CHECK(chi2 < 104.0);  // chi-square with 59 dof: P(> 104) < 0.001
}

TEST_CASE("uniform01 is in [0, 1) and uniform01_open_low in (0, 1]", "[random]") {
  cp::rng g(2);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = cp::uniform01(g), v = cp::uniform01_open_low(g);
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    REQUIRE(v > 0.0);
    REQUIRE(v <= 1.0);
    sum += u;
  }
  CHECK(sum / 100000 == Approx(0.5).margin(0.005));
}

TEST_CASE("geometric_failures has mean (1-p)/p and variance (1-p)/p^2", "[random]") {
  cp::rng g(3);
  for (double p : {0.02, 0.3, 0.9}) {
    constexpr int n = 200000;
    double s = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
      const double k = static_cast<double>(cp::geometric_failures(g, p));
      s += k;
      s2 += k * k;
    }
    const double mean = s / n, var = s2 / n - mean * mean;
    const double em = (1 - p) / p, ev = (1 - p) / (p * p);
    INFO("p = " << p);
    CHECK(std::fabs(mean - em) < 5 * std::sqrt(ev / n));
    CHECK(var == Approx(ev).epsilon(0.05));
  }
  CHECK(cp::geometric_failures(g, 1.0) == 0);
}

TEST_CASE("standard_normal has mean 0 and variance 1", "[random]") {
  cp::rng g(4);
  double s = 0, s2 = 0;
  constexpr int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = cp::standard_normal(g);
    s += x;
    s2 += x * x;
  }
  CHECK(std::fabs(s / n) < 5 / std::sqrt(double(n)));
  CHECK(s2 / n == Approx(1.0).epsilon(0.02));
}
