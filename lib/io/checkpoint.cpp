#include "cellpotts/io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace cellpotts::io {

void write_checkpoint(const std::filesystem::path& path, const checkpoint_archive& a) {
  // Streamed to the temporary file through a small buffer, so that writing never holds a second
  // copy of the sections; the same bytes as encode().
  produce_file_atomically(path, [&](const std::filesystem::path& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw io_error(tmp.string() + ": cannot create file: " + std::strerror(errno));
    std::string buffer;
    constexpr std::size_t chunk = 1 << 16;
    buffer.reserve(chunk);
    try {
      a.encode_to([&](std::string_view piece) {
        if (buffer.size() + piece.size() > chunk) {
          write_all(fd, buffer, tmp);
          buffer.clear();
        }
        if (piece.size() > chunk) write_all(fd, piece, tmp);
        else buffer += piece;
      });
      write_all(fd, buffer, tmp);
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) throw io_error(tmp.string() + ": close failed: " + std::strerror(errno));
  });
}

checkpoint_archive read_checkpoint(const std::filesystem::path& path, std::string_view expected_model) {
  return checkpoint_archive::decode(read_file(path), path, expected_model);
}

}  // namespace cellpotts::io
