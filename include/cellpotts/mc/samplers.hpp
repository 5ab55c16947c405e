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
#include <cmath>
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

/// Geometric(p) by inversion with log(1 − p) cached: |B| changes only at accepted copies.
struct geometric_law {
  std::size_t size = 0;
  double inv_log_q = 0.0;  ///< 1 / log(1 − p); 0 when p = 1
  geometric_law() = default;
  geometric_law(std::size_t sz, double p) : size(sz), inv_log_q(p >= 1.0 ? 0.0 : 1.0 / std::log1p(-p)) {}
  template <class Generator>
  std::uint64_t operator()(Generator& g) const noexcept {
    if (inv_log_q == 0.0) return 0;
    const double k = std::floor(std::log(uniform01_open_low(g)) * inv_log_q);
    return k < 9.0e18 ? static_cast<std::uint64_t>(k) : std::uint64_t{9'000'000'000'000'000'000ULL};
  }
};

struct boundary_sampler {
  static constexpr bool needs_boundary = true;
  template <class Lattice, class Generator, class Attempt>
  void sweep(const Lattice& lat, Generator& g, Attempt&& attempt) const {
    const std::uint64_t n = lat.site_count();
    const double inv_n = 1.0 / static_cast<double>(n);
    std::uint64_t done = 0;  // attempts of this MCS used so far
    geometric_law law;
    while (done < n) {
      const auto& b = lat.boundary_sites();
      if (b.empty()) return;
      if (b.size() != law.size) law = geometric_law(b.size(), static_cast<double>(b.size()) * inv_n);
      const std::uint64_t nulls = law(g);
      if (nulls >= n - done) return;
      done += nulls + 1;
      attempt(b.sample(g));
    }
  }
};

}  // namespace cellpotts
