#include "cellpotts/analysis/furth.hpp"
#include "cellpotts/analysis/statistics.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>

#include "cellpotts/analysis/theory.hpp"
#include "names.hpp"
#include "cellpotts/core/random.hpp"

namespace cellpotts::analysis {

namespace {

using theory::phi;

/// 1 − e^{−u}(1 + u) ≥ 0.
double decay_remainder(double u) noexcept { return -std::expm1(-u) - u * std::exp(-u); }

struct lm_problem {
  std::size_t params;
  std::function<void(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& j)> residuals;  // weighted
  Eigen::VectorXd lower, upper;
};

struct lm_result {
  Eigen::VectorXd p;
  double cost = 0;
  bool converged = false;
  Eigen::MatrixXd jtj;
};

lm_result levenberg_marquardt(const lm_problem& prob, Eigen::VectorXd p) {
  auto clamp = [&](Eigen::VectorXd& x) { x = x.cwiseMax(prob.lower).cwiseMin(prob.upper); };
  clamp(p);
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  prob.residuals(p, r, j);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  lm_result out;
  for (int iter = 0; iter < 500; ++iter) {
    const Eigen::MatrixXd jtj = j.transpose() * j;
    const Eigen::VectorXd g = j.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 40; ++tries) {
      Eigen::MatrixXd a = jtj;
      for (Eigen::Index i = 0; i < a.rows(); ++i) a(i, i) += lambda * std::max(jtj(i, i), 1e-300);
      Eigen::VectorXd step = a.ldlt().solve(-g);
      Eigen::VectorXd trial = p + step;
      clamp(trial);
      Eigen::VectorXd rt;
      Eigen::MatrixXd jt;
      prob.residuals(trial, rt, jt);
      const double ct = rt.squaredNorm();
      if (std::isfinite(ct) && ct <= cost) {
        const double rel_step = ((trial - p).array().abs() / (p.array().abs() + 1e-300)).maxCoeff();
        const double rel_cost = (cost - ct) / std::max(cost, 1e-300);
        p = trial;
        r = rt;
        j = jt;
        cost = ct;
        lambda = std::max(lambda / 3, 1e-12);
        improved = true;
        if (rel_step < 1e-13 || rel_cost < 1e-16) out.converged = true;
        break;
      }
      lambda *= 4;
    }
    if (!improved) {
      out.converged = true;  // no downhill step: at a (constrained) minimum
      break;
    }
    if (out.converged) break;
  }
  out.p = p;
  out.cost = cost;
  out.jtj = j.transpose() * j;
  return out;
}

std::vector<double> weights_of(const fit_input& in, fit_weighting w) {
  std::vector<double> out(in.lag.size(), 1.0);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (w == fit_weighting::relative) out[i] = in.value[i] > 0 ? 1.0 / (in.value[i] * in.value[i]) : 0.0;
    if (w == fit_weighting::windows) out[i] = in.windows[i];
  }
  return out;
}

/// Least-squares D for a model linear in D: y ≈ D·g.
double linear_d(const std::vector<double>& g, const fit_input& in, const std::vector<double>& w, double& rss) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < g.size(); ++i) num += w[i] * g[i] * in.value[i], den += w[i] * g[i] * g[i];
  const double d = den > 0 ? std::max(num / den, 1e-300) : 1e-300;
  rss = 0;
  for (std::size_t i = 0; i < g.size(); ++i) rss += w[i] * (d * g[i] - in.value[i]) * (d * g[i] - in.value[i]);
  return d;
}

double unweighted_rss(const fit_input& in, const std::function<double(double)>& model) {
  double rss = 0;
  for (std::size_t i = 0; i < in.lag.size(); ++i) rss += (model(in.lag[i]) - in.value[i]) * (model(in.lag[i]) - in.value[i]);
  return rss;
}

}  // namespace

const char* to_string(fit_weighting w) noexcept {
  switch (w) {
    case fit_weighting::none: return "none";
    case fit_weighting::relative: return "relative";
    case fit_weighting::windows: return "windows";
  }
  return "?";
}

fit_weighting fit_weighting_from(const std::string& name) {
  return detail::parse_name(name, {fit_weighting::none, fit_weighting::relative, fit_weighting::windows}, "fit weighting");
}

double classic_model(double t, double d, double p, int dims) noexcept { return 2.0 * dims * d * p * phi(t / p); }
double modified_model(double t, double d, double p, double s) noexcept {
  return 2.0 * d * p * phi(t / p) + 2.0 * d * s / (1.0 - s) * t;
}

fit_input fit_points(const std::vector<msd_row>& rows, const fit_window& w, double dt, int dims) {
  fit_input in;
  in.sampling = dt;
  in.dims = dims;
  for (const auto& r : rows)
    if (r.lag_time >= w.min_lag && r.lag_time <= w.max_lag) {
      in.lag.push_back(r.lag_time);
      in.value.push_back(r.value);
      in.windows.push_back(static_cast<double>(r.windows));
    }
  return in;
}

classic_fit fit_classic(const fit_input& in, fit_weighting wk) {
  classic_fit out;
  out.points = in.lag.size();
  if (in.lag.size() < 3) throw analysis_error("classic Fürth fit: fewer than 3 points in the window");
  const auto w = weights_of(in, wk);
  const double tmax = in.lag.back(), tmin = in.lag.front();
  // Profile over P on a log grid, D linear.
  double best_rss = INFINITY, best_p = tmin, best_d = 1;
  for (int k = 0; k <= 60; ++k) {
    const double p = tmin / 10 * std::pow(1000 * tmax / tmin, k / 60.0);
    std::vector<double> g(in.lag.size());
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = 2.0 * in.dims * p * phi(in.lag[i] / p);
    double rss;
    const double d = linear_d(g, in, w, rss);
    if (rss < best_rss) best_rss = rss, best_p = p, best_d = d;
  }
  lm_problem prob{2,
                  [&](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& j) {
                    r.resize(static_cast<Eigen::Index>(in.lag.size()));
                    j.resize(r.size(), 2);
                    for (std::size_t i = 0; i < in.lag.size(); ++i) {
                      const double sw = std::sqrt(w[i]), u = in.lag[i] / p[1], c = 2.0 * in.dims;
                      const auto ii = static_cast<Eigen::Index>(i);
                      r[ii] = sw * (c * p[0] * p[1] * phi(u) - in.value[i]);
                      j(ii, 0) = sw * c * p[1] * phi(u);
                      // d/dP [P φ(t/P)] = φ(u) − u φ'(u) = −(1 − e^{−u}(1 + u))
                      j(ii, 1) = -sw * c * p[0] * decay_remainder(u);
                    }
                  },
                  Eigen::Vector2d(1e-300, 1e-12 * tmin), Eigen::Vector2d(1e300, 1e6 * tmax)};
  const auto res = levenberg_marquardt(prob, Eigen::Vector2d(best_d, best_p));
  out.D = res.p[0];
  out.P = res.p[1];
  out.rss = unweighted_rss(in, [&](double t) { return classic_model(t, out.D, out.P, in.dims); });
  // A non-finite parameter or residual is never a converged fit.
  out.converged = res.converged && std::isfinite(out.D) && std::isfinite(out.P) && std::isfinite(out.rss);
  if (in.lag.size() > 2) {
    const double sigma2 = res.cost / static_cast<double>(in.lag.size() - 2);
    const Eigen::MatrixXd cov = sigma2 * res.jtj.inverse();
    out.se_D = std::sqrt(std::max(0.0, cov(0, 0)));
    out.se_P = std::sqrt(std::max(0.0, cov(1, 1)));
  }
  return out;
}

modified_fit fit_modified(const fit_input& in, fit_weighting wk, const modified_fit* start) {
  modified_fit out;
  out.points = in.lag.size();
  if (in.lag.size() < 4) throw analysis_error("modified Fürth fit: fewer than 4 points in the window");
  const auto w = weights_of(in, wk);
  const double tmin = in.lag.front(), tmax = in.lag.back();
  Eigen::Vector3d p0(1.0, tmin, 0.0);
  if (start) {
    p0 << start->D, start->P, start->S;
  } else {
    const classic_fit c = fit_classic(in, wk);
    double best = INFINITY;
    for (double ps : {0.3, 0.6, 1.0, 1.6, 3.0})
      for (double s : {0.0, 0.01, 0.03, 0.1, 0.2, 0.35, 0.5, 0.7, 0.9}) {
        const double p = c.P * ps;
        std::vector<double> g(in.lag.size());
        for (std::size_t i = 0; i < g.size(); ++i) g[i] = 2.0 * p * phi(in.lag[i] / p) + 2.0 * s / (1 - s) * in.lag[i];
        double rss;
        const double d = linear_d(g, in, w, rss);
        if (rss < best) best = rss, p0 << d, p, s;
      }
  }
  lm_problem prob{3,
                  [&](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& j) {
                    r.resize(static_cast<Eigen::Index>(in.lag.size()));
                    j.resize(r.size(), 3);
                    const double d = p[0], pp = p[1], s = p[2];
                    for (std::size_t i = 0; i < in.lag.size(); ++i) {
                      const double sw = std::sqrt(w[i]), t = in.lag[i], u = t / pp;
                      const auto ii = static_cast<Eigen::Index>(i);
                      r[ii] = sw * (modified_model(t, d, pp, s) - in.value[i]);
                      j(ii, 0) = sw * (2.0 * pp * phi(u) + 2.0 * s / (1 - s) * t);
                      j(ii, 1) = -sw * 2.0 * d * decay_remainder(u);
                      j(ii, 2) = sw * 2.0 * d * t / ((1 - s) * (1 - s));
                    }
                  },
                  Eigen::Vector3d(1e-300, 1e-12 * tmin, 0.0), Eigen::Vector3d(1e300, 1e6 * tmax, 1.0 - 1e-9)};
  const auto res = levenberg_marquardt(prob, p0);
  out.D = res.p[0];
  out.P = res.p[1];
  out.S = res.p[2];
  out.rss = unweighted_rss(in, [&](double t) { return modified_model(t, out.D, out.P, out.S); });
  out.converged = res.converged && std::isfinite(out.D) && std::isfinite(out.P) && std::isfinite(out.S) && std::isfinite(out.rss);
  if (in.lag.size() > 3) {
    const double sigma2 = res.cost / static_cast<double>(in.lag.size() - 3);
    const Eigen::Matrix3d cov = sigma2 * res.jtj.inverse();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) out.covariance[a][b] = cov(a, b);
    out.se_D = std::sqrt(std::max(0.0, cov(0, 0)));
    out.se_P = std::sqrt(std::max(0.0, cov(1, 1)));
    out.se_S = std::sqrt(std::max(0.0, cov(2, 2)));
  }
  if (!out.converged) out.flags.push_back("the fit did not converge");
  if (out.P < 2 * in.sampling)
    out.flags.push_back("P is shorter than two sampling intervals: P and S are not identifiable from these lags");
  if (out.P > tmax) out.flags.push_back("P exceeds the longest fitted lag: the diffusive regime is not in the window");
  if (out.S <= 1e-6) out.flags.push_back("S is at its lower bound 0: the fast diffusive regime is not resolved");
  if (out.S >= 0.99) out.flags.push_back("S is at its upper bound: the motion is diffusive at every lag");
  if (out.se_S > out.S && out.S > 1e-6) out.flags.push_back("S is poorly determined (naive SE larger than S)");
  return out;
}

second_derivative_fit fit_second_derivative(const std::vector<msd_row>& rows, const fit_window& win, std::size_t short_points) {
  second_derivative_fit out;
  if (rows.size() < 4) return out;
  // MSD at consecutive lags (with MSD(0) = 0); second differences on a uniform lag grid.
  std::vector<double> t{0.0}, m{0.0};
  for (const auto& r : rows) {
    if (r.lag != static_cast<std::int64_t>(t.size())) break;  // stop at the first missing lag
    t.push_back(r.lag_time);
    m.push_back(r.value);
  }
  const double h = t.size() > 1 ? t[1] : 1.0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (std::size_t k = 1; k + 1 < t.size(); ++k) {
    if (t[k] < win.min_lag || t[k] > win.max_lag) continue;
    const double second = (m[k + 1] - 2 * m[k] + m[k - 1]) / (h * h);
    if (!(second > 0)) continue;
    const double y = std::log(second);
    sx += t[k], sy += y, sxx += t[k] * t[k], sxy += t[k] * y, n += 1;
  }
  if (n < 3) return out;
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), intercept = (sy - slope * sx) / n;
  if (!(slope < 0)) return out;
  out.P = -1.0 / slope;
  out.D = std::exp(intercept) * out.P / 2.0;  // MSD'' = (2D/P) e^{−t/P}
  out.points_used = static_cast<std::size_t>(n);
  // Zero-intercept line through the remainder at short lags: slope = 2DS/(1 − S).
  double num = 0, den = 0;
  for (std::size_t k = 1; k < t.size() && k <= short_points; ++k) {
    const double rem = m[k] - 2 * out.D * out.P * phi(t[k] / out.P);
    num += t[k] * rem, den += t[k] * t[k];
  }
  const double b = den > 0 ? num / den : 0;
  out.S = b > 0 ? b / (2 * out.D + b) : 0.0;
  out.ok = true;
  return out;
}

bootstrap_result bootstrap_modified(const std::vector<track_sums>& per_track, msd_convention c, double dt, int dims,
                                    const fit_window& window, fit_weighting w, const modified_fit& point,
                                    std::size_t resamples, std::uint64_t seed, double confidence) {
  bootstrap_result out;
  out.resamples = resamples;
  out.confidence = confidence;
  out.seed = seed;
  const std::size_t n = per_track.size();
  if (n < 2) throw analysis_error("bootstrap: needs at least two tracks (runs) to resample");
  std::int64_t max_lag = 0;
  for (const auto& t : per_track) max_lag = std::max<std::int64_t>(max_lag, static_cast<std::int64_t>(t.sum.size()) - 1);
  const auto top = static_cast<std::int64_t>(std::min<double>(static_cast<double>(max_lag), std::floor(window.max_lag / dt + 1e-9)));
  std::vector<double> d, p, s, d2;
  std::vector<const track_sums*> pick(n);
  for (std::size_t b = 0; b < resamples; ++b) {
    const auto picks = bootstrap_picks(seed, b, n);
    for (std::size_t i = 0; i < n; ++i) pick[i] = &per_track[picks[i]];
    try {
      const auto rows = combine(pick, c, dt, top);
      const auto f = fit_modified(fit_points(rows, window, dt, dims), w, &point);
      d.push_back(f.D), p.push_back(f.P), s.push_back(f.S), d2.push_back(f.diffusion_2d());
    } catch (const analysis_error&) {
      ++out.failed;
    }
  }
  out.D = percentile_interval(d, confidence);
  out.P = percentile_interval(p, confidence);
  out.S = percentile_interval(s, confidence);
  out.diffusion_2d = percentile_interval(d2, confidence);
  return out;
}

std::vector<std::size_t> bootstrap_picks(std::uint64_t seed, std::size_t b, std::size_t n) {
  rng g = rng::stream(seed, b);
  std::vector<std::size_t> picks(n);
  for (auto& i : picks) i = static_cast<std::size_t>(uniform_below(g, n));
  return picks;
}

interval percentile_interval(std::vector<double>& v, double confidence) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return interval{NAN, NAN};
  std::sort(v.begin(), v.end());
  const double a = (1 - confidence) / 2;
  return interval{quantile_of_sorted(v, a), quantile_of_sorted(v, 1 - a)};
}

}  // namespace cellpotts::analysis
