// Initial layouts of cells, in CompuCell3D's terms (docs/extending.md):
//   blob_initializer     BlobInitializer: cubes of side `width` with corners on a grid of step
//                        width + gap from the origin; a cube becomes a cell when its corner lies
//                        strictly within `radius` of the centre;
//   uniform_initializer  UniformInitializer: the box [lo, hi) filled with such cubes;
//   random_cells         `count` non-overlapping cubes at random positions (rejection).
// Every cell is a new one-compartment cell whose type is drawn uniformly from `types`, in the
// order the cubes are visited (the last axis outermost). Cubes are clipped at the lattice's
// (or the box's) far side. Each returns the labels it made; blob_cell_count and
// uniform_cell_count say how many cells they will make. Header-only, standard library only.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/core/random.hpp"
#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts::model {

namespace detail {

// Visits grid corners lo + k·step (< hi) on every axis, the last axis outermost.
template <std::size_t Dim, class F>
void for_each_corner(const coord<Dim>& lo, const coord<Dim>& hi, int step, F&& f) {
  coord<Dim> corner{};
  auto visit = [&](auto&& self, std::size_t axis) -> void {
    if (axis == static_cast<std::size_t>(-1)) {
      f(corner);
      return;
    }
    for (int x = lo[axis]; x < hi[axis]; x += step) {
      corner[axis] = x;
      self(self, axis - 1);
    }
  };
  visit(visit, Dim - 1);
}

// The number of corners for_each_corner(lo, hi, step, ·) visits.
template <std::size_t Dim>
std::uint64_t corner_count(const coord<Dim>& lo, const coord<Dim>& hi, int step) {
  std::uint64_t n = 1;
  for (std::size_t a = 0; a < Dim; ++a) n *= static_cast<std::uint64_t>((hi[a] - lo[a] + step - 1) / step);
  return n;
}

// Paints the cube [corner, corner + width) ∩ [0, limit) with `label`.
template <class Lattice>
void paint_cube(Lattice& lat, const coord<Lattice::dimension>& corner, int width, const coord<Lattice::dimension>& limit,
                typename Lattice::label_type label) {
  constexpr std::size_t Dim = Lattice::dimension;
  coord<Dim> c{};
  auto fill = [&](auto&& self, std::size_t axis) -> void {
    if (axis == Dim) {
      lat.set_label(lat.index(c), label);
      return;
    }
    for (int k = 0; k < width && corner[axis] + k < limit[axis]; ++k) {
      c[axis] = corner[axis] + k;
      self(self, axis + 1);
    }
  };
  fill(fill, 0);
}

template <class Lattice>
typename Lattice::label_type new_cell_of(Lattice& lat, const std::vector<type_id>& types, rng& g) {
  return lat.add_compartment(lat.new_cell(), types[uniform_below(g, types.size())]);
}

inline void check(const std::vector<type_id>& types, double width, double gap) {
  if (types.empty()) throw std::invalid_argument("initializer: no cell type given");
  if (!(width >= 1) || !(gap >= 0))
    throw std::invalid_argument("initializer: width = " + format_value(width) + ", gap = " + format_value(gap) +
                                " are not allowed: width >= 1 and gap >= 0");
}

}  // namespace detail

struct blob_layout {
  double radius = 40;
  int width = 5, gap = 0;
  std::vector<type_id> types;
  /// The centre; empty: the lattice's centre (extent / 2 on every axis).
  std::vector<double> centre;
};

namespace detail {

// The blob's centre: its own, or the lattice's (extent / 2 on every axis).
template <std::size_t Dim>
std::vector<double> blob_centre(const coord<Dim>& extent, const blob_layout& b) {
  std::vector<double> centre = b.centre;
  if (centre.empty())
    for (std::size_t a = 0; a < Dim; ++a) centre.push_back(extent[a] / 2.0);
  return centre;
}
// Whether the cube at `corner` is one of the blob's: its corner strictly within the radius.
template <std::size_t Dim>
bool in_blob(const coord<Dim>& corner, const std::vector<double>& centre, double radius) {
  double r2 = 0;
  for (std::size_t a = 0; a < Dim; ++a) r2 += (corner[a] - centre[a]) * (corner[a] - centre[a]);
  return r2 < radius * radius;
}

}  // namespace detail

/// The cells blob_initializer makes on a lattice of `extent` (of a layout it accepts).
template <std::size_t Dim>
std::uint64_t blob_cell_count(const coord<Dim>& extent, const blob_layout& b) {
  const auto centre = detail::blob_centre(extent, b);
  std::uint64_t n = 0;
  detail::for_each_corner<Dim>(coord<Dim>{}, extent, b.width + b.gap, [&](const coord<Dim>& corner) { n += detail::in_blob(corner, centre, b.radius); });
  return n;
}

template <class Lattice>
std::vector<typename Lattice::label_type> blob_initializer(Lattice& lat, const blob_layout& b, rng& g) {
  constexpr std::size_t Dim = Lattice::dimension;
  detail::check(b.types, b.width, b.gap);
  const auto& extent = lat.geo().extent();
  const std::vector<double> centre = detail::blob_centre(extent, b);
  if (centre.size() != Dim) throw std::invalid_argument("blob_initializer: the centre needs one coordinate per axis");
  require_positive("blob_initializer", "radius", b.radius);
  for (std::size_t a = 0; a < Dim; ++a)  // CompuCell3D's BlobInitializer: a Center on the lattice
    require_in("blob_initializer", "centre[" + std::to_string(a) + "]", centre[a], 0.0, extent[a] - 1.0);
  std::vector<typename Lattice::label_type> made;
  detail::for_each_corner<Dim>(coord<Dim>{}, extent, b.width + b.gap, [&](const coord<Dim>& corner) {
    if (!detail::in_blob(corner, centre, b.radius)) return;
    const auto l = detail::new_cell_of(lat, b.types, g);
    detail::paint_cube(lat, corner, b.width, extent, l);
    made.push_back(l);
  });
  if (made.empty())
    invalid_parameter("blob_initializer", "radius", b.radius,
                      "one that holds a cell corner (corners every width + gap = " + std::to_string(b.width + b.gap) + " sites)");
  return made;
}

template <std::size_t Dim>
struct uniform_layout {
  coord<Dim> lo{}, hi{};  ///< the box [lo, hi)
  int width = 5, gap = 0;
  std::vector<type_id> types;
};

/// The cells uniform_initializer makes: one per corner of the box's grid.
template <std::size_t Dim>
std::uint64_t uniform_cell_count(const uniform_layout<Dim>& u) {
  return detail::corner_count(u.lo, u.hi, u.width + u.gap);
}

template <class Lattice>
std::vector<typename Lattice::label_type> uniform_initializer(Lattice& lat, const uniform_layout<Lattice::dimension>& u, rng& g) {
  constexpr std::size_t Dim = Lattice::dimension;
  detail::check(u.types, u.width, u.gap);
  for (std::size_t a = 0; a < Dim; ++a)
    if (u.lo[a] < 0 || u.hi[a] > lat.geo().extent(a) || u.lo[a] >= u.hi[a])
      throw std::invalid_argument("uniform_initializer: the box must be non-empty and inside the lattice");
  std::vector<typename Lattice::label_type> made;
  detail::for_each_corner<Dim>(u.lo, u.hi, u.width + u.gap, [&](const coord<Dim>& corner) {
    const auto l = detail::new_cell_of(lat, u.types, g);
    detail::paint_cube(lat, corner, u.width, u.hi, l);
    made.push_back(l);
  });
  return made;
}

/// `count` cubes of side `width` placed uniformly at random where they overlap no cell and fit
/// in the lattice; std::runtime_error after `max_tries` rejected placements in a row.
template <class Lattice>
std::vector<typename Lattice::label_type> random_cells(Lattice& lat, std::size_t count, int width,
                                                       const std::vector<type_id>& types, rng& g, std::size_t max_tries = 100000) {
  constexpr std::size_t Dim = Lattice::dimension;
  detail::check(types, width, 0);
  const auto& extent = lat.geo().extent();
  for (std::size_t a = 0; a < Dim; ++a)
    if (width > extent[a]) throw std::invalid_argument("random_cells: a cell is wider than the lattice");
  std::vector<typename Lattice::label_type> made;
  std::size_t tries = 0;
  while (made.size() < count) {
    coord<Dim> corner{};
    for (std::size_t a = 0; a < Dim; ++a) corner[a] = static_cast<int>(uniform_below(g, static_cast<std::uint64_t>(extent[a] - width + 1)));
    bool free = true;
    detail::for_each_corner<Dim>(corner, [&] {
      coord<Dim> end = corner;
      for (auto& v : end) v += width;
      return end;
    }(), 1, [&](const coord<Dim>& c) { free = free && lat.at(c) == Lattice::medium; });
    if (!free) {
      if (++tries > max_tries) throw std::runtime_error("random_cells: no room for another cell after many tries");
      continue;
    }
    tries = 0;
    const auto l = detail::new_cell_of(lat, types, g);
    detail::paint_cube(lat, corner, width, extent, l);
    made.push_back(l);
  }
  return made;
}

}  // namespace cellpotts::model
