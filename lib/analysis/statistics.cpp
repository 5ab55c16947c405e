#include "cellpotts/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "cellpotts/analysis/tracks.hpp"
#include "names.hpp"
#include "cellpotts/core/random.hpp"

namespace cellpotts::analysis {

double quantile_of_sorted(std::span<const double> v, double f) noexcept {
  if (v.empty()) return NAN;
  const double x = f * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(x);
  return i + 1 < v.size() ? v[i] + (x - static_cast<double>(i)) * (v[i + 1] - v[i]) : v.back();
}

namespace {

double mean_of(std::span<const double> v) noexcept {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return quantile_of_sorted(v, 0.5);
}

double log_mean_of(std::span<const double> v) {
  double s = 0;
  for (double x : v) s += std::log(x);
  return s / static_cast<double>(v.size());
}

}  // namespace

distribution_summary summarize(std::span<const double> values) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  distribution_summary d;
  d.n = v.size();
  if (v.empty()) {
    d.mean = d.sd = d.min = d.q05 = d.q25 = d.median = d.q75 = d.q95 = d.max = d.log_mean = d.log_sd = NAN;
    return d;
  }
  std::sort(v.begin(), v.end());
  d.mean = mean_of(v);
  double ss = 0;
  for (double x : v) ss += (x - d.mean) * (x - d.mean);
  d.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  d.min = v.front(), d.max = v.back();
  d.q05 = quantile_of_sorted(v, 0.05), d.q25 = quantile_of_sorted(v, 0.25), d.median = quantile_of_sorted(v, 0.5);
  d.q75 = quantile_of_sorted(v, 0.75), d.q95 = quantile_of_sorted(v, 0.95);
  if (v.front() > 0) {
    d.log_mean = log_mean_of(v);
    double sl = 0;
    for (double x : v) sl += (std::log(x) - d.log_mean) * (std::log(x) - d.log_mean);
    d.log_sd = v.size() > 1 ? std::sqrt(sl / static_cast<double>(v.size() - 1)) : 0.0;
  } else {
    d.log_mean = d.log_sd = NAN;
  }
  return d;
}

const char* to_string(two_sample_statistic s) noexcept {
  switch (s) {
    case two_sample_statistic::median_difference: return "median-difference";
    case two_sample_statistic::mean_difference: return "mean-difference";
    case two_sample_statistic::log_mean_ratio: return "log-mean-ratio";
  }
  return "?";
}

two_sample_statistic two_sample_statistic_from(const std::string& name) {
  return detail::parse_name(name, {two_sample_statistic::median_difference, two_sample_statistic::mean_difference,
                                   two_sample_statistic::log_mean_ratio},
                            "two-sample statistic");
}

double two_sample_value(std::span<const double> a, std::span<const double> b, two_sample_statistic s) {
  switch (s) {
    case two_sample_statistic::median_difference:
      return median_of({a.begin(), a.end()}) - median_of({b.begin(), b.end()});
    case two_sample_statistic::mean_difference: return mean_of(a) - mean_of(b);
    case two_sample_statistic::log_mean_ratio: return log_mean_of(a) - log_mean_of(b);
  }
  return NAN;
}

permutation_result permutation_test(std::span<const double> a, std::span<const double> b, two_sample_statistic statistic,
                                    std::size_t permutations, std::uint64_t seed) {
  if (a.empty() || b.empty()) throw analysis_error("permutation test: both samples need at least one value");
  for (auto v : {a, b})
    for (double x : v) {
      if (!std::isfinite(x)) throw analysis_error("permutation test: a value is not finite");
      if (statistic == two_sample_statistic::log_mean_ratio && !(x > 0))
        throw analysis_error("permutation test: log-mean-ratio needs positive values");
    }
  if (permutations == 0) throw analysis_error("permutation test: needs at least one permutation");
  permutation_result r;
  r.n_a = a.size(), r.n_b = b.size();
  r.observed = two_sample_value(a, b, statistic);
  const double threshold = std::abs(r.observed) * (1 - 1e-12);
  std::vector<double> pooled(a.begin(), a.end());
  pooled.insert(pooled.end(), b.begin(), b.end());
  const std::size_t n = pooled.size(), k = a.size();
  std::vector<double> first(k), second(n - k);

  // C(n, k), stopping as soon as it exceeds the budget.
  double splits = 1;
  for (std::size_t i = 0; i < k && splits <= static_cast<double>(permutations); ++i)
    splits = splits * static_cast<double>(n - i) / static_cast<double>(i + 1);
  std::size_t hits = 0;
  if (splits <= static_cast<double>(permutations)) {
    // Every k-subset of the pooled indices, in lexicographic order.
    std::vector<std::size_t> pick(k);
    std::iota(pick.begin(), pick.end(), 0);
    std::vector<char> in(n);
    for (;;) {
      std::fill(in.begin(), in.end(), 0);
      for (std::size_t i = 0; i < k; ++i) first[i] = pooled[pick[i]], in[pick[i]] = 1;
      for (std::size_t i = 0, j = 0; i < n; ++i)
        if (!in[i]) second[j++] = pooled[i];
      if (std::abs(two_sample_value(first, second, statistic)) >= threshold) ++hits;
      ++r.permutations;
      std::size_t i = k;
      while (i > 0 && pick[i - 1] == n - k + i - 1) --i;
      if (i == 0) break;
      ++pick[i - 1];
      for (std::size_t j = i; j < k; ++j) pick[j] = pick[j - 1] + 1;
    }
    r.exact = true;
    r.p_value = static_cast<double>(hits) / static_cast<double>(r.permutations);
    return r;
  }
  rng g = rng::stream(seed, 0);
  std::vector<double> shuffled = pooled;
  for (std::size_t p = 0; p < permutations; ++p) {
    for (std::size_t i = n - 1; i > 0; --i) std::swap(shuffled[i], shuffled[uniform_below(g, i + 1)]);
    std::copy(shuffled.begin(), shuffled.begin() + static_cast<std::ptrdiff_t>(k), first.begin());
    std::copy(shuffled.begin() + static_cast<std::ptrdiff_t>(k), shuffled.end(), second.begin());
    if (std::abs(two_sample_value(first, second, statistic)) >= threshold) ++hits;
  }
  r.permutations = permutations;
  r.p_value = static_cast<double>(1 + hits) / static_cast<double>(1 + permutations);
  return r;
}

}  // namespace cellpotts::analysis
