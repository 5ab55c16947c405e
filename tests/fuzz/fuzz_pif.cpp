// libFuzzer harness: a CompuCell3D PIF file read into a small 3D lattice. Any outcome but
// pif_error or a lattice whose volumes add up to its site count is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "cellpotts/io/pif.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace cp = cellpotts;
  cp::lattice<3> lat(cp::geometry<3>({12, 10, 6}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::bounded}));
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    cp::io::read_pif(in, "fuzz.piff", lat, {{"Wall"}, (size & 1) != 0});
  } catch (const cp::io::pif_error&) {
  } catch (const std::length_error&) {  // more types or labels than the lattice can hold
  }
  std::int64_t total = 0;
  for (std::size_t l = 0; l < lat.label_count(); ++l) total += lat.volume(static_cast<std::uint16_t>(l));
  if (total != static_cast<std::int64_t>(lat.site_count())) __builtin_trap();
  return 0;
}
