#include "cellpotts/analysis/msd.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>

#include "names.hpp"

namespace cellpotts::analysis {

namespace {

double squared_distance(const point& a, const point& b, int dims) {
  double s = 0;
  for (int i = 0; i < dims; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

void direct_sums(const track& tr, const std::vector<std::int64_t>& f, int dims, track_sums& out) {
  const std::int64_t max_lag = static_cast<std::int64_t>(out.sum.size()) - 1;
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = i + 1; j < f.size(); ++j) {
      const std::int64_t k = f[j] - f[i];
      if (k > max_lag) break;
      out.sum[k] += squared_distance(tr.r[i], tr.r[j], dims);
      ++out.count[k];
    }
}

/// Σ_i w_i w_{i+k} |x_{i+k} − x_i|² from correlations of the frame grid:
///   = corr(w, B)[k] + corr(B, w)[k] − 2 Σ_a corr(A_a, A_a)[k],  A_a = w·x_a, B = w·|x|²,
/// and the count corr(w, w)[k]; corr(f, g)[k] = Σ_i f_i g_{i+k} = IFFT(conj(F)·G)[k].
void fft_sums(const track& tr, const std::vector<std::int64_t>& f, int dims, track_sums& out) {
  const std::int64_t max_lag = static_cast<std::int64_t>(out.sum.size()) - 1;
  const std::size_t frames = static_cast<std::size_t>(f.back() + 1);
  std::size_t n = 1;
  while (n < 2 * frames) n <<= 1;
  // Buffers and the FFT object (with its plans and twiddles) are reused across calls:
  // allocating and planning dominated the cost otherwise. One workspace per thread.
  struct workspace {
    Eigen::FFT<double> fft;
    std::vector<double> w, b, a, s_cross, s_auto, s_count;
    std::vector<std::complex<double>> W, B, A, cross, auto_a, ww;
    workspace() { fft.SetFlag(Eigen::FFT<double>::HalfSpectrum); }
  };
  thread_local workspace ws;
  // Centre positions first: the sums are translation invariant and this keeps them small.
  point mean{};
  for (const auto& p : tr.r)
    for (int c = 0; c < dims; ++c) mean[c] += p[c] / static_cast<double>(tr.r.size());
  ws.w.assign(n, 0.0);
  ws.b.assign(n, 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto g = static_cast<std::size_t>(f[i]);
    ws.w[g] = 1.0;
    double r2 = 0;
    for (int c = 0; c < dims; ++c) r2 += (tr.r[i][c] - mean[c]) * (tr.r[i][c] - mean[c]);
    ws.b[g] = r2;
  }
  ws.fft.fwd(ws.W, ws.w);
  ws.fft.fwd(ws.B, ws.b);
  const std::size_t half = ws.W.size();
  ws.cross.resize(half);
  ws.ww.resize(half);
  ws.auto_a.assign(half, 0.0);
  for (std::size_t k = 0; k < half; ++k) {
    ws.cross[k] = 2.0 * std::real(std::conj(ws.W[k]) * ws.B[k]);
    ws.ww[k] = std::norm(ws.W[k]);
  }
  for (int c = 0; c < dims; ++c) {
    ws.a.assign(n, 0.0);
    for (std::size_t i = 0; i < f.size(); ++i) ws.a[static_cast<std::size_t>(f[i])] = tr.r[i][c] - mean[c];
    ws.fft.fwd(ws.A, ws.a);
    for (std::size_t k = 0; k < half; ++k) ws.auto_a[k] += std::norm(ws.A[k]);
  }
  ws.fft.inv(ws.s_cross, ws.cross);
  ws.fft.inv(ws.s_auto, ws.auto_a);
  ws.fft.inv(ws.s_count, ws.ww);
  const std::int64_t top = std::min<std::int64_t>(max_lag, static_cast<std::int64_t>(frames) - 1);
  for (std::int64_t k = 1; k <= top; ++k) {
    const auto count = static_cast<std::uint64_t>(std::llround(ws.s_count[k]));
    out.count[k] += count;
    if (count) out.sum[k] += std::max(0.0, ws.s_cross[k] - 2.0 * ws.s_auto[k]);
  }
}

}  // namespace

const char* to_string(msd_convention c) noexcept {
  switch (c) {
    case msd_convention::pooled: return "pooled";
    case msd_convention::per_track: return "per-track";
    case msd_convention::weighted: return "weighted";
  }
  return "?";
}

msd_convention msd_convention_from(const std::string& name) {
  return detail::parse_name(name, {msd_convention::pooled, msd_convention::per_track, msd_convention::weighted},
                            "MSD convention");
}

double effective_measurements(double n, double k) noexcept {
  // trackpy's _msd_N (Qian et al. 1991), n frames, lag k frames.
  if (k > n / 2) return 1.0 / (1.0 + ((n - k) * (n - k) * (n - k) + 5 * k - 4 * (n - k) * (n - k) * k - n) / (6 * (n - k) * k * k));
  return 6 * (n - k) * (n - k) * k / (2 * n - k + 4 * n * k * k - 5 * k * k * k);
}

track_sums square_displacement_sums(const track& tr, int dims, double dt, std::int64_t max_lag, double tolerance,
                                    msd_method method) {
  track_sums out;
  out.points = tr.size();
  if (tr.size() == 0) return out;
  const auto f = frames_of(tr, dt, tolerance);
  out.frames = f.back() + 1;
  const std::int64_t top = max_lag > 0 ? max_lag : f.back();
  out.sum.assign(static_cast<std::size_t>(top + 1), 0.0);
  out.count.assign(static_cast<std::size_t>(top + 1), 0);
  if (tr.size() < 2) return out;
  const bool use_fft = method == msd_method::fft || (method == msd_method::automatic && tr.size() > 1500 && top > 64);
  if (use_fft) fft_sums(tr, f, dims, out);
  else direct_sums(tr, f, dims, out);
  return out;
}

std::vector<msd_row> combine(const std::vector<const track_sums*>& sums, msd_convention c, double dt, std::int64_t max_lag) {
  std::int64_t top = 0;
  for (const auto* s : sums) top = std::max<std::int64_t>(top, static_cast<std::int64_t>(s->sum.size()) - 1);
  if (max_lag > 0) top = std::min(top, max_lag);
  std::vector<msd_row> rows;
  for (std::int64_t k = 1; k <= top; ++k) {
    double total = 0, mean_of_tracks = 0, weighted = 0, weight = 0;
    std::uint64_t windows = 0;
    std::size_t tracks = 0;
    for (const auto* s : sums) {
      if (k >= static_cast<std::int64_t>(s->count.size()) || s->count[k] == 0) continue;
      const double m = s->sum[k] / static_cast<double>(s->count[k]);
      // trackpy's weight: N(frames, k) · points / frames.
      const double n = effective_measurements(static_cast<double>(s->frames), static_cast<double>(k)) *
                       static_cast<double>(s->points) / static_cast<double>(s->frames);
      total += s->sum[k];
      windows += s->count[k];
      ++tracks;
      mean_of_tracks += m;
      weighted += n * m;
      weight += n;
    }
    if (windows == 0) continue;
    msd_row row{k, static_cast<double>(k) * dt, 0.0, windows, tracks, static_cast<double>(windows)};
    switch (c) {
      case msd_convention::pooled: row.value = total / static_cast<double>(windows); break;
      case msd_convention::per_track: row.value = mean_of_tracks / static_cast<double>(tracks); break;
      case msd_convention::weighted:
        row.value = weighted / weight;
        row.effective_n = weight;
        break;
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<msd_row> msd(const track_set& s, const msd_options& o) {
  if (!(s.dt > 0)) throw analysis_error("msd: the sampling interval dt must be set (infer_interval)");
  std::vector<track_sums> sums;
  sums.reserve(s.tracks.size());
  for (const auto& tr : s.tracks) sums.push_back(square_displacement_sums(tr, s.dims, s.dt, o.max_lag, o.tolerance, o.method));
  std::vector<const track_sums*> ptrs;
  for (const auto& x : sums) ptrs.push_back(&x);
  return combine(ptrs, o.convention, s.dt, o.max_lag);
}

namespace {
/// Pooled mean of f over windows of k index steps taken at the given start stride.
template <class F>
std::vector<msd_row> index_windows(const track_set& s, std::int64_t max_lag, bool non_overlapping, bool prefix_only, F&& f) {
  std::vector<msd_row> rows;
  for (std::int64_t k = 1; k <= max_lag; ++k) {
    double total = 0;
    std::uint64_t windows = 0;
    std::size_t tracks = 0;
    for (const auto& tr : s.tracks) {
      const auto n = static_cast<std::int64_t>(tr.size());
      bool any = false;
      const std::int64_t stride = non_overlapping ? k : 1;
      for (std::int64_t start = 0; start + k < n; start += stride) {
        total += f(tr, static_cast<std::size_t>(start), static_cast<std::size_t>(start + k));
        ++windows;
        any = true;
        if (prefix_only) break;
      }
      tracks += any;
    }
    if (windows) rows.push_back({k, static_cast<double>(k) * s.dt, total / static_cast<double>(windows), windows, tracks,
                                 static_cast<double>(windows)});
  }
  return rows;
}
}  // namespace

std::vector<msd_row> msd_nonoverlapping(const track_set& s, std::int64_t max_lag) {
  return index_windows(s, max_lag, true, false, [&](const track& tr, std::size_t i, std::size_t j) {
    return squared_distance(tr.r[i], tr.r[j], s.dims);
  });
}

std::vector<msd_row> msd_prefix(const track_set& s, std::int64_t max_lag) {
  return index_windows(s, max_lag, false, true, [&](const track& tr, std::size_t i, std::size_t j) {
    return squared_distance(tr.r[i], tr.r[j], s.dims);
  });
}

std::vector<msd_row> mean_displacement(const track_set& s, std::int64_t max_lag, double tolerance) {
  if (!(s.dt > 0)) throw analysis_error("mean_displacement: dt must be set");
  std::vector<double> total(static_cast<std::size_t>(max_lag + 1), 0.0);
  std::vector<std::uint64_t> windows(total.size(), 0);
  std::vector<std::size_t> tracks(total.size(), 0);
  for (const auto& tr : s.tracks) {
    const auto f = frames_of(tr, s.dt, tolerance);
    std::vector<char> seen(total.size(), 0);
    for (std::size_t i = 0; i < f.size(); ++i)
      for (std::size_t j = i + 1; j < f.size(); ++j) {
        const std::int64_t k = f[j] - f[i];
        if (k > max_lag) break;
        total[k] += std::sqrt(squared_distance(tr.r[i], tr.r[j], s.dims));
        ++windows[k];
        seen[k] = 1;
      }
    for (std::size_t k = 0; k < seen.size(); ++k) tracks[k] += seen[k];
  }
  std::vector<msd_row> rows;
  for (std::int64_t k = 1; k <= max_lag; ++k)
    if (windows[k])
      rows.push_back({k, static_cast<double>(k) * s.dt, total[k] / static_cast<double>(windows[k]), windows[k], tracks[k],
                      static_cast<double>(windows[k])});
  return rows;
}

std::vector<msd_row> direction_autocorrelation(const track_set& s, std::int64_t max_steps) {
  auto rows = index_windows(s, max_steps, false, false, [&](const track& tr, std::size_t i, std::size_t j) {
    point u{}, v{};
    for (int a = 0; a < s.dims; ++a) {
      u[a] = tr.r[i + 1][a] - tr.r[i][a];
      v[a] = tr.r[j][a] - tr.r[j - 1][a];
    }
    double dot = 0, nu = 0, nv = 0;
    for (int a = 0; a < s.dims; ++a) dot += u[a] * v[a], nu += u[a] * u[a], nv += v[a] * v[a];
    return nu > 0 && nv > 0 ? dot / std::sqrt(nu * nv) : 0.0;
  });
  for (auto& r : rows) r.lag_time = static_cast<double>(r.lag - 1) * s.dt;
  return rows;
}

}  // namespace cellpotts::analysis
