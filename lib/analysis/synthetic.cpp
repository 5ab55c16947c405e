#include "cellpotts/analysis/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cellpotts/core/random.hpp"

namespace cellpotts::analysis {

namespace {

void check(const aou_parameters& p) {
  if (!(p.D > 0 && p.P > 0 && p.S >= 0 && p.S < 1 && p.dt > 0 && p.rotational_share >= 0 && p.rotational_share < 1))
    throw analysis_error("generate_aou: need D > 0, P > 0, 0 <= S < 1, dt > 0, 0 <= rotational_share < 1");
}

track aou_track(const aou_parameters& p, rng& g, std::string id) {
  const double d_r = p.rotational_share / p.P;
  const double p_v = p.P / (1.0 - p.rotational_share);
  const double sigma = std::sqrt(p.D / p.P);
  const double d_perp = p.D * p.S / (1.0 - p.S);
  const int inner = std::max(1, static_cast<int>(std::ceil(p.dt / std::min(p.dt, p.P / 100.0))));
  const double h = p.dt / inner;
  const double keep = std::exp(-h / p_v), kick = sigma * std::sqrt(-std::expm1(-2.0 * h / p_v));
  track tr;
  tr.id = std::move(id);
  double x = 0, y = 0;
  double angle = 2.0 * std::numbers::pi * uniform01(g);
  double v = sigma * standard_normal(g);  // stationary start
  for (std::size_t k = 0; k < p.points; ++k) {
    tr.t.push_back(static_cast<double>(k) * p.dt);
    tr.r.push_back({x, y, 0.0});
    tr.polarization.push_back({std::cos(angle), std::sin(angle), 0.0});
    for (int s = 0; s < inner; ++s) {
      const double ex0 = std::cos(angle), ey0 = std::sin(angle), v0 = v;
      v = v * keep + kick * standard_normal(g);
      angle += std::sqrt(2.0 * d_r * h) * standard_normal(g);
      const double ex1 = std::cos(angle), ey1 = std::sin(angle);
      const double perp = std::sqrt(2.0 * d_perp * h) * standard_normal(g);
      x += 0.5 * h * (v0 * ex0 + v * ex1) - perp * 0.5 * (ey0 + ey1);
      y += 0.5 * h * (v0 * ey0 + v * ey1) + perp * 0.5 * (ex0 + ex1);
    }
  }
  return tr;
}

}  // namespace

track_set generate_aou(const aou_parameters& p, std::size_t tracks, std::uint64_t seed) {
  return generate_aou_population(std::vector<aou_parameters>(tracks, p), seed);
}

track_set generate_aou_population(const std::vector<aou_parameters>& cells, std::uint64_t seed) {
  track_set out;
  out.dims = 2;
  out.dt = cells.empty() ? 0.0 : cells.front().dt;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    check(cells[i]);
    if (cells[i].dt != out.dt) throw analysis_error("generate_aou_population: every cell needs the same dt");
    rng g = rng::stream(seed, i);
    out.tracks.push_back(aou_track(cells[i], g, std::to_string(i + 1)));
  }
  return out;
}

}  // namespace cellpotts::analysis
