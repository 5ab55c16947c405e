// A time series written as a run goes (a trajectory, a table of contacts): appended to, with
// its length and a running content hash, so that a checkpoint can name the exact prefix it
// belongs to and a resumed run cuts the file back there. Rows of named label groups:
// run/trajectory.hpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "cellpotts/io/files.hpp"

namespace cellpotts::io {

/// A growing file (e.g. `trajectory.csv.part`); any write failure is an io_error naming it.
class trajectory_file {
 public:
  explicit trajectory_file(std::filesystem::path path) : path_(std::move(path)) {}
  trajectory_file(const trajectory_file&) = delete;
  trajectory_file& operator=(const trajectory_file&) = delete;
  ~trajectory_file();

  /// Creates the file empty.
  void start();
  /// Opens an existing file whose first `bytes` bytes must hash to `hash` (what a
  /// checkpoint recorded), cuts it there and appends from there; io_error when the file is
  /// shorter or its content differs.
  void resume(std::uint64_t bytes, std::uint64_t hash);
  void write(std::string_view text);
  /// Everything written so far is on disk (write + fsync).
  void sync();
  /// sync, close and rename to `final_path` (then fsync of the folder).
  void finish(const std::filesystem::path& final_path);

  [[nodiscard]] std::uint64_t bytes() const noexcept { return bytes_; }
  [[nodiscard]] std::uint64_t hash() const noexcept { return hash_; }

  /// A resumable observer's state for checkpoints (io::save_observer / load_observer): the
  /// prefix on disk so far. save_state syncs first, so that the checkpoint never names bytes
  /// that a kill could lose; load_state resumes the file at that prefix (io_error when the
  /// file is shorter or differs).
  template <class Writer>
  void save_state(Writer& w) {
    sync();
    w.put(bytes_);
    w.put(hash_);
  }
  template <class Reader>
  void load_state(Reader& r) {
    const auto b = r.template get<std::uint64_t>();
    const auto h = r.template get<std::uint64_t>();
    resume(b, h);
  }

 private:
  void drain();
  std::filesystem::path path_;
  int fd_ = -1;
  std::string pending_;
  std::uint64_t bytes_ = 0;
  std::uint64_t hash_ = content_hash_basis;
};

}  // namespace cellpotts::io
