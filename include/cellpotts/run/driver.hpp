// The driver: advances any stepper MCS by MCS and calls observers on triggers — what
// Boost.Odeint's integrate_const(stepper, ..., observer) and HOOMD-blue's triggered writers
// are for a CPM. A stepper is anything with step() (one MCS: a Metropolis sweep, or a sweep
// followed by a PDE solve and model rules) and mcs() (the MCS count after it).
//
//   run::run_until(sim, 100000,
//       run::on(run::every{10},  [&](const auto& s, std::uint64_t t) { rows.push_back(s.record()); }),
//       run::on(run::at{{5000}}, [&](const auto& s, std::uint64_t t) { snapshot(s); }),
//       run::stop_when([&](const auto& s, std::uint64_t) { return s.detached_now(); }));
//
// After each step, the observers are called in the order given, each when its trigger fires.
// An observer may return run::verdict::stop: the run ends at once (the later observers of that
// MCS are not called) and run_until reports which observer stopped it. With no observer the
// loop is just the steps (benchmarks/bench_sweep.cpp measures it against a hand loop).
#pragma once

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace cellpotts::run {

/// What the driver advances: step() is one MCS, mcs() the count after it.
template <class S>
concept Stepper = requires(S& s) {
  s.step();
  { s.mcs() } -> std::convertible_to<std::uint64_t>;
};

// ----- triggers: when an observer fires, given the MCS count t after a step ---------------------
struct every {
  std::uint64_t period = 1;  ///< fires at multiples of period; 0 never fires
  [[nodiscard]] constexpr bool operator()(std::uint64_t t) const noexcept { return period != 0 && t % period == 0; }
};
struct at {
  std::vector<std::uint64_t> times;  ///< fires at these MCS
  [[nodiscard]] bool operator()(std::uint64_t t) const { return std::find(times.begin(), times.end(), t) != times.end(); }
};
struct after {
  std::uint64_t from = 0;  ///< fires at every MCS > from
  [[nodiscard]] constexpr bool operator()(std::uint64_t t) const noexcept { return t > from; }
};
struct always {
  [[nodiscard]] constexpr bool operator()(std::uint64_t) const noexcept { return true; }
};

enum class verdict : std::uint8_t { proceed, stop };

template <class Trigger, class Action>
struct observer {
  Trigger when;
  Action action;
};
/// An observer: `action(stepper, t)` when `when(t)`; it may return void or a verdict.
template <class Trigger, class Action>
[[nodiscard]] constexpr observer<std::decay_t<Trigger>, std::decay_t<Action>> on(Trigger&& when, Action&& action) {
  return {std::forward<Trigger>(when), std::forward<Action>(action)};
}
/// A stop condition checked after every MCS.
template <class Predicate>
[[nodiscard]] constexpr auto stop_when(Predicate&& p) {
  return on(always{}, [p = std::forward<Predicate>(p)](const auto& s, std::uint64_t t) {
    return p(s, t) ? verdict::stop : verdict::proceed;
  });
}

/// Stops the run after the MCS in which `flag` (a signal handler's) became set, first calling
/// `before_stop()` — a driver's checkpoint on SIGINT/SIGTERM.
template <class Flag, class Action>
[[nodiscard]] constexpr auto stop_on_flag(const Flag& flag, Action&& before_stop) {
  return on(always{}, [&flag, act = std::forward<Action>(before_stop)](const auto&, std::uint64_t) mutable {
    if (!flag) return verdict::proceed;
    act();
    return verdict::stop;
  });
}

struct outcome {
  std::uint64_t mcs = 0;                                        ///< the stepper's count at the end
  std::size_t stopped_by = std::numeric_limits<std::size_t>::max();  ///< index of the observer that stopped the run
  [[nodiscard]] bool stopped() const noexcept { return stopped_by != std::numeric_limits<std::size_t>::max(); }
};

namespace detail {
template <class S, class Observer>
bool notify(Observer& o, S& s, std::uint64_t t) {
  if (!o.when(t)) return false;
  if constexpr (std::is_same_v<decltype(o.action(s, t)), verdict>) return o.action(s, t) == verdict::stop;
  else {
    o.action(s, t);
    return false;
  }
}
}  // namespace detail

/// Steps until s.mcs() reaches `until` or an observer stops the run.
template <Stepper S, class... Observers>
outcome run_until(S& s, std::uint64_t until, Observers&&... observers) {
  outcome out;
  while (s.mcs() < until) {
    s.step();
    const std::uint64_t t = s.mcs();
    if constexpr (sizeof...(Observers) > 0) {
      std::size_t index = 0, stopper = out.stopped_by;
      // Left to right; the fold stops at the first observer that asks to stop.
      const bool stop = ((detail::notify(observers, s, t) ? (stopper = index, true) : (++index, false)) || ...);
      if (stop) {
        out.stopped_by = stopper;
        break;
      }
    }
  }
  out.mcs = s.mcs();
  return out;
}

/// A Metropolis sweep as a Stepper: step() is one sweep with `g`; mcs() counts them.
template <class Sweep, class Generator>
class sweeper {
 public:
  sweeper(Sweep& sweep, Generator& g, std::uint64_t start = 0) : sweep_(sweep), g_(g), mcs_(start) {}
  void step() {
    counts_ += sweep_.sweep(g_);
    ++mcs_;
  }
  [[nodiscard]] std::uint64_t mcs() const noexcept { return mcs_; }
  [[nodiscard]] const auto& counts() const noexcept { return counts_; }
  [[nodiscard]] Sweep& sweep() noexcept { return sweep_; }

 private:
  Sweep& sweep_;
  Generator& g_;
  std::uint64_t mcs_;
  decltype(std::declval<Sweep&>().sweep(std::declval<Generator&>())) counts_{};
};

}  // namespace cellpotts::run
