// The diffusion solver's row kernel — F + D·(Σ_faces F − 2·Dim·F) − k·F over a span of
// consecutive sites, optionally cut at `negligible` — compiled for the portable x86-64 baseline
// and, where GCC or Clang can target them, for AVX2 and AVX-512, and chosen once at run time
// from the CPU (no -march=native needed; the portable build stays the default binary).
// Every version is the same loop body, compiled without FMA contraction, so every version
// gives the portable version's bits (tests/pde/test_row_kernel.cpp checks it on each ISA the
// machine has). The version: core/isa.hpp (CELLPOTTS_ISA forces one).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "cellpotts/core/isa.hpp"

namespace cellpotts {

/// The restricted region's cut: a value of size `negligible` or less becomes 0.
[[nodiscard, gnu::always_inline]] inline double negligible_cut(double v, double negligible) noexcept { return std::fabs(v) > negligible ? v : 0.0; }

namespace detail {

/// o[x] = F + d·(Σ_faces F − Faces·F) − k·F at x = lo..hi (p, o: the row's first site in the
/// current and the next buffer), the faces summed in `faces`' order; with Cut, a value of size
/// `negligible` or less is 0 (negligible_cut). diffusion_solver::updated() is this at one site.
template <std::size_t Faces, bool Cut>
[[gnu::always_inline]] inline void diffuse_span_body(const double* p, double* o, std::int32_t lo, std::int32_t hi,
                                                     const std::array<std::int32_t, Faces>& faces, double d, double k,
                                                     double negligible) noexcept {
#if defined(__clang__)
#pragma clang fp contract(off)
#endif
  for (std::int32_t x = lo; x <= hi; ++x) {
    const double fs = p[x];
    double sum = 0.0;
#pragma GCC unroll 6
    for (std::int32_t off : faces) sum += p[x + off];
    const double v = fs + d * (sum - static_cast<double>(Faces) * fs) - k * fs;
    if constexpr (Cut) o[x] = negligible_cut(v, negligible);
    else o[x] = v;
  }
}

template <std::size_t Faces, bool Cut>
CELLPOTTS_KERNEL_PLAIN void diffuse_span_portable(const double* p, double* o, std::int32_t lo, std::int32_t hi,
                                                              const std::array<std::int32_t, Faces>& faces, double d, double k,
                                                              double negligible) noexcept {
  diffuse_span_body<Faces, Cut>(p, o, lo, hi, faces, d, k, negligible);
}
#if CELLPOTTS_KERNEL_DISPATCH
template <std::size_t Faces, bool Cut>
CELLPOTTS_KERNEL_TARGET("avx2") void diffuse_span_avx2(const double* p, double* o, std::int32_t lo, std::int32_t hi,
                                                       const std::array<std::int32_t, Faces>& faces, double d, double k,
                                                       double negligible) noexcept {
  diffuse_span_body<Faces, Cut>(p, o, lo, hi, faces, d, k, negligible);
}
template <std::size_t Faces, bool Cut>
CELLPOTTS_KERNEL_TARGET("avx512f") void diffuse_span_avx512(const double* p, double* o, std::int32_t lo, std::int32_t hi,
                                                           const std::array<std::int32_t, Faces>& faces, double d, double k,
                                                           double negligible) noexcept {
  diffuse_span_body<Faces, Cut>(p, o, lo, hi, faces, d, k, negligible);
}
#endif

}  // namespace detail

/// The row kernel of version `isa` (one the CPU has: cpu_supports).
template <std::size_t Faces, bool Cut>
using diffuse_span_fn = void (*)(const double*, double*, std::int32_t, std::int32_t, const std::array<std::int32_t, Faces>&, double,
                                 double, double) noexcept;
template <std::size_t Faces, bool Cut>
[[nodiscard]] diffuse_span_fn<Faces, Cut> diffuse_span_kernel(kernel_isa isa) noexcept {
#if CELLPOTTS_KERNEL_DISPATCH
  if (isa == kernel_isa::avx512) return &detail::diffuse_span_avx512<Faces, Cut>;
  if (isa == kernel_isa::avx2) return &detail::diffuse_span_avx2<Faces, Cut>;
#else
  (void)isa;
#endif
  return &detail::diffuse_span_portable<Faces, Cut>;
}

}  // namespace cellpotts
