#include "cellpotts/io/checkpoint.hpp"

namespace cellpotts::io {


void write_checkpoint(const std::filesystem::path& path, const checkpoint_archive& a) {
  // Streamed to the file: writing never holds a second copy of the sections.
  write_file_streamed(path, [&](const auto& emit) { a.encode_to(emit); });
}

void write_checkpoint(const std::filesystem::path& path, const std::string& model,
                      const std::function<void(checkpoint_archive&)>& save) {
  write_file_streamed(path, [&](const auto& emit) { checkpoint_archive::stream(model, save, emit); });
}

checkpoint_archive read_checkpoint(const std::filesystem::path& path, std::string_view expected_model) {
  return checkpoint_archive::decode(read_file(path), path, expected_model);
}

}  // namespace cellpotts::io
