// Active motility: the "Act" model of Niculescu, Textor & de Boer (PLoS Comput Biol 2015), as
// Artistoo's ActivityConstraint defines it.
//
// Every site has an activity in [0, max_act]. A site a cell has just taken gets its type's
// max_act; after every MCS all activities drop by 1 (not below 0). A(i), the local activity at
// i, is the mean — geometric or arithmetic — of the activities of i and of its neighbours that
// belong to the same cell (Moore neighbourhood: Order 2 in 2D, 3 in 3D); A = 0 outside cells.
//   ΔE = λ_act (A(target) − A(source)) / max_act,
// with λ_act and max_act of the source's type, or of the target's when the source is medium
// (a retraction of an active cell). Copies from active into less active sites cost less, which
// makes protrusions self-reinforcing and cells migrate persistently. Not conservative.
//
// The activities are kept per site: after_copy and after_sweep update them (the hooks the
// Metropolis sweep calls), and after_change for changes made outside the copy. The per-site
// arrays (9 bytes per site) are allocated when a type first gets max_act > 0: a model without
// active types (every tissue that does not use Act) holds none.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/hamiltonian/copy_attempt.hpp"
#include "cellpotts/hamiltonian/scope.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts {

enum class activity_mean : std::uint8_t { geometric, arithmetic };

template <std::size_t Dim, int Order = (Dim == 2 ? 2 : 3)>
class activity_constraint {
 public:
  struct parameters {
    double lambda = 0.0;
    double max_act = 0.0;
  };

  template <class Lattice>
  activity_constraint(const Lattice& lat, activity_mean mean = activity_mean::geometric, scope s = scope::compartment)
      : mean_(mean), scope_(s), by_type_(lat.type_count()), sites_(lat.geo().storage_size()) {
    for (const auto& o : stencil<Dim, Order>) offsets_.push_back(lat.geo().linear_offset(o));
  }

  /// Sized for the lattice's types and sites when built: metropolis checks they still fit.
  template <class Lattice>
  void check(const Lattice& lat) const {
    require_types_covered("activity_constraint", by_type_.size(), lat.type_count());
    if (lat.geo().storage_size() != sites_)
      invalid_parameter("activity_constraint", "geometry", std::to_string(sites_) + " storage sites", "the lattice's, " + lat.geo().describe());
  }

  /// Artistoo's LAMBDA_ACT and MAX_ACT for cells of `type` (max_act: MCS an activity lasts).
  void set(type_id type, double lambda, double max_act) {
    require_non_negative("activity_constraint", "lambda", lambda);
    require_non_negative("activity_constraint", "max_act", max_act);
    by_type_.at(index_of(type)) = {lambda, max_act};
    if (max_act > 0) allocate();
  }
  /// The bytes of the per-site arrays: 0 until a type gets max_act > 0, then 9 per storage site.
  [[nodiscard]] std::size_t site_bytes() const noexcept { return act_.capacity() * sizeof(double) + listed_.capacity(); }
  /// The activity of a (real) site.
  [[nodiscard]] double activity(site_index s) const noexcept { return act_.empty() ? 0.0 : act_[s]; }

  template <class Lattice>
  [[nodiscard]] double delta(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    const auto& p = by_type_[index_of(lat.type_of(a.new_label != Lattice::medium ? a.new_label : a.old_label))];
    if (p.max_act == 0.0 || p.lambda == 0.0) return 0.0;
    return p.lambda * (local(lat, a.target) - local(lat, a.source)) / p.max_act;
  }

  template <class Lattice>
  void after_copy(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) {
    if (act_.empty()) return;  // no type has max_act > 0: every activity is 0 and stays so
    const double v = lat.cell_of(a.new_label) == environment ? 0.0 : by_type_[index_of(lat.type_of(a.new_label))].max_act;
    act_[a.target] = v;
    if (v > 0 && !listed_[a.target]) {
      if (in_blocks_) listed_[a.target] = newly_listed;  // blocks on several threads: listed at the end of the MCS
      else listed_[a.target] = 1, active_.push_back(a.target);
    }
  }
  /// This MCS is swept in blocks that run at once (mc/parallel_sweep.hpp): until after_sweep,
  /// after_copy marks the sites it activates instead of appending them to the shared list;
  /// after_sweep appends them in storage order (one pass over the sites).
  void begin_blocks() noexcept { in_blocks_ = true; }

  /// A site changed outside the copy (division, a model rule): it takes the new cell's max_act.
  template <class Lattice>
  void after_change(const Lattice& lat, site_index s, typename Lattice::label_type old) {
    after_copy(lat, copy_attempt<typename Lattice::label_type>{s, s, lat[s], old});
  }

  template <class Lattice>
  void after_sweep(const Lattice&) {
    if (in_blocks_) {
      for (site_index s = 0; s < listed_.size(); ++s)  // (empty without active types)
        if (listed_[s] == newly_listed) listed_[s] = 1, active_.push_back(s);
      in_blocks_ = false;
    }
    for (std::size_t i = 0; i < active_.size();) {
      const site_index s = active_[i];
      act_[s] = std::max(0.0, act_[s] - 1.0);
      if (act_[s] > 0.0) {
        ++i;
        continue;
      }
      listed_[s] = 0;
      active_[i] = active_.back();
      active_.pop_back();
    }
  }

  /// A(i): the mean activity of i and its same-cell neighbours (0 outside cells).
  template <class Lattice>
  [[nodiscard]] double local(const Lattice& lat, site_index i) const noexcept {
    const auto li = lat[i];
    const std::size_t key = scope_key(lat, li, scope_);
    if (key == 0 || act_.empty()) return 0.0;
    double sum = act_[i], product = act_[i];
    int n = 1;
    for (auto d : offsets_) {
      const auto j = static_cast<site_index>(static_cast<std::int64_t>(i) + d);
      const auto lj = lat[j];
      if (lj == Lattice::outside || scope_key(lat, lj, scope_) != key) continue;
      const double v = act_[lat.canonical(j)];
      sum += v, product *= v, ++n;
    }
    if (mean_ == activity_mean::arithmetic) return sum / n;
    return product == 0.0 ? 0.0 : std::pow(product, 1.0 / n);
  }

  // ----- checkpoints (io/model_state.hpp): the activities and the order of the active list ---
  template <class Writer>
  void save_state(Writer& w) const {
    std::vector<double> values;
    for (site_index s : active_) values.push_back(act_[s]);
    w.put_vector(active_);
    w.put_vector(values);
  }
  template <class Reader, class Lattice>
  void load_state(Reader& r, const Lattice& lat) {
    const auto active = r.template get_vector<site_index>();
    const auto values = r.template get_vector<double>();
    if (active.size() != values.size()) throw std::invalid_argument("activity_constraint: sites and activities differ in number");
    if (!active.empty()) allocate();
    std::vector<std::uint8_t> listed(listed_.size(), 0);
    for (std::size_t i = 0; i < active.size(); ++i) {
      const site_index s = active[i];
      if (s >= listed.size() || lat.canonical(s) != s || lat[s] == Lattice::outside || listed[s])
        throw std::invalid_argument("activity_constraint: an active site is not a real site, or repeated");
      if (!(values[i] >= 0.0) || !std::isfinite(values[i])) throw std::invalid_argument("activity_constraint: an activity is negative or not finite");
      listed[s] = 1;
    }
    std::fill(act_.begin(), act_.end(), 0.0);
    for (std::size_t i = 0; i < active.size(); ++i) act_[active[i]] = values[i];
    listed_ = std::move(listed);
    active_ = active;
  }

 private:
  void allocate() {
    if (act_.empty()) act_.assign(sites_, 0.0), listed_.assign(sites_, 0);
  }
  activity_mean mean_;
  scope scope_;
  std::vector<parameters> by_type_;
  std::vector<std::int64_t> offsets_;
  std::size_t sites_;                ///< the lattice's storage sites
  std::vector<double> act_;          ///< by real site (storage index); empty while no type has max_act > 0
  std::vector<std::uint8_t> listed_;
  std::vector<site_index> active_;   ///< the sites with activity > 0
  static constexpr std::uint8_t newly_listed = 2;  ///< listed_: activated by a block, not yet in active_
  bool in_blocks_ = false;
};

}  // namespace cellpotts
