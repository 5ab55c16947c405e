#include "cellpotts/model/crawling_cell/tracks.hpp"

#include <cstdlib>
#include <cmath>
#include <fstream>

#include "cellpotts/io/tracks_csv.hpp"
#include "cellpotts/model/crawling_cell/config.hpp"

namespace cellpotts::model {

using io::config_error;
using io::parse_double;
using io::split_csv_line;

const char* to_string(polarization_kind k) noexcept {
  switch (k) {
    case polarization_kind::l_n: return "L-N";
    case polarization_kind::l_cn: return "L-CN";
    case polarization_kind::c_n: return "C-N";
    case polarization_kind::cn_n: return "CN-N";
    case polarization_kind::c_cn: return "C-CN";
  }
  return "?";
}

std::vector<analysis::point> polarization_vectors(const compartment_track& c, polarization_kind k) {
  const auto& [a, b] = [&]() -> std::pair<const std::vector<analysis::point>&, const std::vector<analysis::point>&> {
    switch (k) {
      case polarization_kind::l_n: return {c.lamellipodium, c.nucleus};
      case polarization_kind::l_cn: return {c.lamellipodium, c.body};
      case polarization_kind::c_n: return {c.cytoplasm, c.nucleus};
      case polarization_kind::cn_n: return {c.body, c.nucleus};
      case polarization_kind::c_cn: return {c.cytoplasm, c.body};
    }
    return {c.cytoplasm, c.body};
  }();
  std::vector<analysis::point> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = {a[i][0] - b[i][0], a[i][1] - b[i][1], 0.0};
  return out;
}


compartment_track read_run(const std::filesystem::path& dir, const run_reading& rr) {
  const auto path = dir / "trajectory.csv";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw config_error(path.string() + ": cannot open (is " + dir.string() + " a finished cellpotts run?)");
  return read_run_trajectory(in, path, dir.filename().string().empty() ? dir.string() : dir.filename().string(), rr);
}

compartment_track read_run_trajectory(std::istream& in, const std::filesystem::path& path, const std::string& id,
                                                const run_reading& rr) {
  std::string line;
  if (!std::getline(in, line)) throw config_error(path.string() + ": empty file");
  const auto header = split_csv_line(line);
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw config_error(path.string() + ":1: no column '" + name + "'");
  };
  const std::size_t mcs = col("mcs");
  struct part {
    std::vector<analysis::point>* out;
    std::size_t x, y, z;
  };
  compartment_track c;
  c.cell.id = id;
  const std::size_t vn = col("V_nucleus"), vc = col("V_cytoplasm");
  std::vector<part> parts = {{&c.cell.r, col("x_cell"), col("y_cell"), col("z_cell")},
                             {&c.nucleus, col("x_nucleus"), col("y_nucleus"), col("z_nucleus")},
                             {&c.cytoplasm, col("x_cytoplasm"), col("y_cytoplasm"), col("z_cytoplasm")},
                             {&c.lamellipodium, col("x_lamellipodium"), col("y_lamellipodium"), col("z_lamellipodium")},
                             {&c.body, col("x_body"), col("y_body"), col("z_body")}};
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const auto f = split_csv_line(line);
    const std::string where = path.string() + ":" + std::to_string(line_no);
    if (f.size() != header.size()) throw config_error(where + ": " + std::to_string(f.size()) + " fields, expected " + std::to_string(header.size()));
    auto number = [&](std::size_t i) {  // "nan" is allowed: an empty compartment
      double v = 0;
      if (!parse_double(f[i], v)) throw config_error(where + ": column '" + header[i] + "': '" + f[i] + "' is not a number");
      return v;
    };
    const double t = number(mcs);
    if (!std::isfinite(t)) throw config_error(where + ": column 'mcs': '" + f[mcs] + "' is not a finite time");
    if (t < rr.warmup) continue;
    if (!c.cell.t.empty() && t <= c.cell.t.back()) throw config_error(where + ": column 'mcs': not increasing");
    c.cell.t.push_back(t);
    for (auto& p : parts) {
      analysis::point q{number(p.x) / rr.scale, number(p.y) / rr.scale, number(p.z) / rr.scale};
      if (!std::isfinite(q[0]) || !std::isfinite(q[1])) {
        if (p.out == &c.cell.r)
          throw config_error(where + ": column '" + header[p.x] + "': the cell has no position (nan)");
        // An empty compartment (e.g. no lamellipodium): polarization needs it; keep NaN, the analysis skips it.
      }
      p.out->push_back(q);
    }
    c.v_nucleus.push_back(number(vn));
    c.v_cytoplasm.push_back(number(vc));
    if (!(c.v_nucleus.back() >= 0) || !(c.v_cytoplasm.back() >= 0) || !std::isfinite(c.v_nucleus.back() + c.v_cytoplasm.back()))
      throw config_error(where + ": a volume is negative or not finite");
  }
  if (c.cell.t.size() < 3)
    throw short_run_error(path.string() + ": fewer than 3 rows after the warm-up of " + std::to_string(rr.warmup) + " MCS");
  return c;
}

followed_point followed_point_named(std::string_view name, std::string_view key) {
  if (name.empty() || name == "cell") return followed_point::cell;
  if (name == "body") return followed_point::body;
  throw io::config_error(std::string(key) + ": '" + std::string(name) + "' is not allowed: cell or body");
}

double length_scale_named(std::string_view text, std::string_view key) {
  if (text.empty()) return 1.0;
  if (text == "auto") return 0.0;
  const std::string s(text);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0' || !(v > 0) || !std::isfinite(v))
    throw io::config_error(std::string(key) + ": '" + s + "' is not allowed: 'auto' or a number > 0");
  return v;
}

double run_radius(const std::filesystem::path& dir) {
  model::run_config cfg = model::default_config();
  model::apply_file(cfg, (dir / "config.toml").string());
  return cfg.model.cell.radius;
}

loaded_runs load_runs(const std::vector<std::filesystem::path>& run_dirs, double warmup, double scale, followed_point point) {
  if (run_dirs.empty()) throw config_error("no run folder given");
  if (scale == 0) scale = run_radius(run_dirs.front());
  if (!(scale > 0) || !std::isfinite(scale)) throw config_error("the length scale must be > 0");
  loaded_runs out;
  std::vector<compartment_track> cells;
  for (const auto& r : run_dirs) {
    try {
      cells.push_back(read_run(r, {warmup, scale}));
    } catch (const short_run_error& e) {
      if (run_dirs.size() == 1) throw;
      ++out.too_short;
      out.left_out.emplace_back(e.what());
    }
  }
  if (cells.empty()) throw config_error("every run ended before the warm-up of " + std::to_string(warmup) + " MCS: nothing to analyse");
  for (auto k : all_polarization_kinds) out.polarized.emplace_back(to_string(k), analysis::track_set{});
  for (const auto& c : cells) {
    out.tracks.tracks.push_back(c.cell);
    if (point == followed_point::body) out.tracks.tracks.back().r = c.body;
    std::size_t n = 0;
    for (auto k : all_polarization_kinds) {
      analysis::track t = c.cell;
      t.polarization = polarization_vectors(c, k);
      out.polarized[n++].second.tracks.push_back(std::move(t));
    }
  }
  out.tracks.dims = 2;
  for (auto& [name, set] : out.polarized) set.dims = 2;
  out.runs = cells.size();
  return out;
}

}  // namespace cellpotts::model
