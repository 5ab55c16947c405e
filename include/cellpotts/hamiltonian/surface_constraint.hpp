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
// change of the lattice made outside the Metropolis copy (set_label, convert, assign) reaches
// after_change through the lattice's listener (hamiltonian::attach, which a sweep does); a
// lattice without one must be followed by recount().
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/hamiltonian/copy_attempt.hpp"
#include "cellpotts/hamiltonian/scope.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/neighbour_counts.hpp"
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts {

template <std::size_t Dim, int Order = 1>
class surface_constraint {
 public:

  template <class Lattice>
  explicit surface_constraint(const Lattice& lat, scope mode = scope::compartment)
      : mode_(mode), offsets_(lat.geo().linear_offsets(stencil<Dim, Order>)), count_(lat.geo()), geo_(lat.geo()) {}
  /// Built for one lattice's geometry (its stencil offsets): metropolis checks it is this one.
  template <class Lattice>
  void check(const Lattice& lat) const {
    require_same_geometry("surface_constraint", geo_, lat.geo());
  }


  /// Constrains compartment `label` (mode compartment) or cell number `cell` (mode cell).
  void set(std::size_t key, double lambda, double target) {
    require_non_negative("surface_constraint", "lambda", lambda);
    require_non_negative("surface_constraint", "target", target);
    if (key == 0) throw std::invalid_argument("surface_constraint: key 0 (medium / the environment) has no surface");
    if (key >= keys_.size()) keys_.resize(key + 1);
    slot_labels_ = 0;  // stale
    keys_[key].lambda = lambda;
    keys_[key].target = target;
    keys_[key].refresh();
  }
  void set_target(std::size_t key, double target) {
    require_non_negative("surface_constraint", "target", target);
    at(key).target = target;
    at(key).refresh();
  }
  [[nodiscard]] double target(std::size_t key) const noexcept { return key < keys_.size() ? keys_[key].target : 0.0; }
  [[nodiscard]] double lambda(std::size_t key) const noexcept { return key < keys_.size() ? keys_[key].lambda : 0.0; }
  /// The surface the term holds for `key` (valid after recount()).
  [[nodiscard]] std::int64_t surface(std::size_t key) const noexcept { return key < keys_.size() ? keys_[key].surface : 0; }
  [[nodiscard]] scope mode() const noexcept { return mode_; }

  // ----- checkpoints (io/model_state.hpp): λ and target per key; surfaces are recounted -----
  template <class Writer>
  void save_state(Writer& w) const {
    std::vector<double> p;
    for (const auto& k : keys_) p.push_back(k.lambda), p.push_back(k.target);
    w.put(static_cast<std::uint8_t>(mode_));
    w.put_vector(p);
  }
  template <class Reader, class Lattice>
  void load_state(Reader& r, const Lattice& lat) {
    if (r.template get<std::uint8_t>() != static_cast<std::uint8_t>(mode_))
      throw std::invalid_argument("surface_constraint: saved with another scope");
    const auto p = r.template get_vector<double>();
    if (p.size() < 2 || p.size() % 2 != 0 || p[0] != 0.0 || p[1] != 0.0)
      throw std::invalid_argument("surface_constraint: a malformed table of keys");
    for (std::size_t i = 0; i < p.size(); i += 2)
      if (!(p[i] >= 0.0) || !std::isfinite(p[i]) || !std::isfinite(p[i + 1]))
        throw std::invalid_argument("surface_constraint: a lambda or target is negative or not finite");
    keys_.assign(p.size() / 2, {});
    for (std::size_t i = 0; i < keys_.size(); ++i) keys_[i].lambda = p[2 * i], keys_[i].target = p[2 * i + 1];
    slot_labels_ = 0;  // stale
    recount(lat);
  }

  /// Counts every constrained surface from scratch (at the start, and after outside changes).
  template <class Lattice>
  void recount(const Lattice& lat) {
    for (auto& k : keys_) k.surface = 0;
    lat.for_each_site([&](site_index s) {
      const std::size_t k = key_of(lat, lat[s]);
      if (k == 0 || k >= keys_.size()) return;
      for (auto d : offsets_) {
        const auto n = lat[static_cast<site_index>(static_cast<std::int64_t>(s) + d)];
        if (n != Lattice::outside && key_of(lat, n) != k) ++keys_[k].surface;
      }
    });
    for (auto& k : keys_) k.refresh();
  }

  /// The label-to-key table made current (before blocks of a sweep run at once).
  template <class Lattice>
  void prepare(const Lattice& lat) const {
    refresh_slots(lat);
  }

  template <class Lattice>
  [[nodiscard]] double delta(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    // The constrained key of each side, 0 when unconstrained (medium, walls, λ = 0): keys_[0]
    // has λ = slope = 0, so both sides are summed without a branch on which is constrained
    // (a copy between a cell and medium is as likely as one between two cells).
    refresh_slots(lat);
    const std::uint32_t gain = slot_[a.new_label], lose = slot_[a.old_label];
    if ((gain | lose) == 0 || gain == lose) return 0.0;  // nothing constrained, or one cell
    const auto [dg, dl] = diffs(lat, a.target, gain, lose, a.new_label, a.old_label);
    return keys_[gain].change(dg) + keys_[lose].change(dl);
  }

  template <class Lattice>
  void after_copy(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) {
    refresh_slots(lat);
    const std::uint32_t gain = slot_[a.new_label], lose = slot_[a.old_label];
    if ((gain | lose) == 0 || gain == lose) return;
    const auto [dg, dl] = diffs(lat, a.target, gain, lose, a.new_label, a.old_label);  // the target's neighbours did not change
    if (gain) keys_[gain].add(dg);
    if (lose) keys_[lose].add(dl);
  }

  /// A change outside the copy (the neighbours are as they were): the same update as a copy.
  template <class Lattice>
  void after_change(const Lattice& lat, site_index s, typename Lattice::label_type old) {
    after_copy(lat, copy_attempt<typename Lattice::label_type>{s, s, lat[s], old});
  }

  /// Σ λ (S − S_target)² with every S counted from the lattice (not from the kept values).
  template <class Lattice>
  [[nodiscard]] double total(const Lattice& lat) const {
    surface_constraint fresh = *this;
    fresh.recount(lat);
    double e = 0.0;
    for (std::size_t k = 1; k < keys_.size(); ++k) {
      const double ds = static_cast<double>(fresh.keys_[k].surface) - keys_[k].target;
      e += keys_[k].lambda * ds * ds;
    }
    return e;
  }

 private:
  template <class Lattice>
  [[nodiscard]] std::size_t key_of(const Lattice& lat, typename Lattice::label_type l) const noexcept {
    return scope_key(lat, l, mode_);
  }
  [[nodiscard]] bool constrained(std::size_t k) const noexcept { return k != 0 && k < keys_.size() && keys_[k].lambda > 0; }

  template <class Lattice>
  [[nodiscard]] std::pair<std::int64_t, std::int64_t> diffs(const Lattice& lat, site_index target, std::size_t gain,
                                                            std::size_t lose, typename Lattice::label_type ln,
                                                            typename Lattice::label_type lo) const noexcept {
    std::int64_t dg = 0, dl = 0;
    const auto* site = lat.data() + target;
    if (mode_ == scope::compartment) {
      // Keys are labels here: compare labels, no per-neighbour lookup. (The diff of an
      // unconstrained side, which would differ for the environment, is never used.)
      const auto n = count_(site, Lattice::outside, ln, lo);
      const int outside = n.a, same_new = n.b, same_old = n.c;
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
  /// One constrained compartment or cell: its parameters, its surface, and the energy's slope
  /// 2λ(S − S_target), kept with S so that ΔE = λ d² + 2λ d (S − S_target) is d (λ d + slope).
  struct key_state {
    double lambda = 0.0, target = 0.0, slope = 0.0;
    std::int64_t surface = 0;
    void refresh() noexcept { slope = 2.0 * lambda * (static_cast<double>(surface) - target); }
    void add(std::int64_t d) noexcept {
      surface += d;
      refresh();
    }
    [[nodiscard]] double change(std::int64_t d) const noexcept {
      const double dd = static_cast<double>(d);
      return dd * (lambda * dd + slope);
    }
  };
  template <class Lattice>
  void refresh_slots(const Lattice& lat) const {
    const std::size_t n = lat.label_count();
    if (n == slot_labels_ && lat.label_version() == slot_version_) return;
    slot_.resize(n);
    for (std::size_t l = 0; l < n; ++l) {
      const std::size_t k = key_of(lat, static_cast<typename Lattice::label_type>(l));
      slot_[l] = constrained(k) ? static_cast<std::uint32_t>(k) : 0;
    }
    slot_labels_ = n;
    slot_version_ = lat.label_version();
  }
  key_state& at(std::size_t key) {
    if (key >= keys_.size()) throw std::out_of_range("surface_constraint: key has no constraint");
    return keys_[key];
  }

  scope mode_;
  std::array<std::int32_t, stencil<Dim, Order>.size()> offsets_;  // fixed size: the walk unrolls
  neighbour_counter<Dim, Order> count_;
  geometry<Dim> geo_;
  std::vector<key_state> keys_ = std::vector<key_state>(1);  ///< by key (label or cell number); [0]: none
  // Per label: its key if constrained, else 0; rebuilt when labels change (the lattice's
  // label version) or a constraint is set.
  mutable std::vector<std::uint32_t> slot_;
  mutable std::size_t slot_labels_ = 0;
  mutable std::uint64_t slot_version_ = 0;
};

}  // namespace cellpotts
