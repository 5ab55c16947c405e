// The Metropolis copy dynamics, with CompuCell3D's semantics (docs/model.md §4): one attempt
// takes a uniform source site and one of the copy stencil's offsets uniformly as the target
// (the sampler draws them together or one after the other); skips if the source is frozen,
// or the target outside, frozen, or carrying the source's label; otherwise accepts with
// probability min(1, exp(−ΔE/T)). Skipped attempts count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/core/random.hpp"
#include "cellpotts/hamiltonian/concepts.hpp"
#include "cellpotts/lattice/stencil.hpp"
#include "cellpotts/mc/acceptance.hpp"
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

/// What a copy attempt may change and how its copy is made: the serial sweep's (everything;
/// lattice::copy). A block of a parallel sweep holds back some cells and defers the
/// environment's bookkeeping (mc/parallel_sweep.hpp).
struct unguarded_copies {
  template <class Label>
  [[nodiscard, gnu::always_inline]] bool may_change(Label, Label) const noexcept { return true; }
  template <class Lattice>
  [[gnu::always_inline]] void copy(Lattice& lat, site_index source, site_index target) const { lat.copy(source, target); }
};

/// Sampler: auto_sampler (the default: pair or uniform, chosen from the lattice), or one of
/// pair_sampler, boundary_sampler, uniform_sampler (samplers.hpp).
template <class Lattice, class Hamiltonian, class Sampler = auto_sampler>
class metropolis {
 public:
  using label_type = typename Lattice::label_type;

  /// Holds references to `lat` and `h`: both must outlive this object.
  metropolis(Lattice& lat, Hamiltonian& h, double temperature, int copy_order = 1, Sampler sampler = {})
      : lat_(lat), h_(h), sampler_(sampler) {
    set_temperature(temperature);
    check_terms();
    const auto st = stencil_of_order<Lattice::dimension>(copy_order);
    if (st.empty()) throw std::invalid_argument("metropolis: copy order must be 1..4");
    for (const auto& o : st) copy_offsets_.push_back(static_cast<std::int32_t>(lat.geo().linear_offset(o)));
    copy_order_ = copy_order;
    bool boundary = Sampler::needs_boundary;
    if constexpr (adaptive) {
      sampler_.choose(lat, copy_offsets_);  // a sampler that decides from the lattice (auto_sampler)
      boundary = sampler_.uses_boundary();
    }
    if (boundary && (!lat.tracks_boundary() || lat.boundary_order() != copy_order)) lat.track_boundary(copy_order);
    if constexpr (requires { h.attach(lat); }) h.attach(lat);  // changes outside the sweep reach the terms
  }

  void set_temperature(double t) {
    require_positive("metropolis", "temperature", t);
    accept_uphill_ = uphill_acceptance(t);
    temperature_ = t;
  }
  /// The temperature set (also while quenched: what a checkpoint saves).
  [[nodiscard]] double temperature() const noexcept { return temperature_; }
  /// T = 0: every uphill copy is rejected (CompuCell3D's Anneal steps after the run), until
  /// set_temperature is called again. The draws are those of any T (uphill copies still draw u).
  /// Not saved: a model that quenches says when (model::tissue: after its steps).
  void quench() noexcept { accept_uphill_ = uphill_acceptance(0.0); }
  [[nodiscard]] bool quenched() const noexcept { return accept_uphill_.temperature() == 0.0; }

  /// One Monte Carlo step: N = Lx·Ly·Lz attempts (or as many as the sampler's clock makes:
  /// artistoo_sampler), then the terms' after_sweep hooks.
  template <class Generator>
  sweep_counts sweep(Generator& g) {
    if (lat_.type_count() != checked_types_ || lat_.label_version() != checked_labels_) check_terms();
    sweep_counts c;
    // The sweep draws from a copy that no pointer can reach: its state stays in registers
    // instead of being reloaded after every store to the lattice.
    with_local_copy(g, [&](Generator& local) { sweep_with(local, c); });
    if constexpr (requires { sampler_.attempts(lat_); }) c.attempts = sampler_.attempts(lat_);
    else c.attempts = lat_.site_count();
    h_.after_sweep(lat_);
    if constexpr (adaptive) {
      if (sampler_.review(lat_, copy_offsets_)) {  // between MCS: no attempt sees the change
        if (sampler_.uses_boundary()) lat_.track_boundary(copy_order_);
        else lat_.stop_tracking_boundary();
      }
    }
    return c;
  }

  /// One copy attempt from `source` (a real site) in a uniformly drawn direction.
  template <class Generator, class Guard = unguarded_copies>
  void attempt(site_index source, Generator& g, sweep_counts& c, const Guard& guard = {}) {
    if (lat_.frozen(lat_[source])) return;
    attempt_along(source, uniform_below(g, copy_offsets_.size()), g, c, guard);
  }

  /// One copy attempt from `source` along copy direction `direction` (stencil index).
  /// `KnownLive`: the sampler guarantees the pair is not null (skips re-checking it).
  /// True when the target took the source's label (the copy's only change to the lattice).
  /// `guard`: which labels may change and how the copy is made (unguarded_copies: all, lattice::copy).
  template <bool KnownLive = false, class Generator, class Guard = unguarded_copies>
  bool attempt_along(site_index source, std::size_t direction, Generator& g, sweep_counts& c, const Guard& guard = {}) {
    const label_type src = lat_[source];
    const site_index target = target_of(source, direction);
    const label_type tgt = lat_[target];
    // The common null first (same label: most attempts in a tissue), the label table after.
    if (!KnownLive && (tgt == src || lat_.frozen(src) || lat_.frozen(tgt))) return false;
    if (!guard.may_change(src, tgt)) return false;
    lat_.prefetch_copy(source, target);  // loads that overlap with the energy's
    const copy_attempt<label_type> a{source, target, src, tgt};
    if constexpr (Hamiltonian::template has_constraints<Lattice>) {
      if (!h_.allowed(lat_, a)) return false;
    }
    ++c.evaluated;
    const double de = h_.delta(lat_, a);
    // Written so that a NaN ΔE (a term's bug: parameters are checked where they enter) is a
    // rejection: NaN fails `de <= 0` and every comparison of the acceptance test.
    if (!(de <= 0.0) && !accept_uphill_(de, uniform01(g))) return false;
    make_copy(a, guard);
    ++c.accepted;
    return true;
  }

  /// An accepted copy made again (another process's, mc/parallel_sweep.hpp's sweep_peers):
  /// the lattice and every term's state change exactly as when it was accepted.
  template <class Guard = unguarded_copies>
  void replay_copy(site_index source, site_index target, const Guard& guard = {}) {
    make_copy(copy_attempt<label_type>{source, target, lat_[source], lat_[target]}, guard);
  }

  // ----- a sweep in blocks (mc/parallel_sweep.hpp) ---------------------------------------
  /// Before blocks are swept from several threads: the terms checked against the lattice
  /// and their lazily built tables made current, so that no block rebuilds one.
  void prepare_blocks() {
    if (lat_.type_count() != checked_types_ || lat_.label_version() != checked_labels_) check_terms();
    if constexpr (requires { h_.prepare(lat_); }) h_.prepare(lat_);
    if constexpr (requires { h_.begin_blocks(); }) h_.begin_blocks();
  }
  /// One block: as many attempts as `box` has sites, each source uniform in the box and a
  /// uniform direction (uniform_sampler::sweep_box, drawn as the sampler draws its uniform
  /// attempts: uniform_draws_of), each copy made through `guard`.
  /// Blocks of one MCS may run at once when no attempt of one reads what another writes.
  template <class Generator, class Guard>
  void sweep_block(const site_box<Lattice::dimension>& box, Generator& g, sweep_counts& c, const Guard& guard) {
    const uniform_sampler blocks{uniform_draws_of(sampler_)};
    with_local_copy(g, [&](Generator& local) { blocks.sweep_box(lat_, local, visitor<Generator, Guard>{*this, local, c, guard}, box); });
    c.attempts += box.site_count();
  }
  /// The end of an MCS swept in blocks: the terms' after_sweep hooks.
  void end_blocks() { h_.after_sweep(lat_); }
  /// The largest per-axis step of a copy (1 for orders 1–3, 2 for order 4).
  [[nodiscard]] int copy_reach() const { return reach_of_order<Lattice::dimension>(copy_order_); }
  [[nodiscard]] int copy_order() const noexcept { return copy_order_; }

  /// Checkpoints (io/model_state.hpp): the temperature and the sampler's state. Load it
  /// before the lattice: the lattice's boundary set is then kept or not as when saved.
  template <class Writer>
  void save_state(Writer& w) const {
    w.put(temperature());
    w.put(static_cast<std::int32_t>(copy_order_));
    if constexpr (stateful_sampler<Writer>) sampler_.save_state(w);
  }
  template <class Reader>
  void load_state(Reader& r) {
    const auto t = r.template get<double>();
    if (r.template get<std::int32_t>() != copy_order_) throw std::invalid_argument("metropolis: saved with another copy order");
    set_temperature(t);
    if constexpr (requires { sampler_.load_state(r); }) sampler_.load_state(r);
    if constexpr (adaptive) {
      if (sampler_.uses_boundary() && !(lat_.tracks_boundary() && lat_.boundary_order() == copy_order_)) lat_.track_boundary(copy_order_);
      else if (!sampler_.uses_boundary() && lat_.tracks_boundary()) lat_.stop_tracking_boundary();
    }
  }

  [[nodiscard]] Lattice& lattice() noexcept { return lat_; }
  [[nodiscard]] Hamiltonian& energy() noexcept { return h_; }
  [[nodiscard]] const Sampler& sampler() const noexcept { return sampler_; }

 private:
  /// The terms fit the lattice (hamiltonian::check); again whenever its types or labels
  /// changed, at the start of a sweep (a type added after a J table was built, a division).
  void check_terms() {
    if constexpr (requires { h_.check(lat_); }) h_.check(lat_);
    checked_types_ = lat_.type_count();
    checked_labels_ = lat_.label_version();
  }
  static constexpr bool adaptive = requires(Sampler& s, const Lattice& l, const std::vector<std::int32_t>& o) {
    s.choose(l, o);
    s.review(l, o);
  };
  template <class Guard>
  [[gnu::always_inline]] void make_copy(const copy_attempt<label_type>& a, const Guard& guard) {
    guard.copy(lat_, a.source, a.target);
    h_.after_copy(lat_, a);
  }
  /// The sampler's view of a sweep (samplers.hpp), its copies made through `guard`.
  template <class Generator, class Guard>
  struct visitor {
    metropolis& m;
    Generator& g;
    sweep_counts& c;
    const Guard& guard;
    // Always inlined, as the local visitor they replace was: a call per attempt shows (callgrind).
    [[nodiscard]] std::size_t directions() const noexcept { return m.copy_offsets_.size(); }
    /// The linear offset of each direction (a target is source + offset away from periodic seams).
    [[nodiscard]] const std::int32_t* copy_offsets() const noexcept { return m.copy_offsets_.data(); }
    void site(site_index source) { m.attempt(source, g, c, guard); }
    bool pair(site_index source, std::size_t direction) { return m.attempt_along(source, direction, g, c, guard); }
    [[nodiscard, gnu::always_inline]] site_index target(site_index source, std::size_t direction) const noexcept { return m.target_of(source, direction); }
    /// A hint: the labels pair(source, direction) will read (s + d: a halo index near a seam).
    [[gnu::always_inline]] void prefetch(site_index source, std::size_t direction) const noexcept {
      const auto* labels = m.lat_.data();
      __builtin_prefetch(labels + source);
      __builtin_prefetch(labels + static_cast<std::int64_t>(source) + m.copy_offsets_[direction]);
    }
    void live_pair(site_index source, std::size_t direction) { m.template attempt_along<true>(source, direction, g, c, guard); }
  };
  template <class Generator>
  void sweep_with(Generator& g, sweep_counts& c) {
    static constexpr unguarded_copies everything{};
    sampler_.sweep(lat_, g, visitor<Generator, unguarded_copies>{*this, g, c, everything});
  }
  /// The target of a copy from `source` along copy direction `direction`.
  [[nodiscard, gnu::always_inline]] site_index target_of(site_index source, std::size_t direction) const noexcept {
    return lat_.neighbour(source, copy_offsets_[direction]);
  }
  template <class Writer>
  static constexpr bool stateful_sampler = requires(const Sampler& s, Writer& w) { s.save_state(w); };
  Lattice& lat_;
  Hamiltonian& h_;
  Sampler sampler_;
  double temperature_ = 1.0;
  int copy_order_ = 1;
  uphill_acceptance accept_uphill_;
  std::vector<std::int32_t> copy_offsets_;
  std::size_t checked_types_ = 0;
  std::uint64_t checked_labels_ = 0;
};

}  // namespace cellpotts
