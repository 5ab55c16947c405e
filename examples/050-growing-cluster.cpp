// A growing and dividing cluster in 2D: every cell's target volume grows by a fixed amount per
// MCS; a cell that reaches twice its initial volume divides across its long axis (CompuCell3D's
// divideCellAlongMinorAxis) and both daughters take half the mother's target. The cell count
// doubles once per growth time V0 / rate; volumes follow their targets.
//
// usage: 050-growing-cluster [--mcs N] [--rate R] [--seed S]
#include <cmath>
#include <cstdio>
#include <string>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/initializers.hpp"
#include "cellpotts/model/life_cycle.hpp"
#include "command_line.hpp"

namespace cp = cellpotts;
namespace m = cellpotts::model;

int main(int argc, char** argv) {
  long mcs = 1500, seed = 1;
  double rate = 0.1;  // target volume per MCS
  example::command_line cl("050-growing-cluster", "a growing, dividing cluster of cells in 2D");
  cl.option("--mcs", mcs, "Monte Carlo steps").option("--rate", rate, "target volume added per MCS").option("--seed", seed, "random seed");
  if (!cl.parse(argc, argv)) return cl.exit_code();
  if (mcs < 0 || !(rate >= 0)) return std::fprintf(stderr, "--mcs >= 0, --rate >= 0\n"), 2;
  constexpr double v0 = 36;
  cp::lattice<2> lat(cp::geometry<2>({120, 120}, {cp::boundary::periodic, cp::boundary::periodic}));
  const auto type = lat.add_type("cell");
  lat.track_members();
  cp::rng g(static_cast<std::uint64_t>(seed));
  const auto first = m::uniform_initializer(lat, m::uniform_layout<2>{{54, 54}, {66, 66}, 6, 0, {type}}, g);  // 4 cells
  cp::interface_energy<2, 2> contact(lat.geo(), lat.type_count());
  contact.set_external(cp::medium_type, type, 16);
  contact.set_external(type, type, 8);
  cp::volume_constraint volume;
  for (auto l : first) volume.set(l, 4, v0);
  cp::hamiltonian<cp::interface_energy<2, 2>, cp::volume_constraint> h(contact, volume);
  cp::metropolis<cp::lattice<2>, decltype(h)> mc(lat, h, 10.0, 2);
  auto& vol = h.term<cp::volume_constraint>();

  std::printf("mcs,cells,mean_volume_over_target\n");
  std::size_t cells = first.size();
  for (long t = 1; t <= mcs; ++t) {
    mc.sweep(g);
    std::vector<cp::cell_id> ready;
    for (std::size_t l = 2; l < lat.label_count(); ++l) {
      const auto label = static_cast<std::uint16_t>(l);
      if (lat.cell_of(label) == cp::environment) continue;
      vol.set_target(label, vol.target(label) + rate);
      if (lat.volume(label) >= 2 * v0) ready.push_back(lat.cell_of(label));
    }
    for (auto c : ready) {
      const auto mother = m::labels_of(lat, c).front();
      if (auto d = m::divide_cell(lat, c, m::division_axis::minor, g)) {
        const double half = vol.target(mother) / 2;
        vol.set_target(mother, half);
        for (const auto& [mom, kid] : d->compartments) vol.set(kid, vol.lambda(mom), half);
        ++cells;
      }
    }
    if (t % 100 == 0) {
      double ratio = 0;
      for (std::size_t l = 2; l < lat.label_count(); ++l) {
        const auto label = static_cast<std::uint16_t>(l);
        if (lat.cell_of(label) != cp::environment) ratio += static_cast<double>(lat.volume(label)) / vol.target(label);
      }
      std::printf("%ld,%zu,%.4f\n", t, cells, ratio / static_cast<double>(cells));
    }
  }
  return 0;
}
