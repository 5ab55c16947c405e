// Progress of a long run: rate and ETA, redrawn in place on a terminal, logged at every
// tenth of the run otherwise (so CI logs stay short).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace cellpotts::io {

class progress_meter {
 public:
  progress_meter(std::uint64_t total, std::string unit = "MCS");
  /// Reports that `done` of `total` units are finished; cheap to call every unit.
  void update(std::uint64_t done);
  /// Final line: units done, wall time, mean rate.
  void finish();
  [[nodiscard]] double elapsed_seconds() const;

 private:
  std::uint64_t total_;
  std::string unit_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::uint64_t next_decile_ = 1;
  std::uint64_t done_ = 0;
};

}  // namespace cellpotts::io
