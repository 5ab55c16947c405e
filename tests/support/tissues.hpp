// Tissues the sampler tests sweep: CompuCell3D's cellsort demo (model/cell_sorting.hpp) and a
// random lattice (random_system.hpp), each with its Hamiltonian (contact + volume).
#pragma once

#include <array>
#include <cstdint>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "support/random_system.hpp"

namespace cellpotts::testing {

template <std::size_t Dim, class Label = std::uint16_t>
struct cellsort_system {
  model::cell_sorting_params p;
  model::cell_sorting<Dim, Label> s;
  hamiltonian<interface_energy<Dim, 2>, volume_constraint> h;
};
/// The demo of dimension Dim (side `extent` and blob `radius`, or the demo's own for 0), built from `seed`.
template <std::size_t Dim, class Label = std::uint16_t>
cellsort_system<Dim, Label> make_cellsort(std::uint64_t seed, int extent = 0, double radius = 0) {
  auto p = Dim == 2 ? model::cell_sorting_params{} : model::cellsort_3d_params();
  if (extent > 0) p.extent = extent, p.radius = radius;
  rng g(seed);
  auto s = model::make_cell_sorting<Dim, Label>(p, g);
  hamiltonian<interface_energy<Dim, 2>, volume_constraint> h{s.contact, s.volume};
  return {p, std::move(s), std::move(h)};
}

template <std::size_t Dim>
struct random_tissue {
  random_system<Dim> sys;
  hamiltonian<interface_energy<Dim, 2>, volume_constraint> h;
};
/// A random lattice (make_random_system) with random J and volumes, all drawn from `seed`.
template <std::size_t Dim>
random_tissue<Dim> make_random_tissue(const coord<Dim>& extent, const std::array<boundary, Dim>& bc, std::uint64_t seed) {
  rng g(seed);
  auto sys = make_random_system<Dim>(extent, bc, g);
  auto contact = random_contact<Dim, 2>(sys, g);
  auto volume = random_volume<Dim>(sys, g);
  return {std::move(sys), hamiltonian<interface_energy<Dim, 2>, volume_constraint>{std::move(contact), std::move(volume)}};
}

}  // namespace cellpotts::testing
