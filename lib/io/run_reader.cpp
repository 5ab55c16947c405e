#include "cellpotts/io/run_reader.hpp"

#include <cmath>
#include <fstream>

#include "cellpotts/model/run_config.hpp"
#include "cellpotts/io/tracks_csv.hpp"

namespace cellpotts::io {

analysis::compartment_track read_run(const std::filesystem::path& dir, const run_reading& rr) {
  const auto path = dir / "trajectory.csv";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw config_error(path.string() + ": cannot open (is " + dir.string() + " a finished cellpotts run?)");
  return read_run_trajectory(in, path, dir.filename().string().empty() ? dir.string() : dir.filename().string(), rr);
}

analysis::compartment_track read_run_trajectory(std::istream& in, const std::filesystem::path& path, const std::string& id,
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
  analysis::compartment_track c;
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

double run_radius(const std::filesystem::path& dir) {
  model::run_config cfg = model::default_config();
  model::apply_file(cfg, (dir / "config.toml").string());
  return cfg.model.cell.radius;
}

}  // namespace cellpotts::io
