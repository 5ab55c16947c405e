// libFuzzer harness: a TrackMate XML model file, as `cellpotts analyze --tracks FILE.xml`
// reads it (XML, spots, edge lists, segments), then the interval inference. Any outcome but
// success, config_error or analysis_error is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cellpotts/io/files.hpp"
#include "cellpotts/io/tracks_trackmate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    auto set = cellpotts::io::parse_trackmate_xml(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.xml");
    set.dt = cellpotts::analysis::infer_interval(set);
  } catch (const cellpotts::io::config_error&) {
  } catch (const cellpotts::analysis::analysis_error&) {
  }
  return 0;
}
