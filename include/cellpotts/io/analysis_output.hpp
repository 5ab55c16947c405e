// Writing an analysis: long-form CSV tables, summary.json with every fitted value, interval
// and setting, and the figures of the paper's Figs. 3–7 as PNG.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cellpotts/analysis/pipeline.hpp"

namespace cellpotts::io {

struct analysis_settings {
  std::vector<std::pair<std::string, std::string>> entries;  ///< (key, JSON value) written under "settings"
  std::string time_unit = "MCS", length_unit = "sites";      ///< labels of the lab units
};

/// msd.csv, speed.csv, alpha.csv, polarization.csv, speed_polarization.csv, speed_histograms.csv,
/// summary.json and
/// figures/*.png into `dir` (created). Every file through a temporary file and a rename.
void write_analysis(const std::filesystem::path& dir, const analysis::pipeline_result& r, const analysis_settings& s);

}  // namespace cellpotts::io
