// Static composition of Hamiltonian terms: hamiltonian<A, B, C> sums their ΔE with a fold,
// so the compiler sees every term's code at the call site (no virtual call per attempt).
#pragma once

#include <cstddef>
#include <tuple>
#include <utility>

#include "cellpotts/hamiltonian/concepts.hpp"

namespace cellpotts {

/// Holds its own copies of the terms (taken by value, as std::tuple does): change a term
/// after assembly through term<I>() or term<T>(), not through the object passed in.
template <class... Terms>
class hamiltonian {
 public:
  hamiltonian() = default;
  explicit hamiltonian(Terms... terms) : terms_(std::move(terms)...) {}

  /// Throws std::invalid_argument, naming the term and what is wrong, when a term does not
  /// fit `lat` (a J table for fewer types, a term built for another geometry, …).
  template <class Lattice>
  void check(const Lattice& lat) const {
    std::apply([&](const auto&... t) {
      ([&] { if constexpr (CheckedTerm<Terms, Lattice>) t.check(lat); }(), ...);
    }, terms_);
  }

  // Always inlined, the fold written out without std::apply: the sum is the hot path of every
  // attempt, and GCC's inliner let std::apply's call go out of line in a tissue's sweep after
  // unrelated growth of the lattice code (callgrind: +8 % instructions in cellsort_2D's attempt).
  template <class Lattice>
  [[nodiscard, gnu::always_inline]] double delta(const Lattice& lat, const attempt_of<Lattice>& a) const {
    static_assert((EnergyTerm<Terms, Lattice> && ...), "every term needs delta(lattice, attempt)");
    return [&]<std::size_t... I>(std::index_sequence<I...>) __attribute__((always_inline)) {
      return (0.0 + ... + static_cast<double>(std::get<I>(terms_).delta(lat, a)));
    }(std::index_sequence_for<Terms...>{});
  }

  /// Sum of the totals of the conservative terms (non-conservative ones have none).
  template <class Lattice>
  [[nodiscard]] double total(const Lattice& lat) const {
    return std::apply([&](const auto&... t) { return (0.0 + ... + total_of(t, lat)); }, terms_);
  }

  template <class Lattice>
  [[nodiscard]] bool allowed(const Lattice& lat, const attempt_of<Lattice>& a) const {
    return std::apply([&](const auto&... t) { return (true && ... && allowed_by(t, lat, a)); }, terms_);
  }

  template <class Lattice>
  void after_copy(const Lattice& lat, const attempt_of<Lattice>& a) {
    std::apply([&](auto&... t) {
      ([&] { if constexpr (CopyListener<Terms, Lattice>) t.after_copy(lat, a); }(), ...);
    }, terms_);
  }

  /// Site `s` was changed outside the copy (its label was `old`): terms with incremental state
  /// update it — through after_change, or, for a term that has only after_copy, through
  /// after_copy of the copy that would have made the same change ({s, s, new, old}: the
  /// source is the site itself, as a change outside the copy has no source).
  template <class Lattice>
  void after_change(const Lattice& lat, site_index s, typename Lattice::label_type old) {
    std::apply([&](auto&... t) {
      ([&] {
        if constexpr (ChangeListener<Terms, Lattice>) t.after_change(lat, s, old);
        else if constexpr (CopyListener<Terms, Lattice>) t.after_copy(lat, attempt_of<Lattice>{s, s, lat[s], old});
      }(), ...);
    }, terms_);
  }
  /// Wires `lat`'s changes made outside the copy (set_label, convert, assign) to
  /// after_change, so that no term with incremental state goes stale (a no-op when no term
  /// listens). metropolis does it for its lattice; this object must then stay where it is
  /// (not moved or destroyed) while the lattice changes.
  template <class Lattice>
  void attach(Lattice& lat) {
    if constexpr (((ChangeListener<Terms, Lattice> || CopyListener<Terms, Lattice>) || ...))
      lat.set_change_listener(this, [this, &lat](site_index s, typename Lattice::label_type old) { after_change(lat, s, old); });
  }

  template <class Lattice>
  void after_sweep(const Lattice& lat) {
    std::apply([&](auto&... t) {
      ([&] { if constexpr (SweepListener<Terms, Lattice>) t.after_sweep(lat); }(), ...);
    }, terms_);
  }

  /// The terms' tables made current, and whether they allow a parallel sweep (concepts.hpp).
  template <class Lattice>
  void prepare(const Lattice& lat) const {
    std::apply([&](const auto&... t) {
      ([&] { if constexpr (PreparedTerm<Terms, Lattice>) t.prepare(lat); }(), ...);
    }, terms_);
  }
  void begin_blocks() {
    std::apply([&](auto&... t) {
      ([&] { if constexpr (BlockAwareTerm<Terms>) t.begin_blocks(); }(), ...);
    }, terms_);
  }
  template <class Lattice>
  void check_parallel(const Lattice& lat) const {
    std::apply([&](const auto&... t) {
      ([&] { if constexpr (ParallelCheckedTerm<Terms, Lattice>) t.check_parallel(lat); }(), ...);
    }, terms_);
  }

  /// True when a term keeps state of its own that the copies or the sweeps change (a surface
  /// count, an activity per site): a distributed sweep (mc/parallel_sweep.hpp), whose processes
  /// learn of each other's copies only as labels, cannot keep such state in step (yet).
  template <class Lattice>
  [[nodiscard]] bool keeps_copy_state() const {
    return std::apply([&](const auto&... t) { return (false || ... || keeps_copy_state_of<Lattice>(t)); }, terms_);
  }

  /// True when some term can veto a copy (lets the sweep skip the check entirely).
  template <class Lattice>
  static constexpr bool has_constraints = (HardConstraint<Terms, Lattice> || ...);

  static constexpr std::size_t term_count = sizeof...(Terms);
  template <std::size_t I>
  [[nodiscard]] auto& term() noexcept { return std::get<I>(terms_); }
  template <std::size_t I>
  [[nodiscard]] const auto& term() const noexcept { return std::get<I>(terms_); }
  template <class T>
  [[nodiscard]] T& term() noexcept { return std::get<T>(terms_); }
  template <class T>
  [[nodiscard]] const T& term() const noexcept { return std::get<T>(terms_); }

 private:
  template <class T, class Lattice>
  static double total_of(const T& t, const Lattice& lat) {
    if constexpr (ConservativeTerm<T, Lattice>) return static_cast<double>(t.total(lat));
    else return 0.0;
  }
  template <class Lattice, class T>
  static bool keeps_copy_state_of(const T& t) {
    if constexpr (requires { t.template keeps_copy_state<Lattice>(); }) return t.template keeps_copy_state<Lattice>();
    else return KeepsCopyState<T, Lattice>;
  }
  template <class T, class Lattice>
  static bool allowed_by(const T& t, const Lattice& lat, const attempt_of<Lattice>& a) {
    if constexpr (HardConstraint<T, Lattice>) return t.allowed(lat, a);
    else return true;
  }

  std::tuple<Terms...> terms_;
};

}  // namespace cellpotts
