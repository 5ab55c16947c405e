// The parallel sweep under ThreadSanitizer (built with -fsanitize=thread by tests/CMakeLists.txt):
// every header-only local term at once — contact, volume, surface, connectivity, Act — with
// member lists, on a 3D lattice periodic on every axis (cells cross the seams), 4 subdomains on
// 2 threads, cells held back in zones they share; after every MCS a diffusing field (secretion,
// uptake, substeps) is solved on the sweep's threads, as model::tissue does. Any data race is a
// TSan report and a failure. (It found the Act model's shared list of active sites, fixed by
// begin_blocks().)
#include <cstdio>
#include "cellpotts/hamiltonian/activity_constraint.hpp"
#include "cellpotts/hamiltonian/connectivity_constraint.hpp"
#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/mc/parallel_sweep.hpp"
#include "cellpotts/model/initializers.hpp"
#include "cellpotts/pde/diffusion_solver.hpp"
namespace cp = cellpotts;
int main() {
  using L = cp::lattice<3>;
  L lat(cp::geometry<3>({32, 32, 48}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::periodic}));
  const auto a = lat.add_type("A"), b = lat.add_type("B");
  lat.track_members();
  cp::rng g(5);
  const auto cells = cp::model::uniform_initializer(lat, {{0, 0, 0}, {32, 32, 48}, 4, 1, {a, b}}, g);
  cp::interface_energy<3, 2> contact(lat.geo(), lat.type_count());
  contact.set_external(cp::medium_type, a, 10); contact.set_external(cp::medium_type, b, 12);
  contact.set_external(a, a, 4); contact.set_external(b, b, 8); contact.set_external(a, b, 9);
  cp::volume_constraint volume;
  cp::surface_constraint<3, 1> surface(lat);
  cp::connectivity_constraint<3> connected(lat);
  for (auto l : cells) { volume.set(l, 2, 64); surface.set(l, 0.2, 96); connected.constrain(l); }
  cp::activity_constraint<3> act(lat, cp::activity_mean::geometric);
  act.set(a, 20, 20);
  cp::hamiltonian<cp::interface_energy<3, 2>, cp::volume_constraint, cp::surface_constraint<3, 1>, cp::connectivity_constraint<3>, cp::activity_constraint<3>> h{contact, volume, surface, connected, act};
  h.template term<2>().recount(lat);
  cp::metropolis<L, decltype(h), cp::uniform_sampler> mc(lat, h, 8.0, 2);
  cp::parallel_sweep<decltype(mc)> sweep(mc, 4, 2);
  cp::diffusion_parameters pde{0.3, 0.01, {{a, 0.5, std::nullopt}}};
  pde.sinks.push_back({b, 0.05, 0.1});
  cp::diffusion_solver<3> solver(lat.geo(), pde);
  cp::scalar_field<3> field(lat.geo());
  std::uint64_t acc = 0;
  for (std::uint64_t t = 0; t < 30; ++t) {
    acc += sweep.sweep(3, t).accepted;
    solver.step(lat, field, &sweep.team());
  }
  std::printf("%s: accepted %llu, held back %llu\n", sweep.layout().describe().c_str(), (unsigned long long)acc, (unsigned long long)sweep.held_back());
  return acc > 0 && sweep.held_back() > 0 && field.at({5, 5, 5}) > 0.0 ? 0 : 1;  // copies made, the shared-cell rule exercised, the field moved
}
