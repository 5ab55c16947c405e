// How many of a site's stencil neighbours carry each of three given labels: the inner loop of
// the surface constraint (ΔS needs the neighbours in the gaining and in the losing compartment,
// and those beyond a bounded edge).
//
// A stencil inside the 3^Dim box around the site (orders 1–2 in 2D, 1–3 in 3D) has every row
// of neighbours (same y[, z]) within x−1..x+1. With 16-bit labels each row is one 64-bit load
// of x−1..x+2 (x+2 is still inside the halo of the row), two rows make one SSE2 register, and
// three compares with a per-row lane mask count all neighbours of the row at once. `reference`
// is the plain per-neighbour loop (the oracle, and the path for wider labels, order 4, or a
// target without SSE2); both give the same counts (tests/lattice/test_neighbour_counts.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "cellpotts/lattice/geometry.hpp"
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts {

struct label_counts {
  int a = 0, b = 0, c = 0;
  friend bool operator==(const label_counts&, const label_counts&) = default;
};

template <std::size_t Dim, int Order>
class neighbour_counter {
 public:
  static constexpr auto offsets = stencil<Dim, Order>;

  /// True when the stencil lies in the 3^Dim box: the packed path applies (16-bit labels).
  static constexpr bool boxed = [] {
    for (const auto& o : offsets)
      for (int v : o)
        if (v < -1 || v > 1) return false;
    return true;
  }();

  explicit neighbour_counter(const geometry<Dim>& geo) : linear_(geo.linear_offsets(offsets)) {
    if constexpr (!boxed) return;
    // One row per distinct (y[, z]) offset, in stencil order of first appearance; lane k of
    // a row stands for x = −1 + k.
    std::array<std::uint8_t, max_rows + 1> row_lanes{};  // + 1: the mask loop reads rows in pairs
    for (const auto& o : offsets) {
      offset<Dim> r = o;
      r[0] = -1;
      const auto base = static_cast<std::int32_t>(geo.linear_offset(r));
      std::size_t i = 0;
      while (i < rows_ && row_base_[i] != base) ++i;
      if (i == rows_) row_base_[rows_++] = base;
      row_lanes[i] |= static_cast<std::uint8_t>(1u << (o[0] + 1));
    }
#if defined(__SSE2__)
    for (std::size_t p = 0; p < (max_rows + 1) / 2; ++p) {
      alignas(16) std::array<std::uint16_t, 8> lanes{};
      for (int k = 0; k < 4; ++k) {
        if (2 * p < rows_ && (row_lanes[2 * p] >> k & 1u)) lanes[k] = 0xFFFF;
        if (2 * p + 1 < rows_ && (row_lanes[2 * p + 1] >> k & 1u)) lanes[4 + k] = 0xFFFF;
      }
      lane_masks_[p] = _mm_load_si128(reinterpret_cast<const __m128i*>(lanes.data()));
    }
#endif
  }

  /// Counts of neighbours equal to a, b and c (plain loop over the stencil).
  template <class Label>
  [[nodiscard]] label_counts reference(const Label* site, Label a, Label b, Label c) const noexcept {
    label_counts n;
#pragma GCC unroll 32
    for (std::int32_t d : linear_) {
      const Label m = site[d];
      n.a += m == a;
      n.b += m == b;
      n.c += m == c;
    }
    return n;
  }

  template <class Label>
  [[nodiscard]] label_counts operator()(const Label* site, Label a, Label b, Label c) const noexcept {
#if defined(__SSE2__)
    if constexpr (std::is_same_v<Label, std::uint16_t> && boxed) return packed(site, a, b, c);
#endif
    return reference(site, a, b, c);
  }

 private:
  static constexpr std::size_t max_rows = Dim == 2 ? 3 : 9;  // rows of the 3^Dim box

#if defined(__SSE2__)
  label_counts packed(const std::uint16_t* site, std::uint16_t a, std::uint16_t b, std::uint16_t c) const noexcept {
    const __m128i va = _mm_set1_epi16(static_cast<short>(a)), vb = _mm_set1_epi16(static_cast<short>(b)),
                  vc = _mm_set1_epi16(static_cast<short>(c));
    __m128i na = _mm_setzero_si128(), nb = na, nc = na;
    for (std::size_t i = 0; i < rows_; i += 2) {
      const __m128i lo = load_row(site, i), hi = i + 1 < rows_ ? load_row(site, i + 1) : _mm_setzero_si128();
      const __m128i v = _mm_unpacklo_epi64(lo, hi);
      const __m128i mask = lane_masks_[i / 2];
      na = _mm_sub_epi16(na, _mm_and_si128(_mm_cmpeq_epi16(v, va), mask));
      nb = _mm_sub_epi16(nb, _mm_and_si128(_mm_cmpeq_epi16(v, vb), mask));
      nc = _mm_sub_epi16(nc, _mm_and_si128(_mm_cmpeq_epi16(v, vc), mask));
    }
    return {sum(na), sum(nb), sum(nc)};
  }
  __m128i load_row(const std::uint16_t* site, std::size_t i) const noexcept {
    std::int64_t bits;
    std::memcpy(&bits, site + row_base_[i], sizeof bits);  // x−1..x+2 of the row
    return _mm_cvtsi64_si128(bits);
  }
  static int sum(__m128i v) noexcept {
    const __m128i s = _mm_madd_epi16(v, _mm_set1_epi16(1));  // 4 × 32-bit pair sums
    const __m128i t = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0x4E));
    return _mm_cvtsi128_si32(_mm_add_epi32(t, _mm_shuffle_epi32(t, 0xB1)));
  }
  /// Lane masks of row pairs (2p, 2p+1): 0xFFFF in the lanes that are stencil neighbours.
  __m128i lane_masks_[(max_rows + 1) / 2]{};  // a C array: std::array<__m128i> drops the alignment attribute
#endif

  std::array<std::int32_t, offsets.size()> linear_;
  std::array<std::int32_t, max_rows> row_base_{};
  std::size_t rows_ = 0;
};

}  // namespace cellpotts
