// 32-bit labels: more than 65 535 compartments on one lattice (a tissue of many small cells),
// with the interface term's many-label path, the volume term and the Metropolis sweep.
#include <cmath>
#include <cstdint>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/testing/conformance.hpp"
#include "support/catch.hpp"
#include "support/invariants.hpp"

namespace cp = cellpotts;

TEST_CASE("32-bit labels: 70 000 cells, exact ΔE, invariants after sweeps", "[lattice][labels]") {
  using lattice_type = cp::lattice<2, std::uint32_t>;
  lattice_type lat(cp::geometry<2>({280, 280}, {cp::boundary::periodic, cp::boundary::periodic}));
  const cp::type_id a = lat.add_type("A"), b = lat.add_type("B");
  cp::rng g(4);
  cp::volume_constraint volume;
  // One cell per site (a 16-bit label would run out at 65 535), a patch of medium in a corner.
  std::size_t cells = 0;
  for (int y = 0; y < 280; ++y)
    for (int x = 0; x < 280; ++x) {
      if (y >= 250 && x >= 250) continue;  // a patch of medium
      const auto l = lat.add_compartment(lat.new_cell(), (x + y) % 3 ? a : b);
      lat.set_label(lat.index({x, y}), l);
      volume.set(l, 1.0, 1.5);
      ++cells;
    }
  REQUIRE(cells > 65535);
  REQUIRE(lat.label_count() > 65537);
  cp::interface_energy<2, 2> contact(lat.geo(), lat.type_count());
  contact.set_external(cp::medium_type, a, 12);
  contact.set_external(cp::medium_type, b, 7);
  contact.set_external(a, a, 3);
  contact.set_external(b, b, 9);
  contact.set_external(a, b, 5);
  cp::hamiltonian<decltype(contact), cp::volume_constraint> h(contact, volume);
  // ΔE against the brute-force totals for copies anywhere.
  const auto check = cp::testing::check_energy_differences(h, lat, g, 20);
  CHECK(check.copies == 20);
  CHECK(check.worst < 1e-12);
  cp::metropolis<lattice_type, decltype(h)> mc(lat, h, 5.0, 2);
  std::uint64_t accepted = 0;
  for (int t = 0; t < 5; ++t) accepted += mc.sweep(g).accepted;
  CHECK(accepted > 0);
  cp::testing::require_invariants(lat);
}
