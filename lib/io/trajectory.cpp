#include "cellpotts/io/trajectory.hpp"

#include <cmath>
#include <cstdio>

namespace cellpotts::io {

std::string trajectory_header() {
  std::string h = "mcs";
  for (const char* c : trajectory_compartments)
    for (const char* q : {"V_", "x_", "y_", "z_"}) {
      h += ',';
      h += q;
      h += c;
    }
  return h + "\n";
}

std::string trajectory_row(const model::cell_record& r) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%llu", static_cast<unsigned long long>(r.mcs));
  std::string row = buf;
  for (const auto* c : {&r.nucleus, &r.cytoplasm, &r.lamellipodium, &r.body, &r.cell}) {
    std::snprintf(buf, sizeof buf, ",%lld", static_cast<long long>(c->volume));
    row += buf;
    for (double x : c->com) {
      if (std::isnan(x)) std::snprintf(buf, sizeof buf, ",nan");
      else std::snprintf(buf, sizeof buf, ",%.6f", x);
      row += buf;
    }
  }
  row += '\n';
  return row;
}

}  // namespace cellpotts::io
