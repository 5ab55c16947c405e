// The paper's cell on its lattice (docs/model.md §1–3, §7): lattice size from R, the frozen
// substrate and lid, the three compartments, the J tables, the volume targets and the
// initial ball of cytoplasm with its nucleus. Header-only, standard library only.
//
// The lamellipodium label exists from the start with no site and a target of 0; the
// lamellipodium-creation rule gives it sites and a target (docs/model.md §6).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts::model {

using lattice3 = lattice<3, std::uint16_t>;
using contact32 = interface_energy<3, 4>;

/// The switches of docs/model.md §9 that concern the set-up. `cc3d` is the default everywhere.
struct setup_variant {
  bool paper_internal_cl = false;   ///< #1: internal J(C, L) = 20 instead of 10
  bool paper_total_volume = false;  ///< #5: (4π/3)R³ instead of 4.19R³
  bool no_lid = false;              ///< #6: no frozen lid at z = Lz − 1
  bool nucleus_sphere = false;      ///< #7: a sphere of nucleus instead of a 6³ cube
};

struct crawling_cell_params {
  double radius = 15.0;            ///< R, in lattice sites
  double phi = 0.10;               ///< lamellipodium share of the total target volume
  int lx = 0, ly = 0, lz = 0;      ///< 0: from R (docs/model.md §1)
  double j0 = 20.0;
  double lambda_volume = 10.0;
  setup_variant variant{};
};

struct compartment_types {
  type_id substrate, lid, cytoplasm, lamellipodium, nucleus;
};

struct compartment_labels {
  lattice3::label_type substrate, lid, cytoplasm, lamellipodium, nucleus;
};

struct crawling_cell {
  lattice3 lat;
  compartment_types types;
  compartment_labels labels;
  cell_id cell;
  double total_target;  ///< V, conserved by lamellipodium creation
  contact32 contact;
  volume_constraint volume;
};

/// Lx = Ly = floor(8R) (floor(10R) when R >= 20 and phi >= 0.2), Lz = floor(2.1R) — but at least
/// 2 floor(R) + 1, the ball's height on the substrate (floor(2.1R) is less only for R < 9.52, none
/// of the paper's sets; below it the ball used to be cut by the lid).
inline coord<3> paper_extent(double radius, double phi) {
  const int side = static_cast<int>(std::floor((radius >= 20.0 && phi >= 0.2 ? 10.0 : 8.0) * radius));
  const int height = std::max(static_cast<int>(std::floor(2.1 * radius)), 2 * static_cast<int>(std::floor(radius)) + 1);
  return {side, side, height};
}

inline crawling_cell make_crawling_cell(const crawling_cell_params& p) {
  if (!(p.radius >= 3.0)) throw std::invalid_argument("crawling cell: radius must be >= 3");
  coord<3> ext = paper_extent(p.radius, p.phi);
  if (p.lx > 0) ext[0] = p.lx;
  if (p.ly > 0) ext[1] = p.ly;
  if (p.lz > 0) ext[2] = p.lz;
  lattice3 lat(geometry<3>(ext, {boundary::periodic, boundary::periodic, boundary::bounded}));

  compartment_types t{};
  t.substrate = lat.add_type("substrate", true);
  t.lid = lat.add_type("lid", true);
  t.cytoplasm = lat.add_type("cytoplasm");
  t.lamellipodium = lat.add_type("lamellipodium");
  t.nucleus = lat.add_type("nucleus");

  const cell_id cell = lat.new_cell();
  compartment_labels l{};
  l.substrate = lat.add_compartment(environment, t.substrate);
  l.lid = lat.add_compartment(environment, t.lid);
  l.cytoplasm = lat.add_compartment(cell, t.cytoplasm);
  l.lamellipodium = lat.add_compartment(cell, t.lamellipodium);
  l.nucleus = lat.add_compartment(cell, t.nucleus);

  const double j0 = p.j0;
  contact32 contact(lat.geo(), lat.type_count());
  contact.set_external(medium_type, t.substrate, j0);
  contact.set_external(medium_type, t.lid, -j0);
  contact.set_external(medium_type, t.cytoplasm, j0);
  contact.set_external(medium_type, t.lamellipodium, 2.0 * j0 / 3.0);
  contact.set_external(medium_type, t.nucleus, 5.0 * j0);
  contact.set_external(t.substrate, t.cytoplasm, j0);
  contact.set_external(t.substrate, t.lamellipodium, j0 / 3.0);
  contact.set_external(t.substrate, t.nucleus, 5.0 * j0);
  contact.set_external(t.lid, t.cytoplasm, j0);
  contact.set_external(t.lid, t.lamellipodium, 2.0 * j0 / 3.0);
  contact.set_external(t.lid, t.nucleus, 5.0 * j0);
  // Between two different cells (unused with one cell).
  for (type_id a : {t.cytoplasm, t.lamellipodium, t.nucleus})
    for (type_id b : {t.cytoplasm, t.lamellipodium, t.nucleus}) contact.set_external(a, b, 5.0 * j0);
  contact.set_external(t.cytoplasm, t.cytoplasm, 2.0 * j0);
  contact.set_external(t.lamellipodium, t.lamellipodium, 2.0 * j0);
  contact.set_internal(t.cytoplasm, t.lamellipodium, p.variant.paper_internal_cl ? j0 : j0 / 2.0);
  contact.set_internal(t.cytoplasm, t.nucleus, j0);
  contact.set_internal(t.lamellipodium, t.nucleus, 2.0 * j0);

  const double r3 = p.radius * p.radius * p.radius;
  const double total = p.variant.paper_total_volume ? 4.0 * M_PI / 3.0 * r3 : 4.19 * r3;
  volume_constraint volume;
  volume.set(l.nucleus, p.lambda_volume, std::floor(0.15 * total) + 0.5);
  volume.set(l.cytoplasm, p.lambda_volume, std::floor(0.85 * total) + 0.5);
  volume.set(l.lamellipodium, p.lambda_volume, 0.0);  // no site yet: no energy until created

  // Frozen planes.
  for (int y = 0; y < ext[1]; ++y)
    for (int x = 0; x < ext[0]; ++x) {
      lat.set_label(lat.index({x, y, 0}), l.substrate);
      if (!p.variant.no_lid) lat.set_label(lat.index({x, y, ext[2] - 1}), l.lid);
    }

  // Ball of cytoplasm touching the substrate, then the nucleus at its integer centre of mass.
  const int rb = static_cast<int>(std::floor(p.radius));
  const coord<3> c{ext[0] / 2, ext[1] / 2, rb};
  for (int z = 1; z < ext[2] - 1; ++z)
    for (int y = 0; y < ext[1]; ++y)
      for (int x = 0; x < ext[0]; ++x) {
        const int dx = x - c[0], dy = y - c[1], dz = z - c[2];
        if (dx * dx + dy * dy + dz * dz < rb * rb) lat.set_label(lat.index({x, y, z}), l.cytoplasm);
      }
  const auto com = lat.center_of_mass(l.cytoplasm);
  const coord<3> n{static_cast<int>(com[0]), static_cast<int>(com[1]), static_cast<int>(com[2])};
  if (p.variant.nucleus_sphere) {
    // Same volume as the cube would have at the nucleus target: radius from the target.
    const double rn = std::cbrt(3.0 * volume.target(l.nucleus) / (4.0 * M_PI));
    const int reach = static_cast<int>(std::ceil(rn));
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx)
          if (dx * dx + dy * dy + dz * dz < rn * rn) lat.set_label(lat.index({n[0] + dx, n[1] + dy, n[2] + dz}), l.nucleus);
  } else {
    for (int dz = -3; dz <= 2; ++dz)
      for (int dy = -3; dy <= 2; ++dy)
        for (int dx = -3; dx <= 2; ++dx) lat.set_label(lat.index({n[0] + dx, n[1] + dy, n[2] + dz}), l.nucleus);
  }
  return crawling_cell{std::move(lat), t, l, cell, total, std::move(contact), std::move(volume)};
}

}  // namespace cellpotts::model
