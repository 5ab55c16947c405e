// Fürth fits and the optimal interval: celltrackR's recipe on TCells, exact roots, the
// cancellation-free forms, and the second-derivative recipe on exact model curves.
#include <cmath>

#include "cellpotts/analysis/furth.hpp"
#include "cellpotts/analysis/theory.hpp"
#include "support/catch.hpp"
#include "support/reference_data.hpp"

namespace a = cellpotts::analysis;
namespace th = cellpotts::analysis::theory;
namespace t = cellpotts::testing;

TEST_CASE("TCells: classic and modified Fürth fits equal celltrackR's vignette recipe", "[analysis][furth]") {
  auto s = t::read_tracks("TCells.csv");
  for (auto& tr : s.tracks)
    for (auto& x : tr.t) x /= 60.0;  // minutes, as in the recipe
  s.dt = a::infer_interval(s);
  const auto rows = a::msd(s);
  const auto in = a::fit_points(rows, {0.0, 5.0 - 1e-9}, s.dt, 2);  // lags < 5 min: i = 1..12
  REQUIRE(in.lag.size() == 12);
  const auto ref = t::read_table(t::test_data("reference/celltrackR/TCells_furth_fit_vignette_recipe.csv"));
  const auto c = a::fit_classic(in, a::fit_weighting::none);
  CHECK(c.converged);
  CHECK(t::relative_difference(c.D, ref["D_um2_per_min"][0]) < 1e-6);
  CHECK(t::relative_difference(c.P, ref["P_min"][0]) < 1e-6);
  CHECK(t::relative_difference(c.rss, ref["rss"][0]) < 1e-6);
  CHECK(t::relative_difference(c.se_D, ref["D_se"][0]) < 1e-4);
  CHECK(t::relative_difference(c.se_P, ref["P_se"][0]) < 1e-4);
  const auto m = a::fit_modified(in, a::fit_weighting::none);
  CHECK(t::relative_difference(m.D, ref["D_um2_per_min"][1]) < 1e-5);
  CHECK(t::relative_difference(m.P, ref["P_min"][1]) < 1e-5);
  // S is weakly determined here (its SE exceeds it); R's nls stops at a relative tolerance
  // of 1e-5, so we ask for S to 1e-4 and for a residual sum no larger than nls's.
  CHECK(t::relative_difference(m.S, ref["S"][1]) < 1e-4);
  CHECK(m.rss <= ref["rss"][1] * (1 + 1e-12));
  CHECK(t::relative_difference(m.rss, ref["rss"][1]) < 1e-6);
  CHECK(m.diffusion_2d() == Approx(m.D / (2 * (1 - m.S))));
}

TEST_CASE("fits recover the parameters of exact model curves", "[analysis][furth]") {
  a::fit_input in;
  in.sampling = 0.01;
  for (int k = 1; k <= 300; ++k) {
    const double lag = 0.01 * k;
    in.lag.push_back(lag);
    in.value.push_back(a::modified_model(lag, 3.0, 0.4, 0.15));
    in.windows.push_back(1000.0 - k);
  }
  for (auto w : {a::fit_weighting::none, a::fit_weighting::relative, a::fit_weighting::windows}) {
    const auto f = a::fit_modified(in, w);
    CHECK(f.D == Approx(3.0).epsilon(1e-8));
    CHECK(f.P == Approx(0.4).epsilon(1e-8));
    CHECK(f.S == Approx(0.15).epsilon(1e-8));
    CHECK(f.flags.empty());
  }
  // With S = 0 the modified fit flags S at its bound; Eq. 3's D is twice Eq. 1's in 2D.
  for (auto& v : in.value) v = 0;
  for (std::size_t i = 0; i < in.lag.size(); ++i) in.value[i] = a::classic_model(in.lag[i], 1.5, 0.4, 2);
  const auto c = a::fit_classic(in);
  CHECK(c.D == Approx(1.5).epsilon(1e-8));
  const auto m = a::fit_modified(in);
  CHECK(m.D == Approx(3.0).epsilon(1e-6));
  CHECK(m.S < 1e-6);
  CHECK(!m.flags.empty());
  // The authors' second-derivative recipe on an exact curve.
  std::vector<a::msd_row> rows;
  for (int k = 1; k <= 200; ++k) {
    const double lag = 0.01 * k;
    rows.push_back({k, lag, a::modified_model(lag, 3.0, 0.4, 0.15), 1, 1, 1});
  }
  const auto sd = a::fit_second_derivative(rows, {0.0, 1.0}, 3);
  REQUIRE(sd.ok);
  CHECK(sd.D == Approx(3.0).epsilon(1e-3));
  CHECK(sd.P == Approx(0.4).epsilon(1e-3));
  CHECK(sd.S == Approx(0.15).epsilon(2e-2));
}

TEST_CASE("the optimal interval by root-finding", "[analysis][theory]") {
  CHECK(th::optimal_interval(0.0946) == Approx(0.6725).margin(5e-5));
  CHECK(th::optimal_interval(3.902e-4) == Approx(0.0480).margin(5e-5));
  // It maximises α: the slope is lower on either side.
  for (double s : {1e-8, 1e-4, 0.0946, 0.5, 0.9}) {
    const double x = th::optimal_interval(s), best = th::slope(x, s);
    CHECK(th::slope(x * 0.999, s) < best);
    CHECK(th::slope(x * 1.001, s) < best);
    CHECK(th::optimal_slope(s) == Approx(best));
  }
  // Small-S limits, and the paper's power law: 13 % off at its own S, above 2 for S < 5e-5.
  CHECK(th::optimal_interval(1e-10) == Approx(th::small_s_interval(1e-10)).epsilon(1e-4));
  CHECK(th::optimal_slope(1e-10) == Approx(th::small_s_slope(1e-10)).epsilon(1e-8));
  CHECK(th::power_law_interval(3.902e-4) / th::optimal_interval(3.902e-4) == Approx(1.13).margin(0.01));
  CHECK(th::power_law_slope(4e-5) > 2.0);
  CHECK(th::optimal_slope(4e-5) < 2.0);
  CHECK_THROWS_AS(th::optimal_interval(0.0), a::analysis_error);
}

TEST_CASE("m and alpha are cancellation-free where the printed forms fail", "[analysis][theory]") {
  // Against long-double evaluations of the series, far below Δτ = 0.01.
  for (double x : {1e-9, 1e-6, 1e-3, 0.3, 0.7, 2.0, 30.0}) {
    long double phi = 0, term = static_cast<long double>(x) * x / 2;
    for (int n = 2; n < 60; ++n) phi += term, term *= -static_cast<long double>(x) / (n + 1);
    if (x > 1) phi = static_cast<long double>(x) + std::expm1(-static_cast<long double>(x));
    CHECK(th::phi(x) == Approx(static_cast<double>(phi)).epsilon(1e-14));
    const long double psi = 2 * (std::cosh(static_cast<long double>(x)) - 1) - static_cast<long double>(x) * x;
    if (x > 1e-3) CHECK(th::psi(x) == Approx(static_cast<double>(psi)).epsilon(1e-9));
  }
  CHECK(th::psi(1e-6) == Approx(1e-24 / 12).epsilon(1e-10));
  CHECK(th::slope(1e-8, 0.0) == Approx(2.0).epsilon(1e-7));
  CHECK(th::slope(1e-8, 0.1) == Approx(1.0).epsilon(1e-6));
  // The printed form loses everything: x − (1 − S)(1 − e^{−x}) at x = 1e-9, S = 0.
  const double printed = 1e-9 - (1 - std::exp(-1e-9));
  CHECK(std::fabs(printed - 5e-19) / 5e-19 > 1e-3);
  CHECK(th::msd(1e-9, 0.0) == Approx(5e-19).epsilon(1e-8));
}
