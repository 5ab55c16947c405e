// Parsing the names of the analysis' enumerations (one helper for all of them).
#pragma once

#include <initializer_list>
#include <string>

#include "cellpotts/analysis/tracks.hpp"

namespace cellpotts::analysis::detail {

/// The value of `all` whose to_string() is `name`; analysis_error listing them otherwise.
template <class E>
E parse_name(const std::string& name, std::initializer_list<E> all, const char* what) {
  std::string allowed;
  for (E e : all) {
    if (name == to_string(e)) return e;
    allowed += (allowed.empty() ? "" : ", ") + std::string(to_string(e));
  }
  throw analysis_error("unknown " + std::string(what) + " '" + name + "' (allowed: " + allowed + ")");
}

}  // namespace cellpotts::analysis::detail
