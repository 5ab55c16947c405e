#include "cellpotts/analysis/polarization.hpp"

#include <cmath>

namespace cellpotts::analysis {

namespace {

/// Calls f(track, i, j) for every pair of frames exactly `lag` frames apart.
template <class F>
void for_each_window(const track_set& s, std::int64_t lag, double tolerance, F&& f) {
  for (const auto& tr : s.tracks) {
    const auto frames = frames_of(tr, s.dt, tolerance);
    std::size_t j = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      while (j < frames.size() && frames[j] < frames[i] + lag) ++j;
      if (j == frames.size()) break;
      if (frames[j] == frames[i] + lag) f(tr, i, j);
    }
  }
}

double planar_norm(const point& p) { return std::hypot(p[0], p[1]); }

}  // namespace

std::vector<speed_row> mean_speed(const track_set& s, const std::vector<std::int64_t>& lags, double tolerance) {
  std::vector<speed_row> rows;
  for (const auto lag : lags) {
    double sum = 0, sum2 = 0;
    std::uint64_t n = 0;
    const double delta = static_cast<double>(lag) * s.dt;
    for_each_window(s, lag, tolerance, [&](const track& tr, std::size_t i, std::size_t j) {
      double d2 = 0;
      for (int a = 0; a < s.dims; ++a) d2 += (tr.r[j][a] - tr.r[i][a]) * (tr.r[j][a] - tr.r[i][a]);
      const double u = std::sqrt(d2) / delta;
      sum += u, sum2 += u * u, ++n;
    });
    if (n == 0) continue;
    const double mean = sum / static_cast<double>(n);
    const double sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * mean) / static_cast<double>(n - 1))) : 0.0;
    rows.push_back({lag, delta, mean, sd, mean > 0 ? sd / mean : 0.0, n});
  }
  return rows;
}

std::vector<polarization_row> polarization_statistics(const track_set& s, const std::vector<std::int64_t>& lags,
                                                      double threshold, double tolerance) {
  std::vector<polarization_row> rows;
  for (const auto lag : lags) {
    polarization_row row{lag, static_cast<double>(lag) * s.dt, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    double sum_cos = 0, sum_abs_sin = 0, sum_sin = 0, sum_theta = 0, sum_theta2 = 0, sum_par = 0, sum_par2 = 0, sum_norm = 0;
    for_each_window(s, lag, tolerance, [&](const track& tr, std::size_t i, std::size_t j) {
      if (tr.polarization.empty()) return;
      const point& pi = tr.polarization[i];
      const double npi = planar_norm(pi);
      const double dx = tr.r[j][0] - tr.r[i][0], dy = tr.r[j][1] - tr.r[i][1];
      const double nd = std::hypot(dx, dy);
      if (!(npi >= threshold) || npi == 0 || !(nd > 0)) {  // NaN Π (empty compartment) too
        ++row.excluded;
        return;
      }
      const double c = (pi[0] * dx + pi[1] * dy) / (npi * nd);
      const double sn = (pi[0] * dy - pi[1] * dx) / (npi * nd);
      const double theta = std::atan2(sn, c);
      sum_cos += c, sum_sin += sn, sum_abs_sin += std::fabs(sn);
      sum_theta += theta, sum_theta2 += theta * theta;
      const double par = (pi[0] * dx + pi[1] * dy) / npi / row.delta;
      sum_par += par;
      sum_par2 += par * par;
      sum_norm += npi;
      ++row.windows;
    });
    if (row.windows == 0) continue;
    const double n = static_cast<double>(row.windows);
    row.mean_cos = sum_cos / n;
    row.mean_abs_sin = sum_abs_sin / n;
    row.xi = row.mean_abs_sin > 0 ? row.mean_cos / row.mean_abs_sin : INFINITY;
    const double mt = sum_theta / n;
    row.sd_angle = row.windows > 1 ? std::sqrt(std::max(0.0, (sum_theta2 - n * mt * mt) / (n - 1))) : 0.0;
    const double rbar = std::hypot(sum_cos, sum_sin) / n;
    row.circular_sd = rbar > 0 ? std::sqrt(-2.0 * std::log(rbar)) : INFINITY;
    row.mean_parallel_speed = sum_par / n;
    row.rms_parallel_speed = std::sqrt(sum_par2 / n);
    row.mean_norm = sum_norm / n;
    rows.push_back(row);
  }
  return rows;
}

std::vector<speed_polarization_point> speed_against_polarization(const track_set& s, std::int64_t lag, double tolerance) {
  std::vector<speed_polarization_point> out;
  const double delta = static_cast<double>(lag) * s.dt;
  for_each_window(s, lag, tolerance, [&](const track& tr, std::size_t i, std::size_t j) {
    if (tr.polarization.empty()) return;
    out.push_back({planar_norm(tr.polarization[i]),
                   std::hypot(tr.r[j][0] - tr.r[i][0], tr.r[j][1] - tr.r[i][1]) / delta});
  });
  return out;
}

}  // namespace cellpotts::analysis
