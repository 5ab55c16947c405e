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
#include <vector>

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

/// Geometric(|B|/N) by inversion, floor(log U / log(1 − |B|/N)), with 1/log(1 − |B|/N)
/// remembered per |B|: |B| moves at nearly every accepted copy but within a narrow range,
/// so the table stays hot and log1p is computed once per size.
class geometric_gaps {
 public:
  void prepare(std::size_t n) {
    if (n == sites_) return;
    sites_ = n;
    inv_log_q_.assign(n + 1, 0.0);  // 0: not computed yet (a real value is always < 0)
  }
  template <class Generator>
  std::uint64_t operator()(Generator& g, std::size_t boundary) noexcept {
    if (boundary >= sites_) return 0;  // p = 1: every attempt hits
    double& c = inv_log_q_[boundary];
    if (c == 0.0) c = 1.0 / std::log1p(-static_cast<double>(boundary) / static_cast<double>(sites_));
    const double k = std::floor(std::log(uniform01_open_low(g)) * c);
    return k < 9.0e18 ? static_cast<std::uint64_t>(k) : std::uint64_t{9'000'000'000'000'000'000ULL};
  }

 private:
  std::size_t sites_ = 0;
  std::vector<double> inv_log_q_;
};

struct boundary_sampler {
  static constexpr bool needs_boundary = true;
  template <class Lattice, class Generator, class Attempt>
  void sweep(const Lattice& lat, Generator& g, Attempt&& attempt) {
    const std::uint64_t n = lat.site_count();
    gaps_.prepare(n);
    std::uint64_t done = 0;  // attempts of this MCS used so far
    while (done < n) {
      const auto& b = lat.boundary_sites();
      if (b.empty()) return;
      const std::uint64_t nulls = gaps_(g, b.size());
      if (nulls >= n - done) return;
      done += nulls + 1;
      attempt(b.sample(g));
    }
  }

 private:
  geometric_gaps gaps_;
};

}  // namespace cellpotts
