// How much memory this process may still use, for messages that say what a request needs
// against what there is (a lattice too large, a run that would not fit).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>
#include <string>
#include <cstdio>
#include <limits>
#include <string_view>

#if __has_include(<sys/resource.h>)
#include <sys/resource.h>
#endif
#if __has_include(<sys/mman.h>)
#include <sys/mman.h>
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

/// A line "Name: N kB" of Linux's /proc/self/status, in bytes; 0 when unknown.
[[nodiscard]] inline double process_status_bytes(const char* name) {
  double bytes = 0;
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    const std::string_view key(name);
    while (std::fgets(line, sizeof line, f)) {
      unsigned long long kb = 0;
      if (std::string_view(line).substr(0, key.size()) == key && std::sscanf(line + key.size(), ": %llu kB", &kb) == 1)
        bytes = static_cast<double>(kb) * 1024.0;
    }
    std::fclose(f);
  }
  return bytes;
}
/// The most memory this process has held resident so far, and what it holds now.
[[nodiscard]] inline double peak_resident_bytes() { return process_status_bytes("VmHWM"); }
[[nodiscard]] inline double resident_bytes() { return process_status_bytes("VmRSS"); }

/// An allocator whose memory starts zeroed and whose value-initialisation writes nothing: a large
/// zero buffer takes the system's untouched zero pages, which cost no physical memory until
/// written. A field that is zero away from a few cells (the paper's F-actin) and its solver's
/// second buffer then hold memory where they are nonzero only, and a lattice that keeps a window
/// of planes (a process of a distributed sweep) only there. From 1 MiB on the pages come from
/// mmap itself: calloc would take them from the heap once glibc's dynamic mmap threshold has
/// risen past the size (after a large free), and then write the zeros.
template <class T>
struct zeroed_allocator {
  static_assert(std::is_trivially_copyable_v<T>);
  using value_type = T;
  static constexpr std::size_t mapped_from = std::size_t{1} << 20;
  zeroed_allocator() = default;
  template <class U>
  zeroed_allocator(const zeroed_allocator<U>&) noexcept {}
  [[nodiscard]] T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_alloc();
#if __has_include(<sys/mman.h>)
    if (n * sizeof(T) >= mapped_from) {
      void* p = ::mmap(nullptr, n * sizeof(T), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      return static_cast<T*>(p);
    }
#endif
    if (void* p = std::calloc(n, sizeof(T))) return static_cast<T*>(p);
    throw std::bad_alloc();
  }
  void deallocate(T* p, std::size_t n) noexcept {
#if __has_include(<sys/mman.h>)
    if (n * sizeof(T) >= mapped_from) {
      ::munmap(p, n * sizeof(T));
      return;
    }
#endif
    std::free(p);
  }
  template <class U>
  void construct(U*) noexcept {}  // already zero
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const zeroed_allocator<U>&) const noexcept { return true; }
};

}  // namespace cellpotts
