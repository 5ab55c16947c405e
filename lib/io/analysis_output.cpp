#include "cellpotts/io/analysis_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cellpotts/analysis/theory.hpp"
#include "cellpotts/io/figures.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/tracks_csv.hpp"
#include "cellpotts/version.hpp"

namespace cellpotts::io {

namespace {

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";  // e.g. the open end of the histograms' overflow bin
  if (!std::isfinite(v)) return "nan";
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string interval_json(const analysis::interval& i) { return "[" + json_number(i.low) + ", " + json_number(i.high) + "]"; }

/// The interval row of `lag` (the bootstrap was made on the same lags as the rows it serves).
template <class Row>
const Row& interval_at(const std::vector<Row>& rows, std::int64_t lag) {
  const auto it = std::find_if(rows.begin(), rows.end(), [&](const Row& x) { return x.lag == lag; });
  if (it == rows.end()) throw std::logic_error("analysis output: no bootstrap interval at lag " + std::to_string(lag));
  return *it;
}
const std::vector<analysis::polarization_interval_row>& kind_intervals(const analysis::motion_bootstrap& b, const std::string& kind) {
  for (const auto& [k, rows] : b.polarization)
    if (k == kind) return rows;
  throw std::logic_error("analysis output: no bootstrap intervals for polarization '" + kind + "'");
}
analysis::interval peak_interval(const analysis::motion_bootstrap& b, const std::string& kind) {
  for (const auto& [k, i] : b.xi_peak_delta)
    if (k == kind) return i;
  return {NAN, NAN};
}

void msd_figure(const std::filesystem::path& path, const analysis::pipeline_result& r, const analysis_settings& s) {
  plot_spec p;
  p.title = "Mean square displacement";
  p.x_label = "lag (" + s.time_unit + ")";
  p.y_label = "MSD (" + s.length_unit + "#u2#d)";
  p.log_x = p.log_y = true;
  plot_series data{"measured", {}, {}, plot_series::style::points, 9};
  plot_series mod{"modified Fürth", {}, {}, plot_series::style::line, 1};
  plot_series cls{"classic Fürth", {}, {}, plot_series::style::line, 3};
  for (const auto& row : r.msd) {
    data.x.push_back(row.lag_time), data.y.push_back(row.value);
    mod.x.push_back(row.lag_time), mod.y.push_back(analysis::modified_model(row.lag_time, r.modified.D, r.modified.P, r.modified.S));
    cls.x.push_back(row.lag_time), cls.y.push_back(analysis::classic_model(row.lag_time, r.classic.D, r.classic.P, r.data.dims));
  }
  p.series = {data, mod, cls};
  p.vertical_lines = {{r.dt_opt, "dt#dopt"}, {r.window.max_lag, "fit window"}};
  write_plot_png(path, p);
}

}  // namespace

void write_analysis(const std::filesystem::path& dir, const analysis::pipeline_result& r, const analysis_settings& s) {
  std::filesystem::create_directories(dir / "figures");
  const double L = r.length_unit, T = r.time_unit;
  {  // msd.csv
    std::string t = "lag,lag_time,lag_natural,msd,msd_natural,windows,tracks,effective_n,model_modified,model_classic\n";
    for (const auto& row : r.msd)
      t += std::to_string(row.lag) + "," + num(row.lag_time) + "," + num(row.lag_time / T) + "," + num(row.value) + "," +
           num(row.value / (L * L)) + "," + std::to_string(row.windows) + "," + std::to_string(row.tracks) + "," +
           num(row.effective_n) + "," + num(analysis::modified_model(row.lag_time, r.modified.D, r.modified.P, r.modified.S)) +
           "," + num(analysis::classic_model(row.lag_time, r.classic.D, r.classic.P, r.data.dims)) + "\n";
    write_file_atomically(dir / "msd.csv", t);
  }
  {  // speed.csv
    // With the bootstrap: percentile intervals over tracks (runs) at the same lags.
    std::string t = "lag,delta,delta_natural,mean_speed,mean_speed_natural,sd_speed,relative_error,windows";
    if (r.motion_ci) t += ",mean_speed_low,mean_speed_high,relative_error_low,relative_error_high";
    t += "\n";
    for (const auto& row : r.speed) {
      t += std::to_string(row.lag) + "," + num(row.delta) + "," + num(row.delta / T) + "," + num(row.mean_speed) + "," +
           num(row.mean_speed * T / L) + "," + num(row.sd_speed) + "," + num(row.relative_error) + "," + std::to_string(row.windows);
      if (r.motion_ci) {
        const auto& ci = interval_at(r.motion_ci->speed, row.lag);
        t += "," + num(ci.mean_speed.low) + "," + num(ci.mean_speed.high) + "," + num(ci.relative_error.low) + "," +
             num(ci.relative_error.high);
      }
      t += "\n";
    }
    write_file_atomically(dir / "speed.csv", t);
  }
  {  // alpha.csv: empirical slope and the theory at the fitted S
    std::string t = "lag_time,lag_natural,alpha_measured,alpha_theory\n";
    for (const auto& [lag, a] : r.empirical_alpha)
      t += num(lag) + "," + num(lag / T) + "," + num(a) + "," + num(analysis::theory::slope(lag / T, r.modified.S)) + "\n";
    write_file_atomically(dir / "alpha.csv", t);
  }
  {  // polarization.csv, long form
    std::string t = "kind,lag,delta,delta_natural,mean_cos,mean_abs_sin,xi,sd_angle,circular_sd,u_parallel,u_parallel_rms,mean_norm,"
                    "windows,excluded,speed_norm_r";
    if (r.motion_ci)
      t += ",xi_low,xi_high,sd_angle_low,sd_angle_high,mean_norm_low,mean_norm_high,u_parallel_low,u_parallel_high,"
           "speed_norm_r_low,speed_norm_r_high";
    t += "\n";
    for (const auto& [kind, rows] : r.polarization)
      for (const auto& row : rows) {
        t += kind + "," + std::to_string(row.lag) + "," + num(row.delta) + "," + num(row.delta / T) + "," + num(row.mean_cos) + "," +
             num(row.mean_abs_sin) + "," + num(row.xi) + "," + num(row.sd_angle) + "," + num(row.circular_sd) + "," +
             num(row.mean_parallel_speed) + "," + num(row.rms_parallel_speed) + "," + num(row.mean_norm) + "," +
             std::to_string(row.windows) + "," + std::to_string(row.excluded) + "," + num(row.speed_norm_r);
        if (r.motion_ci) {
          const auto& ci = interval_at(kind_intervals(*r.motion_ci, kind), row.lag);
          for (const auto* i : {&ci.xi, &ci.sd_angle, &ci.mean_norm, &ci.mean_parallel_speed, &ci.speed_norm_r})
            t += "," + num(i->low) + "," + num(i->high);
        }
        t += "\n";
      }
    write_file_atomically(dir / "polarization.csv", t);
  }
  {  // speed against |Π| at Δt_opt: every window
    std::string t = "kind,norm_polarization,speed,angle\n";
    for (const auto& [kind, pts] : r.speed_vs_polarization)
      for (const auto& p : pts)
        if (std::isfinite(p.norm_polarization))
          t += kind + "," + num(p.norm_polarization) + "," + num(p.speed) + "," + num(p.angle) + "\n";
    write_file_atomically(dir / "speed_polarization.csv", t);
  }
  {  // histograms of |u| at Δt_opt conditioned on |Π| (quartiles of |Π|), per kind: Figs. 6–7
    std::string t = "kind,pi_low,pi_high,u_low,u_high,count,fraction\n";
    plot_spec fig{"Speed at dt_opt by |Pi| quartile (" + std::string(r.speed_vs_polarization.empty() ? "" : "CN-N") + ")",
                  "|u| (" + s.length_unit + "/" + s.time_unit + ")", "fraction of windows", false, false, {}, {}, 900, 650};
    for (const auto& [kind, pts] : r.speed_vs_polarization) {
      std::vector<analysis::speed_polarization_point> v;
      for (const auto& p : pts)
        if (std::isfinite(p.norm_polarization) && std::isfinite(p.speed)) v.push_back(p);
      if (v.size() < 8) continue;
      std::vector<double> norms, speeds;
      for (const auto& p : v) norms.push_back(p.norm_polarization), speeds.push_back(p.speed);
      std::sort(norms.begin(), norms.end());
      std::sort(speeds.begin(), speeds.end());
      // A cell that never moves has u_max = 0: one bin scale for it, and no 0/0 as an index.
      const double u_top = speeds[speeds.size() * 99 / 100], u_max = u_top > 0 ? u_top : 1.0;
      constexpr int u_bins = 20;
      const int colours[] = {9, 3, 8, 1};
      for (int q = 0; q < 4; ++q) {
        const double lo = norms[norms.size() * q / 4], hi = q == 3 ? norms.back() : norms[norms.size() * (q + 1) / 4];
        std::vector<double> count(u_bins + 1, 0.0);
        double total = 0;
        for (const auto& p : v) {
          if (p.norm_polarization < lo || (q < 3 ? p.norm_polarization >= hi : p.norm_polarization > hi)) continue;
          // Speeds above the 99th percentile go to the overflow bin [u_99, inf), its own row.
          const int b = p.speed >= u_max ? u_bins : static_cast<int>(p.speed / u_max * u_bins);
          count[b] += 1, total += 1;
        }
        char label[96];
        std::snprintf(label, sizeof label, "|Pi| in [%.3g, %.3g]", lo, hi);
        plot_series line{label, {}, {}, plot_series::style::line_points, colours[q]};
        for (int b = 0; b <= u_bins; ++b) {
          const double ulo = u_max * b / u_bins, uhi = b == u_bins ? INFINITY : u_max * (b + 1) / u_bins;
          t += kind + "," + num(lo) + "," + num(hi) + "," + num(ulo) + "," + num(uhi) + "," + num(count[b]) + "," +
               num(total > 0 ? count[b] / total : 0.0) + "\n";
          if (b == u_bins) break;  // the overflow bin is in the table, not on the line
          line.x.push_back(0.5 * (ulo + uhi));
          line.y.push_back(total > 0 ? count[b] / total : 0.0);
        }
        if (kind == "CN-N") fig.series.push_back(line);
      }
    }
    write_file_atomically(dir / "speed_histograms.csv", t);
    if (!fig.series.empty()) write_plot_png(dir / "figures" / "speed_histograms.png", fig);
  }
  {  // summary.json
    const auto& m = r.modified;
    std::ostringstream j;
    j << "{\n  \"cellpotts_version\": " << json_string(version_string) << ",\n";
    j << "  \"units\": {\"time\": " << json_string(s.time_unit) << ", \"length\": " << json_string(s.length_unit) << "},\n";
    j << "  \"settings\": {";
    for (std::size_t i = 0; i < s.entries.size(); ++i) j << (i ? ", " : "") << json_string(s.entries[i].first) << ": " << s.entries[i].second;
    j << "},\n";
    j << "  \"data\": {\"tracks\": " << r.data.tracks.size() << ", \"sampling_interval\": " << json_number(r.data.dt)
      << ", \"gaps\": " << r.gaps.gaps << ", \"tracks_with_gaps\": " << r.gaps.tracks_with_gaps
      << ", \"tracks_dropped\": " << r.gaps.tracks_dropped << ", \"frames_interpolated\": " << r.gaps.frames_interpolated << "},\n";
    j << "  \"fit_window\": [" << json_number(r.window.min_lag) << ", " << json_number(r.window.max_lag) << "],\n";
    j << "  \"classic_furth\": {\"convention\": \"Eq. 1: MSD = 2 d D [dt - P(1 - exp(-dt/P))]\", \"D\": " << json_number(r.classic.D)
      << ", \"P\": " << json_number(r.classic.P) << ", \"se_D_naive\": " << json_number(r.classic.se_D) << ", \"se_P_naive\": "
      << json_number(r.classic.se_P) << ", \"rss\": " << json_number(r.classic.rss) << ", \"points\": " << r.classic.points << "},\n";
    j << "  \"modified_furth\": {\"convention\": \"Eq. 3: MSD = 2D[dt - P(1 - exp(-dt/P))] + 2DS/(1-S) dt\", \"D\": " << json_number(m.D)
      << ", \"P\": " << json_number(m.P) << ", \"S\": " << json_number(m.S)
      << ", \"diffusion_coefficient_2d\": " << json_number(m.diffusion_2d())
      << ", \"diffusion_coefficient_2d_definition\": \"D/(2(1-S)): long-time MSD = 4 D_2d dt\""
      << ", \"se_naive\": {\"D\": " << json_number(m.se_D) << ", \"P\": " << json_number(m.se_P) << ", \"S\": " << json_number(m.se_S)
      << "}, \"rss\": " << json_number(m.rss) << ", \"points\": " << m.points << ", \"converged\": " << (m.converged ? "true" : "false")
      << ", \"flags\": [";
    for (std::size_t i = 0; i < m.flags.size(); ++i) j << (i ? ", " : "") << json_string(m.flags[i]);
    j << "]";
    if (r.ci)
      j << ", \"bootstrap\": {\"over\": \"whole tracks\", \"resamples\": " << r.ci->resamples << ", \"failed\": " << r.ci->failed
        << ", \"confidence\": " << json_number(r.ci->confidence) << ", \"seed\": " << r.ci->seed << ", \"D\": " << interval_json(r.ci->D)
        << ", \"P\": " << interval_json(r.ci->P) << ", \"S\": " << interval_json(r.ci->S)
        << ", \"diffusion_coefficient_2d\": " << interval_json(r.ci->diffusion_2d) << "}";
    j << "},\n";
    const auto& sd = r.second_derivative;
    j << "  \"second_derivative_recipe\": {\"ok\": " << (sd.ok ? "true" : "false") << ", \"D\": " << json_number(sd.D)
      << ", \"P\": " << json_number(sd.P) << ", \"S\": " << json_number(sd.S) << ", \"points\": " << sd.points_used << "},\n";
    j << "  \"natural_units\": {\"time\": " << json_number(T) << ", \"length\": " << json_number(L) << "},\n";
    j << "  \"optimal_interval\": {\"tau_opt\": " << json_number(r.tau_opt) << ", \"alpha_opt\": " << json_number(r.alpha_opt)
      << ", \"dt_opt\": " << json_number(r.dt_opt) << ", \"lag_opt\": " << r.lag_opt << ", \"method\": \"root of m(m' + x m'') - x m'^2\""
      << ", \"power_law_tau_opt\": " << json_number(m.S > 0 ? analysis::theory::power_law_interval(m.S) : NAN)
      << ", \"empirical_alpha_max\": " << json_number(r.empirical_alpha_max) << ", \"empirical_alpha_max_lag\": "
      << json_number(r.empirical_alpha_lag) << "},\n";
    double speed_opt = NAN;
    for (const auto& row : r.speed)
      if (row.lag == r.lag_opt) speed_opt = row.mean_speed;
    j << "  \"speed_at_dt_opt\": {\"mean_speed\": " << json_number(speed_opt) << ", \"mean_speed_natural\": "
      << json_number(speed_opt * T / L) << ", \"epsilon\": " << json_number(r.epsilon_opt);
    if (r.motion_ci) {
      const auto& ci = interval_at(r.motion_ci->speed, r.lag_opt);
      j << ", \"bootstrap\": {\"mean_speed\": " << interval_json(ci.mean_speed) << ", \"mean_speed_natural\": "
        << interval_json({ci.mean_speed.low * T / L, ci.mean_speed.high * T / L}) << ", \"epsilon\": " << interval_json(ci.relative_error) << "}";
    }
    j << "},\n";
    j << "  \"polarization_at_dt_opt\": {";
    bool first = true;
    for (const auto& [kind, rows] : r.polarization)
      for (const auto& row : rows)
        if (row.lag == r.lag_opt) {
          j << (first ? "" : ", ") << json_string(kind) << ": {\"xi\": " << json_number(row.xi) << ", \"mean_cos\": "
            << json_number(row.mean_cos) << ", \"sd_angle\": " << json_number(row.sd_angle) << ", \"circular_sd\": "
            << json_number(row.circular_sd) << ", \"u_parallel\": " << json_number(row.mean_parallel_speed)
            << ", \"mean_norm\": " << json_number(row.mean_norm) << ", \"windows\": " << row.windows
            << ", \"speed_norm_r\": " << json_number(row.speed_norm_r) << ", \"xi_peak_delta\": " << json_number(analysis::xi_peak_delta(rows));
          if (r.motion_ci) {
            const auto& ci = interval_at(kind_intervals(*r.motion_ci, kind), r.lag_opt);
            j << ", \"bootstrap\": {\"xi\": " << interval_json(ci.xi) << ", \"sd_angle\": " << interval_json(ci.sd_angle)
              << ", \"mean_norm\": " << interval_json(ci.mean_norm) << ", \"u_parallel\": " << interval_json(ci.mean_parallel_speed)
              << ", \"speed_norm_r\": " << interval_json(ci.speed_norm_r) << ", \"xi_peak_delta\": "
              << interval_json(peak_interval(*r.motion_ci, kind)) << "}";
          }
          j << "}";
          first = false;
        }
    j << "},\n";
    if (r.motion_ci)
      j << "  \"motion_bootstrap\": {\"over\": \"whole tracks\", \"resamples\": " << r.motion_ci->resamples
        << ", \"confidence\": " << json_number(r.motion_ci->confidence) << ", \"seed\": " << r.motion_ci->seed
        << ", \"conditional_on\": \"the point estimate's dt_opt and delta grid; the fit's resamples (same seed, same tracks)\"},\n";
    j << "  \"notes\": [";
    for (std::size_t i = 0; i < r.notes.size(); ++i) j << (i ? ", " : "") << json_string(r.notes[i]);
    j << "]\n}\n";
    write_file_atomically(dir / "summary.json", j.str());
  }
  {  // set_summary.csv: the one-row digest of this data set that `cellpotts compare` collects
    double speed_opt = NAN;
    for (const auto& row : r.speed)
      if (row.lag == r.lag_opt) speed_opt = row.mean_speed;
    std::string head = "D,P,S,D_2d,tau_opt,alpha_opt,dt_opt,mean_speed_opt,mean_speed_opt_natural,epsilon";
    std::string row = num(r.modified.D) + "," + num(r.modified.P) + "," + num(r.modified.S) + "," +
                      num(r.modified.diffusion_2d()) + "," + num(r.tau_opt) + "," + num(r.alpha_opt) + "," + num(r.dt_opt) +
                      "," + num(speed_opt) + "," + num(speed_opt * T / L) + "," + num(r.epsilon_opt);
    for (const auto& [kind, rows] : r.polarization)
      for (const auto& p : rows)
        if (p.lag == r.lag_opt) {
          head += ",norm_" + kind + ",xi_" + kind + ",mean_cos_" + kind + ",u_parallel_" + kind;
          row += "," + num(p.mean_norm) + "," + num(p.xi) + "," + num(p.mean_cos) + "," + num(p.mean_parallel_speed);
        }
    write_file_atomically(dir / "set_summary.csv", head + "\n" + row + "\n");
  }
  // Figures (the paper's Figs. 3–7).
  msd_figure(dir / "figures" / "msd.png", r, s);
  {
    plot_spec p{"Mean speed over an interval", "delta (" + s.time_unit + ")", "<u>_delta (" + s.length_unit + "/" + s.time_unit + ")", true, true, {}, {{r.dt_opt, "dt#dopt"}}, 900, 650};
    plot_series sp{"<|u|>_delta", {}, {}, plot_series::style::line_points, 9};
    for (const auto& row : r.speed) sp.x.push_back(row.delta), sp.y.push_back(row.mean_speed);
    p.series = {sp};
    write_plot_png(dir / "figures" / "speed.png", p);
  }
  {
    plot_spec p{"Local log-log slope of the MSD", "lag (" + s.time_unit + ")", "alpha", true, false, {}, {{r.dt_opt, "dt#dopt"}}, 900, 650};
    plot_series me{"measured", {}, {}, plot_series::style::points, 9}, th{"theory at fitted S", {}, {}, plot_series::style::line, 1};
    for (const auto& [lag, a] : r.empirical_alpha) {
      me.x.push_back(lag), me.y.push_back(a);
      th.x.push_back(lag), th.y.push_back(analysis::theory::slope(lag / T, r.modified.S));
    }
    p.series = {me, th};
    write_plot_png(dir / "figures" / "alpha.png", p);
  }
  if (!r.polarization.empty()) {
    const int colours[] = {1, 3, 9, 13, 8, 2};
    plot_spec xi{"Polarization against motion", "delta (" + s.time_unit + ")", "xi = <cos theta>/<|sin theta|>", true, false, {}, {{r.dt_opt, "dt#dopt"}}, 900, 650};
    plot_spec up{"Speed along the polarization", "delta (" + s.time_unit + ")", "u_par (" + s.length_unit + "/" + s.time_unit + ")", true, false, {}, {{r.dt_opt, "dt#dopt"}}, 900, 650};
    for (std::size_t k = 0; k < r.polarization.size(); ++k) {
      plot_series a{r.polarization[k].first, {}, {}, plot_series::style::line_points, colours[k % 6]};
      plot_series b = a;
      for (const auto& row : r.polarization[k].second) {
        a.x.push_back(row.delta), a.y.push_back(row.xi);
        b.x.push_back(row.delta), b.y.push_back(row.mean_parallel_speed);
      }
      xi.series.push_back(a);
      up.series.push_back(b);
    }
    write_plot_png(dir / "figures" / "xi.png", xi);
    write_plot_png(dir / "figures" / "u_parallel.png", up);
    plot_spec sc{"Speed at dt_opt against |Pi|", "|Pi| (" + s.length_unit + ")", "|u| (" + s.length_unit + "/" + s.time_unit + ")", false, false, {}, {}, 900, 650};
    for (std::size_t k = 0; k < r.speed_vs_polarization.size(); ++k) {
      plot_series c{r.speed_vs_polarization[k].first, {}, {}, plot_series::style::points, colours[k % 6]};
      const auto& pts = r.speed_vs_polarization[k].second;
      const std::size_t stride = std::max<std::size_t>(1, pts.size() / 3000);  // keep the picture readable
      for (std::size_t i = 0; i < pts.size(); i += stride) c.x.push_back(pts[i].norm_polarization), c.y.push_back(pts[i].speed);
      sc.series.push_back(c);
    }
    write_plot_png(dir / "figures" / "speed_polarization.png", sc);
  }
}

namespace {

constexpr const char* per_cell_header = "id,points,duration,status,D,P,S,se_D,se_P,se_S,D_2d,tau_opt,dt_opt,rss,fit_points,flags";

// RFC 4180 field: quoted, inner quotes doubled (split_csv_line reads it back).
std::string csv_quoted(const std::string& v) {
  std::string out = "\"";
  for (char c : v) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A histogram as a step line: 2 points per bin edge. Log-spaced bins when `log` (positive values).
plot_series histogram_series(std::vector<double> v, bool log, const std::string& label) {
  plot_series h{label, {}, {}, plot_series::style::line, 9};
  if (v.empty()) return h;
  std::sort(v.begin(), v.end());
  double lo = v.front(), hi = v.back();
  if (log) lo = std::log10(lo), hi = std::log10(hi);
  if (!(hi > lo)) lo -= 0.5, hi += 0.5;
  const int bins = std::clamp(static_cast<int>(std::ceil(std::sqrt(static_cast<double>(v.size())))), 5, 40);
  std::vector<double> count(static_cast<std::size_t>(bins), 0.0);
  for (double x : v) {
    const double u = ((log ? std::log10(x) : x) - lo) / (hi - lo);
    count[static_cast<std::size_t>(std::clamp(static_cast<int>(u * bins), 0, bins - 1))] += 1;
  }
  auto edge = [&](int b) {
    const double e = lo + (hi - lo) * b / bins;
    return log ? std::pow(10.0, e) : e;
  };
  h.x.push_back(edge(0)), h.y.push_back(0);
  for (int b = 0; b < bins; ++b) {
    h.x.push_back(edge(b)), h.y.push_back(count[static_cast<std::size_t>(b)]);
    h.x.push_back(edge(b + 1)), h.y.push_back(count[static_cast<std::size_t>(b)]);
  }
  h.x.push_back(edge(bins)), h.y.push_back(0);
  return h;
}

}  // namespace

void write_population(const std::filesystem::path& dir, const analysis::population_result& p, const analysis_settings& s,
                      const analysis::modified_fit* pooled) {
  using analysis::cell_parameter;
  {
    std::string t = std::string(per_cell_header) + "\n";
    for (const auto& c : p.cells) {
      const bool has = c.status == analysis::per_track_status::fitted || c.status == analysis::per_track_status::flagged;
      const auto& f = c.fit;
      std::string flags;
      for (const auto& fl : f.flags) flags += (flags.empty() ? "" : "; ") + fl;
      t += csv_quoted(c.id) + "," + std::to_string(c.points) + "," + num(c.duration) + "," + analysis::to_string(c.status) + ",";
      if (has)
        t += num(f.D) + "," + num(f.P) + "," + num(f.S) + "," + num(f.se_D) + "," + num(f.se_P) + "," + num(f.se_S) + "," +
             num(f.diffusion_2d()) + "," + num(c.tau_opt) + "," + num(c.dt_opt) + "," + num(f.rss) + "," + std::to_string(f.points);
      else
        t += "nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,0";
      t += "," + csv_quoted(flags) + "\n";
    }
    write_file_atomically(dir / "per_cell_fits.csv", t);
  }
  {
    std::string t = "parameter,n,mean,sd,min,q05,q25,median,q75,q95,max,log_mean,log_sd\n";
    for (auto q : analysis::all_cell_parameters) {
      const auto& d = p.of(q);
      t += std::string(analysis::to_string(q)) + "," + std::to_string(d.n) + "," + num(d.mean) + "," + num(d.sd) + "," +
           num(d.min) + "," + num(d.q05) + "," + num(d.q25) + "," + num(d.median) + "," + num(d.q75) + "," + num(d.q95) + "," +
           num(d.max) + "," + num(d.log_mean) + "," + num(d.log_sd) + "\n";
    }
    t += "# tracks " + std::to_string(p.cells.size()) + ", fitted " + std::to_string(p.fitted) + ", flagged " +
         std::to_string(p.flagged) + (p.include_flagged ? " (included)" : " (excluded)") + ", not converged " +
         std::to_string(p.not_converged) + ", too short " + std::to_string(p.too_short) + ", window reference P " +
         num(p.reference_persistence) + "\n";
    write_file_atomically(dir / "population.csv", t);
  }
  struct panel {
    cell_parameter q;
    bool log;
    std::string axis;
    double pooled_value;
  };
  const std::string lu = s.length_unit, tu = s.time_unit;
  const std::vector<panel> panels{
      {cell_parameter::D, true, "D (" + lu + "#u2#d/" + tu + ", Eq. 3)", pooled ? pooled->D : NAN},
      {cell_parameter::P, true, "P (" + tu + ")", pooled ? pooled->P : NAN},
      {cell_parameter::S, false, "S", pooled ? pooled->S : NAN},
      {cell_parameter::tau_opt, false, "dtau#dopt (units of P)", NAN}};
  for (const auto& [q, log, axis, pooled_value] : panels) {
    const auto v = p.values(q);
    if (v.empty()) continue;
    const auto& d = p.of(q);
    plot_spec fig{"Per-cell " + std::string(analysis::to_string(q)) + ": " + std::to_string(v.size()) + " cells", axis,
                  "cells", log, false, {histogram_series(v, log, "")}, {{d.median, "median"}}, 900, 650};
    if (std::isfinite(pooled_value)) fig.vertical_lines.push_back({pooled_value, "pooled fit"});
    write_plot_png(dir / "figures" / ("per_cell_" + std::string(analysis::to_string(q)) + ".png"), fig);
  }
}

analysis::population_result read_per_cell_fits(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw config_error(file.string() + ": cannot be read (run `cellpotts analyze` on the data set first)");
  return read_per_cell_fits(in, file.string());
}

analysis::population_result read_per_cell_fits(std::istream& in, const std::string& source) {
  std::string line;
  if (!std::getline(in, line) || line != per_cell_header)
    throw config_error(source + ":1: not a per_cell_fits.csv header (expected '" + per_cell_header + "')");
  analysis::population_result p;
  std::size_t n = 1;
  const auto header = split_csv_line(per_cell_header);
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const std::string where = source + ":" + std::to_string(n);
    const auto f = split_csv_line(line);
    if (f.size() != header.size())
      throw config_error(where + ": " + std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size()));
    analysis::per_track_fit c;
    c.id = f[0];
    auto number = [&](std::size_t i) {
      double v;
      if (f[i] == "nan") return static_cast<double>(NAN);
      if (!parse_double(f[i], v)) throw config_error(where + ": column '" + header[i] + "': '" + f[i] + "' is not a number");
      return v;
    };
    const double points = number(1);
    if (!(points >= 0 && points < 1e15 && points == std::floor(points)))
      throw config_error(where + ": column 'points': '" + f[1] + "' is not a count");
    c.points = static_cast<std::size_t>(points);
    c.duration = number(2);
    bool known = false;
    for (auto st : {analysis::per_track_status::fitted, analysis::per_track_status::flagged,
                    analysis::per_track_status::not_converged, analysis::per_track_status::too_short})
      if (f[3] == analysis::to_string(st)) c.status = st, known = true;
    if (!known) throw config_error(where + ": column 'status': '" + f[3] + "' (allowed: fitted, flagged, not-converged, too-short)");
    c.fit.D = number(4), c.fit.P = number(5), c.fit.S = number(6);
    c.fit.se_D = number(7), c.fit.se_P = number(8), c.fit.se_S = number(9);
    c.tau_opt = number(11), c.dt_opt = number(12), c.fit.rss = number(13);
    c.fit.converged = c.usable(true);
    if (c.status == analysis::per_track_status::flagged) c.fit.flags.push_back(f[15]);
    p.add(std::move(c));
  }
  p.summarize_cells();
  return p;
}

}  // namespace cellpotts::io
