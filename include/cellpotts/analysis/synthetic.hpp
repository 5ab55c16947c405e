// Synthetic tracks whose MSD is exactly the modified Fürth equation with known D, P, S:
// the anisotropic Ornstein–Uhlenbeck model of de Almeida et al. (2020).
//
// A polarization direction ê(t) diffuses (angle: rotational diffusion D_r); the speed along
// it follows a 1D OU process (persistence P_v, variance σ²); the displacement perpendicular
// to ê is white noise (diffusion D_⊥). The velocity autocorrelation along the track is then
// σ² e^{−Δt/P} with 1/P = 1/P_v + D_r, so that, with σ² = D/P and D_⊥ = D·S/(1 − S),
//   MSD(Δt) = 2D[Δt − P(1 − e^{−Δt/P})] + 2DS/(1 − S)·Δt   exactly (stationary start).
// Integration: exact OU and angle updates on an inner step h ≤ min(dt, P/100), trapezoidal
// displacement (error O(h²/P²)).
#pragma once

#include <cstdint>
#include <vector>

#include "cellpotts/analysis/tracks.hpp"

namespace cellpotts::analysis {

struct aou_parameters {
  double D = 1.0, P = 1.0, S = 0.1;
  double rotational_share = 0.5;  ///< fraction of 1/P due to the rotation of ê (D_r = share/P)
  double dt = 0.1;                ///< output interval
  std::size_t points = 1000;      ///< per track
};

/// `tracks` independent tracks; track i uses stream i of `seed`. Polarization = ê.
[[nodiscard]] track_set generate_aou(const aou_parameters& p, std::size_t tracks, std::uint64_t seed);
/// A heterogeneous population: cell i has parameters cells[i] (one dt for all) and uses
/// stream i of `seed`, so a population of equal cells is generate_aou's output exactly.
[[nodiscard]] track_set generate_aou_population(const std::vector<aou_parameters>& cells, std::uint64_t seed);

}  // namespace cellpotts::analysis
