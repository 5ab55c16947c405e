#include "cellpotts/io/trajectory.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace cellpotts::io {

trajectory_file::~trajectory_file() {
  if (fd_ >= 0) ::close(fd_);
}

void trajectory_file::start() {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io_error(path_.string() + ": cannot create: " + std::strerror(errno));
  bytes_ = 0;
  hash_ = content_hash_basis;
}

void trajectory_file::resume(std::uint64_t bytes, std::uint64_t hash) {
  std::string content = read_file(path_);
  if (content.size() < bytes)
    throw io_error(path_.string() + ": holds " + std::to_string(content.size()) + " bytes, fewer than the " +
                   std::to_string(bytes) + " the checkpoint was taken at: cannot resume (the trajectory is damaged; start the run again)");
  content.resize(bytes);
  if (content_hash(content) != hash)
    throw io_error(path_.string() + ": its first " + std::to_string(bytes) +
                   " bytes differ from what the checkpoint recorded: cannot resume (the trajectory is damaged; start the run again)");
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0 || ::ftruncate(fd_, static_cast<off_t>(bytes)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0)
    throw io_error(path_.string() + ": cannot cut back to the checkpoint: " + std::strerror(errno));
  bytes_ = bytes;
  hash_ = hash;
}

void trajectory_file::write(std::string_view text) {
  pending_ += text;
  bytes_ += text.size();
  hash_ = content_hash(text, hash_);
  if (pending_.size() >= (1u << 16)) drain();
}

void trajectory_file::drain() {
  write_all(fd_, pending_, path_);
  pending_.clear();
}

void trajectory_file::sync() {
  drain();
  if (::fsync(fd_) != 0) throw io_error(path_.string() + ": fsync failed: " + std::strerror(errno));
}

void trajectory_file::finish(const std::filesystem::path& final_path) {
  sync();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw io_error(path_.string() + ": close failed: " + std::strerror(errno));
  commit_file(path_, final_path);
}

}  // namespace cellpotts::io
