// libFuzzer harness: a TOML run configuration, as `cellpotts run CONFIG` reads it (parse,
// key checks, cross-key validation, resolved config written back and read again). Any
// outcome but success or config_error is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cellpotts/model/crawling_cell/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  cellpotts::model::run_config c = cellpotts::model::default_config();
  try {
    cellpotts::model::apply_toml(c, text, "fuzz.toml");
    cellpotts::model::validate(c);
  } catch (const cellpotts::io::config_error&) {
    return 0;
  }
  // An accepted config must survive its own resolved form (what config.toml holds).
  cellpotts::model::run_config again = cellpotts::model::default_config();
  cellpotts::model::apply_toml(again, cellpotts::model::to_toml(c), "resolved.toml");
  if (cellpotts::model::to_toml(again) != cellpotts::model::to_toml(c)) __builtin_trap();
  return 0;
}
