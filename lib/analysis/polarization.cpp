#include "cellpotts/analysis/polarization.hpp"

#include <algorithm>
#include <cmath>

namespace cellpotts::analysis {

namespace {

/// Calls f(i, j) for every pair of frames of `tr` exactly `lag` frames apart.
template <class F>
void for_each_window(const std::vector<std::int64_t>& frames, std::int64_t lag, F&& f) {
  std::size_t j = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    while (j < frames.size() && frames[j] < frames[i] + lag) ++j;
    if (j == frames.size()) break;
    if (frames[j] == frames[i] + lag) f(i, j);
  }
}

double planar_norm(const point& p) { return std::hypot(p[0], p[1]); }

}  // namespace

speed_sums_table speed_sums_per_track(const track_set& s, const std::vector<std::int64_t>& lags, double tolerance) {
  speed_sums_table table;
  for (const auto& t : s.tracks) {
    const auto frames = frames_of(t, s.dt, tolerance);
    auto& row = table.emplace_back(lags.size());
    for (std::size_t k = 0; k < lags.size(); ++k) {
      const double delta = static_cast<double>(lags[k]) * s.dt;
      for_each_window(frames, lags[k], [&](std::size_t i, std::size_t j) {
        double d2 = 0;
        for (int a = 0; a < s.dims; ++a) d2 += (t.r[j][a] - t.r[i][a]) * (t.r[j][a] - t.r[i][a]);
        const double u = std::sqrt(d2) / delta;
        row[k].u += u, row[k].u2 += u * u, ++row[k].windows;
      });
    }
  }
  return table;
}

std::vector<speed_row> combine_speed(const speed_sums_table& t, const std::vector<std::size_t>& picks,
                                     const std::vector<std::int64_t>& lags, double dt) {
  std::vector<speed_row> rows;
  for (std::size_t k = 0; k < lags.size(); ++k) {
    double sum = 0, sum2 = 0;
    std::uint64_t n = 0;
    for (const auto i : picks) sum += t[i][k].u, sum2 += t[i][k].u2, n += t[i][k].windows;
    if (n == 0) continue;
    const double mean = sum / static_cast<double>(n);
    const double sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * mean) / static_cast<double>(n - 1))) : 0.0;
    rows.push_back({lags[k], static_cast<double>(lags[k]) * dt, mean, sd, mean > 0 ? sd / mean : 0.0, n});
  }
  return rows;
}

std::vector<speed_row> mean_speed(const track_set& s, const std::vector<std::int64_t>& lags, double tolerance) {
  return combine_speed(speed_sums_per_track(s, lags, tolerance), every_track_of(s), lags, s.dt);
}

polarization_sums_table polarization_sums_per_track(const track_set& s, const std::vector<std::int64_t>& lags,
                                                    double threshold, double tolerance) {
  polarization_sums_table table;
  for (const auto& t : s.tracks) {
    auto& row = table.emplace_back(lags.size());
    if (t.polarization.empty()) continue;
    const auto frames = frames_of(t, s.dt, tolerance);
    for (std::size_t k = 0; k < lags.size(); ++k) {
      const double delta = static_cast<double>(lags[k]) * s.dt;
      auto& q = row[k];
      for_each_window(frames, lags[k], [&](std::size_t i, std::size_t j) {
        const point& pi = t.polarization[i];
        const double npi = planar_norm(pi);
        const double dx = t.r[j][0] - t.r[i][0], dy = t.r[j][1] - t.r[i][1];
        const double nd = std::hypot(dx, dy);
        if (std::isfinite(npi)) {
          const double u = nd / delta;
          ++q.pairs, q.pn += npi, q.pn2 += npi * npi, q.pu += u, q.pu2 += u * u, q.pnu += npi * u;
        }
        if (!(npi >= threshold) || npi == 0 || !(nd > 0)) {  // NaN Π (empty compartment) too
          ++q.excluded;
          return;
        }
        const double c = (pi[0] * dx + pi[1] * dy) / (npi * nd);
        const double sn = (pi[0] * dy - pi[1] * dx) / (npi * nd);
        const double theta = std::atan2(sn, c);
        q.cos += c, q.sin += sn, q.abs_sin += std::fabs(sn);
        q.theta += theta, q.theta2 += theta * theta;
        const double par = (pi[0] * dx + pi[1] * dy) / npi / delta;
        q.parallel += par, q.parallel2 += par * par;
        q.norm += npi;
        ++q.windows;
      });
    }
  }
  return table;
}

std::vector<polarization_row> combine_polarization(const polarization_sums_table& t, const std::vector<std::size_t>& picks,
                                                   const std::vector<std::int64_t>& lags, double dt) {
  std::vector<polarization_row> rows;
  for (std::size_t k = 0; k < lags.size(); ++k) {
    polarization_sums q;
    for (const auto i : picks) {
      const auto& x = t[i][k];
      q.windows += x.windows, q.excluded += x.excluded, q.cos += x.cos, q.abs_sin += x.abs_sin, q.sin += x.sin;
      q.theta += x.theta, q.theta2 += x.theta2, q.parallel += x.parallel, q.parallel2 += x.parallel2, q.norm += x.norm;
      q.pairs += x.pairs, q.pn += x.pn, q.pn2 += x.pn2, q.pu += x.pu, q.pu2 += x.pu2, q.pnu += x.pnu;
    }
    if (q.windows == 0) continue;
    polarization_row row{};
    row.lag = lags[k], row.delta = static_cast<double>(lags[k]) * dt;
    row.windows = q.windows, row.excluded = q.excluded, row.pairs = q.pairs;
    const double n = static_cast<double>(q.windows);
    row.mean_cos = q.cos / n;
    row.mean_abs_sin = q.abs_sin / n;
    row.xi = row.mean_abs_sin > 0 ? row.mean_cos / row.mean_abs_sin : INFINITY;
    const double mt = q.theta / n;
    row.sd_angle = q.windows > 1 ? std::sqrt(std::max(0.0, (q.theta2 - n * mt * mt) / (n - 1))) : 0.0;
    const double rbar = std::hypot(q.cos, q.sin) / n;
    row.circular_sd = rbar > 0 ? std::sqrt(-2.0 * std::log(rbar)) : INFINITY;
    row.mean_parallel_speed = q.parallel / n;
    row.rms_parallel_speed = std::sqrt(q.parallel2 / n);
    row.mean_norm = q.norm / n;
    // Pearson r from the sums (NaN when either variable is constant or there are too few pairs).
    const double m = static_cast<double>(q.pairs);
    const double cov = q.pnu - q.pn * q.pu / m, vn = q.pn2 - q.pn * q.pn / m, vu = q.pu2 - q.pu * q.pu / m;
    row.speed_norm_r = q.pairs > 2 && vn > 0 && vu > 0 ? cov / std::sqrt(vn * vu) : NAN;
    rows.push_back(row);
  }
  return rows;
}

std::vector<polarization_row> polarization_statistics(const track_set& s, const std::vector<std::int64_t>& lags,
                                                      double threshold, double tolerance) {
  return combine_polarization(polarization_sums_per_track(s, lags, threshold, tolerance), every_track_of(s), lags, s.dt);
}

std::vector<std::size_t> every_track_of(const track_set& s) {
  std::vector<std::size_t> all(s.tracks.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

double xi_peak_delta(const std::vector<polarization_row>& rows) noexcept {
  double best = -INFINITY, at = NAN;
  for (const auto& r : rows)
    if (std::isfinite(r.xi) && r.xi > best) best = r.xi, at = r.delta;
  return at;
}

motion_bootstrap bootstrap_motion(const speed_sums_table& speed,
                                  const std::vector<std::pair<std::string, polarization_sums_table>>& kinds,
                                  const std::vector<std::int64_t>& lags, double dt, std::size_t resamples,
                                  std::uint64_t seed, double confidence) {
  const std::size_t n = speed.size();
  if (n < 2) throw analysis_error("bootstrap: needs at least two tracks (runs) to resample");
  for (const auto& [kind, t] : kinds)
    if (t.size() != n) throw analysis_error("bootstrap: the '" + kind + "' polarization tracks are not the position tracks");
  motion_bootstrap out;
  out.resamples = resamples, out.confidence = confidence, out.seed = seed;
  // Draws per statistic, indexed by lag (a lag without windows in a resample gives no draw).
  const std::size_t L = lags.size();
  auto at_lag = [&](std::int64_t lag) { return static_cast<std::size_t>(std::lower_bound(lags.begin(), lags.end(), lag) - lags.begin()); };
  std::vector<std::vector<double>> u(L), eps(L);
  struct kind_draws {
    std::vector<std::vector<double>> xi, sd, norm, par, r;
    std::vector<double> peak;
  };
  std::vector<kind_draws> draws(kinds.size(), {std::vector<std::vector<double>>(L), std::vector<std::vector<double>>(L),
                                               std::vector<std::vector<double>>(L), std::vector<std::vector<double>>(L),
                                               std::vector<std::vector<double>>(L), {}});
  for (std::size_t b = 0; b < resamples; ++b) {
    const auto picks = bootstrap_picks(seed, b, n);
    for (const auto& row : combine_speed(speed, picks, lags, dt)) {
      const auto k = at_lag(row.lag);
      u[k].push_back(row.mean_speed), eps[k].push_back(row.relative_error);
    }
    for (std::size_t c = 0; c < kinds.size(); ++c) {
      const auto rows = combine_polarization(kinds[c].second, picks, lags, dt);
      for (const auto& row : rows) {
        const auto k = at_lag(row.lag);
        auto& d = draws[c];
        d.xi[k].push_back(row.xi), d.sd[k].push_back(row.sd_angle), d.norm[k].push_back(row.mean_norm);
        d.par[k].push_back(row.mean_parallel_speed), d.r[k].push_back(row.speed_norm_r);
      }
      draws[c].peak.push_back(xi_peak_delta(rows));
    }
  }
  for (std::size_t k = 0; k < L; ++k)
    out.speed.push_back({lags[k], percentile_interval(u[k], confidence), percentile_interval(eps[k], confidence)});
  for (std::size_t c = 0; c < kinds.size(); ++c) {
    auto& d = draws[c];
    auto& rows = out.polarization.emplace_back(kinds[c].first, std::vector<polarization_interval_row>{}).second;
    for (std::size_t k = 0; k < L; ++k)
      rows.push_back({lags[k], percentile_interval(d.xi[k], confidence), percentile_interval(d.sd[k], confidence),
                      percentile_interval(d.norm[k], confidence), percentile_interval(d.par[k], confidence),
                      percentile_interval(d.r[k], confidence)});
    out.xi_peak_delta.emplace_back(kinds[c].first, percentile_interval(d.peak, confidence));
  }
  return out;
}

std::vector<speed_polarization_point> speed_against_polarization(const track_set& s, std::int64_t lag, double tolerance) {
  std::vector<speed_polarization_point> out;
  const double delta = static_cast<double>(lag) * s.dt;
  for (const auto& tr : s.tracks) {
    if (tr.polarization.empty()) continue;
    for_each_window(frames_of(tr, s.dt, tolerance), lag, [&](std::size_t i, std::size_t j) {
      const point& pi = tr.polarization[i];
      const double dx = tr.r[j][0] - tr.r[i][0], dy = tr.r[j][1] - tr.r[i][1];
      const double npi = planar_norm(pi), nd = std::hypot(dx, dy);
      const double angle = npi > 0 && nd > 0 ? std::atan2(pi[0] * dy - pi[1] * dx, pi[0] * dx + pi[1] * dy) : NAN;
      out.push_back({npi, nd / delta, angle});
    });
  }
  return out;
}

}  // namespace cellpotts::analysis
