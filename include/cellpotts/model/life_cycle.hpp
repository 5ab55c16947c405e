// Cell life cycle: division of a cell (all its compartments) by a plane through its centre of
// mass, and removal (death) with the labels given back for reuse.
//
// Division follows CompuCell3D's MitosisSteppable for the orientation: a random direction, or
// the axes of the inertia tensor — divide_cell_along(major) cuts along the major axis (the
// plane contains it, its normal is the minor axis), along(minor) cuts across it (the usual
// choice: two rounder daughters). Every site of the cell whose unwrapped position r satisfies
// (r − com)·n > 0 goes to the daughter, into a compartment of the same type as the one it left,
// in a new cell; sites do not move (their periodic images are kept), so volumes split and centres
// of mass stay exact. Unlike CompuCell3D's compartmental mitosis (which re-seeds compartments
// around kernels), every compartment is cut by the same plane. The daughter's compartments are
// returned beside the mother's so that the caller sets their terms (targets, λ): the usual
// choice is the mother's values, with volume targets halved for both.
// Removal paints a cell's sites with medium and releases its labels (lattice::release_compartment).
// Terms with incremental state follow every site they change through the lattice's change
// listener (hamiltonian::attach; a metropolis sweep sets it).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts::model {

enum class division_axis : std::uint8_t {
  random,  ///< CC3D divideCellRandomOrientation
  major,   ///< CC3D divideCellAlongMajorAxis: the plane contains the major axis
  minor,   ///< CC3D divideCellAlongMinorAxis: the plane contains the minor axis (cuts the long axis)
};

/// The names model files and Python use: "random", "major", "minor".
[[nodiscard]] constexpr std::string_view name_of(division_axis a) noexcept {
  return a == division_axis::major ? "major" : a == division_axis::minor ? "minor" : "random";
}
/// The axis called `name`; std::invalid_argument for another name.
[[nodiscard]] inline division_axis division_axis_named(std::string_view name) {
  for (auto a : {division_axis::random, division_axis::major, division_axis::minor})
    if (name_of(a) == name) return a;
  throw std::invalid_argument("division axis \"" + std::string(name) + "\" is not allowed: random, major or minor");
}

template <class Label>
struct division {
  cell_id daughter;
  std::vector<std::pair<Label, Label>> compartments;  ///< (mother's label, daughter's label)
};

/// The labels of cell `c` (its compartments), in label order.
template <class Lattice>
std::vector<typename Lattice::label_type> labels_of(const Lattice& lat, cell_id c) {
  return lat.registry().labels_of(c);  // O(compartments): the registry lists each cell's labels
}

namespace detail {

// The sites of the labels `ls` in storage order: from their members when tracked (O(sites of
// the cell)), else by a scan of the lattice. One order either way, so that a division sums its
// second moments and moves its sites alike whether or not the lattice keeps member lists.
template <class Lattice>
std::vector<site_index> sites_of(const Lattice& lat, const std::vector<typename Lattice::label_type>& ls) {
  std::vector<site_index> out;
  if (lat.tracks_members()) {
    for (auto l : ls) out.insert(out.end(), lat.members(l).begin(), lat.members(l).end());
    std::sort(out.begin(), out.end());
  } else {
    lat.for_each_site([&](site_index s) {
      for (auto l : ls)
        if (lat[s] == l) out.push_back(s);
    });
  }
  return out;
}

// Eigen-decomposition of a symmetric 3×3 matrix by cyclic Jacobi rotations: eigenvalues in
// `w`, eigenvectors in the columns of `v`.
inline void symmetric_eigen(std::array<std::array<double, 3>, 3> a, std::array<double, 3>& w,
                            std::array<std::array<double, 3>, 3>& v) {
  v = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = std::fabs(a[0][1]) + std::fabs(a[0][2]) + std::fabs(a[1][2]);
    if (off < 1e-14 * (std::fabs(a[0][0]) + std::fabs(a[1][1]) + std::fabs(a[2][2]) + 1e-300)) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; ++k) {  // A ← Jᵀ A J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  for (int i = 0; i < 3; ++i) w[static_cast<std::size_t>(i)] = a[i][i];
}

}  // namespace detail

/// The normal of the division plane of cell `c` for `axis` (unit length; random draws use `g`).
template <class Lattice>
std::array<double, Lattice::dimension> division_normal(const Lattice& lat, cell_id c, division_axis axis, rng& g) {
  constexpr std::size_t Dim = Lattice::dimension;
  std::array<double, Dim> n{};
  if (axis == division_axis::random) {
    if constexpr (Dim == 2) {
      const double phi = 2.0 * std::numbers::pi * uniform01(g);
      n = {std::cos(phi), std::sin(phi)};
    } else {
      const double z = 2.0 * uniform01(g) - 1.0, phi = 2.0 * std::numbers::pi * uniform01(g), r = std::sqrt(1 - z * z);
      n = {r * std::cos(phi), r * std::sin(phi), z};
    }
    return n;
  }
  const auto ls = labels_of(lat, c);
  const auto com = lat.center_of_mass(std::span<const typename Lattice::label_type>(ls));
  std::array<std::array<double, 3>, 3> cov{};  // second moments about the centre (the inertia tensor's eigenvectors)
  for (site_index s : detail::sites_of(lat, ls)) {
    const auto u = lat.unwrapped(s);
    std::array<double, 3> d{};
    for (std::size_t a = 0; a < Dim; ++a) d[a] = static_cast<double>(u[a]) - com[a];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) cov[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] += d[static_cast<std::size_t>(i)] * d[static_cast<std::size_t>(j)];
  }
  std::array<double, 3> w{};
  std::array<std::array<double, 3>, 3> v{};
  detail::symmetric_eigen(cov, w, v);
  // The major axis has the largest second moment; in 2D the third (z) direction is empty.
  std::size_t best = 0, least = 0;
  std::vector<std::size_t> in_plane;
  for (std::size_t i = 0; i < 3; ++i)
    if (Dim == 3 || std::fabs(v[2][i]) < 0.5) in_plane.push_back(i);
  best = least = in_plane.front();
  for (std::size_t i : in_plane) {
    if (w[i] > w[best]) best = i;
    if (w[i] < w[least]) least = i;
  }
  // along(major): the plane contains the major axis, so its normal is the minor axis; and v.v.
  const std::size_t pick = axis == division_axis::major ? least : best;
  for (std::size_t a = 0; a < Dim; ++a) n[a] = v[a][pick];
  return n;
}

/// Divides cell `c` by the plane through its centre of mass with normal `n`. Nothing changes
/// (and nullopt is returned) when one side would be empty.
template <class Lattice>
std::optional<division<typename Lattice::label_type>> divide_cell(Lattice& lat, cell_id c,
                                                                  const std::array<double, Lattice::dimension>& n) {
  using Label = typename Lattice::label_type;
  constexpr std::size_t Dim = Lattice::dimension;
  const auto ls = labels_of(lat, c);
  if (ls.empty()) throw std::invalid_argument("divide_cell: no such cell");
  const auto com = lat.center_of_mass(std::span<const Label>(ls));
  std::vector<std::pair<site_index, Label>> moving;
  std::size_t staying = 0;
  for (site_index s : detail::sites_of(lat, ls)) {
    const auto u = lat.unwrapped(s);
    double side = 0;
    for (std::size_t a = 0; a < Dim; ++a) side += (static_cast<double>(u[a]) - com[a]) * n[a];
    if (side > 0) moving.emplace_back(s, lat[s]);
    else ++staying;
  }
  if (moving.empty() || staying == 0) return std::nullopt;
  division<Label> d{lat.new_cell(), {}};
  for (Label l : ls) d.compartments.emplace_back(l, lat.add_compartment(d.daughter, lat.type_of(l)));
  for (const auto& [s, l] : moving) {
    Label to = l;
    for (const auto& [m, x] : d.compartments)
      if (m == l) to = x;
    lat.convert(s, to);  // the site keeps its periodic image
  }
  return d;
}

template <class Lattice>
std::optional<division<typename Lattice::label_type>> divide_cell(Lattice& lat, cell_id c, division_axis axis, rng& g) {
  return divide_cell(lat, c, division_normal(lat, c, axis, g));
}

/// Death: every site of cell `c` becomes medium and its labels are released for reuse.
template <class Lattice>
void remove_cell(Lattice& lat, cell_id c) {
  const auto ls = labels_of(lat, c);
  for (site_index s : detail::sites_of(lat, ls)) lat.set_label(s, Lattice::medium);
  for (auto l : ls) lat.release_compartment(l);
}

}  // namespace cellpotts::model
