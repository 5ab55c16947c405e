// Neighbour stencils as compile-time tables.
//
// Order n holds every offset whose squared length is one of the n smallest squared lengths
// that occur on the lattice: in 3D 1, 2, 3, 4 (6, 18, 26, 32 offsets), in 2D 1, 2, 4, 5
// (4, 8, 12, 20 offsets). Offsets are sorted by squared length, then lexicographically, so
// the table is the same on every compiler.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>

namespace cellpotts {

inline constexpr int max_stencil_order = 4;
/// Largest |component| of any offset up to order 4: the halo width of the lattice.
inline constexpr int stencil_reach = 2;

template <std::size_t Dim>
using offset = std::array<int, Dim>;

namespace detail {

template <std::size_t Dim>
constexpr int squared_length(const offset<Dim>& o) {
  int s = 0;
  for (int c : o) s += c * c;
  return s;
}

template <std::size_t Dim>
constexpr std::size_t candidate_count() {
  std::size_t n = 1;
  for (std::size_t a = 0; a < Dim; ++a) n *= 2 * stencil_reach + 1;
  return n;
}

/// All offsets in [-reach, reach]^Dim except zero, sorted by (squared length, lexicographic).
template <std::size_t Dim>
constexpr auto sorted_candidates() {
  std::array<offset<Dim>, candidate_count<Dim>() - 1> out{};
  std::size_t k = 0;
  for (std::size_t code = 0; code < candidate_count<Dim>(); ++code) {
    offset<Dim> o{};
    std::size_t rest = code;
    for (std::size_t a = Dim; a-- > 0;) {
      o[a] = static_cast<int>(rest % (2 * stencil_reach + 1)) - stencil_reach;
      rest /= 2 * stencil_reach + 1;
    }
    if (squared_length(o) != 0) out[k++] = o;
  }
  std::sort(out.begin(), out.end(), [](const offset<Dim>& a, const offset<Dim>& b) {
    const int la = squared_length(a), lb = squared_length(b);
    return la != lb ? la < lb : a < b;
  });
  return out;
}

/// The squared length that closes order `order`.
template <std::size_t Dim>
constexpr int order_radius2(int order) {
  const auto c = sorted_candidates<Dim>();
  int seen = 0, last = 0;
  for (const auto& o : c) {
    const int l = squared_length(o);
    if (l != last) {
      if (seen == order) return last;
      ++seen;
      last = l;
    }
  }
  return last;
}

template <std::size_t Dim>
constexpr std::size_t stencil_size(int order) {
  const int r2 = order_radius2<Dim>(order);
  std::size_t n = 0;
  for (const auto& o : sorted_candidates<Dim>())
    if (squared_length(o) <= r2) ++n;
  return n;
}

}  // namespace detail

/// The offsets of neighbour order `Order` in `Dim` dimensions, as a constexpr array.
template <std::size_t Dim, int Order>
  requires(Dim >= 1 && Dim <= 3 && Order >= 1 && Order <= max_stencil_order)
inline constexpr auto stencil = [] {
  std::array<offset<Dim>, detail::stencil_size<Dim>(Order)> out{};
  const auto all = detail::sorted_candidates<Dim>();
  std::copy_n(all.begin(), out.size(), out.begin());
  return out;
}();

/// Runtime access to a stencil of order 1–4 (orders outside that range give an empty span).
template <std::size_t Dim>
constexpr std::span<const offset<Dim>> stencil_of_order(int order) noexcept {
  switch (order) {
    case 1: return stencil<Dim, 1>;
    case 2: return stencil<Dim, 2>;
    case 3: return stencil<Dim, 3>;
    case 4: return stencil<Dim, 4>;
    default: return {};
  }
}

/// The largest per-axis step of the stencil of `order` (1 for orders 1–3, 2 for order 4).
template <std::size_t Dim>
[[nodiscard]] int reach_of_order(int order) {
  int reach = 0;
  for (const auto& o : stencil_of_order<Dim>(order))
    for (int v : o) reach = std::max(reach, v < 0 ? -v : v);
  return reach;
}

}  // namespace cellpotts
