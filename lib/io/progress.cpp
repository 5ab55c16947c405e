#include "cellpotts/io/progress.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace cellpotts::io {

namespace {
std::string format_duration(double s) {
  const auto total = static_cast<long long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", total / 3600, (total / 60) % 60, total % 60);
  return buf;
}
}  // namespace

progress_meter::progress_meter(std::uint64_t total, std::string unit)
    : total_(total), unit_(std::move(unit)), terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

double progress_meter::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void progress_meter::update(std::uint64_t done) {
  done_ = done;
  if (total_ == 0) return;
  const auto now = std::chrono::steady_clock::now();
  const bool decile = done * 10 >= next_decile_ * total_;
  if (terminal_ ? now - last_draw_ < std::chrono::milliseconds(200) : !decile) return;
  last_draw_ = now;
  while (done * 10 >= next_decile_ * total_) ++next_decile_;
  const double t = elapsed_seconds();
  const double rate = t > 0 ? static_cast<double>(done) / t : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  if (terminal_) {
    std::fprintf(stderr, "\r%llu/%llu %s  %.0f %s/s  ETA %s   ", static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_), unit_.c_str(), rate, unit_.c_str(),
                 format_duration(eta).c_str());
    std::fflush(stderr);
  } else {
    spdlog::info("{}/{} {} ({:.0f}%), {:.0f} {}/s, ETA {}", done, total_, unit_,
                 100.0 * static_cast<double>(done) / static_cast<double>(total_), rate, unit_,
                 format_duration(eta));
  }
}

void progress_meter::finish() {
  const double t = elapsed_seconds();
  if (terminal_) std::fprintf(stderr, "\n");
  spdlog::info("{} {} in {} ({:.0f} {}/s)", done_, unit_, format_duration(t),
               t > 0 ? static_cast<double>(done_) / t : 0.0, unit_);
}

}  // namespace cellpotts::io
