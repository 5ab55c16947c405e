#include "cellpotts/io/checkpoint.hpp"

namespace cellpotts::io {

void write_checkpoint(const std::filesystem::path& path, const checkpoint_archive& a) {
  write_file_atomically(path, a.encode());
}

checkpoint_archive read_checkpoint(const std::filesystem::path& path, std::string_view expected_model) {
  return checkpoint_archive::decode(read_file(path), path, expected_model);
}

}  // namespace cellpotts::io
