// Writing an analysis: long-form CSV tables, summary.json with every fitted value, interval
// and setting, and the figures of the paper's Figs. 3–7 as PNG.
#pragma once

#include <filesystem>
#include <istream>
#include <string>
#include <utility>
#include <vector>

#include "cellpotts/analysis/pipeline.hpp"
#include "cellpotts/analysis/population.hpp"

namespace cellpotts::io {

struct analysis_settings {
  std::vector<std::pair<std::string, std::string>> entries;  ///< (key, JSON value) written under "settings"
  std::string time_unit = "MCS", length_unit = "sites";      ///< labels of the lab units
};

/// msd.csv, speed.csv, alpha.csv, polarization.csv, speed_polarization.csv, speed_histograms.csv,
/// summary.json and
/// figures/*.png into `dir` (created). Every file through a temporary file and a rename.
void write_analysis(const std::filesystem::path& dir, const analysis::pipeline_result& r, const analysis_settings& s);

/// Per-cell fits and their population distribution (docs/analysis.md §12): per_cell_fits.csv
/// (one row per track: status, D, P, S, naive SEs, Δτ_opt, Δt_opt, flags), population.csv (the
/// summary of each parameter over the usable cells, and the counts) and
/// figures/per_cell_{D,P,S,tau_opt}.png (histograms with the median and, when given, the
/// pooled fit's value marked).
void write_population(const std::filesystem::path& dir, const analysis::population_result& p, const analysis_settings& s,
                      const analysis::modified_fit* pooled = nullptr);

/// Reads a per_cell_fits.csv back (for `cellpotts compare`): config_error naming the file and
/// line on a malformed row. Distributions are recomputed from the rows.
[[nodiscard]] analysis::population_result read_per_cell_fits(const std::filesystem::path& file);
/// The same from a stream; `source` names it in errors.
[[nodiscard]] analysis::population_result read_per_cell_fits(std::istream& in, const std::string& source);

}  // namespace cellpotts::io
