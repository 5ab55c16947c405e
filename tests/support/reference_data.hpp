// Access to tests/data (real tracks and outside tools' results on them; provenance in its README).
#pragma once

#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cellpotts/io/tracks_csv.hpp"

namespace cellpotts::testing {

inline std::string test_data(const std::string& relative) { return std::string(CELLPOTTS_TEST_DATA) + "/" + relative; }

/// A numeric CSV table by column name ("NA" and empty fields become NaN).
struct table {
  std::map<std::string, std::vector<double>> columns;
  [[nodiscard]] const std::vector<double>& operator[](const std::string& c) const { return columns.at(c); }
  [[nodiscard]] std::size_t rows() const { return columns.empty() ? 0 : columns.begin()->second.size(); }
};

inline table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::getline(in, line);
  const auto header = io::split_csv_line(line);
  table t;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto f = io::split_csv_line(line);
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i) {
      double v = std::nan("");
      try {
        v = std::stod(f[i]);
      } catch (...) {
      }
      t.columns[header[i]].push_back(v);
    }
  }
  return t;
}

inline analysis::track_set read_tracks(const std::string& name, bool three_d = false) {
  io::csv_track_columns c;
  if (three_d) c.position = {"x", "y", "z"};
  auto s = io::read_tracks_csv(test_data("tracks/" + name), c);
  s.dims = 2;  // the references use the xy projection
  s.dt = analysis::infer_interval(s);
  return s;
}

inline double relative_difference(double a, double b) { return std::fabs(a - b) / std::fmax(std::fabs(b), 1e-300); }

}  // namespace cellpotts::testing
