// The whole analysis of one data set (the runs of one parameter set, or one file of cell
// tracks): MSD → classic and modified Fürth fits (+ the second-derivative recipe and a
// bootstrap over tracks) → Δτ_opt and α_opt → the empirical α → speeds over a grid of δ →
// polarization statistics per kind of polarization vector → speed against |Π| at Δt_opt.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cellpotts/analysis/furth.hpp"
#include "cellpotts/analysis/msd.hpp"
#include "cellpotts/analysis/polarization.hpp"

namespace cellpotts::analysis {

struct pipeline_options {
  msd_options msd{};
  gap_policy gaps = gap_policy::time_lags;
  double fit_max_lag = 0;            ///< 0: fit_max_fraction of the longest track's duration
  double fit_max_fraction = 0.25;
  fit_weighting weighting = fit_weighting::relative;
  std::size_t bootstrap = 1000;      ///< resamples over tracks (0: none)
  std::uint64_t seed = 1;
  double confidence = 0.95;
  double polarization_threshold = 1e-9;  ///< |Π| below this: no direction
  std::size_t delta_points = 40;     ///< log-spaced δ grid for speeds and polarization
};

struct pipeline_result {
  track_set data;  ///< after the gap policy
  gap_report gaps;
  std::vector<msd_row> msd;
  fit_window window;
  classic_fit classic;
  modified_fit modified;
  second_derivative_fit second_derivative;
  std::optional<bootstrap_result> ci;
  double tau_opt = 0, alpha_opt = 0, dt_opt = 0;  ///< natural and lab units
  std::int64_t lag_opt = 1;
  std::vector<std::pair<double, double>> empirical_alpha;  ///< (lag time, local log-log slope)
  double empirical_alpha_max = 0, empirical_alpha_lag = 0;
  std::vector<std::int64_t> delta_lags;
  std::vector<speed_row> speed;
  double epsilon_opt = 0;
  std::optional<motion_bootstrap> motion_ci;  ///< intervals of speed and polarization over tracks
  std::vector<std::pair<std::string, std::vector<polarization_row>>> polarization;
  std::vector<std::pair<std::string, std::vector<speed_polarization_point>>> speed_vs_polarization;
  double length_unit = 0, time_unit = 0;  ///< √(2DP/(1−S)) and P
  std::vector<std::string> notes;
};

/// `s` holds the positions; `polarized` one copy of it per polarization kind, with the
/// `polarization` member of every track filled (may be empty: no polarization analysis).
[[nodiscard]] pipeline_result run_pipeline(const track_set& s,
                                           const std::vector<std::pair<std::string, track_set>>& polarized,
                                           const pipeline_options& o);

}  // namespace cellpotts::analysis
