// Checks at the API boundary: every parameter a piece takes is checked where it enters, and a
// bad one is a std::invalid_argument that names the piece, the parameter, the value and what
// is allowed ("volume_constraint: lambda = nan is not allowed: a finite number >= 0").
// Comparisons are written so that NaN fails them (`!(v >= 0)`, never `v < 0`).
//
// CELLPOTTS_ASSERT guards what is too hot to check always (a label's record read in ΔE, a
// site index in a sweep): on when CELLPOTTS_ASSERTIONS is defined (the sanitizer build and
// Debug builds define it), compiled away otherwise.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cellpotts {

/// The shortest text that reads back as v ("nan", "inf", "-0.5", "1e+09").
[[nodiscard]] inline std::string format_value(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return {buf, r.ptr};
}

/// Throws std::invalid_argument "<piece>: <name> = <value> is not allowed: <allowed>".
[[noreturn]] inline void invalid_parameter(std::string_view piece, std::string_view name, std::string_view value,
                                           std::string_view allowed) {
  throw std::invalid_argument(std::string(piece) + ": " + std::string(name) + " = " + std::string(value) +
                              " is not allowed: " + std::string(allowed));
}
[[noreturn]] inline void invalid_parameter(std::string_view piece, std::string_view name, double value,
                                           std::string_view allowed) {
  invalid_parameter(piece, name, format_value(value), allowed);
}

/// v, when finite; else invalid_parameter.
inline double require_finite(std::string_view piece, std::string_view name, double v) {
  if (!std::isfinite(v)) invalid_parameter(piece, name, v, "a finite number");
  return v;
}
/// v, when finite and >= 0.
inline double require_non_negative(std::string_view piece, std::string_view name, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) invalid_parameter(piece, name, v, "a finite number >= 0");
  return v;
}
/// v, when finite and > 0.
inline double require_positive(std::string_view piece, std::string_view name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) invalid_parameter(piece, name, v, "a finite number > 0");
  return v;
}
/// v, when lo <= v <= hi.
inline double require_in(std::string_view piece, std::string_view name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) invalid_parameter(piece, name, v, "a number in [" + format_value(lo) + ", " + format_value(hi) + "]");
  return v;
}

/// A term sized for `built` types when it was constructed, on a lattice with `lattice_types`.
inline void require_types_covered(std::string_view piece, std::size_t built, std::size_t lattice_types) {
  if (lattice_types > built)
    invalid_parameter(piece, "type_count", std::to_string(built),
                      "at least the lattice's " + std::to_string(lattice_types) +
                          " types (a term is sized for the types registered when it is built: add every type first)");
}

namespace detail {
[[noreturn]] inline void assertion_failed(const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: cellpotts assertion failed: %s\n", file, line, what);
  std::abort();
}
}  // namespace detail

}  // namespace cellpotts

#ifdef CELLPOTTS_ASSERTIONS
#define CELLPOTTS_ASSERT(cond, what) \
  ((cond) ? static_cast<void>(0) : ::cellpotts::detail::assertion_failed(what, __FILE__, __LINE__))
#else
#define CELLPOTTS_ASSERT(cond, what) static_cast<void>(0)
#endif
