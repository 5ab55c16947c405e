// A term that can be switched off at run time: while off it contributes ΔE = 0, allows every
// copy and follows no change, at the cost of one predictable branch — so that a model assembled
// from a file (model::tissue) can carry the terms its file does not use without paying for them.
// It has exactly the capabilities of the term it wraps (the concepts of concepts.hpp see through
// it). Switching on a term with incremental state (a surface count) needs that state recounted
// first, as after any change the term did not follow.
#pragma once

#include <utility>

#include "cellpotts/hamiltonian/concepts.hpp"

namespace cellpotts {

template <class Term>
class switchable {
 public:
  explicit switchable(Term t, bool on = false) : term_(std::move(t)), on_(on) {}

  [[nodiscard]] bool on() const noexcept { return on_; }
  void switch_on(bool on = true) noexcept { on_ = on; }
  [[nodiscard]] Term& term() noexcept { return term_; }
  [[nodiscard]] const Term& term() const noexcept { return term_; }

  template <class Lattice>
    requires EnergyTerm<Term, Lattice>
  [[nodiscard, gnu::always_inline]] double delta(const Lattice& lat, const attempt_of<Lattice>& a) const {
    if (!on_) [[likely]] return 0.0;
    return delta_when_on(lat, a);
  }
  template <class Lattice>
    requires ConservativeTerm<Term, Lattice>
  [[nodiscard]] double total(const Lattice& lat) const {
    return on_ ? static_cast<double>(term_.total(lat)) : 0.0;
  }
  template <class Lattice>
    requires HardConstraint<Term, Lattice>
  [[nodiscard, gnu::always_inline]] bool allowed(const Lattice& lat, const attempt_of<Lattice>& a) const {
    if (!on_) [[likely]] return true;
    return allowed_when_on(lat, a);
  }
  template <class Lattice>
    requires CopyListener<Term, Lattice>
  [[gnu::always_inline]] void after_copy(const Lattice& lat, const attempt_of<Lattice>& a) {
    if (on_) [[unlikely]] after_copy_when_on(lat, a);
  }
  template <class Lattice>
    requires ChangeListener<Term, Lattice>
  void after_change(const Lattice& lat, site_index s, typename Lattice::label_type old) {
    if (on_) term_.after_change(lat, s, old);
  }
  template <class Lattice>
    requires SweepListener<Term, Lattice>
  void after_sweep(const Lattice& lat) {
    if (on_) term_.after_sweep(lat);
  }
  // Checked and checkpointed whether on or not: its tables must fit the lattice either way, and
  // a checkpoint has the same sections whatever a run switched.
  template <class Lattice>
    requires CheckedTerm<Term, Lattice>
  void check(const Lattice& lat) const {
    term_.check(lat);
  }
  template <class Writer>
    requires requires(const Term& t, Writer& w) { t.save_state(w); }
  void save_state(Writer& w) const {
    term_.save_state(w);
  }
  template <class Reader, class Lattice>
    requires requires(Term& t, Reader& r, const Lattice& lat) { t.load_state(r, lat); }
  void load_state(Reader& r, const Lattice& lat) {
    term_.load_state(r, lat);
  }

 private:
  // The term's own code out of line: the sweep's loop, where it is off, stays as small as the
  // loop without it (inlined, an unused surface or chemotaxis term bloated the attempt loop and
  // cost cellsort_2D 8 %).
  template <class Lattice>
  [[gnu::noinline]] double delta_when_on(const Lattice& lat, const attempt_of<Lattice>& a) const {
    return static_cast<double>(term_.delta(lat, a));
  }
  template <class Lattice>
  [[gnu::noinline]] bool allowed_when_on(const Lattice& lat, const attempt_of<Lattice>& a) const {
    return term_.allowed(lat, a);
  }
  template <class Lattice>
  [[gnu::noinline]] void after_copy_when_on(const Lattice& lat, const attempt_of<Lattice>& a) {
    term_.after_copy(lat, a);
  }

  Term term_;
  bool on_;
};

}  // namespace cellpotts
