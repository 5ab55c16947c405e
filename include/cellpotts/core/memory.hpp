// How much memory this process may still use, for messages that say what a request needs
// against what there is (a lattice too large, a run that would not fit).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <cstdio>
#include <limits>
#include <string_view>

#if __has_include(<sys/resource.h>)
#include <sys/resource.h>
#endif

namespace cellpotts {

/// MemAvailable (Linux's /proc/meminfo), or the address-space limit if lower; infinity when
/// neither is known.
[[nodiscard]] inline double available_memory_bytes() {
  double avail = std::numeric_limits<double>::infinity();
  if (std::FILE* f = std::fopen("/proc/meminfo", "r")) {
    char name[64];
    unsigned long long kb = 0;
    while (std::fscanf(f, "%63s %llu kB", name, &kb) == 2)
      if (std::string_view(name) == "MemAvailable:") avail = static_cast<double>(kb) * 1024.0;
    std::fclose(f);
  }
#if __has_include(<sys/resource.h>)
  rlimit lim{};
  if (::getrlimit(RLIMIT_AS, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) avail = std::min(avail, static_cast<double>(lim.rlim_cur));
#endif
  return avail;
}

/// "1234 MiB" or "unknown".
[[nodiscard]] inline std::string available_memory_text() {
  const double b = available_memory_bytes();
  return std::isfinite(b) ? std::to_string(static_cast<long long>(b / 1048576.0)) + " MiB" : "an unknown amount of memory";
}

}  // namespace cellpotts
