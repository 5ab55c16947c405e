#include "cellpotts/io/snapshot.hpp"

#include <png.h>

#include <array>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <sstream>
#include <string>

#include <xtensor/xbuilder.hpp>
#include <xtensor/xmath.hpp>
#include <xtensor/xoperation.hpp>
#include <xtensor/xreducer.hpp>
#include <xtensor/xview.hpp>

#include "cellpotts/external/xtensor.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/vti.hpp"
#include "cellpotts/version.hpp"

namespace cellpotts::io {

namespace {

using rgb = std::array<std::uint8_t, 3>;

rgb colour_of(const model::simulation& sim, model::lattice3::label_type l) {
  const auto& lab = sim.cell().labels;
  if (l == lab.lamellipodium) return {60, 170, 60};    // green, as in the paper
  if (l == lab.cytoplasm) return {70, 110, 200};       // blue
  if (l == lab.nucleus) return {235, 200, 40};         // yellow
  if (l == lab.substrate) return {90, 90, 90};
  if (l == lab.lid) return {200, 200, 200};
  return {255, 255, 255};
}

std::string provenance(const model::simulation& sim) {
  return std::string("cellpotts ") + version_string + ", variant " + sim.params().variant.name() + ", MCS " +
         std::to_string(sim.mcs());
}

}  // namespace

void write_vti(const std::filesystem::path& path, const model::simulation& sim) {
  const auto& field = sim.factin();
  write_file_atomically(path, vti_of(sim.lattice(), {{"factin", [&](site_index s) { return field[s]; }}}, sim.mcs(), provenance(sim)));
}

void write_png(const std::filesystem::path& path, int width, int height, const std::vector<std::uint8_t>& rgb_data,
               const std::string& comment) {
  // Encoded in memory, then written like every other file (atomically, with fsync).
  std::string encoded;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw io_error(path.string() + ": PNG encoding failed");
  }
  png_set_write_fn(
      png, &encoded,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
      },
      [](png_structp) {});
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_text text{};
  std::string key = "Comment";
  if (!comment.empty()) {
    text.compression = PNG_TEXT_COMPRESSION_NONE;
    text.key = key.data();
    text.text = const_cast<char*>(comment.c_str());
    png_set_text(png, info, &text, 1);
  }
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb_data.data() + static_cast<std::size_t>(y) * width * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  write_file_atomically(path, encoded);
}

bool is_complete_png(std::string_view bytes) {
  static constexpr unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static constexpr unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  return bytes.size() >= 20 && std::memcmp(bytes.data(), signature, 8) == 0 &&
         std::memcmp(bytes.data() + bytes.size() - 12, iend, 12) == 0;
}

void write_snapshot_png(const std::filesystem::path& path, const model::simulation& sim, int scale) {
  const auto& lat = sim.lattice();
  const auto& ext = lat.geo().extent();
  const int lx = ext[0], ly = ext[1], lz = ext[2], gap = 4;
  const auto com = sim.record().cell.com;
  // Shift so that the cell's centre of mass sits in the middle of the picture.
  const int sx = std::isnan(com[0]) ? 0 : static_cast<int>(std::lround(com[0])) - lx / 2;
  const int sy = std::isnan(com[1]) ? 0 : static_cast<int>(std::lround(com[1])) - ly / 2;
  auto wrap = [](int v, int l) { return ((v % l) + l) % l; };
  const int width = lx * scale, height = (ly + gap + lz) * scale;
  std::vector<std::uint8_t> img(static_cast<std::size_t>(width) * height * 3, 255);
  auto put = [&](int px, int py, rgb c) {
    for (int dy = 0; dy < scale; ++dy)
      for (int dx = 0; dx < scale; ++dx) {
        const std::size_t i = (static_cast<std::size_t>(py * scale + dy) * width + px * scale + dx) * 3;
        img[i] = c[0], img[i + 1] = c[1], img[i + 2] = c[2];
      }
  };
  const auto& lab = sim.cell().labels;
  // Top view: the highest site of the cell in each column, else the substrate. The height
  // map is the largest z·[site belongs to the cell] along z.
  const auto labels = external::labels(lat);  // [z][y][x]
  xt::xtensor<int, 3> in_cell = xt::zeros<int>(labels.shape());
  for (const auto l : {lab.cytoplasm, lab.nucleus, lab.lamellipodium}) in_cell += xt::cast<int>(xt::equal(labels, l));
  const xt::xtensor<int, 3> z_index = xt::view(xt::arange<int>(lz), xt::all(), xt::newaxis(), xt::newaxis()) * xt::ones<int>(labels.shape());
  const xt::xtensor<int, 2> top = xt::amax(xt::where(in_cell > 0, z_index, -1), {0});
  for (int y = 0; y < ly; ++y)
    for (int x = 0; x < lx; ++x) {
      const int wx = wrap(x + sx, lx), wy = wrap(y + sy, ly);
      const int z = top(wy, wx);
      put(x, ly - 1 - y, z < 0 ? colour_of(sim, lab.substrate) : colour_of(sim, labels(z, wy, wx)));  // y up
    }
  for (int x = 0; x < lx; ++x) put(x, ly + gap / 2, {0, 0, 0});  // a separating line
  // Cross-section through the centre of mass, z up.
  const int wy = wrap(ly / 2 + sy, ly);
  for (int z = 0; z < lz; ++z)
    for (int x = 0; x < lx; ++x) put(x, ly + gap + (lz - 1 - z), colour_of(sim, lat.at({wrap(x + sx, lx), wy, z})));
  write_png(path, width, height, img, provenance(sim));
}

}  // namespace cellpotts::io
