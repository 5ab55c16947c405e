// Parsing numbers given on the command line; one place, one wording of the errors.
#pragma once
#include <vector>
#include <cstdio>

#include <cmath>
#include <cstdint>
#include <string>

#include "cellpotts/io/files.hpp"

namespace cellpotts::cli {

/// A non-negative integer; config_error "FLAG: 'TEXT' is not a non-negative integer".
/// `cellpotts COMMAND --help` (or -h): print the command's usage to stdout and succeed.
inline bool printed_help(const std::vector<std::string>& args, const char* usage) {
  if (args.empty() || (args[0] != "--help" && args[0] != "-h")) return false;
  std::fputs(usage, stdout);
  return true;
}

inline std::uint64_t parse_count(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  unsigned long long v = 0;
  try {
    v = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || text[0] == '-')
    throw io::config_error(flag + ": '" + text + "' is not a non-negative integer");
  return v;
}

/// A non-negative integer no larger than `max`; config_error naming the flag and the range.
inline std::uint64_t parse_count_at_most(const std::string& flag, const std::string& text, std::uint64_t max) {
  const auto v = parse_count(flag, text);
  if (v > max) throw io::config_error(flag + ": " + text + " is out of range (allowed: an integer in [0, " + std::to_string(max) + "])");
  return v;
}

/// A finite number; config_error "FLAG: 'TEXT' is not a number".
inline double parse_number(const std::string& flag, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw io::config_error(flag + ": '" + text + "' is not a number");
}

}  // namespace cellpotts::cli
