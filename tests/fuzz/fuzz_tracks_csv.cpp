// libFuzzer harness: a CSV of cell tracks, as `cellpotts analyze --tracks` reads it, then the
// sampling-interval inference and the gap policy. Any outcome but success, config_error or
// analysis_error is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "cellpotts/analysis/tracks.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/tracks_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  cellpotts::io::csv_track_columns cols;
  if (size > 0 && (data[0] & 1)) cols.polarization = {"px", "py"};  // both shapes from one corpus
  try {
    auto set = cellpotts::io::read_tracks_csv(in, "fuzz.csv", cols);
    set.dt = cellpotts::analysis::infer_interval(set);
    (void)cellpotts::analysis::apply_gap_policy(set, cellpotts::analysis::gap_policy::split, 1e-3);
  } catch (const cellpotts::io::config_error&) {
  } catch (const cellpotts::analysis::analysis_error&) {
  }
  return 0;
}
