// Where the copy attempts of one MCS come from. Both samplers produce, in distribution,
// the same sequence of Lx·Ly·Lz attempts (CompuCell3D's metropolisFast):
//
// uniform_sampler  — the reference: every attempt draws its source uniformly among all real
//                    sites, frozen ones included (they are skipped by the attempt).
// boundary_sampler — draws only sources that can change the lattice (the lattice's tracked
//                    boundary set B). Of N iid uniform draws, the ones landing in B are a
//                    Bernoulli(|B|/N) thinning, so the number of null attempts before the
//                    next hit is Geometric(|B|/N). B changes only at accepted copies, which
//                    happen at hits, so redrawing the gap with the current |B| after every
//                    hit is exact (memorylessness); so is dropping the gap that overruns the
//                    end of the MCS. The MCS clock therefore counts exactly N attempts —
//                    unlike a clock rescaled by |B|.
#pragma once

#include <cstddef>
#include <cstdint>

#include "cellpotts/core/random.hpp"
#include "cellpotts/lattice/geometry.hpp"

namespace cellpotts {

struct uniform_sampler {
  static constexpr bool needs_boundary = false;
  template <class Lattice, class Generator, class Attempt>
  void sweep(const Lattice& lat, Generator& g, Attempt&& attempt) const {
    const std::size_t n = lat.site_count();
    for (std::size_t i = 0; i < n; ++i) attempt(lat.geo().real_site(uniform_below(g, n)));
  }
};

struct boundary_sampler {
  static constexpr bool needs_boundary = true;
  template <class Lattice, class Generator, class Attempt>
  void sweep(const Lattice& lat, Generator& g, Attempt&& attempt) const {
    const std::uint64_t n = lat.site_count();
    const double inv_n = 1.0 / static_cast<double>(n);
    std::uint64_t done = 0;  // attempts of this MCS used so far
    while (done < n) {
      const auto& b = lat.boundary_sites();
      if (b.empty()) return;
      const std::uint64_t nulls = geometric_failures(g, static_cast<double>(b.size()) * inv_n);
      if (nulls >= n - done) return;
      done += nulls + 1;
      attempt(b.sample(g));
    }
  }
};

}  // namespace cellpotts
