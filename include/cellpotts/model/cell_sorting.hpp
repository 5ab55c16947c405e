// Differential-adhesion cell sorting (Graner & Glazier 1992) as CompuCell3D's demos
// `cellsort_2D` and `cellsort_3D` set it up: a blob of square (cubic) cells of two types in
// medium, contact energy and copies over the second neighbour order, a volume constraint
// per cell, no-flux (bounded) borders. The defaults are the demos' numbers.
//
// The blob follows CompuCell3D's BlobInitializer: cube corners on a grid of step
// width + gap from the origin; the cube of side `width` whose corner lies strictly within
// `radius` of the centre becomes one cell, of a type drawn uniformly from the two.
// 2D: 100×100, radius 40, width 5 → 193 cells; 3D: 100³ → 2 103 cells.
//
// Header-only, standard library only.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "cellpotts/core/random.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/model/initializers.hpp"

namespace cellpotts::model {

struct cell_sorting_params {
  int extent = 100;  ///< lattice side (every axis)
  double radius = 40, width = 5, gap = 0;
  double j_medium_condensing = 16, j_medium_noncondensing = 16;
  double j_condensing_condensing = 2, j_noncondensing_noncondensing = 16, j_condensing_noncondensing = 11;
  double temperature = 10;
  double target_volume = 25;  ///< 25 in the 2D demo, 125 in the 3D one
  double lambda_volume = 2;
  int order = 2;  ///< neighbour order of contact energy and copies
};

/// The 3D demo's parameters.
inline cell_sorting_params cellsort_3d_params() {
  cell_sorting_params p;
  p.target_volume = 125;
  return p;
}

template <std::size_t Dim, class Label = std::uint16_t>
struct cell_sorting {
  using lattice_type = lattice<Dim, Label>;
  using contact_type = interface_energy<Dim, 2>;
  lattice_type lat;
  type_id condensing, noncondensing;
  contact_type contact;
  volume_constraint volume;
  std::size_t cells = 0;
};

/// Builds the demo: lattice, the blob (types drawn with `g`), J and volume constraints.
template <std::size_t Dim, class Label = std::uint16_t>
cell_sorting<Dim, Label> make_cell_sorting(const cell_sorting_params& p, rng& g) {
  static_assert(Dim == 2 || Dim == 3);
  coord<Dim> extent;
  std::array<boundary, Dim> bc;
  for (std::size_t a = 0; a < Dim; ++a) extent[a] = p.extent, bc[a] = boundary::bounded;
  lattice<Dim, Label> lat{geometry<Dim>(extent, bc)};
  const type_id cond = lat.add_type("Condensing"), noncond = lat.add_type("NonCondensing");
  interface_energy<Dim, 2> contact(lat.geo(), lat.type_count());
  cell_sorting<Dim, Label> s{std::move(lat), cond, noncond, std::move(contact), {}, 0};
  s.contact.set_external(medium_type, cond, p.j_medium_condensing);
  s.contact.set_external(medium_type, noncond, p.j_medium_noncondensing);
  s.contact.set_external(cond, cond, p.j_condensing_condensing);
  s.contact.set_external(noncond, noncond, p.j_noncondensing_noncondensing);
  s.contact.set_external(cond, noncond, p.j_condensing_noncondensing);

  // CompuCell3D's BlobInitializer; one type drawn per cell, the last axis outermost.
  const blob_layout blob{p.radius, static_cast<int>(p.width), static_cast<int>(p.gap), {cond, noncond}, {}};
  for (const Label l : blob_initializer(s.lat, blob, g)) {
    s.volume.set(l, p.lambda_volume, p.target_volume);
    ++s.cells;
  }
  return s;
}

}  // namespace cellpotts::model
