// The crawling cell's model rules (docs/model.md §5–§7), each a component of its own: what
// happens once per MCS besides the copy sweep. CompuCell3D calls these steppables.
//
// The rule concept: `r.apply(ctx)` with a `rule_context` — the lattice, the Hamiltonian (its
// terms' state: targets, λ), the random generator and the MCS count. That is all a rule may
// touch; a rule that changes sites tells the terms (hamiltonian::after_change), so terms
// with incremental state stay exact. Each rule keeps its own state (creation finished, the
// first detachment) and exposes it for checkpoints.
//
//   factin_update           the F-actin PDE step (the sources are read from the lattice)
//   lamellipodium_creation  cytoplasm sites on the substrate become lamellipodium (cc3d or paper rule)
//   detachment_check        is any lamellipodium site still touching the cytoplasm?
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/model/crawling_cell/cell.hpp"
#include "cellpotts/pde/diffusion_solver.hpp"
#include "cellpotts/pde/field.hpp"

namespace cellpotts::model {

/// What a rule may touch.
template <class Hamiltonian>
struct rule_context {
  lattice3& lat;
  Hamiltonian& energy;
  rng& generator;
  std::uint64_t mcs;  ///< MCS completed before this one
};

template <class R, class Context>
concept ModelRule = requires(R& r, Context& c) { r.apply(c); };

/// One MCS of the F-actin field (docs/model.md §5): the solver's step on the field it is given.
class factin_update {
 public:
  factin_update(diffusion_solver<3> solver, scalar_field<3>& field) : solver_(std::move(solver)), field_(&field) {}
  template <class Context>
  void apply(Context& c) {
    solver_.step(c.lat, *field_);
  }
  [[nodiscard]] const diffusion_solver<3>& solver() const noexcept { return solver_; }

 private:
  diffusion_solver<3> solver_;
  scalar_field<3>* field_;
};

/// Lamellipodium creation (docs/model.md §6). Every MCS, the cytoplasm sites touching the
/// substrate (z = 1), in site order then shuffled, each become lamellipodium with probability
/// p, re-evaluated after every conversion:
///   cc3d rule:  p = prefactor (1 − V_L,target / (φ V_target,total)); each conversion moves one
///               unit of target volume from the cytoplasm to the lamellipodium (1.5 at a
///               (re-)creation, after the vanished lamellipodium's stale target returns); stops
///               for good once p ≤ 0;
///   paper rule: p = prefactor (1 − V_L / V_L,target), current volume; targets fixed.
class lamellipodium_creation {
 public:
  lamellipodium_creation(const compartment_labels& labels, double phi, double prefactor, bool paper_rule)
      : labels_(labels), phi_(phi), prefactor_(prefactor), paper_(paper_rule) {}

  template <class Context>
  void apply(Context& c) {
    if (paper_) create_paper(c);
    else create_cc3d(c);
  }
  /// cc3d rule: p has reached 0 and creation is over.
  [[nodiscard]] bool finished() const noexcept { return finished_; }
  void set_finished(bool f) noexcept { finished_ = f; }

 private:
  /// Cytoplasm sites touching the substrate, in a canonical order then shuffled.
  std::vector<site_index>& shuffled_floor_cytoplasm(const lattice3& lat, rng& g) {
    floor_.clear();
    for (site_index s : lat.members(labels_.cytoplasm))
      if (lat.coordinate(s)[2] == 1) floor_.push_back(s);
    std::sort(floor_.begin(), floor_.end());  // independent of member-list order
    for (std::size_t i = floor_.size(); i > 1; --i) std::swap(floor_[i - 1], floor_[uniform_below(g, i)]);
    return floor_;
  }

  template <class Context>
  void convert(Context& c, site_index s) {
    c.lat.convert(s, labels_.lamellipodium);  // the terms hear of it through the lattice's listener
  }

  template <class Context>
  void create_cc3d(Context& c) {
    if (finished_) return;
    const auto& l = labels_;
    auto& vol = c.energy.template term<volume_constraint>();
    auto probability = [&] {
      const double vt_total = vol.target(l.cytoplasm) + vol.target(l.nucleus) + vol.target(l.lamellipodium);
      return prefactor_ * (1.0 - vol.target(l.lamellipodium) / (phi_ * vt_total));
    };
    double p = probability();
    if (p <= 0.0) {
      finished_ = true;
      return;
    }
    for (site_index s : shuffled_floor_cytoplasm(c.lat, c.generator)) {
      if (!(uniform01(c.generator) < p)) continue;
      if (c.lat.volume(l.lamellipodium) == 0) {
        // (Re-)creation: a vanished lamellipodium's target returns to the cytoplasm first,
        // so the total target volume is conserved; then 1.5 moves as on first creation.
        const double stale = vol.target(l.lamellipodium);
        vol.set_target(l.cytoplasm, vol.target(l.cytoplasm) + stale - 1.5);
        vol.set_target(l.lamellipodium, 1.5);
      } else {
        vol.set_target(l.cytoplasm, vol.target(l.cytoplasm) - 1.0);
        vol.set_target(l.lamellipodium, vol.target(l.lamellipodium) + 1.0);
      }
      convert(c, s);
      p = probability();
      if (p <= 0.0) {
        finished_ = true;
        return;
      }
    }
  }

  template <class Context>
  void create_paper(Context& c) {
    const auto& l = labels_;
    const double target = c.energy.template term<volume_constraint>().target(l.lamellipodium);
    auto probability = [&] {
      return prefactor_ * (1.0 - static_cast<double>(c.lat.volume(l.lamellipodium)) / target);
    };
    double p = probability();
    if (p <= 0.0) return;
    for (site_index s : shuffled_floor_cytoplasm(c.lat, c.generator)) {
      if (!(uniform01(c.generator) < p)) continue;
      convert(c, s);
      p = probability();
      if (p <= 0.0) return;
    }
  }

  compartment_labels labels_;
  double phi_, prefactor_;
  bool paper_;
  bool finished_ = false;
  std::vector<site_index> floor_;
};

/// The detachment check (docs/model.md §7): after `after` MCS, a lamellipodium with no face
/// bond to the cytoplasm is detached. Remembers the first MCS it happened.
class detachment_check {
 public:
  detachment_check(const lattice3& lat, const compartment_labels& labels, std::uint64_t after)
      : labels_(labels), after_(after), faces_(lat.geo().linear_offsets(stencil<3, 1>)) {}

  /// `c.mcs` is the MCS just completed.
  template <class Context>
  void apply(Context& c) {
    detached_now_ = c.mcs > after_ && !touches_cytoplasm(c.lat);
    if (detached_now_ && first_ == 0) first_ = c.mcs;
  }

  /// True when some lamellipodium site has a cytoplasm face neighbour, found without counting them all.
  [[nodiscard]] bool touches_cytoplasm(const lattice3& lat) const {
    for (site_index s : lat.members(labels_.lamellipodium))
      for (auto d : faces_)
        if (lat[static_cast<site_index>(static_cast<std::int64_t>(s) + d)] == labels_.cytoplasm) return true;
    return false;
  }
  /// Face bonds between cytoplasm and lamellipodium sites (0: the lamellipodium is detached).
  [[nodiscard]] std::int64_t contact_cl(const lattice3& lat) const {
    std::int64_t n = 0;
    for (site_index s : lat.members(labels_.lamellipodium))
      for (auto d : faces_) n += lat[static_cast<site_index>(static_cast<std::int64_t>(s) + d)] == labels_.cytoplasm;
    return n;
  }

  [[nodiscard]] bool detached_now() const noexcept { return detached_now_; }
  [[nodiscard]] std::uint64_t first_detachment() const noexcept { return first_; }
  void restore(bool detached_now, std::uint64_t first) noexcept {
    detached_now_ = detached_now;
    first_ = first;
  }

 private:
  compartment_labels labels_;
  std::uint64_t after_;
  std::array<std::int32_t, 6> faces_;
  bool detached_now_ = false;
  std::uint64_t first_ = 0;
};

}  // namespace cellpotts::model
