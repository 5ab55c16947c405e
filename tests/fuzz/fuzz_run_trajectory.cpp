// libFuzzer harness: a run's trajectory.csv, as `cellpotts analyze RUN_DIR` reads it. Any
// outcome but config_error or a track whose times are finite and increasing is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "cellpotts/io/files.hpp"
#include "cellpotts/model/crawling_cell/tracks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const auto c = cellpotts::model::read_run_trajectory(in, "trajectory.csv", "fuzz", {0.0, 1.0});
    for (std::size_t i = 0; i < c.cell.t.size(); ++i) {
      if (!std::isfinite(c.cell.t[i]) || (i > 0 && !(c.cell.t[i] > c.cell.t[i - 1]))) __builtin_trap();
      if (!std::isfinite(c.cell.r[i][0]) || !std::isfinite(c.cell.r[i][1])) __builtin_trap();
    }
  } catch (const cellpotts::io::config_error&) {
  }
  return 0;
}
