// The Metropolis copy dynamics, with CompuCell3D's semantics (docs/model.md §4): one attempt
// takes a source site; skips it if frozen; draws one of the copy stencil's offsets uniformly
// as the target; skips if the target is outside, frozen, or carries the source's label;
// otherwise accepts with probability min(1, exp(−ΔE/T)). Skipped attempts count.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/hamiltonian/concepts.hpp"
#include "cellpotts/lattice/stencil.hpp"
#include "cellpotts/mc/samplers.hpp"

namespace cellpotts {

struct sweep_counts {
  std::uint64_t attempts = 0;   ///< copy attempts (N per MCS, null ones included)
  std::uint64_t evaluated = 0;  ///< attempts that reached the energy evaluation
  std::uint64_t accepted = 0;
  sweep_counts& operator+=(const sweep_counts& o) noexcept {
    attempts += o.attempts;
    evaluated += o.evaluated;
    accepted += o.accepted;
    return *this;
  }
};

template <class Lattice, class Hamiltonian, class Sampler = pair_sampler>
class metropolis {
 public:
  using label_type = typename Lattice::label_type;

  /// Holds references to `lat` and `h`: both must outlive this object.
  metropolis(Lattice& lat, Hamiltonian& h, double temperature, int copy_order = 1, Sampler sampler = {})
      : lat_(lat), h_(h), sampler_(sampler) {
    set_temperature(temperature);
    const auto st = stencil_of_order<Lattice::dimension>(copy_order);
    if (st.empty()) throw std::invalid_argument("metropolis: copy order must be 1..4");
    for (const auto& o : st) copy_offsets_.push_back(static_cast<std::int32_t>(lat.geo().linear_offset(o)));
    if constexpr (Sampler::needs_boundary) {
      if (!lat.tracks_boundary() || lat.boundary_order() != copy_order) lat.track_boundary(copy_order);
    }
  }

  void set_temperature(double t) {
    if (!(t > 0.0)) throw std::invalid_argument("metropolis: temperature must be > 0");
    temperature_ = t;
  }
  [[nodiscard]] double temperature() const noexcept { return temperature_; }

  /// One Monte Carlo step: N = Lx·Ly·Lz attempts, then the terms' after_sweep hooks.
  template <class Generator>
  sweep_counts sweep(Generator& g) {
    sweep_counts c;
    sampler_.sweep(
        lat_, g, [&](site_index source) { attempt(source, g, c); },
        [&](site_index source, std::size_t direction) { attempt_along<true>(source, direction, g, c); });
    c.attempts = lat_.site_count();
    h_.after_sweep(lat_);
    return c;
  }

  /// One copy attempt from `source` (a real site) in a uniformly drawn direction.
  template <class Generator>
  void attempt(site_index source, Generator& g, sweep_counts& c) {
    if (lat_.frozen(lat_[source])) return;
    attempt_along(source, uniform_below(g, copy_offsets_.size()), g, c);
  }

  /// One copy attempt from `source` along copy direction `direction` (stencil index).
  /// `KnownLive`: the sampler guarantees the pair is not null (skips re-checking it).
  template <bool KnownLive = false, class Generator>
  void attempt_along(site_index source, std::size_t direction, Generator& g, sweep_counts& c) {
    const label_type src = lat_[source];
    if (!KnownLive && lat_.frozen(src)) return;
    const auto d = copy_offsets_[direction];
    const site_index target = lat_.canonical(static_cast<site_index>(static_cast<std::int64_t>(source) + d));
    const label_type tgt = lat_[target];
    if (!KnownLive && (tgt == src || lat_.frozen(tgt))) return;
    const copy_attempt<label_type> a{source, target, src, tgt};
    if constexpr (Hamiltonian::template has_constraints<Lattice>) {
      if (!h_.allowed(lat_, a)) return;
    }
    ++c.evaluated;
    const double de = h_.delta(lat_, a);
    if (de > 0.0 && !(uniform01(g) < std::exp(-de / temperature_))) return;
    lat_.copy(source, target);
    h_.after_copy(lat_, a);
    ++c.accepted;
  }

  [[nodiscard]] Lattice& lattice() noexcept { return lat_; }
  [[nodiscard]] Hamiltonian& energy() noexcept { return h_; }

 private:
  Lattice& lat_;
  Hamiltonian& h_;
  Sampler sampler_;
  double temperature_ = 1.0;
  std::vector<std::int32_t> copy_offsets_;
};

}  // namespace cellpotts
