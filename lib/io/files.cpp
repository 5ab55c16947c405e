#include "cellpotts/io/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

namespace cellpotts::io {

namespace {

std::string errno_text() { return std::strerror(errno); }

void fsync_path(const std::filesystem::path& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) throw io_error(p.string() + ": cannot open for fsync: " + errno_text());
  const int r = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // A folder on a file system without directory fsync (EINVAL) is not an error.
  if (r != 0 && !(directory && (err == EINVAL || err == ENOTSUP)))
    throw io_error(p.string() + ": fsync failed: " + std::strerror(err));
}

bool is_temporary_name(const std::string& name) {
  const auto at = name.rfind(".tmp");
  if (at == std::string::npos || at + 4 == name.size()) return false;
  for (std::size_t i = at + 4; i < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return false;
  return true;
}

}  // namespace

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  return path.string() + ".tmp" + std::to_string(::getpid());
}

void commit_file(const std::filesystem::path& from, const std::filesystem::path& to) {
  fsync_path(from, false);
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (ec) throw io_error(to.string() + ": cannot rename " + from.filename().string() + " into place: " + ec.message());
  const auto dir = to.parent_path().empty() ? std::filesystem::path(".") : to.parent_path();
  fsync_path(dir, true);
}

void write_all(int fd, std::string_view data, const std::filesystem::path& path) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw io_error(path.string() + ": write failed: " + errno_text());
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

void write_file_streamed(const std::filesystem::path& path,
                         const std::function<void(const std::function<void(std::string_view)>&)>& fill) {
  const std::filesystem::path tmp = temporary_path_for(path);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw io_error(tmp.string() + ": cannot create file: " + errno_text());
  try {
    // Small pieces through a buffer; a piece larger than it is written as it is (no copy).
    std::string buffer;
    constexpr std::size_t chunk = 1 << 16;
    fill([&](std::string_view piece) {
      if (buffer.size() + piece.size() > chunk) {
        write_all(fd, buffer, tmp);
        buffer.clear();
      }
      if (piece.size() > chunk) write_all(fd, piece, tmp);
      else buffer += piece;
    });
    write_all(fd, buffer, tmp);
    if (::fsync(fd) != 0) throw io_error(tmp.string() + ": fsync failed: " + errno_text());
    const int closed = ::close(std::exchange(fd, -1));
    if (closed != 0) throw io_error(tmp.string() + ": close failed: " + errno_text());
    commit_file(tmp, path);
  } catch (...) {
    if (fd >= 0) ::close(fd);
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  write_file_streamed(path, [&](const auto& emit) { emit(content); });
}

std::size_t remove_stale_temporaries(const std::filesystem::path& dir) {
  std::size_t removed = 0;
  std::error_code ec;
  auto sweep = [&](const std::filesystem::path& d, bool descend) {
    for (const auto& e : std::filesystem::directory_iterator(d, ec)) {
      if (descend && e.is_directory(ec)) continue;
      if (e.is_regular_file(ec) && is_temporary_name(e.path().filename().string()) && std::filesystem::remove(e.path(), ec)) ++removed;
    }
  };
  if (!std::filesystem::is_directory(dir, ec)) return 0;
  sweep(dir, true);
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_directory(ec)) sweep(e.path(), false);
  return removed;
}

folder_lock::folder_lock(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw io_error(dir.string() + ": cannot create the output folder: " + ec.message());
  const auto lock = dir / ".lock";
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io_error(lock.string() + ": cannot create the lock file: " + errno_text());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const bool busy = errno == EWOULDBLOCK;
    const std::string why = errno_text();
    ::close(fd_);
    fd_ = -1;
    throw io_error(dir.string() + (busy ? ": in use by another cellpotts process (its lock " + lock.string() + " is held)"
                                        : ": cannot lock " + lock.string() + ": " + why));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";  // for a person looking at the folder
  if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The pid is only a courtesy; the lock itself is what counts.
  }
}

folder_lock::~folder_lock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

bool folder_lock::held_by_another(const std::filesystem::path& dir) {
  const auto lock = dir / ".lock";
  const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return held;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io_error(path.string() + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw io_error(path.string() + ": read failed");
  return s.str();
}

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string printable(std::string_view s, std::size_t limit) {
  std::string out;
  auto hex = [&](unsigned char c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", c);
    out += buf;
  };
  std::size_t i = 0;
  while (i < s.size() && out.size() < limit) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\n' || c == '\t' || (c >= 0x20 && c < 0x7f)) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    // A complete, shortest-form UTF-8 sequence of 2-4 bytes (no surrogates) is kept.
    const int len = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    bool valid = len > 0 && i + static_cast<std::size_t>(len) <= s.size();
    for (int k = 1; valid && k < len; ++k) valid = (static_cast<unsigned char>(s[i + k]) & 0xc0) == 0x80;
    if (valid && len == 3) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      valid = !(c == 0xe0 && c1 < 0xa0) && !(c == 0xed && c1 >= 0xa0);
    }
    if (valid && len == 4) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      valid = !(c == 0xf0 && c1 < 0x90) && !(c == 0xf4 && c1 >= 0x90);
    }
    if (valid) {
      out.append(s.substr(i, static_cast<std::size_t>(len)));
      i += static_cast<std::size_t>(len);
    } else {
      hex(c);
      ++i;
    }
  }
  if (i < s.size()) out += "…";
  return out;
}

}  // namespace cellpotts::io
