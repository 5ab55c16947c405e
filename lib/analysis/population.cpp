#include "cellpotts/analysis/population.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "cellpotts/analysis/theory.hpp"

namespace cellpotts::analysis {

const char* to_string(per_track_status s) noexcept {
  switch (s) {
    case per_track_status::fitted: return "fitted";
    case per_track_status::flagged: return "flagged";
    case per_track_status::not_converged: return "not-converged";
    case per_track_status::too_short: return "too-short";
  }
  return "?";
}

const char* to_string(cell_parameter p) noexcept {
  switch (p) {
    case cell_parameter::D: return "D";
    case cell_parameter::P: return "P";
    case cell_parameter::S: return "S";
    case cell_parameter::tau_opt: return "tau_opt";
    case cell_parameter::dt_opt: return "dt_opt";
  }
  return "?";
}

double value_of(const per_track_fit& f, cell_parameter p) noexcept {
  switch (p) {
    case cell_parameter::D: return f.fit.D;
    case cell_parameter::P: return f.fit.P;
    case cell_parameter::S: return f.fit.S;
    case cell_parameter::tau_opt: return f.tau_opt;
    case cell_parameter::dt_opt: return f.dt_opt;
  }
  return NAN;
}

void population_result::add(per_track_fit cell) {
  switch (cell.status) {
    case per_track_status::fitted: ++fitted; break;
    case per_track_status::flagged: ++flagged; break;
    case per_track_status::not_converged: ++not_converged; break;
    case per_track_status::too_short: ++too_short; break;
  }
  cells.push_back(std::move(cell));
}

void population_result::summarize_cells() {
  for (auto p : all_cell_parameters) summary[static_cast<std::size_t>(p)] = summarize(values(p));
}

std::vector<double> population_result::values(cell_parameter p) const {
  std::vector<double> v;
  for (const auto& c : cells)
    if (c.usable(include_flagged) && std::isfinite(value_of(c, p))) v.push_back(value_of(c, p));
  return v;
}

namespace {

per_track_fit fit_one(const track& tr, int dims, double dt, double p_pool, const per_track_options& o) {
  per_track_fit out;
  out.id = tr.id;
  out.points = tr.size();
  out.duration = tr.size() > 1 ? tr.t.back() - tr.t.front() : 0.0;
  if (tr.size() < std::max<std::size_t>(o.min_points, 2)) return out;
  const double by_fraction = o.fit_max_fraction * out.duration;
  const fit_window window{0.0, o.fit_max_lag > 0 ? o.fit_max_lag
                                                 : p_pool > 0 ? std::min(o.window_persistences * p_pool, by_fraction)
                                                              : by_fraction};
  const auto top = static_cast<std::int64_t>(std::floor(window.max_lag / dt + 1e-9));
  if (top < static_cast<std::int64_t>(std::max<std::size_t>(o.min_lags, 4))) return out;
  const track_sums sums = square_displacement_sums(tr, dims, dt, top, o.tolerance, o.method);
  const auto rows = combine({&sums}, msd_convention::pooled, dt, top);
  const auto in = fit_points(rows, window, dt, dims);
  if (in.lag.size() < std::max<std::size_t>(o.min_lags, 4)) return out;
  bool all_zero = true;
  for (double v : in.value) all_zero = all_zero && v == 0;
  if (all_zero) {  // a cell that never moves has no Fürth parameters
    out.status = per_track_status::not_converged;
    return out;
  }
  out.fit = fit_modified(in, o.weighting);
  if (!out.fit.converged) {
    out.status = per_track_status::not_converged;
    return out;
  }
  // "did not converge" is the only flag a converged fit cannot carry.
  out.status = out.fit.flags.empty() ? per_track_status::fitted : per_track_status::flagged;
  if (out.fit.S > 0 && out.fit.S < 1) {  // as run_pipeline; at a bound Δτ_opt is undefined
    out.tau_opt = theory::optimal_interval(out.fit.S);
    out.dt_opt = out.tau_opt * out.fit.P;
  } else {
    out.tau_opt = out.dt_opt = NAN;
  }
  return out;
}

// P_pool: the persistence time of the modified fit to the pooled MSD of the tracks long enough
// to be fitted (short tracks' few lags bend the pooled curve). First on run_pipeline's default
// window [0, fraction × the longest track], which few tracks make noisy at long lags (4 cells:
// P off by 4×), then refitted on [0, k·P] until P changes by less than 2 % (at most 8 times).
// 0 when no fit converges: the windows fall back to fractions of each track.
double pooled_persistence(const track_set& s, const per_track_options& o) {
  auto long_enough = [&](const track& tr) { return tr.size() >= std::max<std::size_t>(o.min_points, 2); };
  double longest = 0;
  for (const auto& tr : s.tracks)
    if (long_enough(tr)) longest = std::max(longest, tr.t.back() - tr.t.front());
  const double widest = o.fit_max_fraction * longest;
  const auto top = static_cast<std::int64_t>(std::floor(widest / s.dt + 1e-9));
  if (top < 4) return 0;
  std::vector<track_sums> sums;
  std::vector<const track_sums*> ptr;
  for (const auto& tr : s.tracks)
    if (long_enough(tr)) sums.push_back(square_displacement_sums(tr, s.dims, s.dt, top, o.tolerance, o.method));
  for (const auto& x : sums) ptr.push_back(&x);
  const auto rows = combine(ptr, msd_convention::pooled, s.dt, top);
  auto pooled_p = [&](double max_lag) {
    try {
      const auto f = fit_modified(fit_points(rows, {0.0, max_lag}, s.dt, s.dims), o.weighting);
      return f.converged ? f.P : 0.0;
    } catch (const analysis_error&) {  // fewer than 4 lags in the window
      return 0.0;
    }
  };
  double p = pooled_p(widest);
  for (int i = 0; i < 8 && p > 0; ++i) {
    const double window = std::clamp(o.window_persistences * p, 4.0 * s.dt, widest);
    const double next = pooled_p(window);
    if (!(next > 0)) break;
    const bool settled = std::abs(next - p) < 0.02 * p;
    p = next;
    if (settled) break;
  }
  return p;
}

}  // namespace

population_result fit_per_track(const track_set& s, const per_track_options& o) {
  if (!(s.dt > 0)) throw analysis_error("per-track fits: the sampling interval is not set");
  if (!(o.fit_max_fraction > 0 && o.fit_max_fraction <= 1) && !(o.fit_max_lag > 0))
    throw analysis_error("per-track fits: the fit window fraction must be in (0, 1]");
  if (!(o.window_persistences >= 0)) throw analysis_error("per-track fits: the window in persistence times must be >= 0");
  population_result r;
  r.include_flagged = o.include_flagged;
  if (o.fit_max_lag <= 0 && o.window_persistences > 0) r.reference_persistence = o.reference_persistence > 0 ? o.reference_persistence : pooled_persistence(s, o);
  for (const auto& tr : s.tracks) r.add(fit_one(tr, s.dims, s.dt, r.reference_persistence, o));
  r.summarize_cells();
  return r;
}

std::vector<population_comparison> compare_populations(const population_result& a, const population_result& b,
                                                        two_sample_statistic statistic, std::size_t permutations,
                                                        std::uint64_t seed) {
  std::vector<population_comparison> out;
  for (auto p : all_cell_parameters) {
    const auto va = a.values(p), vb = b.values(p);
    if (va.empty() || vb.empty()) continue;
    population_comparison c{p, permutation_test(va, vb, statistic, permutations, seed), a.of(p).median, b.of(p).median};
    out.push_back(c);
  }
  return out;
}

}  // namespace cellpotts::analysis
