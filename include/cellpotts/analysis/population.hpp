// Per-cell analysis (docs/analysis.md §12): the modified Fürth equation fitted to each track's
// own time-averaged MSD, the population distribution of D, P, S, Δτ_opt and Δt_opt, and the
// comparison of two populations by permutation tests on the per-cell values.
//
// A single track's MSD is noisy at long lags, and P is only identifiable from lags of a few P:
// each track is fitted on [0, min(k·P_pool, fraction × its duration)], where P_pool is the
// persistence time of the pooled fit of the whole set (on synthetic cells the per-cell scatter
// of P is 5× smaller with k = 4 than with a quarter of the track, §12). Tracks with too few
// points or too few lags in that window are counted, not fitted. A fit that converges with
// identifiability flags (S at a bound, P shorter than two sampling intervals, P beyond the
// window, ...) stays in the table, marked, but by default out of the distributions: on real
// tracks such fits are mostly degenerate (P → 0 with S → 0.9 on BT549), and one of them moves
// a log-scale spread by an order of magnitude. `include_flagged = true` takes them in.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cellpotts/analysis/furth.hpp"
#include "cellpotts/analysis/msd.hpp"
#include "cellpotts/analysis/statistics.hpp"

namespace cellpotts::analysis {

struct per_track_options {
  std::size_t min_points = 50;       ///< tracks with fewer points are not fitted
  std::size_t min_lags = 8;          ///< MSD lags needed inside the fit window
  double window_persistences = 4.0;  ///< window [0, min(k·P_pool, fraction × duration)] ...
  double fit_max_fraction = 0.25;
  double fit_max_lag = 0;            ///< ... or [0, fit_max_lag] when > 0 (time units)
  double reference_persistence = 0;  ///< P_pool; 0: from a pooled fit of the set
  fit_weighting weighting = fit_weighting::relative;
  bool include_flagged = false;      ///< converged fits with flags enter the distributions
  double tolerance = 1e-3;           ///< times on the sampling grid within tolerance·dt
  msd_method method = msd_method::automatic;
};

enum class per_track_status : std::uint8_t {
  fitted,         ///< converged, no flag
  flagged,        ///< converged, with identifiability flags
  not_converged,  ///< the fit failed to converge (or produced non-finite values)
  too_short,      ///< fewer than min_points points or min_lags lags in the window
};
[[nodiscard]] const char* to_string(per_track_status s) noexcept;

struct per_track_fit {
  std::string id;
  std::size_t points = 0;
  double duration = 0;
  per_track_status status = per_track_status::too_short;
  modified_fit fit;                    ///< empty unless fitted or flagged
  double tau_opt = 0, dt_opt = 0;      ///< Δτ_opt(S) and Δτ_opt·P (NaN when S is at a bound)
  [[nodiscard]] bool usable(bool include_flagged) const noexcept {
    return status == per_track_status::fitted || (include_flagged && status == per_track_status::flagged);
  }
};

/// The per-cell quantities the distributions and tests are over.
enum class cell_parameter : std::uint8_t { D, P, S, tau_opt, dt_opt };
inline constexpr std::array<cell_parameter, 5> all_cell_parameters{cell_parameter::D, cell_parameter::P, cell_parameter::S,
                                                                   cell_parameter::tau_opt, cell_parameter::dt_opt};
[[nodiscard]] const char* to_string(cell_parameter p) noexcept;
[[nodiscard]] double value_of(const per_track_fit& f, cell_parameter p) noexcept;

struct population_result {
  std::vector<per_track_fit> cells;  ///< one per input track, in input order
  std::size_t fitted = 0, flagged = 0, not_converged = 0, too_short = 0;
  bool include_flagged = false;
  double reference_persistence = 0;  ///< the P_pool the windows were set from (0: fixed windows)
  std::array<distribution_summary, 5> summary;  ///< indexed like all_cell_parameters
  /// Appends a cell and counts its status.
  void add(per_track_fit cell);
  /// Recomputes `summary` from the cells (after the last add).
  void summarize_cells();
  /// The values of one parameter over the usable cells (finite only), in cell order.
  [[nodiscard]] std::vector<double> values(cell_parameter p) const;
  [[nodiscard]] const distribution_summary& of(cell_parameter p) const noexcept {
    return summary[static_cast<std::size_t>(p)];
  }
};

/// Fits every track of `s` on its own (`s.dt` must be set; positions in `s.dims` dimensions).
[[nodiscard]] population_result fit_per_track(const track_set& s, const per_track_options& o = {});

/// One permutation test per cell parameter between two populations' usable cells.
struct population_comparison {
  cell_parameter parameter;
  permutation_result test;
  double median_a = 0, median_b = 0;
};
[[nodiscard]] std::vector<population_comparison> compare_populations(const population_result& a, const population_result& b,
                                                                     two_sample_statistic statistic,
                                                                     std::size_t permutations, std::uint64_t seed);

}  // namespace cellpotts::analysis
