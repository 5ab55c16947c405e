#include "cellpotts/analysis/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "cellpotts/analysis/theory.hpp"

namespace cellpotts::analysis {

pipeline_result run_pipeline(const track_set& input, const std::vector<std::pair<std::string, track_set>>& polarized,
                             const pipeline_options& o) {
  pipeline_result r;
  track_set s = input;
  if (!(s.dt > 0)) s.dt = infer_interval(s);
  r.data = apply_gap_policy(s, o.gaps, o.msd.tolerance, &r.gaps);
  const double dt = r.data.dt;
  if (r.data.tracks.empty()) throw analysis_error("no track left after the gap policy '" + std::string(to_string(o.gaps)) + "'");

  // MSD, keeping per-track sums for the bootstrap.
  double longest = 0;
  for (const auto& tr : r.data.tracks) longest = std::max(longest, tr.t.back() - tr.t.front());
  // Lags are counted in sampling intervals; a grid beyond 10^7 lags is a sign of bad times.
  constexpr double lag_limit = 1e7;
  if (o.msd.max_lag <= 0 && longest / dt / 2 > lag_limit)
    throw analysis_error("the longest track spans " + std::to_string(longest / dt) + " sampling intervals of " + std::to_string(dt) +
                         ": more than 2e7; check the time column, or limit the lags (--max-lag)");
  const std::int64_t max_lag = o.msd.max_lag > 0 ? o.msd.max_lag : std::max<std::int64_t>(4, static_cast<std::int64_t>(longest / dt / 2));
  std::vector<track_sums> sums;
  for (const auto& tr : r.data.tracks)
    sums.push_back(square_displacement_sums(tr, r.data.dims, dt, max_lag, o.msd.tolerance, o.msd.method));
  std::vector<const track_sums*> ptr;
  for (const auto& x : sums) ptr.push_back(&x);
  r.msd = combine(ptr, o.msd.convention, dt, max_lag);
  if (r.msd.size() < 4) throw analysis_error("fewer than 4 MSD lags: tracks too short for a fit");
  for (const auto& row : r.msd)
    if (!std::isfinite(row.value))
      throw analysis_error("the MSD overflows at lag " + std::to_string(row.lag) +
                           " (squared displacements beyond the range of double): rescale the positions");
  if (std::all_of(r.msd.begin(), r.msd.end(), [](const msd_row& row) { return row.value == 0; }))
    throw analysis_error("the MSD is 0 at every lag: no track ever moves, there is nothing to fit");

  // Fits.
  r.window = {0.0, o.fit_max_lag > 0 ? o.fit_max_lag : o.fit_max_fraction * longest};
  const auto in = fit_points(r.msd, r.window, dt, r.data.dims);
  r.classic = fit_classic(in, o.weighting);
  r.modified = fit_modified(in, o.weighting);
  r.second_derivative = fit_second_derivative(r.msd, r.window);
  if (o.bootstrap > 0 && r.data.tracks.size() >= 2)
    r.ci = bootstrap_modified(sums, o.msd.convention, dt, r.data.dims, r.window, o.weighting, r.modified, o.bootstrap,
                              o.seed, o.confidence);
  else if (o.bootstrap > 0)
    r.notes.push_back("one track only: no bootstrap confidence intervals (they resample whole tracks)");
  r.length_unit = std::sqrt(2 * r.modified.D * r.modified.P / (1 - r.modified.S));
  r.time_unit = r.modified.P;

  // Optimal interval.
  if (r.modified.S > 0 && r.modified.S < 1) {
    r.tau_opt = theory::optimal_interval(r.modified.S);
    r.alpha_opt = theory::optimal_slope(r.modified.S);
  } else {
    r.notes.push_back("S at a bound: the optimal interval is the shortest lag");
    r.tau_opt = dt / r.modified.P;
    r.alpha_opt = theory::slope(r.tau_opt, std::max(r.modified.S, 0.0));
  }
  r.dt_opt = r.tau_opt * r.modified.P;
  r.lag_opt = std::max<std::int64_t>(1, std::llround(r.dt_opt / dt));
  if (r.dt_opt < dt) r.notes.push_back("dt_opt is shorter than the sampling interval: the shortest lag is used");

  // Empirical local log-log slope of the measured MSD (consecutive lags only).
  for (std::size_t i = 1; i + 1 < r.msd.size(); ++i) {
    const auto &a = r.msd[i - 1], &b = r.msd[i + 1];
    if (b.lag != a.lag + 2 || !(a.value > 0 && b.value > 0)) continue;
    const double slope = std::log(b.value / a.value) / std::log(b.lag_time / a.lag_time);
    r.empirical_alpha.emplace_back(r.msd[i].lag_time, slope);
    if (slope > r.empirical_alpha_max) r.empirical_alpha_max = slope, r.empirical_alpha_lag = r.msd[i].lag_time;
  }

  // δ grid: log-spaced lags up to the fit window, and the optimal lag.
  std::set<std::int64_t> lags{r.lag_opt};
  const double top = std::max(2.0, r.window.max_lag / dt);
  for (std::size_t k = 0; k < o.delta_points; ++k)
    lags.insert(std::max<std::int64_t>(1, std::llround(std::pow(top, static_cast<double>(k) / static_cast<double>(o.delta_points - 1)))));
  r.delta_lags.assign(lags.begin(), lags.end());
  // Speed and polarization from per-track sums, which the bootstrap over tracks recombines.
  const auto every_track = every_track_of(r.data);
  const auto speed_sums = speed_sums_per_track(r.data, r.delta_lags, o.msd.tolerance);
  r.speed = combine_speed(speed_sums, every_track, r.delta_lags, dt);
  for (const auto& row : r.speed)
    if (row.lag == r.lag_opt) r.epsilon_opt = row.relative_error;

  std::vector<std::pair<std::string, polarization_sums_table>> kinds;
  for (const auto& [name, set] : polarized) {
    auto p = apply_gap_policy(set, o.gaps, o.msd.tolerance);
    auto sums = polarization_sums_per_track(p, r.delta_lags, o.polarization_threshold, o.msd.tolerance);
    r.polarization.emplace_back(name, combine_polarization(sums, every_track_of(p), r.delta_lags, dt));
    r.speed_vs_polarization.emplace_back(name, speed_against_polarization(p, r.lag_opt, o.msd.tolerance));
    kinds.emplace_back(name, std::move(sums));
  }
  if (o.bootstrap > 0 && r.data.tracks.size() >= 2) {
    if (std::all_of(kinds.begin(), kinds.end(), [&](const auto& k) { return k.second.size() == speed_sums.size(); }))
      r.motion_ci = bootstrap_motion(speed_sums, kinds, r.delta_lags, dt, o.bootstrap, o.seed, o.confidence);
    else
      r.notes.push_back("the polarization tracks are not the position tracks: no intervals for speeds and polarization");
  }
  for (const auto& f : r.modified.flags) r.notes.push_back("modified fit: " + f);
  return r;
}

}  // namespace cellpotts::analysis
