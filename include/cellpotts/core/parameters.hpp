// What a piece of a model (a term, the sweep, an initialiser) declares about each of its
// parameters: name, kind, allowed range, default, unit, help, and its name in CompuCell3D's XML
// and in Artistoo where one exists — as HOOMD-blue's parameter dicts do. The model-file reader
// validates every value against these declarations and `cellpotts run --help-keys` lists them,
// so a piece's parameters are described in one place, beside the piece.
// Header-only, standard library only.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "cellpotts/core/checks.hpp"

namespace cellpotts {

enum class parameter_kind : std::uint8_t { real, integer, flag, text, reals, integers, texts };

struct parameter_info {
  std::string_view name;
  parameter_kind kind;
  double lo = 0, hi = 0;         ///< numbers (each entry of a list): the inclusive range
  std::string_view fallback;     ///< the default as a file would write it; empty: required
  std::string_view unit;         ///< e.g. "sites", "energy", "MCS"; empty: none
  std::string_view help;
  std::string_view compucell3d = {};  ///< the element or attribute in CompuCell3D's XML
  std::string_view artistoo = {};     ///< the key in Artistoo's configuration
  std::string_view choices = {};      ///< text: the allowed words, separated by '|'
};

/// True when `v` is allowed by `p` (a number kind; NaN never is).
[[nodiscard]] inline bool allows(const parameter_info& p, double v) noexcept {
  if (!(v >= p.lo && v <= p.hi)) return false;
  if (p.kind == parameter_kind::integer || p.kind == parameter_kind::integers) return std::floor(v) == v;
  return true;
}

/// True when `word` is one of p.choices (or p has none).
[[nodiscard]] inline bool allows(const parameter_info& p, std::string_view word) noexcept {
  if (p.choices.empty()) return true;
  std::string_view rest = p.choices;
  while (!rest.empty()) {
    const auto bar = rest.find('|');
    if (rest.substr(0, bar) == word) return true;
    if (bar == std::string_view::npos) break;
    rest.remove_prefix(bar + 1);
  }
  return false;
}

/// What `p` allows, as an error message says it ("a number in [0, 1e+06]", "one of a, b").
[[nodiscard]] inline std::string allowed_text(const parameter_info& p) {
  auto range = [&](const char* what) { return std::string(what) + " in [" + format_value(p.lo) + ", " + format_value(p.hi) + "]"; };
  switch (p.kind) {
    case parameter_kind::real: return range("a number");
    case parameter_kind::integer: return range("an integer");
    case parameter_kind::reals: return range("a list of numbers, each");
    case parameter_kind::integers: return range("a list of integers, each");
    case parameter_kind::flag: return "true or false";
    case parameter_kind::text:
    case parameter_kind::texts: {
      if (p.choices.empty()) return p.kind == parameter_kind::text ? "a string" : "a list of strings";
      std::string s = p.kind == parameter_kind::text ? "one of " : "a list of ";
      for (char c : p.choices) s += c == '|' ? std::string(", ") : std::string(1, c);
      return s;
    }
  }
  return {};
}

/// One line per parameter of `piece`: name, default, allowed values, unit, help, peers' names.
[[nodiscard]] inline std::string describe_parameters(std::string_view piece, std::span<const parameter_info> ps) {
  std::string out = "[" + std::string(piece) + "]\n";
  for (const auto& p : ps) {
    out += "  " + std::string(p.name) + " = " + (p.fallback.empty() ? std::string("(required)") : std::string(p.fallback)) +
           "    " + allowed_text(p) + (p.unit.empty() ? "" : ", " + std::string(p.unit)) + ": " + std::string(p.help);
    if (!p.compucell3d.empty()) out += " [CompuCell3D: " + std::string(p.compucell3d) + "]";
    if (!p.artistoo.empty()) out += " [Artistoo: " + std::string(p.artistoo) + "]";
    out += "\n";
  }
  return out;
}

}  // namespace cellpotts
