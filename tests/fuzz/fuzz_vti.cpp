// libFuzzer harness: a .vti label image read into a small 2D lattice. Any outcome but
// vti_error or a lattice whose volumes add up to its site count is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "cellpotts/io/vti.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace cp = cellpotts;
  cp::lattice<2> lat(cp::geometry<2>({6, 5}, {cp::boundary::periodic, cp::boundary::periodic}));
  try {
    cp::io::read_vti_labels(std::string(reinterpret_cast<const char*>(data), size), "fuzz.vti", lat);
  } catch (const cp::io::vti_error&) {
  } catch (const std::length_error&) {  // more labels or types than the lattice can hold
  }
  std::int64_t total = 0;
  for (std::size_t l = 0; l < lat.label_count(); ++l) total += lat.volume(static_cast<std::uint16_t>(l));
  if (total != static_cast<std::int64_t>(lat.site_count())) __builtin_trap();
  return 0;
}
