// Writing files so that nothing half-written is ever left under the final name, and one
// owner per output folder.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cellpotts::io {

class io_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input from a user: a configuration key or value, a malformed line of a tracks file.
/// The message names the source (file, line, column or key).
class config_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `content` to `path` through a temporary file in the same folder (`NAME.tmpPID`),
/// fsync of the file, a rename and an fsync of the folder: after a crash the file is
/// either the old one or the new one, never a prefix. io_error on any failure (the
/// temporary file is removed).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Writes a file through `producer(temporary_path)` (for writers that need a path, such as
/// PNG libraries), then checks it is non-empty, fsyncs and renames it into place.
template <class Producer>
void produce_file_atomically(const std::filesystem::path& path, Producer&& producer);

/// Writes a file atomically from pieces: `fill(emit)` passes emit(std::string_view) the file's
/// bytes in order, written through a small buffer — for files of tens of MB (checkpoints,
/// snapshots of large lattices) that should not be held in memory whole.
void write_file_streamed(const std::filesystem::path& path,
                         const std::function<void(const std::function<void(std::string_view)>&)>& fill);

/// Writes all of `data` to the open file `fd` (retrying short writes and EINTR); io_error
/// naming `path` otherwise.
void write_all(int fd, std::string_view data, const std::filesystem::path& path);

/// fsync of an existing file, then rename to `to` and fsync of the folder. io_error otherwise.
void commit_file(const std::filesystem::path& from, const std::filesystem::path& to);

/// The name of the temporary file write_file_atomically uses for `path`.
[[nodiscard]] std::filesystem::path temporary_path_for(const std::filesystem::path& path);
/// Removes `*.tmpPID` files below `dir` (not recursive beyond one level of sub-folders)
/// left by a killed writer; call it only while holding the folder's lock. Returns the count.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

/// Exclusive ownership of an output folder: an flock(2) on DIR/.lock, held until
/// destruction (and released by the kernel when the process dies, however it dies).
class folder_lock {
 public:
  /// Creates DIR if needed; io_error when another process holds the lock.
  explicit folder_lock(const std::filesystem::path& dir);
  folder_lock(const folder_lock&) = delete;
  folder_lock& operator=(const folder_lock&) = delete;
  ~folder_lock();
  /// True when some live process holds DIR's lock now (DIR need not exist).
  [[nodiscard]] static bool held_by_another(const std::filesystem::path& dir);

 private:
  int fd_ = -1;
};

/// FNV-1a over `data`, continuing from `h` (so that a file's hash can be kept as it grows).
inline constexpr std::uint64_t content_hash_basis = 0xcbf29ce484222325ULL;
[[nodiscard]] constexpr std::uint64_t content_hash(std::string_view data, std::uint64_t h = content_hash_basis) noexcept {
  for (unsigned char c : data) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

/// Reads a whole file; io_error naming the path otherwise.
[[nodiscard]] std::string read_file(const std::filesystem::path& path);

/// A JSON string literal (quotes and escapes).
[[nodiscard]] std::string json_string(std::string_view s);
/// A JSON number; NaN and infinities become null.
[[nodiscard]] std::string json_number(double v);

/// Text from outside input made safe to print: valid UTF-8 and tab/newline kept, any other
/// control byte or invalid byte shown as \xNN; longer than `limit` bytes is cut with "…".
[[nodiscard]] std::string printable(std::string_view s, std::size_t limit = 4096);

template <class Producer>
void produce_file_atomically(const std::filesystem::path& path, Producer&& producer) {
  const std::filesystem::path tmp = temporary_path_for(path);
  try {
    producer(tmp);
    std::error_code ec;
    const auto size = std::filesystem::file_size(tmp, ec);
    if (ec || size == 0) throw io_error(tmp.string() + ": write failed (empty or missing file)");
    commit_file(tmp, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

}  // namespace cellpotts::io
