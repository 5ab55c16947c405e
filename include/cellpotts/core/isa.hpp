// The instruction sets the hot kernels are compiled for besides the portable x86-64 baseline —
// AVX2 and AVX-512, where GCC or Clang can target them — and the one chosen once at run time
// from the CPU (no -march=native needed; the portable build stays the default binary). Each
// kernel compiles one loop body per version, so every version gives the portable version's
// bits (tested per kernel). CELLPOTTS_ISA=portable|avx2|avx512 in the environment forces a
// version (for A/B benchmarks); one the CPU lacks is refused. Kernels: pde/row_kernel.hpp (the
// diffusion solver's rows), mc/uniform_lanes.hpp (the uniform sampler's draws).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cellpotts {

enum class kernel_isa : std::uint8_t { portable, avx2, avx512 };

[[nodiscard]] constexpr std::string_view name_of(kernel_isa i) noexcept {
  return i == kernel_isa::avx512 ? "avx512" : i == kernel_isa::avx2 ? "avx2" : "portable";
}

// No FMA contraction in any version (AVX-512F has FMA instructions of its own): GCC through the
// optimize attribute, Clang through the pragma in the loop body.
#if defined(__GNUC__) && !defined(__clang__)
#define CELLPOTTS_KERNEL_PLAIN [[gnu::optimize("fp-contract=off")]]
#else
#define CELLPOTTS_KERNEL_PLAIN
#endif
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
#define CELLPOTTS_KERNEL_DISPATCH 1
#if defined(__clang__)
#define CELLPOTTS_KERNEL_TARGET(isa) [[gnu::target(isa)]]
#else
#define CELLPOTTS_KERNEL_TARGET(isa) [[gnu::target(isa), gnu::optimize("fp-contract=off")]]
#endif
#else
#define CELLPOTTS_KERNEL_DISPATCH 0
#define CELLPOTTS_KERNEL_TARGET(isa)
#endif

/// True when this CPU runs version `i`.
[[nodiscard]] inline bool cpu_supports(kernel_isa i) noexcept {
#if CELLPOTTS_KERNEL_DISPATCH
  if (i == kernel_isa::avx512) return __builtin_cpu_supports("avx512f");
  if (i == kernel_isa::avx2) return __builtin_cpu_supports("avx2");
#endif
  return i == kernel_isa::portable;
}

/// The version used: CELLPOTTS_ISA when set, else the widest this CPU has. std::invalid_argument
/// for another name or a version the CPU lacks.
[[nodiscard]] inline kernel_isa chosen_kernel_isa() {
  static const kernel_isa chosen = [] {
    if (const char* forced = std::getenv("CELLPOTTS_ISA")) {
      for (kernel_isa i : {kernel_isa::portable, kernel_isa::avx2, kernel_isa::avx512})
        if (name_of(i) == forced) {
          if (!cpu_supports(i)) throw std::invalid_argument("CELLPOTTS_ISA=" + std::string(forced) + ": this CPU does not have it");
          return i;
        }
      throw std::invalid_argument("CELLPOTTS_ISA=" + std::string(forced) + " is not allowed: portable, avx2 or avx512");
    }
    return cpu_supports(kernel_isa::avx512) ? kernel_isa::avx512 : cpu_supports(kernel_isa::avx2) ? kernel_isa::avx2 : kernel_isa::portable;
  }();
  return chosen;
}

}  // namespace cellpotts
