#include "cellpotts/io/figures.hpp"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>

#include "cellpotts/io/files.hpp"
#include "cellpotts/io/png.hpp"

namespace cellpotts::io {

void write_plot_png(const std::filesystem::path& path, const plot_spec& spec) {
  // Transformed coordinates (log10 on log axes), finite points only.
  std::vector<std::vector<PLFLT>> xs, ys;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const auto& s : spec.series) {
    std::vector<PLFLT> x, y;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if ((spec.log_x && !(s.x[i] > 0)) || (spec.log_y && !(s.y[i] > 0)) || !std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
        continue;
      x.push_back(spec.log_x ? std::log10(s.x[i]) : s.x[i]);
      y.push_back(spec.log_y ? std::log10(s.y[i]) : s.y[i]);
      xmin = std::min(xmin, x.back()), xmax = std::max(xmax, x.back());
      ymin = std::min(ymin, y.back()), ymax = std::max(ymax, y.back());
    }
    xs.push_back(std::move(x));
    ys.push_back(std::move(y));
  }
  if (!std::isfinite(xmin)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  // A log axis spanning less than a decade would show no tick label at all (PLplot labels
  // powers of ten only): widen it to the surrounding powers of ten.
  if (spec.log_x && xmax - xmin < 1) xmin = std::floor(xmin), xmax = std::ceil(xmax);
  if (spec.log_y && ymax - ymin < 1) ymin = std::floor(ymin), ymax = std::ceil(ymax);
  if (xmax == xmin) xmax = xmin + 1;
  if (ymax == ymin) ymax = ymin + 1;
  const double px = 0.04 * (xmax - xmin), py = 0.06 * (ymax - ymin);
  // The legend sits in the top-left corner: raise the top of the y axis by its height, so
  // that it never covers data. A single unlabelled series needs no legend.
  const bool legend = spec.series.size() > 1 || (spec.series.size() == 1 && !spec.series.front().label.empty());
  const double legend_room = legend ? 0.075 * static_cast<double>(spec.series.size()) * (ymax - ymin) : 0.0;
  // PLplot aborts the process when it cannot open its file: make the folder and check first.
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) throw io_error(path.parent_path().string() + ": cannot create the folder (" + ec.message() + ")");
  produce_file_atomically(path, [&](const std::filesystem::path& tmp) {
    if (std::FILE* probe = std::fopen(tmp.c_str(), "wb")) std::fclose(probe);
    else throw io_error(tmp.string() + ": cannot create the file (" + std::strerror(errno) + ")");
    plsdev("pngcairo");
    plsfnam(tmp.c_str());
    plspage(0, 0, spec.width, spec.height, 0, 0);
    plscolbg(255, 255, 255);
    plinit();
    plscol0(15, 0, 0, 0);
    plcol0(15);
    const int axis = (spec.log_x ? 10 : 0) + (spec.log_y ? 20 : 0);
    plenv(xmin - px, xmax + px, ymin - py, ymax + py + legend_room, 0, axis);
    pllab(spec.x_label.c_str(), spec.y_label.c_str(), spec.title.c_str());
    std::vector<double> labelled;  // x of the labels drawn so far: a near one is raised above them
    for (const auto& [v, label] : spec.vertical_lines) {
      const double xv = spec.log_x ? std::log10(v) : v;
      if (!std::isfinite(xv)) continue;
      PLFLT lx[2] = {xv, xv}, ly[2] = {ymin - py, ymax + py + legend_room};
      plcol0(7);
      pllsty(2);
      plline(2, lx, ly);
      pllsty(1);
      if (label.empty()) continue;
      const auto near = std::count_if(labelled.begin(), labelled.end(), [&](double x) { return std::abs(x - xv) < 0.03 * (xmax - xmin); });
      plptex(xv, ymin - 0.5 * py + 0.3 * static_cast<double>(near) * (ymax - ymin), 0, 1, -0.05, label.c_str());
      labelled.push_back(xv);
    }
    std::vector<PLINT> opt, colours, lstyle, symbols;
    std::vector<PLFLT> widths, scales;
    std::vector<const char*> texts, syms;
    for (std::size_t k = 0; k < spec.series.size(); ++k) {
      const auto& s = spec.series[k];
      plcol0(s.colour);
      if (!xs[k].empty() && s.draw != plot_series::style::points) plline(static_cast<PLINT>(xs[k].size()), xs[k].data(), ys[k].data());
      if (!xs[k].empty() && s.draw != plot_series::style::line) {
        plssym(0, 0.6);
        plpoin(static_cast<PLINT>(xs[k].size()), xs[k].data(), ys[k].data(), 17);
      }
      opt.push_back(s.draw == plot_series::style::points ? PL_LEGEND_SYMBOL
                    : s.draw == plot_series::style::line  ? PL_LEGEND_LINE
                                                          : (PL_LEGEND_LINE | PL_LEGEND_SYMBOL));
      colours.push_back(s.colour);
      lstyle.push_back(1);
      widths.push_back(1.0);
      scales.push_back(0.6);
      symbols.push_back(1);
      texts.push_back(s.label.c_str());
      syms.push_back("#(728)");
    }
    if (legend) {
      PLFLT lw, lh;
      const auto n = static_cast<PLINT>(spec.series.size());
      plcol0(15);
      pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE,
               0.02, 0.02, 0.1, /*bg*/ 0, /*bb*/ 15, /*bb style*/ 1, /*rows*/ 0, /*columns*/ 0, n, opt.data(),
               /*text offset, scale, spacing, justification*/ 1.0, 0.8, 2.0, 1.0, colours.data(), texts.data(),
               /*boxes*/ nullptr, nullptr, nullptr, nullptr,
               /*lines*/ colours.data(), lstyle.data(), widths.data(),
               /*symbols*/ colours.data(), scales.data(), symbols.data(), syms.data());
    }
    plend();
    // PLplot reports no write errors (a full disk leaves a short file): check the PNG is whole.
    if (!is_complete_png(read_file(tmp))) throw io_error(path.string() + ": PLplot wrote an incomplete PNG (disk full?)");
  });
}

}  // namespace cellpotts::io
