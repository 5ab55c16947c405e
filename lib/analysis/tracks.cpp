#include "cellpotts/analysis/tracks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "names.hpp"

namespace cellpotts::analysis {

double infer_interval(const track_set& s) {
  struct step {
    double d;
    const track* tr;
    std::size_t i;
  };
  std::vector<double> steps;
  step shortest{std::numeric_limits<double>::infinity(), nullptr, 0};
  for (const auto& tr : s.tracks)
    for (std::size_t i = 1; i < tr.t.size(); ++i) {
      const double d = tr.t[i] - tr.t[i - 1];
      if (!(d > 0)) continue;
      steps.push_back(d);
      if (d < shortest.d) shortest = {d, &tr, i};
    }
  if (steps.empty()) throw analysis_error("cannot infer the sampling interval: no track has two points");
  const auto mid = steps.begin() + static_cast<std::ptrdiff_t>((steps.size() - 1) / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  const double median = *mid, ratio = median / shortest.d, k = std::round(ratio);
  if (shortest.d >= 0.99 * median || (k >= 2 && k <= 16 && std::fabs(ratio - k) <= 0.01 * k)) return shortest.d;
  char msg[320];
  std::snprintf(msg, sizeof msg,
                "track '%s': times %.17g and %.17g are only %.6g apart, while the typical (median) time step is %.6g: "
                "the sampling interval cannot be inferred; correct the time stamps or give the interval (--interval)",
                shortest.tr->id.c_str(), shortest.tr->t[shortest.i - 1], shortest.tr->t[shortest.i], shortest.d, median);
  throw analysis_error(msg);
}

std::vector<std::int64_t> frames_of(const track& tr, double dt, double tolerance) {
  std::vector<std::int64_t> f(tr.t.size());
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const double k = (tr.t[i] - tr.t[0]) / dt;
    f[i] = static_cast<std::int64_t>(std::llround(k));
    if (std::fabs(k - static_cast<double>(f[i])) > tolerance)
      throw analysis_error("track '" + tr.id + "': time " + std::to_string(tr.t[i]) +
                           " is not on the sampling grid of interval " + std::to_string(dt));
    if (i > 0 && f[i] <= f[i - 1]) {
      char msg[160];
      std::snprintf(msg, sizeof msg, "': times %.17g and %.17g fall on one frame of the sampling interval %.6g", tr.t[i - 1],
                    tr.t[i], dt);
      throw analysis_error("track '" + tr.id + msg);
    }
  }
  return f;
}

const char* to_string(gap_policy g) noexcept {
  switch (g) {
    case gap_policy::time_lags: return "time-lags";
    case gap_policy::split: return "split";
    case gap_policy::drop: return "drop";
    case gap_policy::interpolate: return "interpolate";
  }
  return "?";
}

gap_policy gap_policy_from(const std::string& name) {
  return detail::parse_name(name, {gap_policy::time_lags, gap_policy::split, gap_policy::drop, gap_policy::interpolate},
                            "gap policy");
}

track_set apply_gap_policy(const track_set& s, gap_policy policy, double tolerance, gap_report* report) {
  gap_report rep;
  track_set out;
  out.dims = s.dims;
  out.dt = s.dt > 0 ? s.dt : infer_interval(s);
  for (const auto& tr : s.tracks) {
    const auto f = frames_of(tr, out.dt, tolerance);
    std::size_t gaps = 0;
    for (std::size_t i = 1; i < f.size(); ++i) gaps += f[i] - f[i - 1] > 1;
    rep.gaps += gaps;
    rep.tracks_with_gaps += gaps > 0;
    if (gaps == 0 || policy == gap_policy::time_lags) {
      out.tracks.push_back(tr);
      continue;
    }
    switch (policy) {
      case gap_policy::drop: ++rep.tracks_dropped; break;
      case gap_policy::split: {
        track piece;
        int part = 0;
        auto flush = [&] {
          if (!piece.t.empty()) {
            piece.id = tr.id + "#" + std::to_string(++part);
            out.tracks.push_back(std::move(piece));
          }
          piece = track{};
        };
        for (std::size_t i = 0; i < f.size(); ++i) {
          if (i > 0 && f[i] - f[i - 1] > 1) flush();
          piece.t.push_back(tr.t[i]);
          piece.r.push_back(tr.r[i]);
          if (!tr.polarization.empty()) piece.polarization.push_back(tr.polarization[i]);
        }
        flush();
        break;
      }
      case gap_policy::interpolate: {
        track filled;
        filled.id = tr.id;
        for (std::size_t i = 0; i < f.size(); ++i) {
          if (i > 0)
            for (std::int64_t g = f[i - 1] + 1; g < f[i]; ++g) {
              const double w = static_cast<double>(g - f[i - 1]) / static_cast<double>(f[i] - f[i - 1]);
              point p{};
              for (int a = 0; a < 3; ++a) p[a] = (1 - w) * tr.r[i - 1][a] + w * tr.r[i][a];
              filled.t.push_back(tr.t[0] + static_cast<double>(g) * out.dt);
              filled.r.push_back(p);
              if (!tr.polarization.empty()) {
                point q{};
                for (int a = 0; a < 3; ++a) q[a] = (1 - w) * tr.polarization[i - 1][a] + w * tr.polarization[i][a];
                filled.polarization.push_back(q);
              }
              ++rep.frames_interpolated;
            }
          filled.t.push_back(tr.t[i]);
          filled.r.push_back(tr.r[i]);
          if (!tr.polarization.empty()) filled.polarization.push_back(tr.polarization[i]);
        }
        out.tracks.push_back(std::move(filled));
        break;
      }
      case gap_policy::time_lags: break;
    }
  }
  rep.tracks_after = out.tracks.size();
  if (report) *report = rep;
  return out;
}

}  // namespace cellpotts::analysis
