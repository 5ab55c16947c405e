// Figures as PNG through PLplot (pngcairo): line and point series on linear or log axes.
// Kept behind this one header; PLplot is not thread-safe, so call from one thread.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cellpotts::io {

struct plot_series {
  std::string label;
  std::vector<double> x, y;
  enum class style { line, points, line_points } draw = style::line_points;
  int colour = 1;  ///< PLplot colour map 0 index (1 red, 2 yellow, 3 green, 9 blue, 13 purple, 15 black)
};

struct plot_spec {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<plot_series> series;
  struct marker {
    double x;
    std::string label;
  };
  std::vector<marker> vertical_lines;  ///< dashed, labelled at the top (e.g. Δt_opt)
  int width = 900, height = 650;
};

/// Draws the plot into `path` (via a temporary file and a rename). Non-positive values are
/// dropped on log axes. io_error on failure.
void write_plot_png(const std::filesystem::path& path, const plot_spec& spec);

}  // namespace cellpotts::io
