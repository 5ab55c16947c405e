// libFuzzer harness: a TOML model file, as `cellpotts run MODEL.toml` reads it (parse, every
// key against its declaration, the whole-model check), then written out resolved and read
// again, which must give the same model. Any outcome but success or config_error is a finding.
// The model is not built: an accepted file may ask for a lattice larger than the fuzzer's memory.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cellpotts/io/files.hpp"
#include "cellpotts/model/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  cellpotts::model::model_file m;
  try {
    m = cellpotts::model::parse_model_toml(text, "fuzz.toml", "/fuzz");
  } catch (const cellpotts::io::config_error&) {
    return 0;
  }
  const auto resolved = cellpotts::model::to_toml(m);
  if (cellpotts::model::to_toml(cellpotts::model::parse_model_toml(resolved, "resolved.toml", "/fuzz")) != resolved) __builtin_trap();
  return 0;
}
