// Full recounts of what the lattice keeps incrementally: the oracles for its bookkeeping.
#pragma once

#include <vector>

#include "cellpotts/lattice/lattice.hpp"
#include "support/catch.hpp"

namespace cellpotts::testing {

/// Recomputes volumes and unwrapped coordinate sums from scratch and compares exactly;
/// checks every halo site against the site it mirrors and the boundary set against its
/// definition.
template <class Lattice>
void require_invariants(const Lattice& lat) {
  constexpr std::size_t Dim = Lattice::dimension;
  std::vector<compartment_stats<Dim>> recount(lat.label_count());
  lat.for_each_site([&](site_index s) {
    auto& r = recount[lat[s]];
    ++r.volume;
    const auto u = lat.unwrapped(s);
    for (std::size_t a = 0; a < Dim; ++a) r.sum[a] += u[a];
  });
  for (std::size_t l = 0; l < lat.label_count(); ++l) {
    if (l == Lattice::outside) continue;
    INFO("label " << l);
    REQUIRE(recount[l] == lat.stats(static_cast<typename Lattice::label_type>(l)));
  }
  const auto& geo = lat.geo();
  std::size_t mismatched_halo = 0, mismatched_boundary = 0;
  for (site_index s = 0; s < geo.storage_size(); ++s) {
    const auto c = geo.coordinate(s);
    const auto w = geo.wrap(c);
    const auto expected = geo.inside(w) ? lat.at(w) : Lattice::outside;
    mismatched_halo += lat[s] != expected;
  }
  if (lat.tracks_boundary())
    lat.for_each_site([&](site_index s) { mismatched_boundary += lat.boundary_sites().weight(s) != lat.copy_weight(s); });
  if (lat.tracks_members()) {
    std::size_t listed = 0, wrong = 0;
    for (std::size_t l = 0; l < lat.label_count(); ++l) {
      const auto label = static_cast<typename Lattice::label_type>(l);
      listed += lat.members(label).size();
      for (site_index s : lat.members(label)) wrong += lat[s] != label;
    }
    REQUIRE(wrong == 0);
    REQUIRE(listed == lat.site_count());
  }
  REQUIRE(mismatched_halo == 0);
  REQUIRE(mismatched_boundary == 0);
}

}  // namespace cellpotts::testing
