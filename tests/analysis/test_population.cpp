// Per-cell fits, distribution summaries and permutation tests (docs/analysis.md §12).
#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>

#include "cellpotts/analysis/population.hpp"
#include "cellpotts/analysis/synthetic.hpp"
#include "cellpotts/analysis/theory.hpp"
#include "cellpotts/core/random.hpp"
#include "support/catch.hpp"

using namespace cellpotts;
using namespace cellpotts::analysis;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// A population whose cells have known D, P, S: ln D ~ N(0, σ_D²), ln P ~ N(ln 2, σ_P²),
// S ~ U(s_low, s_high). The per-cell truths are returned beside the tracks.
struct known_population {
  std::vector<aou_parameters> truth;
  track_set tracks;
};
known_population make_population(std::size_t cells, double sigma_d, double sigma_p, double s_low, double s_high,
                                 double d_median, std::uint64_t seed) {
  known_population k;
  rng g = rng::stream(seed, 1u << 20);
  for (std::size_t i = 0; i < cells; ++i) {
    aou_parameters p;
    p.D = d_median * std::exp(sigma_d * standard_normal(g));
    p.P = 2.0 * std::exp(sigma_p * standard_normal(g));
    p.S = s_low + (s_high - s_low) * uniform01(g);
    p.dt = 0.2;
    p.points = 2000;
    k.truth.push_back(p);
  }
  k.tracks = generate_aou_population(k.truth, seed);
  return k;
}

std::vector<double> truth_of(const known_population& k, double aou_parameters::*m) {
  std::vector<double> v;
  for (const auto& p : k.truth) v.push_back(p.*m);
  return v;
}

}  // namespace

TEST_CASE("quantiles and summaries equal numpy's (linear, ddof = 1)", "[analysis][population]") {
  // numpy 1.24.2 (Debian 12): np.quantile(x, f) and np.std(x, ddof=1) of this sample.
  const std::vector<double> x{3.1, -0.5, 2.2, 7.9, 0.0, 4.4, 1.25, 9.0, 2.2, 5.5, -3.0};
  const auto d = summarize(x);
  CHECK(d.n == 11);
  CHECK_THAT(d.min, WithinAbs(-3.0, 1e-15));
  CHECK_THAT(d.q05, WithinAbs(-1.75, 1e-12));
  CHECK_THAT(d.q25, WithinAbs(0.625, 1e-12));
  CHECK_THAT(d.median, WithinAbs(2.2, 1e-12));
  CHECK_THAT(d.q75, WithinAbs(4.95, 1e-12));
  CHECK_THAT(d.q95, WithinAbs(8.45, 1e-12));
  CHECK_THAT(d.max, WithinAbs(9.0, 1e-15));
  CHECK_THAT(d.sd, WithinRel(3.601950229326532, 1e-12));
  CHECK(std::isnan(d.log_mean));  // not all positive
  const std::vector<double> with_nan{1.0, NAN, 4.0, INFINITY};
  const auto e = summarize(with_nan);
  CHECK(e.n == 2);
  CHECK_THAT(e.log_mean, WithinAbs(std::log(2.0), 1e-15));
  CHECK(std::isnan(summarize(std::vector<double>{}).median));
}

TEST_CASE("exact permutation p-values equal a brute force over all label assignments", "[analysis][population]") {
  const std::vector<double> a{1.3, 2.9, 0.4, 3.8, 2.2}, b{0.1, 0.9, -0.4, 1.7, 0.6, 1.1};
  for (auto stat : {two_sample_statistic::median_difference, two_sample_statistic::mean_difference}) {
    // Oracle: every bit mask of 11 labels with 5 ones (a different enumeration from the code's).
    std::vector<double> pooled(a);
    pooled.insert(pooled.end(), b.begin(), b.end());
    const double observed = std::abs(two_sample_value(a, b, stat));
    std::size_t hits = 0, total = 0;
    for (unsigned mask = 0; mask < (1u << pooled.size()); ++mask) {
      if (std::popcount(mask) != static_cast<int>(a.size())) continue;
      std::vector<double> x, y;
      for (std::size_t i = 0; i < pooled.size(); ++i) ((mask >> i) & 1u ? x : y).push_back(pooled[i]);
      ++total;
      if (std::abs(two_sample_value(x, y, stat)) >= observed * (1 - 1e-12)) ++hits;
    }
    const auto r = permutation_test(a, b, stat, 100000, 1);
    CHECK(r.exact);
    CHECK(r.permutations == total);
    CHECK(total == 462);
    CHECK_THAT(r.p_value, WithinAbs(static_cast<double>(hits) / static_cast<double>(total), 1e-15));
    // Monte Carlo with fewer relabellings than splits: close to the exact value, never 0.
    const auto mc = permutation_test(a, b, stat, 400, 3);
    CHECK_FALSE(mc.exact);
    CHECK_THAT(mc.p_value, WithinAbs(r.p_value, 0.05));
  }
  const auto far = permutation_test(std::vector<double>{10, 11, 12, 13, 14, 15, 16, 17, 18, 19},
                                    std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, two_sample_statistic::mean_difference,
                                    999, 5);
  CHECK_FALSE(far.exact);
  CHECK(far.p_value == 1.0 / 1000.0);  // (1 + 0)/(1 + N): never 0
  CHECK_THROWS_AS(permutation_test(std::vector<double>{}, std::vector<double>{1.0}, two_sample_statistic::median_difference, 10, 1),
                  analysis_error);
  CHECK_THROWS_AS(permutation_test(std::vector<double>{-1.0}, std::vector<double>{1.0}, two_sample_statistic::log_mean_ratio, 10, 1),
                  analysis_error);
}

TEST_CASE("the permutation test rejects at its nominal rate when two samples share a population", "[analysis][population]") {
  rng g = rng::stream(99, 0);
  std::size_t rejected = 0;
  const std::size_t trials = 300;
  for (std::size_t t = 0; t < trials; ++t) {
    std::vector<double> a(15), b(20);
    for (auto& x : a) x = std::exp(standard_normal(g));
    for (auto& x : b) x = std::exp(standard_normal(g));
    if (permutation_test(a, b, two_sample_statistic::median_difference, 999, t).p_value <= 0.05) ++rejected;
  }
  // Binomial(300, ≤ 0.05): mean ≤ 15, sd 3.8; a test that rejected 0 or 2× as often fails.
  CHECK(rejected >= 4);
  CHECK(rejected <= 27);
}

TEST_CASE("per-track fits of equal cells: centred on the truth, with the estimation noise as spread", "[analysis][population]") {
  const auto k = make_population(200, 0.0, 0.0, 0.15, 0.15, 1.0, 7);
  const auto pop = fit_per_track(k.tracks);
  CHECK(pop.fitted + pop.flagged == 200);
  CHECK_THAT(pop.reference_persistence, WithinRel(2.0, 0.1));
  CHECK_THAT(pop.of(cell_parameter::D).median, WithinRel(1.0, 0.05));
  CHECK_THAT(pop.of(cell_parameter::P).median, WithinRel(2.0, 0.05));
  CHECK_THAT(pop.of(cell_parameter::S).median, WithinAbs(0.15, 0.01));
  CHECK_THAT(pop.of(cell_parameter::tau_opt).median, WithinRel(theory::optimal_interval(0.15), 0.05));
  // Noise floor for 2 000 points (200 P) per cell, window 4 P: ln D ±0.25, ln P ±0.23, S ±0.03.
  CHECK(pop.of(cell_parameter::D).log_sd < 0.3);
  CHECK(pop.of(cell_parameter::P).log_sd < 0.3);
  CHECK(pop.of(cell_parameter::S).sd < 0.04);
  // A quarter of each track as the window (the pooled fit's default) scatters P five times more.
  per_track_options wide;
  wide.window_persistences = 0;
  CHECK(fit_per_track(k.tracks, wide).of(cell_parameter::P).log_sd > 3 * pop.of(cell_parameter::P).log_sd);
}

TEST_CASE("per-track fits recover a population's known spreads of D, P and S", "[analysis][population]") {
  const auto noise = fit_per_track(make_population(200, 0.0, 0.0, 0.15, 0.15, 1.0, 7).tracks);
  const auto k = make_population(200, 0.4, 0.3, 0.05, 0.3, 1.0, 8);
  const auto pop = fit_per_track(k.tracks);
  CHECK(pop.fitted + pop.flagged == 200);
  auto spread = [](const std::vector<double>& v, bool log) {
    const auto s = summarize(v);
    return log ? s.log_sd : s.sd;
  };
  struct expectation {
    cell_parameter p;
    double aou_parameters::*member;
    bool log;
  };
  for (auto [p, member, log] : {expectation{cell_parameter::D, &aou_parameters::D, true},
                                expectation{cell_parameter::P, &aou_parameters::P, true},
                                expectation{cell_parameter::S, &aou_parameters::S, false}}) {
    INFO(to_string(p));
    const auto truth = truth_of(k, member);
    const double observed = spread(pop.values(p), log), floor = spread(noise.values(p), log);
    // Spreads add in quadrature: true² = observed² − noise². Tolerance: ±20 % of the truth.
    const double recovered = std::sqrt(std::max(0.0, observed * observed - floor * floor));
    CHECK_THAT(recovered, WithinRel(spread(truth, log), 0.2));
    CHECK_THAT(pop.of(p).median, WithinRel(summarize(truth).median, 0.08));
    // Cell by cell, the estimate follows the truth.
    std::vector<double> est, tru;
    for (std::size_t i = 0; i < pop.cells.size(); ++i)
      if (pop.cells[i].usable(pop.include_flagged)) {
        est.push_back(log ? std::log(value_of(pop.cells[i], p)) : value_of(pop.cells[i], p));
        tru.push_back(log ? std::log(truth[i]) : truth[i]);
      }
    const auto me = summarize(est), mt = summarize(tru);
    double cov = 0;
    for (std::size_t i = 0; i < est.size(); ++i) cov += (est[i] - me.mean) * (tru[i] - mt.mean);
    cov /= static_cast<double>(est.size() - 1);
    CHECK(cov / (me.sd * mt.sd) > 0.6);
  }
}

TEST_CASE("two populations: a 1.6-fold difference in D is detected, equal ones are not", "[analysis][population]") {
  const auto a = fit_per_track(make_population(40, 0.3, 0.2, 0.05, 0.3, 1.0, 21).tracks);
  const auto b = fit_per_track(make_population(40, 0.3, 0.2, 0.05, 0.3, 1.6, 22).tracks);
  const auto c = fit_per_track(make_population(40, 0.3, 0.2, 0.05, 0.3, 1.0, 23).tracks);
  const auto differ = compare_populations(a, b, two_sample_statistic::median_difference, 5000, 1);
  const auto same = compare_populations(a, c, two_sample_statistic::median_difference, 5000, 1);
  REQUIRE(differ.size() == 5);
  REQUIRE(same.size() == 5);
  CHECK(differ[0].parameter == cell_parameter::D);
  CHECK(differ[0].test.p_value < 0.01);
  CHECK(differ[0].median_b > differ[0].median_a);
  CHECK(same[0].test.p_value > 0.01);  // deterministic seeds; the rejection rate itself is tested above
  CHECK(differ[2].test.p_value > 0.01);  // S: same distribution in both
}

TEST_CASE("per-track status: short and still tracks are counted, not fitted", "[analysis][population]") {
  auto k = make_population(6, 0.0, 0.0, 0.15, 0.15, 1.0, 3);
  k.tracks.tracks[1].t.resize(30);
  k.tracks.tracks[1].r.resize(30);
  for (auto& r : k.tracks.tracks[2].r) r = {1.0, 2.0, 0.0};
  const auto pop = fit_per_track(k.tracks);
  CHECK(pop.too_short == 1);
  CHECK(pop.not_converged == 1);
  CHECK(pop.fitted + pop.flagged == 4);
  CHECK(pop.cells[1].status == per_track_status::too_short);
  CHECK(pop.cells[2].status == per_track_status::not_converged);
  CHECK(pop.of(cell_parameter::D).n == pop.fitted);
  // A flagged fit is in the table but, by default, not in the distributions.
  auto flagged = pop;
  flagged.cells[0].status = per_track_status::flagged;
  CHECK(flagged.values(cell_parameter::D).size() + 1 == pop.values(cell_parameter::D).size());
  flagged.include_flagged = true;
  CHECK(flagged.values(cell_parameter::D).size() == pop.values(cell_parameter::D).size());
  per_track_options strict;
  strict.min_points = 3000;
  CHECK(fit_per_track(k.tracks, strict).too_short == 6);
  track_set no_dt = k.tracks;
  no_dt.dt = 0;
  CHECK_THROWS_AS(fit_per_track(no_dt), analysis_error);
}

TEST_CASE("a population of equal cells is generate_aou's output exactly", "[analysis][population]") {
  aou_parameters p;
  p.points = 300;
  const auto one = generate_aou(p, 3, 42);
  const auto many = generate_aou_population(std::vector<aou_parameters>(3, p), 42);
  REQUIRE(many.tracks.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) CHECK(many.tracks[i].r == one.tracks[i].r);
}
