// Writing files so that nothing half-written is ever left under the final name.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cellpotts::io {

class io_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `content` to `path` through a temporary file in the same folder and a rename.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file; io_error naming the path otherwise.
[[nodiscard]] std::string read_file(const std::filesystem::path& path);

/// A JSON string literal (quotes and escapes).
[[nodiscard]] std::string json_string(std::string_view s);
/// A JSON number; NaN and infinities become null.
[[nodiscard]] std::string json_number(double v);

}  // namespace cellpotts::io
