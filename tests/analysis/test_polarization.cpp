// Speed and polarization statistics: celltrackR's displacement speeds, the von Mises closed
// form of ξ, the identities between the polarization vectors on a simulated cell, and the
// convergence of u∥ (not of ⟨u⟩_δ) as δ → 0 on anisotropic-OU tracks.
#include <boost/math/special_functions/bessel.hpp>
#include <cmath>
#include <numbers>

#include "cellpotts/analysis/polarization.hpp"
#include "cellpotts/analysis/synthetic.hpp"
#include "cellpotts/core/random.hpp"
#include "cellpotts/model/crawling_tracks.hpp"
#include "cellpotts/model/simulation.hpp"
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
