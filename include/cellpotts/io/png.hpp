// PNG files (8-bit RGB), written atomically, with a provenance comment; the check that a
// file is a complete PNG (the output tests use it). Images of lattices: io/lattice_image.hpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cellpotts::io {

/// An 8-bit RGB image written as PNG (atomically).
/// `comment` goes into a tEXt chunk (provenance).
void write_png(const std::filesystem::path& path, int width, int height, const std::vector<std::uint8_t>& rgb,
               const std::string& comment = {});
/// True when `bytes` start with the PNG signature and end with the IEND chunk.
[[nodiscard]] bool is_complete_png(std::string_view bytes);

}  // namespace cellpotts::io
