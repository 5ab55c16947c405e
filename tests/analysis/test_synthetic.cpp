// Synthetic anisotropic-OU tracks: their MSD is the modified Fürth equation with the
// D, P, S they were made with, and the bootstrap confidence intervals cover them.
#include <cmath>

#include "cellpotts/analysis/furth.hpp"
#include "cellpotts/analysis/synthetic.hpp"
#include "support/catch.hpp"

namespace a = cellpotts::analysis;

TEST_CASE("AOU tracks: the pooled MSD follows the modified Fürth equation", "[analysis][synthetic]") {
  const a::aou_parameters p{2.0, 1.0, 0.2, 0.5, 0.1, 20000};
  const auto s = a::generate_aou(p, 8, 5);
  const auto rows = a::msd(s, {a::msd_convention::pooled, 100});
  double worst = 0;
  for (const auto& r : rows) worst = std::fmax(worst, std::fabs(r.value / a::modified_model(r.lag_time, 2.0, 1.0, 0.2) - 1));
  INFO("largest relative deviation over lags 0.1..10: " << worst);
  CHECK(worst < 0.05);  // statistical error of 8 x 20000 points
}

TEST_CASE("AOU tracks: bootstrap intervals over tracks cover the true D, P, S", "[analysis][synthetic][bootstrap]") {
  // 40 independent data sets of 12 tracks; 90 % percentile intervals from 200 resamples.
  // With true coverage 0.9, fewer than 30 of 40 covering has probability 0.7 %.
  const a::aou_parameters p{1.0, 2.0, 0.1, 0.5, 0.2, 1500};
  const a::fit_window window{0.0, 20.0};
  int cover_d = 0, cover_p = 0, cover_s = 0;
  constexpr int sets = 40;
  for (int k = 0; k < sets; ++k) {
    const auto s = a::generate_aou(p, 12, 1000 + k);
    std::vector<a::track_sums> sums;
    for (const auto& tr : s.tracks) sums.push_back(a::square_displacement_sums(tr, 2, s.dt, 100, 1e-3, a::msd_method::direct));
    std::vector<const a::track_sums*> ptr;
    for (const auto& x : sums) ptr.push_back(&x);
    const auto rows = a::combine(ptr, a::msd_convention::pooled, s.dt, 100);
    const auto fit = a::fit_modified(a::fit_points(rows, window, s.dt, 2), a::fit_weighting::relative);
    const auto ci = a::bootstrap_modified(sums, a::msd_convention::pooled, s.dt, 2, window, a::fit_weighting::relative,
                                          fit, 200, 77 + k, 0.90);
    cover_d += ci.D.low <= p.D && p.D <= ci.D.high;
    cover_p += ci.P.low <= p.P && p.P <= ci.P.high;
    cover_s += ci.S.low <= p.S && p.S <= ci.S.high;
  }
  INFO("coverage of 90% intervals: D " << cover_d << "/40, P " << cover_p << "/40, S " << cover_s << "/40");
  CHECK(cover_d >= 30);
  CHECK(cover_p >= 30);
  CHECK(cover_s >= 30);
}

TEST_CASE("the bootstrap is deterministic for a seed", "[analysis][bootstrap]") {
  const auto s = a::generate_aou({1.0, 2.0, 0.1, 0.5, 0.2, 500}, 6, 3);
  std::vector<a::track_sums> sums;
  for (const auto& tr : s.tracks) sums.push_back(a::square_displacement_sums(tr, 2, s.dt, 50, 1e-3, a::msd_method::direct));
  std::vector<const a::track_sums*> ptr;
  for (const auto& x : sums) ptr.push_back(&x);
  const auto fit = a::fit_modified(a::fit_points(a::combine(ptr, a::msd_convention::pooled, s.dt, 50), {0, 10}, s.dt, 2));
  const auto one = a::bootstrap_modified(sums, a::msd_convention::pooled, s.dt, 2, {0, 10}, a::fit_weighting::none, fit, 50, 9);
  const auto two = a::bootstrap_modified(sums, a::msd_convention::pooled, s.dt, 2, {0, 10}, a::fit_weighting::none, fit, 50, 9);
  CHECK(one.D.low == two.D.low);
  CHECK(one.S.high == two.S.high);
  CHECK(one.D.low < fit.D);
  CHECK(fit.D < one.D.high);
}
