// Pictures of any lattice: a 2D frame, a 3D section (the plane z = k), a 3D vertical section
// (the plane y = k, z up) or a 3D top view (the highest cell site of every column), coloured by
// compartment type (the default palette or the model's own) or by cell, with cell borders, a
// legend of the types shown (a swatch and the type's name), and on periodic lattices an offset
// that keeps a moving cell in the middle. The image is RGB, row 0 at the top (largest y, or z);
// stack_vertically composes views; io::write_png writes them. Header-only, standard library only.
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts::io {

enum class view_kind : std::uint8_t {
  frame,             ///< 2D: the lattice itself (3D: the section through the middle)
  section,           ///< 3D: the plane z = level, seen from above
  top,               ///< 3D: each column's highest site that belongs to a cell (else its lowest site)
  vertical_section,  ///< 3D: the plane y = level, seen from the front (x right, z up)
};
enum class colour_mode : std::uint8_t { type, cell };

using rgb = std::array<std::uint8_t, 3>;

struct view_options {
  view_kind kind = view_kind::frame;
  int level = -1;  ///< the section's z (vertical section: its y); −1: the middle of the picture
  colour_mode colours = colour_mode::type;
  int scale = 4;        ///< pixels per site
  bool borders = true;  ///< black lines between different labels (scale ≥ 3)
  bool legend = true;   ///< a row per type shown, below the picture
  /// The picture's column (x, y) shows the lattice's column (x + offset[0], y + offset[1]),
  /// wrapped: keeps a cell in the middle of a periodic lattice (centred_offset). Each non-zero
  /// entry needs a periodic axis.
  std::array<int, 2> offset{0, 0};
  /// Colour of each type by type index (medium included); empty: type_colour.
  std::vector<rgb> type_colours{};
};

struct rgb_image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  ///< width·height·3, row-major, row 0 at the top
  [[nodiscard]] rgb at(int x, int y) const {
    const auto i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    return {pixels[i], pixels[i + 1], pixels[i + 2]};
  }
  void set(int x, int y, rgb c) {
    const auto i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    pixels[i] = c[0], pixels[i + 1] = c[1], pixels[i + 2] = c[2];
  }
};

/// The colour of a type: medium white, frozen types grey, the others from a palette of
/// distinguishable colours (by type index).
[[nodiscard]] inline rgb type_colour(type_id t, bool frozen) noexcept {
  static constexpr std::array<rgb, 10> palette{{{60, 60, 140}, {200, 200, 120}, {200, 70, 60}, {70, 160, 90},
                                                {230, 150, 40}, {120, 80, 170}, {60, 170, 200}, {200, 110, 170},
                                                {140, 110, 70}, {110, 140, 30}}};
  if (t == medium_type) return {255, 255, 255};
  if (frozen) return {150, 150, 150};
  return palette[(index_of(t) + palette.size() - 2) % palette.size()];  // types 2, 3, … take the palette in order
}

/// A cell's colour: spread over hues by a hash of its number, never white or black.
[[nodiscard]] inline rgb cell_colour(cell_id c) noexcept {
  std::uint32_t h = index_of(c) * 2654435761u;
  h ^= h >> 15;
  return {static_cast<std::uint8_t>(40 + h % 190), static_cast<std::uint8_t>(40 + (h >> 8) % 190),
          static_cast<std::uint8_t>(40 + (h >> 16) % 190)};
}

namespace detail {
/// A 3×5 pixel font: 5 rows of 3 bits (left bit first) for A–Z, 0–9, '-' and '_'; others blank.
[[nodiscard]] inline std::uint16_t glyph(char ch) noexcept {
  static constexpr std::array<std::uint16_t, 26> letters{
      0x2BED, 0x6BAE, 0x3923, 0x6B6E, 0x79A7, 0x79A4, 0x396B, 0x5BED, 0x7497, 0x126A, 0x5BAD, 0x4927, 0x5FED, 0x6B6D, 0x2B6A, 0x6BA4, 0x2B73, 0x6BAD, 0x388E, 0x7492, 0x5B6F, 0x5B6A, 0x5BFD, 0x5AAD, 0x5A92, 0x72A7};
  static constexpr std::array<std::uint16_t, 10> digits{
      0x7B6F, 0x2C97, 0x62A7, 0x628E, 0x5BC9, 0x798E, 0x39EF, 0x7292, 0x7BEF, 0x7BCE};
  const auto u = static_cast<unsigned char>(std::toupper(static_cast<unsigned char>(ch)));
  if (u >= 'A' && u <= 'Z') return letters[u - 'A'];
  if (u >= '0' && u <= '9') return digits[u - '0'];
  if (u == '-') return 0x01C0;
  if (u == '_') return 0x0007;
  return 0;
}
/// Draws `text` with its top-left corner at (x, y), each font pixel `px`×`px`.
inline void draw_text(rgb_image& img, int x, int y, const std::string& text, int px, rgb colour) {
  for (char ch : text) {
    const std::uint16_t g = glyph(ch);
    for (int r = 0; r < 5; ++r)
      for (int c = 0; c < 3; ++c)
        if (g >> (14 - 3 * r - c) & 1u)
          for (int dy = 0; dy < px; ++dy)
            for (int dx = 0; dx < px; ++dx) {
              const int X = x + c * px + dx, Y = y + r * px + dy;
              if (X < img.width && Y < img.height) img.set(X, Y, colour);
            }
    x += 4 * px;
  }
}
}  // namespace detail

/// The offset (view_options::offset) that puts the point `centre` (a centre of mass) in the
/// middle of the picture of a lattice of geometry `geo`; zero where the centre is not finite.
template <std::size_t Dim>
[[nodiscard]] std::array<int, 2> centred_offset(const geometry<Dim>& geo, const std::array<double, Dim>& centre) {
  std::array<int, 2> d{0, 0};
  for (std::size_t a = 0; a < 2; ++a)
    if (std::isfinite(centre[a]) && geo.periodic(a)) d[a] = static_cast<int>(std::lround(centre[a])) - geo.extent(a) / 2;
  return d;
}

/// The picture as `o` asks of the sites `planes` gives (a distributed run's, sent to its writer:
/// a horizontal section asks for one plane), `lat` giving the geometry and the label table.
template <std::size_t Dim, class Label>
[[nodiscard]] rgb_image render(const lattice<Dim, Label>& lat, const typename lattice<Dim, Label>::planes_type& planes, const view_options& o = {}) {
  static_assert(Dim == 2 || Dim == 3, "render: 2D or 3D lattices");
  const auto& geo = lat.geo();
  if (o.scale < 1) throw std::invalid_argument("render: scale must be >= 1");
  if constexpr (Dim == 2) {
    if (o.kind != view_kind::frame) throw std::invalid_argument("render: a 2D lattice has only the frame view");
  }
  for (std::size_t a = 0; a < 2; ++a)
    if (o.offset[a] != 0 && !geo.periodic(a))
      throw std::invalid_argument("render: offset[" + std::to_string(a) + "] = " + std::to_string(o.offset[a]) +
                                  " needs a periodic axis " + std::to_string(a));
  if (!o.type_colours.empty() && o.type_colours.size() < lat.type_count())
    throw std::invalid_argument("render: type_colours has " + std::to_string(o.type_colours.size()) +
                                " colours for a lattice of " + std::to_string(lat.type_count()) + " types (medium included)");
  const bool vertical = o.kind == view_kind::vertical_section;
  const int w = geo.extent(0), h = vertical ? geo.extent(Dim - 1) : geo.extent(1);
  auto wrap = [](int v, int l) { return ((v % l) + l) % l; };
  int level = 0;
  if constexpr (Dim == 3) {
    const int depth = vertical ? geo.extent(1) : geo.extent(2);
    level = o.level >= 0 ? o.level : vertical ? wrap(depth / 2 + o.offset[1], depth) : depth / 2;
    if (o.kind != view_kind::top && level >= depth) throw std::invalid_argument("render: the section lies outside the lattice");
  }
  // The label shown at each point (x, y) of the picture (y up), from the planes of the last axis
  // (2D: the rows y; 3D: the sections z) in order: a plane's site (x, y) is at x + w y.
  using image_type = typename lattice<Dim, Label>::image_type;
  std::vector<Label> shown(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  const auto at = [&](int x, int y) -> Label& { return shown[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)]; };
  const bool top = Dim == 3 && o.kind == view_kind::top, horizontal = Dim == 3 && !vertical && !top;
  planes(horizontal ? plane_window{level, level + 1} : plane_window{}, [&](int z, std::span<const Label> plane, std::span<const image_type>) {
    const auto site = [&](int x, int y) { return plane[static_cast<std::size_t>(x) + static_cast<std::size_t>(w) * static_cast<std::size_t>(y)]; };
    if (Dim == 2) {  // the row y = z: the picture's row whose wrapped y it is
      const int y = wrap(z - o.offset[1], h);
      for (int x = 0; x < w; ++x) at(x, y) = plane[static_cast<std::size_t>(wrap(x + o.offset[0], w))];
    } else if (vertical) {  // the section's row z
      for (int x = 0; x < w; ++x) at(x, z) = site(wrap(x + o.offset[0], w), level);
    } else if (top) {  // the highest site of a cell above each point, else the bottom's
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          if (const Label l = site(wrap(x + o.offset[0], w), wrap(y + o.offset[1], h)); z == 0 || lat.cell_of(l) != environment) at(x, y) = l;
    } else {
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) at(x, y) = site(wrap(x + o.offset[0], w), wrap(y + o.offset[1], h));
    }
  });
  auto label_at = [&](int x, int y) { return shown[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)]; };
  auto colour_of = [&](Label l) {
    const auto& i = lat.info(l);
    if (o.colours == colour_mode::cell && i.cell != environment) return cell_colour(i.cell);
    return o.type_colours.empty() ? type_colour(i.type, i.frozen) : o.type_colours[index_of(i.type)];
  };

  // Types in the picture, for the legend (in type order).
  std::vector<bool> present(lat.type_count(), false);
  for (Label l : shown) present[index_of(lat.type_of(l))] = true;
  std::vector<type_id> legend;
  if (o.legend)
    for (std::size_t t = 0; t < present.size(); ++t)
      if (present[t]) legend.push_back(type_id(static_cast<std::uint8_t>(t)));
  constexpr int px = 2, row = 7 * px + 4;  // legend font pixel, row height
  const int k = o.scale;
  rgb_image img;
  img.width = std::max(w * k, legend.empty() ? 0 : 60 * px);
  img.height = h * k + (legend.empty() ? 0 : 4 + row * static_cast<int>(legend.size()));
  img.pixels.assign(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 3, 255);
  for (int y = 0; y < h * k; ++y)
    for (int x = 0; x < w * k; ++x) {
      const int sx = x / k, sy = h - 1 - y / k;  // row 0 at the top: the largest y
      const Label l = label_at(sx, sy);
      rgb c = colour_of(l);
      if (o.borders && k >= 3) {
        const bool left = x % k == 0 && sx > 0 && label_at(sx - 1, sy) != l;
        const bool above = y % k == 0 && sy + 1 < h && label_at(sx, sy + 1) != l;
        if (left || above) c = {0, 0, 0};
      }
      img.set(x, y, c);
    }
  int y0 = h * k + 4;
  for (type_id t : legend) {
    const rgb c = o.type_colours.empty() ? type_colour(t, lat.type_frozen(t)) : o.type_colours[index_of(t)];
    for (int dy = 0; dy < 5 * px; ++dy)
      for (int dx = 0; dx < 5 * px; ++dx) img.set(2 + dx, y0 + dy, c);
    for (int d = 0; d < 5 * px; ++d) {  // a black frame, so that white medium shows
      img.set(2 + d, y0, {0, 0, 0});
      img.set(2 + d, y0 + 5 * px - 1, {0, 0, 0});
      img.set(2, y0 + d, {0, 0, 0});
      img.set(2 + 5 * px - 1, y0 + d, {0, 0, 0});
    }
    detail::draw_text(img, 4 + 7 * px, y0, lat.type_name(t), px, {0, 0, 0});
    y0 += row;
  }
  return img;
}
/// The picture of `lat` as `o` asks.
template <std::size_t Dim, class Label>
[[nodiscard]] rgb_image render(const lattice<Dim, Label>& lat, const view_options& o = {}) {
  return render(lat, lat.planes(), o);
}

/// The images one below the other (left-aligned, white where one is narrower), `gap` pixel rows
/// apart, with a black line `line` rows thick across the middle of each gap.
[[nodiscard]] inline rgb_image stack_vertically(const std::vector<rgb_image>& parts, int gap, int line) {
  if (gap < 0 || line < 0 || line > gap) throw std::invalid_argument("stack_vertically: need 0 <= line <= gap");
  rgb_image out;
  for (const auto& p : parts) out.width = std::max(out.width, p.width), out.height += p.height;
  if (!parts.empty()) out.height += gap * static_cast<int>(parts.size() - 1);
  out.pixels.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3, 255);
  int y0 = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) {
      for (int y = y0 + gap / 2; y < y0 + gap / 2 + line; ++y)
        for (int x = 0; x < out.width; ++x) out.set(x, y, {0, 0, 0});
      y0 += gap;
    }
    for (int y = 0; y < parts[i].height; ++y)
      for (int x = 0; x < parts[i].width; ++x) out.set(x, y0 + y, parts[i].at(x, y));
    y0 += parts[i].height;
  }
  return out;
}

}  // namespace cellpotts::io
