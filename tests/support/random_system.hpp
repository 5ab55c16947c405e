// Random lattices with several cells and compartments, a frozen wall type and random J and
// volume tables: the test bed for energy conservation and the lattice invariants.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/testing/conformance.hpp"

namespace cellpotts::testing {

template <std::size_t Dim>
struct random_system {
  lattice<Dim> lat;
  std::vector<std::uint16_t> labels;  ///< every label that may be painted (medium and wall included)
  std::vector<type_id> types;         ///< every type but outside
};

/// A lattice of `extent` with boundaries `bc`, painted at random with the labels of three
/// cells (3, 2 and 1 compartments), a frozen wall and medium.
/// `extra_cells` more one-compartment cells push the label count past the dense-table limit
/// of the interface term, so that its many-cell path is exercised too.
template <std::size_t Dim>
random_system<Dim> make_random_system(const coord<Dim>& extent, const std::array<boundary, Dim>& bc, rng& g,
                                      double wall_fraction = 0.05, int extra_cells = 0) {
  random_system<Dim> sys{lattice<Dim>(geometry<Dim>(extent, bc)), {}, {}};
  auto& lat = sys.lat;
  const type_id wall = lat.add_type("wall", true);
  const type_id a = lat.add_type("A"), b = lat.add_type("B"), c = lat.add_type("C");
  sys.types = {medium_type, wall, a, b, c};
  const cell_id c1 = lat.new_cell(), c2 = lat.new_cell(), c3 = lat.new_cell();
  std::vector<std::uint16_t> compartments = {lat.add_compartment(c1, a), lat.add_compartment(c1, b),
                                             lat.add_compartment(c1, c), lat.add_compartment(c2, a),
                                             lat.add_compartment(c2, c), lat.add_compartment(c3, b)};
  for (int k = 0; k < extra_cells; ++k) compartments.push_back(lat.add_compartment(lat.new_cell(), k % 2 ? a : c));
  const std::uint16_t wall_label = lat.add_compartment(environment, wall);
  sys.labels = compartments;
  sys.labels.push_back(lattice<Dim>::medium);
  sys.labels.push_back(wall_label);
  lat.for_each_site([&](site_index s) {
    if (uniform01(g) < wall_fraction) lat.set_label(s, wall_label);
    else lat.set_label(s, sys.labels[uniform_below(g, sys.labels.size() - 1)]);
  });
  return sys;
}

template <std::size_t Dim, int Order>
interface_energy<Dim, Order> random_contact(const random_system<Dim>& sys, rng& g) {
  interface_energy<Dim, Order> e(sys.lat.geo(), sys.lat.type_count());
  for (type_id x : sys.types)
    for (type_id y : sys.types) {
      if (index_of(y) < index_of(x)) continue;
      e.set_external(x, y, -10.0 + 60.0 * uniform01(g));
      e.set_internal(x, y, -10.0 + 60.0 * uniform01(g));
    }
  return e;
}

template <std::size_t Dim>
volume_constraint random_volume(const random_system<Dim>& sys, rng& g) {
  volume_constraint v;
  for (std::size_t k = 0; k + 2 < sys.labels.size(); ++k)  // compartments only
    v.set(sys.labels[k], 0.5 + 4.5 * uniform01(g), 60.0 * uniform01(g));
  return v;
}

// random_attempt: cellpotts/testing/conformance.hpp (installed for authors of terms).

}  // namespace cellpotts::testing
