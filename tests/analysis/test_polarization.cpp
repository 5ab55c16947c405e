// Speed and polarization statistics: celltrackR's displacement speeds, the von Mises closed
// form of ξ, the identities between the polarization vectors on a simulated cell, and the
// convergence of u∥ (not of ⟨u⟩_δ) as δ → 0 on anisotropic-OU tracks.
#include <boost/math/special_functions/bessel.hpp>
#include <cmath>
#include <numbers>

#include "cellpotts/analysis/polarization.hpp"
#include "cellpotts/analysis/synthetic.hpp"
#include "cellpotts/core/random.hpp"
#include "cellpotts/model/crawling_cell/tracks.hpp"
#include "cellpotts/model/crawling_cell/simulation.hpp"
#include "support/catch.hpp"
#include "support/reference_data.hpp"

namespace a = cellpotts::analysis;
namespace t = cellpotts::testing;

namespace {
/// Best & Fisher (1979) von Mises sampler, mean 0.
double von_mises(cellpotts::rng& g, double kappa) {
  const double tau = 1 + std::sqrt(1 + 4 * kappa * kappa), rho = (tau - std::sqrt(2 * tau)) / (2 * kappa);
  const double r = (1 + rho * rho) / (2 * rho);
  for (;;) {
    const double u1 = cellpotts::uniform01(g), u2 = cellpotts::uniform01(g), u3 = cellpotts::uniform01(g);
    const double z = std::cos(std::numbers::pi * u1), f = (1 + r * z) / (r + z), c = kappa * (r - f);
    if (c * (2 - c) - u2 > 0 || std::log(c / u2) + 1 - c >= 0) return (u3 > 0.5 ? 1 : -1) * std::acos(f);
  }
}
}  // namespace

TEST_CASE("mean speed over delta equals celltrackR's mean displacement over the lag", "[analysis][speed]") {
  const auto s = t::read_tracks("TCells.csv");
  const auto ref = t::read_table(t::test_data("reference/celltrackR/TCells_mean_displacement.csv"));
  std::vector<std::int64_t> lags;
  for (double i : ref["i"]) lags.push_back(static_cast<std::int64_t>(i));
  const auto rows = a::mean_speed(s, lags);
  REQUIRE(rows.size() == lags.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CHECK(t::relative_difference(rows[i].mean_speed, ref["mean_speed_disp_over_lag"][i]) < 1e-12);
    CHECK(rows[i].windows == static_cast<std::uint64_t>(ref["ntracks"][i]));
  }
}

TEST_CASE("xi of von Mises angles is pi kappa I1(kappa) / (2 sinh kappa)", "[analysis][polarization]") {
  for (double kappa : {0.5, 2.0, 6.0}) {
    cellpotts::rng g(static_cast<std::uint64_t>(kappa * 10));
    a::track_set s;
    s.dt = 1.0;
    a::track tr;
    tr.id = "vm";
    double x = 0, y = 0;
    constexpr int n = 200000;
    for (int i = 0; i <= n; ++i) {
      tr.t.push_back(i);
      tr.r.push_back({x, y, 0});
      tr.polarization.push_back({0.0, 2.0, 0});  // Π along +y, |Π| = 2
      const double th = von_mises(g, kappa);
      x += -std::sin(th), y += std::cos(th);  // a unit step at angle θ from Π
    }
    s.tracks.push_back(tr);
    const auto row = a::polarization_statistics(s, {1}, 0.1).at(0);
    const double expected = std::numbers::pi * kappa * boost::math::cyl_bessel_i(1, kappa) / (2 * std::sinh(kappa));
    INFO("kappa " << kappa << ": xi " << row.xi << ", expected " << expected);
    CHECK(row.xi == Approx(expected).epsilon(0.02));
    CHECK(row.mean_cos == Approx(boost::math::cyl_bessel_i(1, kappa) / boost::math::cyl_bessel_i(0, kappa)).epsilon(0.01));
    CHECK(row.circular_sd == Approx(std::sqrt(-2 * std::log(row.mean_cos))).epsilon(0.02));
    CHECK(row.mean_norm == Approx(2.0));
    CHECK(row.mean_parallel_speed == Approx(row.mean_cos).epsilon(1e-9));  // unit steps, δ = 1
    CHECK(row.windows == n);
  }
}

TEST_CASE("polarization vectors of a simulated cell satisfy the identities of Eq. 10", "[analysis][polarization]") {
  cellpotts::model::simulation_params p;
  p.cell.radius = 8;
  cellpotts::model::simulation sim(p, 3);
  cellpotts::model::compartment_track c;
  for (int k = 0; k < 60; ++k) {
    sim.step();
    const auto r = sim.record();
    c.cell.t.push_back(static_cast<double>(r.mcs));
    c.cell.r.push_back(r.cell.com);
    c.nucleus.push_back(r.nucleus.com);
    c.cytoplasm.push_back(r.cytoplasm.com);
    c.lamellipodium.push_back(r.lamellipodium.com);
    c.body.push_back(r.body.com);
    c.v_nucleus.push_back(static_cast<double>(r.nucleus.volume));
    c.v_cytoplasm.push_back(static_cast<double>(r.cytoplasm.volume));
  }
  const auto cn = cellpotts::model::polarization_vectors(c, cellpotts::model::polarization_kind::c_n);
  const auto cnn = cellpotts::model::polarization_vectors(c, cellpotts::model::polarization_kind::cn_n);
  const auto ccn = cellpotts::model::polarization_vectors(c, cellpotts::model::polarization_kind::c_cn);
  for (std::size_t i = 0; i < cn.size(); ++i)
    for (int d = 0; d < 2; ++d) {
      const double factor = (c.v_cytoplasm[i] + c.v_nucleus[i]) / c.v_cytoplasm[i];
      CHECK(cn[i][d] == Approx(factor * cnn[i][d]).margin(1e-9));
      CHECK(ccn[i][d] == Approx(cn[i][d] - cnn[i][d]).margin(1e-9));
    }
}

TEST_CASE("u_parallel converges as delta -> 0, the mean speed does not (S > 0)", "[analysis][polarization]") {
  const auto s = a::generate_aou({1.0, 1.0, 0.3, 0.5, 0.01, 20000}, 4, 11);
  const auto speed = a::mean_speed(s, {1, 10});
  const auto pol = a::polarization_statistics(s, {1, 10}, 0.0);
  CHECK(speed[0].mean_speed > 2.0 * speed[1].mean_speed);  // diverges like δ^(-1/2)
  // In this model the speed along Π has mean 0 (either sign): its rms converges.
  CHECK(pol[0].rms_parallel_speed == Approx(pol[1].rms_parallel_speed).epsilon(0.1));
  CHECK(pol[0].rms_parallel_speed == Approx(1.0).epsilon(0.1));  // σ = √(D/P)
}

namespace {
/// AOU tracks whose |Π| varies (generate_aou's Π is the unit vector ê), for correlations.
a::track_set with_varying_norm(a::track_set s) {
  for (auto& tr : s.tracks)
    for (std::size_t i = 0; i < tr.polarization.size(); ++i)
      for (auto& x : tr.polarization[i]) x *= 1.0 + 0.5 * std::sin(static_cast<double>(i) / 37.0);
  return s;
}
}  // namespace

TEST_CASE("a resample's speed and polarization from per-track sums equal those of the resampled tracks",
          "[analysis][polarization][bootstrap]") {
  const auto s = with_varying_norm(a::generate_aou({1.0, 1.0, 0.3, 0.5, 0.01, 3000}, 5, 17));
  const std::vector<std::int64_t> lags{1, 3, 10, 40};
  const auto speed = a::speed_sums_per_track(s, lags);
  const auto pol = a::polarization_sums_per_track(s, lags, 0.05);
  for (std::size_t b = 0; b < 4; ++b) {
    const auto picks = a::bootstrap_picks(9, b, s.tracks.size());
    a::track_set resampled{{}, s.dims, s.dt};
    for (const auto i : picks) resampled.tracks.push_back(s.tracks[i]);
    const auto direct_speed = a::mean_speed(resampled, lags);
    const auto direct_pol = a::polarization_statistics(resampled, lags, 0.05);
    const auto from_speed = a::combine_speed(speed, picks, lags, s.dt);
    const auto from_pol = a::combine_polarization(pol, picks, lags, s.dt);
    REQUIRE(from_speed.size() == direct_speed.size());
    REQUIRE(from_pol.size() == direct_pol.size());
    for (std::size_t k = 0; k < lags.size(); ++k) {
      CHECK(from_speed[k].windows == direct_speed[k].windows);
      CHECK(from_speed[k].mean_speed == Approx(direct_speed[k].mean_speed).epsilon(1e-12));
      CHECK(from_speed[k].relative_error == Approx(direct_speed[k].relative_error).epsilon(1e-10));
      CHECK(from_pol[k].windows == direct_pol[k].windows);
      CHECK(from_pol[k].xi == Approx(direct_pol[k].xi).epsilon(1e-12));
      CHECK(from_pol[k].sd_angle == Approx(direct_pol[k].sd_angle).epsilon(1e-10));
      CHECK(from_pol[k].mean_parallel_speed == Approx(direct_pol[k].mean_parallel_speed).epsilon(1e-10));
      CHECK(from_pol[k].speed_norm_r == Approx(direct_pol[k].speed_norm_r).epsilon(1e-10));
    }
  }
}

TEST_CASE("the speed-|Pi| correlation is Pearson's r over the windows of speed_against_polarization",
          "[analysis][polarization]") {
  const auto s = with_varying_norm(a::generate_aou({1.0, 1.0, 0.3, 0.5, 0.01, 4000}, 3, 5));
  const auto row = a::polarization_statistics(s, {7}, 0.0).at(0);
  const auto pts = a::speed_against_polarization(s, 7);
  double mn = 0, mu = 0;
  for (const auto& p : pts) mn += p.norm_polarization, mu += p.speed;
  mn /= static_cast<double>(pts.size()), mu /= static_cast<double>(pts.size());
  double c = 0, vn = 0, vu = 0;
  for (const auto& p : pts)
    c += (p.norm_polarization - mn) * (p.speed - mu), vn += (p.norm_polarization - mn) * (p.norm_polarization - mn),
        vu += (p.speed - mu) * (p.speed - mu);
  CHECK(row.pairs == pts.size());
  CHECK(row.speed_norm_r == Approx(c / std::sqrt(vn * vu)).epsilon(1e-9));
  // The clouds' angles are the θ of the statistics: their sd is σ_θ.
  double st = 0, st2 = 0, n = 0;
  for (const auto& p : pts)
    if (std::isfinite(p.angle)) st += p.angle, st2 += p.angle * p.angle, n += 1;
  CHECK(n == static_cast<double>(row.windows));
  CHECK(std::sqrt((st2 - st * st / n) / (n - 1)) == Approx(row.sd_angle).epsilon(1e-9));
}

TEST_CASE("bootstrap intervals of speed and polarization: degenerate for identical tracks, around the estimate otherwise",
          "[analysis][polarization][bootstrap]") {
  const std::vector<std::int64_t> lags{1, 5, 25};
  {  // the same track four times: every resample is the data set itself
    auto one = a::generate_aou({1.0, 1.0, 0.3, 0.5, 0.01, 2000}, 1, 3);
    a::track_set same{{}, one.dims, one.dt};
    for (int i = 0; i < 4; ++i) same.tracks.push_back(one.tracks[0]);
    const auto point = a::polarization_statistics(same, lags, 0.0);
    const auto ci = a::bootstrap_motion(a::speed_sums_per_track(same, lags), {{"P", a::polarization_sums_per_track(same, lags, 0.0)}},
                                        lags, same.dt, 50, 1);
    for (std::size_t k = 0; k < lags.size(); ++k) {
      CHECK(ci.polarization[0].second[k].xi.low == Approx(point[k].xi).epsilon(1e-12));
      CHECK(ci.polarization[0].second[k].xi.high == Approx(point[k].xi).epsilon(1e-12));
    }
    CHECK(ci.xi_peak_delta[0].second.low == a::xi_peak_delta(point));
  }
  const auto s = a::generate_aou({1.0, 1.0, 0.3, 0.5, 0.01, 2000}, 8, 21);
  const auto point_speed = a::mean_speed(s, lags);
  const auto point = a::polarization_statistics(s, lags, 0.0);
  const auto ci = a::bootstrap_motion(a::speed_sums_per_track(s, lags), {{"P", a::polarization_sums_per_track(s, lags, 0.0)}}, lags,
                                      s.dt, 400, 2);
  for (std::size_t k = 0; k < lags.size(); ++k) {
    const auto& x = ci.polarization[0].second[k];
    CHECK(x.xi.low < point[k].xi);
    CHECK(point[k].xi < x.xi.high);
    CHECK(x.sd_angle.low < point[k].sd_angle);
    CHECK(point[k].sd_angle < x.sd_angle.high);
    CHECK(ci.speed[k].mean_speed.low < point_speed[k].mean_speed);
    CHECK(point_speed[k].mean_speed < ci.speed[k].mean_speed.high);
  }
  // Tables of other tracks than the positions' are refused.
  auto fewer = s;
  fewer.tracks.pop_back();
  CHECK_THROWS_AS(a::bootstrap_motion(a::speed_sums_per_track(s, lags), {{"P", a::polarization_sums_per_track(fewer, lags, 0.0)}},
                                      lags, s.dt, 10, 1),
                  a::analysis_error);
}
