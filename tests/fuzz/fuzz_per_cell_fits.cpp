// libFuzzer harness: a per_cell_fits.csv, as `cellpotts compare` reads it. Any outcome but
// config_error or a population whose counts add up and whose distributions hold only finite
// values of usable cells is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "cellpotts/io/analysis_output.hpp"
#include "cellpotts/io/files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const auto p = cellpotts::io::read_per_cell_fits(in, "per_cell_fits.csv");
    if (p.fitted + p.flagged + p.not_converged + p.too_short != p.cells.size()) __builtin_trap();
    for (auto q : cellpotts::analysis::all_cell_parameters) {
      const auto v = p.values(q);
      if (v.size() > p.fitted + p.flagged || p.of(q).n != v.size()) __builtin_trap();
      for (double x : v)
        if (!std::isfinite(x)) __builtin_trap();
    }
  } catch (const cellpotts::io::config_error&) {
  }
  return 0;
}
