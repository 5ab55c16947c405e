// Every extension point of the Hamiltonian, in one place.
//
// A term is any type with `delta(lattice, attempt) -> double`: the energy change of one
// copy attempt, evaluated *before* the copy. Everything else is optional and detected:
//   total(lattice) -> double       the term is conservative; tests check ΔE = E(after) − E(before)
//   allowed(lattice, attempt) -> bool   a hard constraint: false vetoes the copy outright
//   after_copy(lattice, attempt)   incremental state of the term, called after an accepted copy
//   after_sweep(lattice)           called once at the end of every MCS
//   after_change(lattice, site, old_label)   incremental state, after a change made outside
//                                  the copy (set_label, convert, assign, division): the
//                                  lattice's listener (hamiltonian::attach) calls it; a term
//                                  with after_copy alone gets after_copy({s, s, new, old}) instead
//   check(lattice)                 throws std::invalid_argument when the term does not fit the
//                                  lattice (types, geometry, labels): metropolis calls it when
//                                  it is assembled and whenever the lattice's types or labels change
//   prepare(lattice) const         makes the term's lazily built tables current (a sweep in
//                                  blocks calls it before blocks run at once, so none rebuilds one)
//   begin_blocks()                 the MCS that follows is swept in blocks that run at once: until
//                                  after_sweep, after_copy runs on several threads (for sites and
//                                  cells no two of them share); a shared list must wait for after_sweep
//   check_parallel(lattice)        throws std::invalid_argument when the term cannot be used by a
//                                  parallel sweep (the volume constraint: on an environment label)
// In a parallel sweep (mc/parallel_sweep.hpp) blocks run at once: a term's delta, allowed and
// after_copy may read the lattice within its halo reach of the target and the source, and
// per-label (or per-cell) state of the attempt's two labels only — never the volume, centre
// or members of an environment label (medium, walls), which are brought up to date between blocks.
// A term that reads a field (F-actin, a chemoattractant) holds a pointer to it; the field
// must outlive the term, and the driver decides when the field is updated (see docs/extending.md).
#pragma once

#include <concepts>

#include "cellpotts/hamiltonian/copy_attempt.hpp"

namespace cellpotts {

template <class Lattice>
using attempt_of = copy_attempt<typename Lattice::label_type>;

template <class T, class Lattice>
concept EnergyTerm = requires(const T& term, const Lattice& lat, const attempt_of<Lattice>& a) {
  { term.delta(lat, a) } -> std::convertible_to<double>;
};

template <class T, class Lattice>
concept ConservativeTerm = EnergyTerm<T, Lattice> && requires(const T& term, const Lattice& lat) {
  { term.total(lat) } -> std::convertible_to<double>;
};

template <class T, class Lattice>
concept HardConstraint = requires(const T& term, const Lattice& lat, const attempt_of<Lattice>& a) {
  { term.allowed(lat, a) } -> std::convertible_to<bool>;
};

template <class T, class Lattice>
concept CopyListener = requires(T& term, const Lattice& lat, const attempt_of<Lattice>& a) {
  term.after_copy(lat, a);
};

template <class T, class Lattice>
concept ChangeListener = requires(T& term, const Lattice& lat, site_index s, typename Lattice::label_type old) {
  term.after_change(lat, s, old);
};

template <class T, class Lattice>
concept CheckedTerm = requires(const T& term, const Lattice& lat) { term.check(lat); };
template <class T, class Lattice>
concept SweepListener = requires(T& term, const Lattice& lat) { term.after_sweep(lat); };
/// A term with state of its own that copies or sweeps change (a surface count, an activity per
/// site): what a distributed sweep cannot share (hamiltonian::keeps_copy_state).
template <class T, class Lattice>
concept KeepsCopyState = CopyListener<T, Lattice> || SweepListener<T, Lattice>;
template <class T, class Lattice>
concept PreparedTerm = requires(const T& term, const Lattice& lat) { term.prepare(lat); };
template <class T>
concept BlockAwareTerm = requires(T& term) { term.begin_blocks(); };
template <class T, class Lattice>
concept ParallelCheckedTerm = requires(const T& term, const Lattice& lat) { term.check_parallel(lat); };

}  // namespace cellpotts
