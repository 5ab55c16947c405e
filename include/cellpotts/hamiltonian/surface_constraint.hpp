// Surface (perimeter) constraint: E = Σ_k λ_k (S_k − S_k,target)², k a compartment (label) or
// a whole cell.
//
// S counts neighbour pairs (x, y), x in k and y not in k, over the stencil of order `Order`:
// CompuCell3D's SurfacePlugin and SurfaceTracker with NeighborOrder = Order (1: faces, the
// plugin's default), on a Cartesian lattice (surface multiplicative factor 1). Neighbours
// beyond a bounded axis are not counted, as in CompuCell3D. Artistoo's PerimeterConstraint is
// the same energy with the Moore neighbourhood: Order = 2 in 2D, 3 in 3D (docs/extending.md).
// Medium and frozen walls carry no constraint.
//
// ΔS of a copy depends only on the target's neighbours (CC3D's getNewOldSurfaceDiffs): for the
// gaining k, −1 per neighbour in k and +1 per other neighbour; for the losing k, +1 per
// neighbour in k and −1 per other. The current S_k are kept incrementally (after_copy); a
// change of the lattice made outside the Metropolis copy (set_label, convert, assign) must be
// reported through after_change (hamiltonian::after_change / repaint, the notifier of the
// model rules) or followed by recount().
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellpotts/hamiltonian/copy_attempt.hpp"
#include "cellpotts/hamiltonian/scope.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts {

template <std::size_t Dim, int Order = 1>
class surface_constraint {
 public:
  struct parameters {
    double lambda = 0.0;
    double target = 0.0;
  };

  template <class Lattice>
  explicit surface_constraint(const Lattice& lat, scope mode = scope::compartment) : mode_(mode) {
    for (const auto& o : stencil<Dim, Order>) offsets_.push_back(lat.geo().linear_offset(o));
  }

  /// Constrains compartment `label` (mode compartment) or cell number `cell` (mode cell).
  void set(std::size_t key, double lambda, double target) {
    if (!(lambda >= 0.0)) throw std::invalid_argument("surface_constraint: lambda must be >= 0");
    if (key == 0) throw std::invalid_argument("surface_constraint: key 0 (medium / the environment) has no surface");
    if (key >= params_.size()) params_.resize(key + 1), surface_.resize(key + 1, 0);
    params_[key] = {lambda, target};
  }
  void set_target(std::size_t key, double target) { at(key).target = target; }
  [[nodiscard]] double target(std::size_t key) const noexcept { return key < params_.size() ? params_[key].target : 0.0; }
  [[nodiscard]] double lambda(std::size_t key) const noexcept { return key < params_.size() ? params_[key].lambda : 0.0; }
  /// The surface the term holds for `key` (valid after recount()).
  [[nodiscard]] std::int64_t surface(std::size_t key) const noexcept { return key < surface_.size() ? surface_[key] : 0; }
  [[nodiscard]] scope mode() const noexcept { return mode_; }

  /// Counts every constrained surface from scratch (at the start, and after outside changes).
  template <class Lattice>
  void recount(const Lattice& lat) {
    std::fill(surface_.begin(), surface_.end(), 0);
    lat.for_each_site([&](site_index s) {
      const std::size_t k = key_of(lat, lat[s]);
      if (k == 0 || k >= surface_.size()) return;
      for (auto d : offsets_) {
        const auto n = lat[static_cast<site_index>(static_cast<std::int64_t>(s) + d)];
        if (n != Lattice::outside && key_of(lat, n) != k) ++surface_[k];
      }
    });
  }

  template <class Lattice>
  [[nodiscard]] double delta(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    const std::size_t gain = key_of(lat, a.new_label), lose = key_of(lat, a.old_label);
    if (gain == lose) return 0.0;  // compartments of one cell, counted as one
    const bool g = constrained(gain), l = constrained(lose);
    if (!g && !l) return 0.0;
    const auto [dg, dl] = diffs(lat, a.target, gain, lose);
    double e = 0.0;
    if (g) e += change(params_[gain], surface_[gain], dg);
    if (l) e += change(params_[lose], surface_[lose], dl);
    return e;
  }

  template <class Lattice>
  void after_copy(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) noexcept {
    const std::size_t gain = key_of(lat, a.new_label), lose = key_of(lat, a.old_label);
    if (gain == lose || (!constrained(gain) && !constrained(lose))) return;
    const auto [dg, dl] = diffs(lat, a.target, gain, lose);  // the target's neighbours did not change
    if (constrained(gain)) surface_[gain] += dg;
    if (constrained(lose)) surface_[lose] += dl;
  }

  /// A change outside the copy (the neighbours are as they were): the same update as a copy.
  template <class Lattice>
  void after_change(const Lattice& lat, site_index s, typename Lattice::label_type old) noexcept {
    after_copy(lat, copy_attempt<typename Lattice::label_type>{s, s, lat[s], old});
  }

  /// Σ λ (S − S_target)² with every S counted from the lattice (not from the kept values).
  template <class Lattice>
  [[nodiscard]] double total(const Lattice& lat) const {
    surface_constraint fresh = *this;
    fresh.recount(lat);
    double e = 0.0;
    for (std::size_t k = 1; k < params_.size(); ++k) {
      const double ds = static_cast<double>(fresh.surface_[k]) - params_[k].target;
      e += params_[k].lambda * ds * ds;
    }
    return e;
  }

 private:
  template <class Lattice>
  [[nodiscard]] std::size_t key_of(const Lattice& lat, typename Lattice::label_type l) const noexcept {
    return scope_key(lat, l, mode_);
  }
  [[nodiscard]] bool constrained(std::size_t k) const noexcept { return k != 0 && k < params_.size() && params_[k].lambda > 0; }

  template <class Lattice>
  [[nodiscard]] std::pair<std::int64_t, std::int64_t> diffs(const Lattice& lat, site_index target, std::size_t gain,
                                                            std::size_t lose) const noexcept {
    std::int64_t dg = 0, dl = 0;
    const auto* site = lat.data() + target;
    if (mode_ == scope::compartment) {
      // Keys are labels here: compare labels, no per-neighbour lookup. (An environment key 0
      // is never constrained, so its diff, which would differ, is never used.)
      const auto ln = static_cast<typename Lattice::label_type>(gain), lo = static_cast<typename Lattice::label_type>(lose);
      int outside = 0, same_new = 0, same_old = 0;
      for (auto d : offsets_) {
        const auto n = site[d];
        outside += n == Lattice::outside;
        same_new += n == ln;
        same_old += n == lo;
      }
      const auto counted = static_cast<std::int64_t>(offsets_.size()) - outside;
      return {counted - 2 * same_new, 2 * same_old - counted};
    }
    for (auto d : offsets_) {
      const auto n = site[d];
      if (n == Lattice::outside) continue;
      const std::size_t k = key_of(lat, n);
      dg += k == gain ? -1 : 1;
      dl += k == lose ? 1 : -1;
    }
    return {dg, dl};
  }
  [[nodiscard]] static double change(const parameters& p, std::int64_t s, std::int64_t d) noexcept {
    const double dd = static_cast<double>(d);
    return p.lambda * (dd * dd + 2.0 * dd * (static_cast<double>(s) - p.target));
  }
  parameters& at(std::size_t key) {
    if (key >= params_.size()) throw std::out_of_range("surface_constraint: key has no constraint");
    return params_[key];
  }

  scope mode_;
  std::vector<std::int64_t> offsets_;
  std::vector<parameters> params_;
  std::vector<std::int64_t> surface_;
};

}  // namespace cellpotts
