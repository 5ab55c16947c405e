// Snapshots of a crawling-cell run: VTK image data (.vti, opens in ParaView) with the
// compartment type, the label and the F-actin field per site; and a PNG like the paper's
// Fig. 2: a top view (the highest cell site of every column) above a vertical cross-section
// through the cell's centre of mass, coloured by compartment, centred on the cell.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "cellpotts/model/simulation.hpp"

namespace cellpotts::io {

void write_vti(const std::filesystem::path& path, const model::simulation& sim);
void write_snapshot_png(const std::filesystem::path& path, const model::simulation& sim, int scale = 3);

/// An 8-bit RGB image written as PNG (atomically).
/// `comment` goes into a tEXt chunk (provenance).
void write_png(const std::filesystem::path& path, int width, int height, const std::vector<std::uint8_t>& rgb,
               const std::string& comment = {});
/// True when `bytes` start with the PNG signature and end with the IEND chunk.
[[nodiscard]] bool is_complete_png(std::string_view bytes);

}  // namespace cellpotts::io
