// The uniform sampler's draws in lanes (uniform_draws::lanes, samplers.hpp): the same law —
// N attempts, each a uniform (real site, direction) pair, independent — from another stream,
// drawn sixteen at a time so that the vector units draw them.
//
// Eight xoshiro256** generators (core/random.hpp's rng, each seeded from one number of the
// sweep's generator) step together; a step gives sixteen 32-bit numbers u (lane l's output: low
// half = candidate l, high half = candidate 8 + l). A candidate's digits (x, r, k) over the radices
// (box extent along axis 0, rows of the box, directions) are read from u as uniform_digits reads
// them from 64 bits (u·L0 = x·2^32 + f1, f1·R = r·2^32 + f2, f2·K = k·2^32 + f3), and Lemire's test
// on the last fraction rejects it exactly when it would be biased (f3 < 2^32 mod n, n = L0·R·K <
// 2^32: probability < n / 2^32): a rejected candidate is no attempt, the next one is. Each digit is
// then uniform and independent, and the accepted candidates are iid uniform pairs — the uniform
// sampler's law, whatever the lanes' number or the block size. A box of 2^32 or more pairs takes
// a whole 64-bit output per candidate (eight per step) through uniform_digits' 64-bit arithmetic.
//
// The draw is one loop body compiled per instruction set (core/isa.hpp), each giving the
// portable version's candidates (tests/mc/test_samplers.cpp); the later-readers scan likewise.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/core/isa.hpp"
#include "cellpotts/core/random.hpp"
#include "cellpotts/lattice/geometry.hpp"

#if CELLPOTTS_KERNEL_DISPATCH
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

// GCC 12's AVX-512 headers pass an uninitialised "undefined" vector to the unmasked forms and
// warn about it where they are inlined (its bug 105593); nothing here reads one.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace cellpotts {

/// Eight xoshiro256** generators stepped together, state word w of lane l at s[w][l]: lane l is
/// rng(seed_l) exactly (core/random.hpp), the seeds the next eight numbers of `g`.
struct generator_lanes {
  static constexpr std::size_t count = 8;
  alignas(64) std::array<std::array<std::uint64_t, count>, 4> s{};
  template <class Generator>
  [[nodiscard]] static generator_lanes seeded_from(Generator& g) {
    generator_lanes lanes;
    for (std::size_t l = 0; l < count; ++l) {
      const auto st = rng(g()).state();
      for (std::size_t w = 0; w < 4; ++w) lanes.s[w][l] = st[w];
    }
    return lanes;
  }
};

/// What candidates are drawn over: a box's radices — its extents (L0, L1, L2; 1 beyond its
/// dimension) and the directions — with its corner's storage index and the storage strides of
/// axes 1 and 2; `threshold` = 2^32 mod n (n = L0 · L1 · L2 · directions < 2^32). The digits
/// (y, z) are the row r = y·L2 + z of the header read in two multiplies (the same numbers).
struct lane_plan {
  std::array<std::uint32_t, 3> extent{1, 1, 1};
  std::uint32_t directions = 1, threshold = 0;
  site_index first = 0;
  std::array<std::uint32_t, 2> stride{0, 0};
};

/// One block of candidates: `steps` steps of the lanes, 16 candidates each (8 when wide).
struct lane_block {
  static constexpr std::size_t per_step = 16, most = 256;
  alignas(64) std::array<site_index, most> source;
  alignas(64) std::array<site_index, most> target;
  alignas(64) std::array<std::uint8_t, most> direction;
  std::array<std::uint64_t, most / 64> ok;  ///< bit i: candidate i is an attempt (not rejected by Lemire's test)
};

namespace detail {

[[gnu::always_inline]] constexpr std::uint64_t lane_rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }

/// `steps` steps of the lanes into b's first 16·steps candidates (the portable reference and
/// every instruction set's version: one body).
[[gnu::always_inline]] inline void draw_lanes_body(generator_lanes& lanes, const lane_plan& p, std::size_t steps, lane_block& b) noexcept {
  constexpr std::size_t L = generator_lanes::count;
  alignas(64) std::array<std::uint64_t, L> s0 = lanes.s[0], s1 = lanes.s[1], s2 = lanes.s[2], s3 = lanes.s[3];
  b.ok = {};
  for (std::size_t step = 0; step < steps; ++step) {
    alignas(64) std::array<std::uint32_t, 2 * L> u;
    for (std::size_t l = 0; l < L; ++l) {  // rng::operator(), lane by lane
      const std::uint64_t out = lane_rotl(s1[l] * 5, 7) * 9;
      const std::uint64_t t = s1[l] << 17;
      s2[l] ^= s0[l];
      s3[l] ^= s1[l];
      s1[l] ^= s2[l];
      s0[l] ^= s3[l];
      s2[l] ^= t;
      s3[l] = lane_rotl(s3[l], 45);
      u[l] = static_cast<std::uint32_t>(out);
      u[L + l] = static_cast<std::uint32_t>(out >> 32);
    }
    const std::size_t at = step * 2 * L;
    for (std::size_t c = 0; c < 2 * L; ++c) {
      std::uint64_t m = std::uint64_t{u[c]} * p.extent[0];
      const auto x = static_cast<std::uint32_t>(m >> 32);
      m = (m & 0xffffffffu) * p.extent[1];
      const auto y = static_cast<std::uint32_t>(m >> 32);
      m = (m & 0xffffffffu) * p.extent[2];
      const auto z = static_cast<std::uint32_t>(m >> 32);
      m = (m & 0xffffffffu) * p.directions;
      b.direction[at + c] = static_cast<std::uint8_t>(m >> 32);
      b.ok[(at + c) / 64] |= static_cast<std::uint64_t>((m & 0xffffffffu) >= p.threshold) << ((at + c) % 64);
      b.source[at + c] = p.first + x + y * p.stride[0] + z * p.stride[1];
    }
  }
  lanes.s[0] = s0, lanes.s[1] = s1, lanes.s[2] = s2, lanes.s[3] = s3;
}

/// Bits j in [from, to) of `bits` set where source[j] or target[j] is t (one body, each version).
[[gnu::always_inline]] inline void later_readers_body(const lane_block& b, std::size_t from, std::size_t to, site_index t,
                                                      std::uint64_t* bits) noexcept {
  for (std::size_t w = from / 64; w * 64 < to; ++w) {  // a word's bits in a register
    std::uint64_t hit = 0;
    for (std::size_t j = std::max(from, w * 64), end = std::min(to, w * 64 + 64); j < end; ++j)
      hit |= static_cast<std::uint64_t>((b.source[j] == t) | (b.target[j] == t)) << (j % 64);
    bits[w] |= hit;
  }
}

#if defined(__SSE2__)
/// The portable version on x86-64, whose baseline has SSE2: the body two lanes per register.
inline void draw_lanes_portable(generator_lanes& lanes, const lane_plan& p, std::size_t steps, lane_block& b) noexcept {
  __m128i s[4][4];
  for (std::size_t w = 0; w < 4; ++w)
    for (std::size_t h = 0; h < 4; ++h) s[w][h] = _mm_load_si128(reinterpret_cast<const __m128i*>(lanes.s[w].data() + 2 * h));
  const __m128i e0 = _mm_set1_epi64x(p.extent[0]), e1 = _mm_set1_epi64x(p.extent[1]), e2 = _mm_set1_epi64x(p.extent[2]);
  const __m128i directions = _mm_set1_epi64x(p.directions), first = _mm_set1_epi64x(p.first);
  const __m128i st1 = _mm_set1_epi64x(p.stride[0]), st2 = _mm_set1_epi64x(p.stride[1]);
  b.ok = {};
  for (std::size_t step = 0; step < steps; ++step) {
    const std::size_t at = step * 16;
    std::uint64_t ok = 0;
    for (std::size_t h = 0; h < 4; ++h) {  // lanes 2h, 2h + 1
      __m128i &s0 = s[0][h], &s1 = s[1][h], &s2 = s[2][h], &s3 = s[3][h];
      const __m128i five = _mm_add_epi64(s1, _mm_slli_epi64(s1, 2));
      const __m128i r7 = _mm_or_si128(_mm_slli_epi64(five, 7), _mm_srli_epi64(five, 57));
      const __m128i out = _mm_add_epi64(r7, _mm_slli_epi64(r7, 3));
      const __m128i t = _mm_slli_epi64(s1, 17);
      s2 = _mm_xor_si128(s2, s0);
      s3 = _mm_xor_si128(s3, s1);
      s1 = _mm_xor_si128(s1, s2);
      s0 = _mm_xor_si128(s0, s3);
      s2 = _mm_xor_si128(s2, t);
      s3 = _mm_or_si128(_mm_slli_epi64(s3, 45), _mm_srli_epi64(s3, 19));
      for (std::size_t half = 0; half < 2; ++half) {  // candidates 8·half + 2h, + 1
        const __m128i u = half == 0 ? out : _mm_srli_epi64(out, 32);
        const __m128i mx = _mm_mul_epu32(u, e0), my = _mm_mul_epu32(mx, e1), mz = _mm_mul_epu32(my, e2), mk = _mm_mul_epu32(mz, directions);
        const __m128i source = _mm_add_epi64(_mm_add_epi64(first, _mm_srli_epi64(mx, 32)),
                                             _mm_add_epi64(_mm_mul_epu32(_mm_srli_epi64(my, 32), st1), _mm_mul_epu32(_mm_srli_epi64(mz, 32), st2)));
        alignas(16) std::array<std::uint64_t, 2> src, k;
        _mm_store_si128(reinterpret_cast<__m128i*>(src.data()), source);
        _mm_store_si128(reinterpret_cast<__m128i*>(k.data()), mk);
        const std::size_t c = at + 8 * half + 2 * h;
        for (std::size_t i = 0; i < 2; ++i) {
          b.source[c + i] = static_cast<site_index>(src[i]);
          b.direction[c + i] = static_cast<std::uint8_t>(k[i] >> 32);
          ok |= static_cast<std::uint64_t>((k[i] & 0xffffffffu) >= p.threshold) << (c + i - at);
        }
      }
    }
    b.ok[at / 64] |= ok << (at % 64);
  }
  for (std::size_t w = 0; w < 4; ++w)
    for (std::size_t h = 0; h < 4; ++h) _mm_store_si128(reinterpret_cast<__m128i*>(lanes.s[w].data() + 2 * h), s[w][h]);
}
/// The scan with SSE2's compares, 4 candidates at a time (bits before `from` masked off).
inline void later_readers_portable(const lane_block& b, std::size_t from, std::size_t to, site_index t, std::uint64_t* bits) noexcept {
  const __m128i tv = _mm_set1_epi32(static_cast<int>(t));
  std::size_t j = from / 4 * 4;
  for (; j + 4 <= to; j += 4) {
    const __m128i s = _mm_load_si128(reinterpret_cast<const __m128i*>(b.source.data() + j));
    const __m128i g = _mm_load_si128(reinterpret_cast<const __m128i*>(b.target.data() + j));
    auto hit = static_cast<std::uint64_t>(static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_or_si128(_mm_cmpeq_epi32(s, tv), _mm_cmpeq_epi32(g, tv))))));
    if (j < from) hit &= ~std::uint64_t{0} << (from - j);
    bits[j / 64] |= hit << (j % 64);
  }
  later_readers_body(b, std::max(j, from), to, t, bits);  // the rest one by one
}
#else
inline void draw_lanes_portable(generator_lanes& lanes, const lane_plan& p, std::size_t steps, lane_block& b) noexcept {
  draw_lanes_body(lanes, p, steps, b);
}
inline void later_readers_portable(const lane_block& b, std::size_t from, std::size_t to, site_index t, std::uint64_t* bits) noexcept {
  later_readers_body(b, from, to, t, bits);
}
#endif
#if CELLPOTTS_KERNEL_DISPATCH
/// The body in AVX2 instructions: two ymm per state word (lanes 0–3, 4–7).
CELLPOTTS_KERNEL_TARGET("avx2")
inline void draw_lanes_avx2(generator_lanes& lanes, const lane_plan& p, std::size_t steps, lane_block& b) noexcept {
  __m256i s[4][2];
  for (std::size_t w = 0; w < 4; ++w)
    for (std::size_t h = 0; h < 2; ++h) s[w][h] = _mm256_load_si256(reinterpret_cast<const __m256i*>(lanes.s[w].data() + 4 * h));
  const __m256i e0 = _mm256_set1_epi64x(p.extent[0]), e1 = _mm256_set1_epi64x(p.extent[1]), e2 = _mm256_set1_epi64x(p.extent[2]);
  const __m256i directions = _mm256_set1_epi64x(p.directions), threshold = _mm256_set1_epi64x(p.threshold), low = _mm256_set1_epi64x(0xffffffff);
  const __m256i first = _mm256_set1_epi64x(p.first), st1 = _mm256_set1_epi64x(p.stride[0]), st2 = _mm256_set1_epi64x(p.stride[1]);
  const __m256i evens = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
  b.ok = {};
  for (std::size_t step = 0; step < steps; ++step) {
    const std::size_t at = step * 16;
    std::uint64_t ok = 0;
    for (std::size_t h = 0; h < 2; ++h) {  // lanes 4h .. 4h + 3
      __m256i &s0 = s[0][h], &s1 = s[1][h], &s2 = s[2][h], &s3 = s[3][h];
      const __m256i five = _mm256_add_epi64(s1, _mm256_slli_epi64(s1, 2));
      const __m256i r7 = _mm256_or_si256(_mm256_slli_epi64(five, 7), _mm256_srli_epi64(five, 57));
      const __m256i out = _mm256_add_epi64(r7, _mm256_slli_epi64(r7, 3));
      const __m256i t = _mm256_slli_epi64(s1, 17);
      s2 = _mm256_xor_si256(s2, s0);
      s3 = _mm256_xor_si256(s3, s1);
      s1 = _mm256_xor_si256(s1, s2);
      s0 = _mm256_xor_si256(s0, s3);
      s2 = _mm256_xor_si256(s2, t);
      s3 = _mm256_or_si256(_mm256_slli_epi64(s3, 45), _mm256_srli_epi64(s3, 19));
      for (std::size_t half = 0; half < 2; ++half) {  // candidates 8·half + 4h .. + 3
        const __m256i u = half == 0 ? out : _mm256_srli_epi64(out, 32);
        const __m256i mx = _mm256_mul_epu32(u, e0), my = _mm256_mul_epu32(mx, e1), mz = _mm256_mul_epu32(my, e2), mk = _mm256_mul_epu32(mz, directions);
        const auto rejected = static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(threshold, _mm256_and_si256(mk, low)))));
        const std::size_t c = at + 8 * half + 4 * h;
        ok |= std::uint64_t{~rejected & 0xfu} << (c - at);
        const __m256i source = _mm256_add_epi64(_mm256_add_epi64(first, _mm256_srli_epi64(mx, 32)),
                                                _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(my, 32), st1), _mm256_mul_epu32(_mm256_srli_epi64(mz, 32), st2)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(b.source.data() + c), _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(source, evens)));
        alignas(32) std::array<std::uint64_t, 4> k;
        _mm256_store_si256(reinterpret_cast<__m256i*>(k.data()), _mm256_srli_epi64(mk, 32));
        for (std::size_t i = 0; i < 4; ++i) b.direction[c + i] = static_cast<std::uint8_t>(k[i]);
      }
    }
    b.ok[at / 64] |= ok << (at % 64);
  }
  for (std::size_t w = 0; w < 4; ++w)
    for (std::size_t h = 0; h < 2; ++h) _mm256_store_si256(reinterpret_cast<__m256i*>(lanes.s[w].data() + 4 * h), s[w][h]);
}
/// The scan in AVX2: 8 candidates per compare, whole aligned vectors (bits before `from` masked off).
CELLPOTTS_KERNEL_TARGET("avx2")
inline void later_readers_avx2(const lane_block& b, std::size_t from, std::size_t to, site_index t, std::uint64_t* bits) noexcept {
  const __m256i tv = _mm256_set1_epi32(static_cast<int>(t));
  std::size_t j = from / 8 * 8;
  for (; j + 8 <= to; j += 8) {
    const __m256i s = _mm256_load_si256(reinterpret_cast<const __m256i*>(b.source.data() + j));
    const __m256i g = _mm256_load_si256(reinterpret_cast<const __m256i*>(b.target.data() + j));
    const __m256i eq = _mm256_or_si256(_mm256_cmpeq_epi32(s, tv), _mm256_cmpeq_epi32(g, tv));
    auto hit = static_cast<std::uint64_t>(static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(eq))));
    if (j < from) hit &= ~std::uint64_t{0} << (from - j);
    bits[j / 64] |= hit << (j % 64);
  }
  later_readers_body(b, std::max(j, from), to, t, bits);  // the rest one by one
}
/// The body in AVX-512 instructions (GCC does not vectorize it by itself): a zmm per state word,
/// the 64-bit lanes' low and high halves as two groups of eight candidates.
CELLPOTTS_KERNEL_TARGET("avx512f,avx512bw,avx512dq,avx512vl")
inline void draw_lanes_avx512(generator_lanes& lanes, const lane_plan& p, std::size_t steps, lane_block& b) noexcept {
  __m512i s0 = _mm512_load_si512(lanes.s[0].data()), s1 = _mm512_load_si512(lanes.s[1].data());
  __m512i s2 = _mm512_load_si512(lanes.s[2].data()), s3 = _mm512_load_si512(lanes.s[3].data());
  const __m512i e0 = _mm512_set1_epi64(p.extent[0]), e1 = _mm512_set1_epi64(p.extent[1]), e2 = _mm512_set1_epi64(p.extent[2]);
  const __m512i directions = _mm512_set1_epi64(p.directions), threshold = _mm512_set1_epi64(p.threshold), low = _mm512_set1_epi64(0xffffffff);
  const __m512i first = _mm512_set1_epi64(p.first), st1 = _mm512_set1_epi64(p.stride[0]), st2 = _mm512_set1_epi64(p.stride[1]);
  b.ok = {};
  for (std::size_t step = 0; step < steps; ++step) {
    const __m512i five = _mm512_add_epi64(s1, _mm512_slli_epi64(s1, 2));
    const __m512i r7 = _mm512_rol_epi64(five, 7);
    const __m512i out = _mm512_add_epi64(r7, _mm512_slli_epi64(r7, 3));
    const __m512i t = _mm512_slli_epi64(s1, 17);
    s2 = _mm512_xor_si512(s2, s0);
    s3 = _mm512_xor_si512(s3, s1);
    s1 = _mm512_xor_si512(s1, s2);
    s0 = _mm512_xor_si512(s0, s3);
    s2 = _mm512_xor_si512(s2, t);
    s3 = _mm512_rol_epi64(s3, 45);
    const std::size_t at = step * 16;
    std::uint64_t ok = 0;
    for (int half = 0; half < 2; ++half) {
      const __m512i u = half == 0 ? out : _mm512_srli_epi64(out, 32);  // mul_epu32 reads each lane's low half
      const __m512i mx = _mm512_mul_epu32(u, e0);
      const __m512i my = _mm512_mul_epu32(mx, e1);
      const __m512i mz = _mm512_mul_epu32(my, e2);
      const __m512i mk = _mm512_mul_epu32(mz, directions);
      const __m512i x = _mm512_srli_epi64(mx, 32), y = _mm512_srli_epi64(my, 32), z = _mm512_srli_epi64(mz, 32), k = _mm512_srli_epi64(mk, 32);
      ok |= std::uint64_t{_mm512_cmpge_epu64_mask(_mm512_and_si512(mk, low), threshold)} << (8 * half);
      const __m512i source = _mm512_add_epi64(_mm512_add_epi64(first, x), _mm512_add_epi64(_mm512_mul_epu32(y, st1), _mm512_mul_epu32(z, st2)));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.source.data() + at + 8 * half), _mm512_cvtepi64_epi32(source));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(b.direction.data() + at + 8 * half), _mm512_cvtepi64_epi8(k));
    }
    b.ok[at / 64] |= ok << (at % 64);
  }
  _mm512_store_si512(lanes.s[0].data(), s0), _mm512_store_si512(lanes.s[1].data(), s1);
  _mm512_store_si512(lanes.s[2].data(), s2), _mm512_store_si512(lanes.s[3].data(), s3);
}
/// The scan with mask compares: 16 candidates per instruction, whole aligned vectors (the
/// bits before `from` masked off; `to` is a multiple of 16 in every sweep, else the rest one by one).
CELLPOTTS_KERNEL_TARGET("avx512f,avx512bw,avx512dq,avx512vl")
inline void later_readers_avx512(const lane_block& b, std::size_t from, std::size_t to, site_index t, std::uint64_t* bits) noexcept {
  const __m512i tv = _mm512_set1_epi32(static_cast<int>(t));
  std::size_t j = from / 16 * 16;
  for (; j + 16 <= to; j += 16) {
    const __m512i s = _mm512_load_si512(b.source.data() + j), g = _mm512_load_si512(b.target.data() + j);
    auto hit = static_cast<std::uint64_t>(_mm512_cmpeq_epi32_mask(s, tv) | _mm512_cmpeq_epi32_mask(g, tv));
    if (j < from) hit &= ~std::uint64_t{0} << (from - j);
    bits[j / 64] |= hit << (j % 64);
  }
  later_readers_body(b, std::max(j, from), to, t, bits);  // the rest one by one
}
#endif

/// The null test of candidates [from, m) on a lattice without periodic axes (a target is its
/// source plus the direction's offset, no halo image to map back): target[i], and bit i of
/// `live` where the two labels differ. Labels of `label_bytes` (2 or 4) bytes.
[[gnu::always_inline]] inline void null_test_body(lane_block& b, std::size_t from, std::size_t m, const std::int32_t* offsets, std::size_t directions, const void* labels,
                                                  std::size_t label_bytes, std::uint64_t* live) noexcept {
  (void)directions;  // (the vector version keeps up to 32 offsets in registers)
  for (std::size_t i = from; i < m; ++i) {
    const auto t = static_cast<site_index>(static_cast<std::int64_t>(b.source[i]) + offsets[b.direction[i]]);
    b.target[i] = t;
    const bool differ = label_bytes == 2 ? static_cast<const std::uint16_t*>(labels)[b.source[i]] != static_cast<const std::uint16_t*>(labels)[t]
                                         : static_cast<const std::uint32_t*>(labels)[b.source[i]] != static_cast<const std::uint32_t*>(labels)[t];
    live[i / 64] |= static_cast<std::uint64_t>(differ) << (i % 64);
  }
}
inline void null_test_portable(lane_block& b, std::size_t m, const std::int32_t* offsets, std::size_t directions, const void* labels, std::size_t label_bytes,
                               std::uint64_t* live) noexcept {
  null_test_body(b, 0, m, offsets, directions, labels, label_bytes, live);
}
#if CELLPOTTS_KERNEL_DISPATCH
/// AVX2's gathers cost more than the loads they replace (measured, docs/benchmarks.md): the body.
CELLPOTTS_KERNEL_TARGET("avx2")
inline void null_test_avx2(lane_block& b, std::size_t m, const std::int32_t* offsets, std::size_t directions, const void* labels, std::size_t label_bytes,
                           std::uint64_t* live) noexcept {
  null_test_body(b, 0, m, offsets, directions, labels, label_bytes, live);
}
/// The labels at sixteen sites. A 16-bit label is read as the aligned 32-bit word that holds it
/// (never beyond the array's last word: the allocators round every array to 8 bytes or more).
/// (A function, not a lambda in null_test_avx512: clang gives a lambda no target of its own.)
CELLPOTTS_KERNEL_TARGET("avx512f,avx512bw,avx512dq,avx512vl")
inline __m512i labels_at_avx512(__m512i idx, const void* labels, std::size_t label_bytes) noexcept {
  if (label_bytes == 4) return _mm512_i32gather_epi32(idx, labels, 4);
  const __m512i word = _mm512_i32gather_epi32(_mm512_srli_epi32(idx, 1), labels, 4);
  return _mm512_and_si512(_mm512_srlv_epi32(word, _mm512_slli_epi32(_mm512_and_si512(idx, _mm512_set1_epi32(1)), 4)), _mm512_set1_epi32(0xffff));
}
/// Sixteen candidates per step: the offsets and both labels gathered.
CELLPOTTS_KERNEL_TARGET("avx512f,avx512bw,avx512dq,avx512vl")
inline void null_test_avx512(lane_block& b, std::size_t m, const std::int32_t* offsets, std::size_t directions, const void* labels, std::size_t label_bytes,
                             std::uint64_t* live) noexcept {
  // Up to 32 directions' offsets in two registers (a permute per 16 candidates, no gather).
  alignas(64) std::array<std::int32_t, 32> table{};
  const bool in_registers = directions <= table.size();
  if (in_registers) std::copy(offsets, offsets + directions, table.begin());
  const __m512i lo = _mm512_load_si512(table.data()), hi = _mm512_load_si512(table.data() + 16);
  std::size_t i = 0;
  for (; i + 16 <= m; i += 16) {
    const __m512i src = _mm512_load_si512(b.source.data() + i);
    const __m512i dir = _mm512_cvtepu8_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(b.direction.data() + i)));
    const __m512i off = in_registers ? _mm512_permutex2var_epi32(lo, dir, hi) : _mm512_i32gather_epi32(dir, offsets, 4);
    const __m512i tgt = _mm512_add_epi32(src, off);
    _mm512_store_si512(b.target.data() + i, tgt);
    live[i / 64] |= std::uint64_t{_mm512_cmpneq_epi32_mask(labels_at_avx512(src, labels, label_bytes), labels_at_avx512(tgt, labels, label_bytes))} << (i % 64);
  }
  null_test_body(b, i, m, offsets, directions, labels, label_bytes, live);  // the rest one by one
}
#endif

}  // namespace detail

/// The lanes' kernels of one instruction set (one the CPU has: cpu_supports).
struct lane_kernels {
  void (*draw)(generator_lanes&, const lane_plan&, std::size_t, lane_block&) noexcept = &detail::draw_lanes_portable;
  void (*later_readers)(const lane_block&, std::size_t, std::size_t, site_index, std::uint64_t*) noexcept = &detail::later_readers_portable;
  void (*null_test)(lane_block&, std::size_t, const std::int32_t*, std::size_t, const void*, std::size_t, std::uint64_t*) noexcept = &detail::null_test_portable;
};
[[nodiscard]] inline lane_kernels lane_kernels_for(kernel_isa isa) noexcept {
#if CELLPOTTS_KERNEL_DISPATCH
  if (isa == kernel_isa::avx512) return {&detail::draw_lanes_avx512, &detail::later_readers_avx512, &detail::null_test_avx512};
  if (isa == kernel_isa::avx2) return {&detail::draw_lanes_avx2, &detail::later_readers_avx2, &detail::null_test_avx2};
#else
  (void)isa;
#endif
  return {};
}

/// A box's lane plan; `wide()`: 2^32 pairs or more (then each candidate takes a whole 64-bit
/// number, read with uniform_digits' 64-bit arithmetic, eight per step).
template <std::size_t Dim>
class lane_draw {
 public:
  lane_draw(const geometry<Dim>& geo, std::uint64_t directions, const site_box<Dim>& box) : sites_(box.site_count()) {
    static_assert(Dim >= 1 && Dim <= 3);
    if (directions < 1 || directions > 256)  // a direction is one byte of a block
      invalid_parameter("lane_draw", "directions", std::to_string(directions), "an integer in 1..256");
    pairs_ = directions;
    for (std::size_t a = 0; a < Dim; ++a) {
      radix_[a] = static_cast<std::uint64_t>(box.extent[a]);
      pairs_ *= radix_[a];
      if (a > 0) plan_.stride[a - 1] = static_cast<std::uint32_t>(geo.stride(a));
    }
    radix_[3] = directions;
    plan_.first = geo.index(box.lo);
    wide_ = pairs_ >= (std::uint64_t{1} << 32);
    if (pairs_ == 0) return;  // an empty box: no attempt to draw
    if (wide_) {
      threshold_ = detail::rejection_threshold(pairs_);
    } else {
      for (std::size_t a = 0; a < 3; ++a) plan_.extent[a] = static_cast<std::uint32_t>(radix_[a]);
      plan_.directions = static_cast<std::uint32_t>(directions);
      plan_.threshold = static_cast<std::uint32_t>(((std::uint64_t{1} << 32) - pairs_) % pairs_);
    }
  }
  [[nodiscard]] std::size_t sites() const noexcept { return sites_; }
  [[nodiscard]] bool wide() const noexcept { return wide_; }
  [[nodiscard]] std::size_t per_step() const noexcept { return wide_ ? generator_lanes::count : lane_block::per_step; }

  /// `steps` steps of candidates into b (per_step() each).
  void draw(const lane_kernels& k, generator_lanes& lanes, std::size_t steps, lane_block& b) const noexcept {
    if (!wide_) return k.draw(lanes, plan_, steps, b);
    b.ok = {};
    for (std::size_t step = 0; step < steps; ++step)
      for (std::size_t l = 0; l < generator_lanes::count; ++l) {
        rng one;  // lane l, one step
        one.set_state({lanes.s[0][l], lanes.s[1][l], lanes.s[2][l], lanes.s[3][l]});
        std::uint64_t f = one();
        const auto st = one.state();
        for (std::size_t w = 0; w < 4; ++w) lanes.s[w][l] = st[w];
        std::array<std::uint64_t, 4> d{};
        for (std::size_t a = 0; a < 4; ++a) {
          const auto m = detail::multiply_wide(f, radix_[a]);
          d[a] = m.hi;
          f = m.lo;
        }
        const std::size_t i = step * generator_lanes::count + l;
        b.ok[i / 64] |= static_cast<std::uint64_t>(f >= threshold_) << (i % 64);
        b.direction[i] = static_cast<std::uint8_t>(d[3]);
        b.source[i] = plan_.first + static_cast<site_index>(d[0] + d[1] * plan_.stride[0] + d[2] * plan_.stride[1]);
      }
  }

 private:
  std::size_t sites_;
  std::array<std::uint64_t, 4> radix_{1, 1, 1, 1};  ///< L0, L1, L2, directions
  std::uint64_t pairs_ = 1, threshold_ = 0;          ///< threshold_: 2^64 mod n, when wide
  bool wide_ = false;
  lane_plan plan_;
};

}  // namespace cellpotts

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
