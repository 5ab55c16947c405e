// The smallest model of one's own: a few cells of one type in 2D with contact and volume
// energies (CompuCell3D's Contact and Volume plugins), run for 200 MCS. Start from here.
#include <cellpotts/hamiltonian/hamiltonian.hpp>
#include <cellpotts/hamiltonian/interface_energy.hpp>
#include <cellpotts/hamiltonian/volume_constraint.hpp>
#include <cellpotts/mc/metropolis.hpp>
#include <cellpotts/model/initializers.hpp>

#include <cstdio>

namespace cp = cellpotts;

int main() {
  cp::lattice<2> lat(cp::geometry<2>({60, 60}, {cp::boundary::periodic, cp::boundary::periodic}));
  const cp::type_id cell = lat.add_type("cell");  // every type before the terms are built
  cp::rng g(1);
  const auto labels = cp::model::uniform_initializer(lat, cp::model::uniform_layout<2>{{20, 20}, {40, 40}, 5, 0, {cell}}, g);

  cp::interface_energy<2, 2> contact(lat.geo(), lat.type_count());  // J over the Moore neighbours
  contact.set_external(cp::medium_type, cell, 16);
  contact.set_external(cell, cell, 2);
  cp::volume_constraint volume;
  for (const auto l : labels) volume.set(l, 2.0, 25.0);  // lambda, target

  cp::hamiltonian<cp::interface_energy<2, 2>, cp::volume_constraint> h(contact, volume);  // holds copies
  cp::metropolis<cp::lattice<2>, decltype(h)> mc(lat, h, /*temperature=*/10.0, /*copy order=*/2);
  for (int t = 0; t < 200; ++t) mc.sweep(g);
  std::printf("%zu cells; cell 1 has volume %lld; energy %.1f\n", labels.size(),
              static_cast<long long>(lat.volume(labels.front())), h.total(lat));
  return 0;
}
