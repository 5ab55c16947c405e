// Terms that can be switched on and off at run time, held as one term of a hamiltonian: while
// all are off the set costs one predictable branch per attempt (ΔE), one per veto check and one
// per accepted copy — not one per term — so that a model assembled from a file (model::tissue)
// can carry the terms its file does not use without paying for them (bench_model_file:
// cellsort_2D with four terms off, 7.5 % slower with a branch per term and call).
//
// An off term contributes ΔE = 0, allows every copy and follows no change; switching on a term
// with incremental state (a surface count) needs that state recounted first, as after any change
// the term did not follow. The set has exactly the capabilities its members have between them
// (the concepts of concepts.hpp see it as a term that has them): each call goes to the members
// that are on and have the capability. Every member is checked and checkpointed whether on or
// not: its tables must fit the lattice either way, and a checkpoint has the same bytes whatever
// a run switched.
#pragma once

#include <cstddef>
#include <cstdint>
#include <tuple>
#include <utility>

#include "cellpotts/hamiltonian/concepts.hpp"

namespace cellpotts {

template <class T, class Writer>
concept saves_state = requires(const T& t, Writer& w) { t.save_state(w); };
template <class T, class Reader, class Lattice>
concept loads_state = requires(T& t, Reader& r, const Lattice& lat) { t.load_state(r, lat); };

template <class... Terms>
class switchable_set {
  static_assert(sizeof...(Terms) > 0 && sizeof...(Terms) <= 32, "a switchable_set holds 1 to 32 terms");

 public:
  explicit switchable_set(Terms... terms) : terms_(std::move(terms)...) {}

  template <std::size_t I>
  [[nodiscard]] bool on() const noexcept { return (on_ >> I) & 1u; }
  template <std::size_t I>
  void switch_on(bool on = true) noexcept {
    if (on) on_ |= bit<I>;
    else on_ &= ~bit<I>;
  }
  [[nodiscard]] bool any_on() const noexcept { return on_ != 0; }
  template <std::size_t I>
  [[nodiscard]] auto& term() noexcept { return std::get<I>(terms_); }
  template <std::size_t I>
  [[nodiscard]] const auto& term() const noexcept { return std::get<I>(terms_); }

  template <class Lattice>
  [[nodiscard, gnu::always_inline]] double delta(const Lattice& lat, const attempt_of<Lattice>& a) const {
    if (on_ == 0) [[likely]] return 0.0;
    return delta_of_those_on(lat, a, indices);
  }
  template <class Lattice>
    requires(ConservativeTerm<Terms, Lattice> || ...)
  [[nodiscard]] double total(const Lattice& lat) const {
    return [&]<std::size_t... I>(std::index_sequence<I...>) {
      return (0.0 + ... + total_of<I>(lat));
    }(indices);
  }
  template <class Lattice>
    requires(HardConstraint<Terms, Lattice> || ...)
  [[nodiscard, gnu::always_inline]] bool allowed(const Lattice& lat, const attempt_of<Lattice>& a) const {
    if ((on_ & mask_of<is_constraint<Lattice>>()) == 0) [[likely]] return true;
    return allowed_by_those_on(lat, a, indices);
  }
  template <class Lattice>
    requires(CopyListener<Terms, Lattice> || ...)
  [[gnu::always_inline]] void after_copy(const Lattice& lat, const attempt_of<Lattice>& a) {
    if ((on_ & mask_of<is_copy_listener<Lattice>>()) == 0) [[likely]] return;
    after_copy_of_those_on(lat, a, indices);
  }
  /// As hamiltonian::after_change, member by member: after_change, or else after_copy of the
  /// copy that would have made the same change.
  template <class Lattice>
    requires((ChangeListener<Terms, Lattice> || CopyListener<Terms, Lattice>) || ...)
  void after_change(const Lattice& lat, site_index s, typename Lattice::label_type old) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      ([&] {
        using T = std::tuple_element_t<I, std::tuple<Terms...>>;
        if (!on<I>()) return;
        if constexpr (ChangeListener<T, Lattice>) std::get<I>(terms_).after_change(lat, s, old);
        else if constexpr (CopyListener<T, Lattice>) std::get<I>(terms_).after_copy(lat, attempt_of<Lattice>{s, s, lat[s], old});
      }(), ...);
    }(indices);
  }
  /// Every member, on or off (one may be switched on before the next sweep).
  template <class Lattice>
    requires(PreparedTerm<Terms, Lattice> || ...)
  void prepare(const Lattice& lat) const {
    std::apply([&](const auto&... t) {
      ([&] { if constexpr (PreparedTerm<Terms, Lattice>) t.prepare(lat); }(), ...);
    }, terms_);
  }
  /// The members on only: after_sweep, which ends the blocks' MCS, reaches only those.
  void begin_blocks()
    requires(BlockAwareTerm<Terms> || ...)
  {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      ([&] {
        if constexpr (BlockAwareTerm<std::tuple_element_t<I, std::tuple<Terms...>>>)
          if (on<I>()) std::get<I>(terms_).begin_blocks();
      }(), ...);
    }(indices);
  }
  /// As hamiltonian::keeps_copy_state, over the members that are on.
  template <class Lattice>
  [[nodiscard]] bool keeps_copy_state() const noexcept {
    return [&]<std::size_t... I>(std::index_sequence<I...>) {
      using members = std::tuple<Terms...>;
      return (false || ... || (on<I>() && KeepsCopyState<std::tuple_element_t<I, members>, Lattice>));
    }(indices);
  }
  template <class Lattice>
    requires(ParallelCheckedTerm<Terms, Lattice> || ...)
  void check_parallel(const Lattice& lat) const {
    std::apply([&](const auto&... t) {
      ([&] { if constexpr (ParallelCheckedTerm<Terms, Lattice>) t.check_parallel(lat); }(), ...);
    }, terms_);
  }
  template <class Lattice>
    requires(SweepListener<Terms, Lattice> || ...)
  void after_sweep(const Lattice& lat) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      ([&] {
        if constexpr (SweepListener<std::tuple_element_t<I, std::tuple<Terms...>>, Lattice>)
          if (on<I>()) std::get<I>(terms_).after_sweep(lat);
      }(), ...);
    }(indices);
  }
  template <class Lattice>
    requires(CheckedTerm<Terms, Lattice> || ...)
  void check(const Lattice& lat) const {
    std::apply([&](const auto&... t) {
      ([&] { if constexpr (CheckedTerm<std::decay_t<decltype(t)>, Lattice>) t.check(lat); }(), ...);
    }, terms_);
  }
  /// The members' states one after the other, in their order (whether on or not).
  template <class Writer>
    requires(saves_state<Terms, Writer> || ...)
  void save_state(Writer& w) const {
    std::apply([&](const auto&... t) {
      ([&] { if constexpr (requires { t.save_state(w); }) t.save_state(w); }(), ...);
    }, terms_);
  }
  template <class Reader, class Lattice>
    requires(loads_state<Terms, Reader, Lattice> || ...)
  void load_state(Reader& r, const Lattice& lat) {
    std::apply([&](auto&... t) {
      ([&] { if constexpr (requires { t.load_state(r, lat); }) t.load_state(r, lat); }(), ...);
    }, terms_);
  }

 private:
  static constexpr auto indices = std::index_sequence_for<Terms...>{};
  template <std::size_t I>
  static constexpr std::uint32_t bit = std::uint32_t{1} << I;

  template <class Lattice>
  struct is_constraint {
    template <class T>
    static constexpr bool of = HardConstraint<T, Lattice>;
  };
  template <class Lattice>
  struct is_copy_listener {
    template <class T>
    static constexpr bool of = CopyListener<T, Lattice>;
  };
  /// The bits of the members that have the capability.
  template <class Capability>
  static constexpr std::uint32_t mask_of() {
    return []<std::size_t... I>(std::index_sequence<I...>) {
      return ((Capability::template of<std::tuple_element_t<I, std::tuple<Terms...>>> ? bit<I> : 0u) | ... | 0u);
    }(indices);
  }

  // The members' own code out of line: the attempt loop, where they are off, stays as small as
  // the loop without them.
  template <class Lattice, std::size_t... I>
  [[gnu::noinline]] double delta_of_those_on(const Lattice& lat, const attempt_of<Lattice>& a, std::index_sequence<I...>) const {
    return (0.0 + ... + delta_of<I>(lat, a));
  }
  template <std::size_t I, class Lattice>
  double delta_of(const Lattice& lat, const attempt_of<Lattice>& a) const {
    if constexpr (EnergyTerm<std::tuple_element_t<I, std::tuple<Terms...>>, Lattice>)
      return on<I>() ? static_cast<double>(std::get<I>(terms_).delta(lat, a)) : 0.0;
    else return 0.0;
  }
  template <std::size_t I, class Lattice>
  double total_of(const Lattice& lat) const {
    if constexpr (ConservativeTerm<std::tuple_element_t<I, std::tuple<Terms...>>, Lattice>)
      return on<I>() ? static_cast<double>(std::get<I>(terms_).total(lat)) : 0.0;
    else return 0.0;
  }
  template <class Lattice, std::size_t... I>
  [[gnu::noinline]] bool allowed_by_those_on(const Lattice& lat, const attempt_of<Lattice>& a, std::index_sequence<I...>) const {
    return (true && ... && allowed_by<I>(lat, a));
  }
  template <std::size_t I, class Lattice>
  bool allowed_by(const Lattice& lat, const attempt_of<Lattice>& a) const {
    if constexpr (HardConstraint<std::tuple_element_t<I, std::tuple<Terms...>>, Lattice>)
      return !on<I>() || std::get<I>(terms_).allowed(lat, a);
    else return true;
  }
  template <class Lattice, std::size_t... I>
  [[gnu::noinline]] void after_copy_of_those_on(const Lattice& lat, const attempt_of<Lattice>& a, std::index_sequence<I...>) {
    ([&] {
      if constexpr (CopyListener<std::tuple_element_t<I, std::tuple<Terms...>>, Lattice>)
        if (on<I>()) std::get<I>(terms_).after_copy(lat, a);
    }(), ...);
  }

  std::tuple<Terms...> terms_;
  std::uint32_t on_ = 0;
};

}  // namespace cellpotts
