// The project's own random numbers: a seeded generator and the few distributions the
// engine needs. No std:: distribution is used anywhere, because their algorithms differ
// between standard libraries and a seed must reproduce a run bit for bit everywhere.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace cellpotts {

/// SplitMix64: expands one 64-bit seed into the state of the main generator.
constexpr std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// xoshiro256** (Blackman & Vigna): fast, 2^256 − 1 period, passes BigCrush.
/// Satisfies std::uniform_random_bit_generator; its state is plain data, so a checkpoint
/// can store and restore it exactly.
class rng {
 public:
  using result_type = std::uint64_t;
  using state_type = std::array<std::uint64_t, 4>;

  explicit constexpr rng(std::uint64_t seed = 0) noexcept { reseed(seed); }

  constexpr void reseed(std::uint64_t seed) noexcept {
    for (auto& word : s_) word = splitmix64(seed);
  }

  /// An independent stream for sub-task `stream` (a run, a replica, a bootstrap).
  [[nodiscard]] static constexpr rng stream(std::uint64_t seed, std::uint64_t stream) noexcept {
    std::uint64_t mix = seed ^ (0xd1b54a32d192ed03ULL * (stream + 1));
    return rng(splitmix64(mix));
  }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  constexpr result_type operator()() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  [[nodiscard]] constexpr const state_type& state() const noexcept { return s_; }
  constexpr void set_state(const state_type& s) noexcept { s_ = s; }

  friend constexpr bool operator==(const rng&, const rng&) = default;

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  state_type s_{};
};

/// Calls f(local) with a copy of `g` that no pointer can reach, then stores it back: the
/// copy's state stays in registers across f's stores instead of being reloaded after each.
/// A generator that is not trivially copyable is passed as it is.
template <class Generator, class F>
[[gnu::always_inline]] inline void with_local_copy(Generator& g, F&& f) {
  if constexpr (std::is_trivially_copyable_v<Generator>) {
    Generator local = g;
    f(local);
    g = local;
  } else {
    f(g);
  }
}

/// Uniform double in [0, 1) with 53 random bits.
template <class Generator>
[[nodiscard]] constexpr double uniform01(Generator& g) noexcept {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

/// Uniform double in (0, 1]: safe to take the logarithm of.
template <class Generator>
[[nodiscard]] constexpr double uniform01_open_low(Generator& g) noexcept {
  return (static_cast<double>(g() >> 11) + 1.0) * 0x1.0p-53;
}

namespace detail {
/// High and low 64-bit halves of a 64×64-bit product.
struct wide_product {
  std::uint64_t hi, lo;
};
constexpr wide_product multiply_wide(std::uint64_t a, std::uint64_t b) noexcept {
#if defined(__SIZEOF_INT128__)
  __extension__ using u128 = unsigned __int128;
  const u128 m = static_cast<u128>(a) * b;
  return {static_cast<std::uint64_t>(m >> 64), static_cast<std::uint64_t>(m)};
#else
  const std::uint64_t a_lo = a & 0xffffffffu, a_hi = a >> 32, b_lo = b & 0xffffffffu, b_hi = b >> 32;
  const std::uint64_t ll = a_lo * b_lo, lh = a_lo * b_hi, hl = a_hi * b_lo, hh = a_hi * b_hi;
  const std::uint64_t mid = (ll >> 32) + (lh & 0xffffffffu) + (hl & 0xffffffffu);
  return {hh + (lh >> 32) + (hl >> 32) + (mid >> 32), (mid << 32) | (ll & 0xffffffffu)};
#endif
}
}  // namespace detail

namespace detail {
// The rare branch's threshold of uniform_below (a 64-bit division), kept out of line. It takes
// no generator, so a generator held in registers by an inlined sweep stays there.
[[gnu::noinline]] constexpr std::uint64_t rejection_threshold(std::uint64_t n) noexcept { return (0 - n) % n; }
}  // namespace detail

/// Exactly uniform integer in [0, n), n > 0 (Lemire's multiply-and-reject method).
template <class Generator>
[[nodiscard, gnu::always_inline]] constexpr inline std::uint64_t uniform_below(Generator& g, std::uint64_t n) noexcept {
  auto m = detail::multiply_wide(g(), n);
  if (m.lo < n) [[unlikely]] {  // probability < n / 2^64
    const std::uint64_t threshold = detail::rejection_threshold(n);
    while (m.lo < threshold) m = detail::multiply_wide(g(), n);
  }
  return m.hi;
}

/// Exactly uniform and independent digits d_i in [0, radix[i]) from one draw: Lemire's
/// method over the product n = Π radix[i] (which must be < 2^64), whose result
/// m = d_0·(n/radix[0]) + … + d_{K−1} is read digit by digit from the successive low words
/// (x·r_0 = d_0·2^64 + f_1, f_1·r_1 = d_1·2^64 + f_2, …, so no division), the last low word
/// f_K = x·n mod 2^64 deciding the rare rejection exactly as in uniform_below(g, n).
template <std::size_t K, class Generator>
[[nodiscard, gnu::always_inline]] constexpr inline std::array<std::uint64_t, K> uniform_digits(
    Generator& g, const std::array<std::uint64_t, K>& radix, std::uint64_t n) noexcept {
  std::array<std::uint64_t, K> d{};
  auto read = [&](std::uint64_t f) {
    for (std::size_t i = 0; i < K; ++i) {
      const auto m = detail::multiply_wide(f, radix[i]);
      d[i] = m.hi;
      f = m.lo;
    }
    return f;
  };
  std::uint64_t f = read(g());
  if (f < n) [[unlikely]] {  // probability < n / 2^64
    const std::uint64_t threshold = detail::rejection_threshold(n);
    while (f < threshold) f = read(g());
  }
  return d;
}

/// Number of failures before the first success of Bernoulli(p) trials, p in (0, 1].
/// Inversion: floor(log U / log(1 − p)), U in (0, 1]. Saturates instead of overflowing.
template <class Generator>
[[nodiscard]] std::uint64_t geometric_failures(Generator& g, double p) noexcept {
  if (p >= 1.0) return 0;
  const double k = std::floor(std::log(uniform01_open_low(g)) / std::log1p(-p));
  constexpr double cap = 9.0e18;
  return k < cap ? static_cast<std::uint64_t>(k) : static_cast<std::uint64_t>(cap);
}

/// Standard normal deviate (Marsaglia polar method; deterministic given the generator).
template <class Generator>
[[nodiscard]] double standard_normal(Generator& g) noexcept {
  for (;;) {
    const double u = 2.0 * uniform01(g) - 1.0;
    const double v = 2.0 * uniform01(g) - 1.0;
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
  }
}

}  // namespace cellpotts
