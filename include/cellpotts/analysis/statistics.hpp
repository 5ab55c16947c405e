// Sample statistics shared by the analysis: quantiles (R's type 7, numpy's default "linear"),
// a distribution summary, and a two-sample permutation test (docs/analysis.md §12).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cellpotts::analysis {

/// Quantile f ∈ [0, 1] of an ascending sample by linear interpolation between order
/// statistics (R type 7 / numpy "linear"). NaN for an empty sample.
[[nodiscard]] double quantile_of_sorted(std::span<const double> sorted, double f) noexcept;

struct distribution_summary {
  std::size_t n = 0;
  double mean = 0, sd = 0;                 ///< sd with n − 1 (0 for n = 1)
  double min = 0, q05 = 0, q25 = 0, median = 0, q75 = 0, q95 = 0, max = 0;
  double log_mean = 0, log_sd = 0;         ///< of ln x when every value is > 0, else NaN
  [[nodiscard]] double iqr() const noexcept { return q75 - q25; }
};
/// Summary of the finite values of `values` (NaN and ±inf are skipped).
[[nodiscard]] distribution_summary summarize(std::span<const double> values);

enum class two_sample_statistic : std::uint8_t {
  median_difference,  ///< median(a) − median(b)
  mean_difference,    ///< mean(a) − mean(b)
  log_mean_ratio,     ///< mean(ln a) − mean(ln b) (positive values only)
};
[[nodiscard]] const char* to_string(two_sample_statistic s) noexcept;
[[nodiscard]] two_sample_statistic two_sample_statistic_from(const std::string& name);

struct permutation_result {
  double observed = 0;       ///< the statistic on the samples as given
  double p_value = 1;        ///< two-sided: P(|T*| ≥ |T|) under exchangeability
  std::size_t permutations = 0;  ///< relabellings evaluated (all of them when `exact`)
  bool exact = false;        ///< every split of the pooled sample enumerated
  std::size_t n_a = 0, n_b = 0;
};
/// Two-sided permutation test of "a and b come from one population": the labels of the
/// pooled sample are reshuffled. Exact enumeration when C(n_a + n_b, n_a) ≤ `permutations`,
/// else `permutations` random relabellings (stream 0 of `seed`) with p = (1 + hits)/(1 + N),
/// which never reports 0. Ties (|T*| within 1e-12·|T| of |T|) count as hits.
[[nodiscard]] permutation_result permutation_test(std::span<const double> a, std::span<const double> b,
                                                  two_sample_statistic statistic, std::size_t permutations,
                                                  std::uint64_t seed);
/// The statistic itself (the test's reference, exposed for tests and tables).
[[nodiscard]] double two_sample_value(std::span<const double> a, std::span<const double> b, two_sample_statistic s);

}  // namespace cellpotts::analysis
