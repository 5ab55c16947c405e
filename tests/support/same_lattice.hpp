// Two lattices hold the same configuration up to label numbers: the same partition of the
// sites, the same types, the same grouping of compartments into cells, the same volumes.
#pragma once

#include <map>

#include "cellpotts/lattice/lattice.hpp"
#include "support/catch.hpp"

namespace cellpotts::testing {

template <std::size_t Dim, class Label>
void require_same_configuration(const lattice<Dim, Label>& a, const lattice<Dim, Label>& b) {
  std::map<Label, Label> forward, backward;
  std::map<std::uint32_t, std::uint32_t> cells;
  a.for_each_site([&](site_index s) {
    const Label x = a[s], y = b[s];
    REQUIRE(forward.emplace(x, y).first->second == y);
    REQUIRE(backward.emplace(y, x).first->second == x);
    REQUIRE(a.type_name(a.type_of(x)) == b.type_name(b.type_of(y)));
    if (a.cell_of(x) != environment)
      REQUIRE(cells.emplace(index_of(a.cell_of(x)), index_of(b.cell_of(y))).first->second == index_of(b.cell_of(y)));
  });
  for (const auto& [x, y] : forward) REQUIRE(a.volume(x) == b.volume(y));
}

}  // namespace cellpotts::testing
