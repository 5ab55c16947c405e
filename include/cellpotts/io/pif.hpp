// CompuCell3D's Potts Initial File (PIF): an initial lattice as boxes of sites.
//
//   <cell> <type> <x_low> <x_high> <y_low> <y_high> <z_low> <z_high>
//   Include Clusters                    (first line: compartmental cells follow)
//   <cluster> <cell> <type> <x_low> <x_high> <y_low> <y_high> <z_low> <z_high>
//
// Ranges are inclusive; a cell may have many lines (PIFDumper writes one site per line). Cell
// and cluster numbers are the file's own: every distinct (cluster,) cell becomes one new
// compartment (label) of one new cell; in the cluster form every cell of a cluster becomes a
// compartment of the same cell. Types are matched by name, and created (not frozen, unless
// listed in `frozen_types`) when missing; "Medium" is the medium. A 2D lattice takes z = 0.
// Lines that are empty or start with '#' are skipped. Errors name the source and the line.
// Header-only and standard library only, like the engine it fills.
#pragma once

#include <algorithm>
#include <charconv>
#include <istream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts::io {

class pif_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct pif_options {
  std::vector<std::string> frozen_types;  ///< types created frozen (walls)
  bool allow_overlap = false;             ///< a later box may repaint a site of an earlier cell
};

struct pif_report {
  std::size_t lines = 0, cells = 0, compartments = 0, sites = 0;
  std::map<std::string, type_id> types;  ///< every type named in the file
};

template <std::size_t Dim, class Label>
pif_report read_pif(std::istream& in, const std::string& source, lattice<Dim, Label>& lat, const pif_options& o = {}) {
  static_assert(Dim == 2 || Dim == 3);
  pif_report rep;
  std::map<std::string, type_id> by_name;
  for (std::size_t t = 0; t < lat.type_count(); ++t) by_name.emplace(lat.type_name(type_id(static_cast<std::uint8_t>(t))), type_id(static_cast<std::uint8_t>(t)));
  std::map<long long, cell_id> clusters;               // file cluster (or cell) → our cell
  std::map<std::pair<long long, long long>, Label> parts;  // (cluster, cell) → our label
  std::vector<char> painted(lat.geo().storage_size(), 0);
  std::string line;
  std::size_t n = 0;
  bool with_clusters = false, first = true;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = source + ":" + std::to_string(n);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.empty() || w[0][0] == '#') continue;
    if (first && w.size() == 2 && w[0] == "Include" && w[1] == "Clusters") {
      with_clusters = true;
      first = false;
      continue;
    }
    first = false;
    const std::size_t fields = with_clusters ? 9 : 8;
    if (w.size() != fields)
      throw pif_error(where + ": " + std::to_string(w.size()) + " fields, a PIF line" + (with_clusters ? " with clusters" : "") +
                      " has " + std::to_string(fields) + " (cell type x_low x_high y_low y_high z_low z_high)");
    auto integer = [&](std::size_t i, const char* what) {
      long long v = 0;
      const auto* b = w[i].data();
      const auto [p, ec] = std::from_chars(b, b + w[i].size(), v);
      if (ec != std::errc{} || p != b + w[i].size()) throw pif_error(where + ": " + what + " '" + w[i] + "' is not an integer");
      return v;
    };
    const std::size_t k = with_clusters ? 1 : 0;
    const long long cluster = integer(0, with_clusters ? "cluster" : "cell"), cell = with_clusters ? integer(1, "cell") : cluster;
    const std::string& type_name = w[k + 1];
    long long lo[3], hi[3];
    const char* axis[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      lo[a] = integer(k + 2 + 2 * static_cast<std::size_t>(a), axis[a]);
      hi[a] = integer(k + 3 + 2 * static_cast<std::size_t>(a), axis[a]);
      const long long extent = a < static_cast<int>(Dim) ? lat.geo().extent(static_cast<std::size_t>(a)) : 1;
      if (lo[a] > hi[a]) throw pif_error(where + ": " + axis[a] + " range " + w[k + 2 + 2 * a] + ".." + w[k + 3 + 2 * a] + " is empty");
      if (lo[a] < 0 || hi[a] >= extent)
        throw pif_error(where + ": " + axis[a] + " range " + std::to_string(lo[a]) + ".." + std::to_string(hi[a]) +
                        " outside the lattice (0.." + std::to_string(extent - 1) + ")");
    }
    ++rep.lines;
    type_id type;
    if (type_name == "Medium" || type_name == "medium") type = medium_type;
    else if (auto it = by_name.find(type_name); it != by_name.end()) type = it->second;
    else {
      const bool frozen = std::find(o.frozen_types.begin(), o.frozen_types.end(), type_name) != o.frozen_types.end();
      type = lat.add_type(type_name, frozen);
      by_name.emplace(type_name, type);
    }
    rep.types[type_name] = type;
    Label label;
    if (type == medium_type) {
      label = lattice<Dim, Label>::medium;
    } else {
      auto [cit, new_cell] = clusters.try_emplace(cluster, environment);
      if (new_cell) cit->second = lat.new_cell(), ++rep.cells;
      auto [pit, new_part] = parts.try_emplace({cluster, cell}, Label{});
      if (new_part) pit->second = lat.add_compartment(cit->second, type), ++rep.compartments;
      else if (lat.type_of(pit->second) != type)
        throw pif_error(where + ": cell " + std::to_string(cell) + " has type '" + type_name + "' here and '" +
                        lat.type_name(lat.type_of(pit->second)) + "' on an earlier line");
      label = pit->second;
    }
    for (long long z = lo[2]; z <= hi[2]; ++z)
      for (long long y = lo[1]; y <= hi[1]; ++y)
        for (long long x = lo[0]; x <= hi[0]; ++x) {
          coord<Dim> c{};
          c[0] = static_cast<int>(x), c[1] = static_cast<int>(y);
          if constexpr (Dim == 3) c[2] = static_cast<int>(z);
          const site_index s = lat.index(c);
          if (painted[s] && !o.allow_overlap && lat[s] != label)
            throw pif_error(where + ": site (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) +
                            ") already belongs to another cell");
          rep.sites += painted[s] ? 0 : 1;
          painted[s] = 1;
          lat.set_label(s, label);
        }
  }
  return rep;
}

/// Writes every site that is not medium, one run of sites along x per line (a valid PIF that
/// CompuCell3D reads; PIFDumper writes single sites). The cluster form when some cell has more
/// than one compartment. Cell numbers are the labels, cluster numbers the cells. Environment
/// labels other than medium (frozen walls) are written as cells of their type, which is how
/// CompuCell3D has them; read back, they are cells (frozen when their type is listed frozen).
template <std::size_t Dim, class Label>
void write_pif(std::ostream& out, const lattice<Dim, Label>& lat) {
  static_assert(Dim == 2 || Dim == 3);
  std::map<std::uint32_t, std::set<Label>> by_cell;
  for (std::size_t l = 2; l < lat.label_count(); ++l) {
    const auto label = static_cast<Label>(l);
    by_cell[index_of(lat.cell_of(label))].insert(label);
  }
  bool clusters = false;
  for (const auto& [c, ls] : by_cell) clusters = clusters || (c != index_of(environment) && ls.size() > 1);
  if (clusters) out << "Include Clusters\n";
  const auto& g = lat.geo();
  const int nz = Dim == 3 ? g.extent(2) : 1;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < g.extent(1); ++y)
      for (int x = 0; x < g.extent(0);) {
        auto at = [&](int xx) {
          coord<Dim> c{};
          c[0] = xx, c[1] = y;
          if constexpr (Dim == 3) c[2] = z;
          return lat.at(c);
        };
        const Label l = at(x);
        int end = x;
        while (end + 1 < g.extent(0) && at(end + 1) == l) ++end;
        if (l != lattice<Dim, Label>::medium) {
          // Environment labels (walls) are written as cells of their own, as CompuCell3D has them.
          const auto cluster = lat.cell_of(l) == environment ? 1000000000u + l : index_of(lat.cell_of(l));
          if (clusters) out << cluster << ' ';
          out << static_cast<unsigned long long>(l) << ' ' << lat.type_name(lat.type_of(l)) << ' ' << x << ' ' << end << ' ' << y
              << ' ' << y << ' ' << z << ' ' << z << '\n';
        }
        x = end + 1;
      }
}

}  // namespace cellpotts::io
