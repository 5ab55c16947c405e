#include "cellpotts/io/trajectory.hpp"

#include <cmath>
#include <cstdio>

namespace cellpotts::io {

std::string trajectory_header() {
  std::string h = "mcs";
  for (const char* c : trajectory_compartments)
    for (const char* q : {"V_", "x_", "y_", "z_"}) h += std::string(",") + q + c;
  return h + "\n";
}

std::string trajectory_row(const model::cell_record& r) {
  std::string row = std::to_string(r.mcs);
  char buf[48];
  for (const auto* c : {&r.nucleus, &r.cytoplasm, &r.lamellipodium, &r.body, &r.cell}) {
    row += "," + std::to_string(c->volume);
    for (double x : c->com) {
      if (std::isnan(x)) row += ",nan";
      else {
        std::snprintf(buf, sizeof buf, ",%.6f", x);
        row += buf;
      }
    }
  }
  return row + "\n";
}

}  // namespace cellpotts::io
