// Lattice geometry: extents, a boundary policy per axis, and the padded storage layout.
//
// Sites are stored with a halo of `stencil_reach` sites on every side, so that every
// neighbour of a real site up to order 4 is `site + linear offset`, with no branch. Halo
// sites of a periodic axis mirror the real site they wrap onto; halo sites of a bounded axis
// hold the reserved `outside` label (its interface energy is zero, it is frozen).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/core/random.hpp"  // detail::multiply_wide
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts {

enum class boundary : std::uint8_t { periodic, bounded };

/// Index of a site in the padded storage (real sites and halo sites alike).
using site_index = std::uint32_t;

template <std::size_t Dim>
using coord = std::array<int, Dim>;

/// A box of real sites: [lo, lo + extent) per axis (a subdomain, a block of a sweep).
template <std::size_t Dim>
struct site_box {
  coord<Dim> lo{};
  coord<Dim> extent{};
  [[nodiscard]] std::size_t site_count() const noexcept {
    std::size_t n = 1;
    for (int e : extent) n *= static_cast<std::size_t>(e);
    return n;
  }
  [[nodiscard]] bool contains(const coord<Dim>& c) const noexcept {
    for (std::size_t a = 0; a < Dim; ++a)
      if (c[a] < lo[a] || c[a] >= lo[a] + extent[a]) return false;
    return true;
  }
  friend bool operator==(const site_box&, const site_box&) = default;
};

template <std::size_t Dim>
class geometry {
 public:
  static constexpr int halo = stencil_reach;
  /// The smallest extent of a periodic axis: its halo copies on both sides must not overlap.
  static constexpr int min_periodic_extent = 2 * stencil_reach + 1;
  /// Storage indices are 32-bit (site_index); one is kept free.
  static constexpr std::uint64_t max_storage = (std::uint64_t{1} << 31) - 1;

  geometry() = default;
  geometry(const coord<Dim>& extent, const std::array<boundary, Dim>& bc)
      : extent_(extent), bc_(bc) {
    std::uint64_t storage = 1, real = 1;
    for (std::size_t a = 0; a < Dim; ++a) {
      const std::string axis = "extent[" + std::to_string(a) + "]";
      if (extent[a] < 1) invalid_parameter("geometry", axis, std::to_string(extent[a]), "an integer >= 1");
      // The lattice's halo copies of a periodic axis must not overlap: 2·reach + 1 sites.
      if (bc[a] == boundary::periodic && extent[a] < min_periodic_extent)
        invalid_parameter("geometry", axis, std::to_string(extent[a]),
                          "an integer >= " + std::to_string(min_periodic_extent) + " on a periodic axis");
      if (static_cast<std::uint64_t>(extent[a]) + 2 * halo > max_storage)
        invalid_parameter("geometry", axis, std::to_string(extent[a]), "at most 2^31 - 1 storage sites in all");
      padded_[a] = extent[a] + 2 * halo;
      divide_[a] = divisor(static_cast<std::uint32_t>(padded_[a]));
      if (extent[a] > 1) real_divide_[a] = divisor(static_cast<std::uint32_t>(extent[a]));
      // Each factor is < 2^31 and the product so far is < 2^31: no wrap-around in 64 bits.
      storage *= static_cast<std::uint64_t>(padded_[a]);
      real *= static_cast<std::uint64_t>(extent[a]);
      if (storage > max_storage) {
        std::string e;
        for (std::size_t b = 0; b < Dim; ++b) {
          if (b) e += 'x';
          e += std::to_string(extent[b]);
        }
        throw std::invalid_argument("geometry: lattice too large: " + e + " needs more than 2^31 - 1 storage sites "
                                    "(the extents plus a halo of " + std::to_string(halo) + " on every side)");
      }
    }
    // Row-major with axis 0 fastest: stride[0] = 1.
    stride_[0] = 1;
    for (std::size_t a = 1; a < Dim; ++a) stride_[a] = stride_[a - 1] * padded_[a - 1];
    storage_size_ = static_cast<std::size_t>(storage);
    site_count_ = static_cast<std::size_t>(real);
  }

  /// Same extents and boundaries (the storage layout follows from them).
  friend bool operator==(const geometry& a, const geometry& b) noexcept { return a.extent_ == b.extent_ && a.bc_ == b.bc_; }
  /// "120x120x31 (periodic, periodic, bounded)", for messages.
  [[nodiscard]] std::string describe() const {
    std::string e, b;
    for (std::size_t a = 0; a < Dim; ++a) {
      if (a) e += 'x', b += ", ";
      e += std::to_string(extent_[a]);
      b += periodic(a) ? "periodic" : "bounded";
    }
    return e + " (" + b + ")";
  }

  [[nodiscard]] const coord<Dim>& extent() const noexcept { return extent_; }
  [[nodiscard]] int extent(std::size_t axis) const noexcept { return extent_[axis]; }
  [[nodiscard]] boundary boundary_of(std::size_t axis) const noexcept { return bc_[axis]; }
  [[nodiscard]] const std::array<boundary, Dim>& boundaries() const noexcept { return bc_; }
  [[nodiscard]] bool periodic(std::size_t axis) const noexcept {
    return bc_[axis] == boundary::periodic;
  }
  /// Number of real sites (Lx·Ly·Lz): the number of copy attempts in one MCS.
  [[nodiscard]] std::size_t site_count() const noexcept { return site_count_; }
  [[nodiscard]] std::size_t storage_size() const noexcept { return storage_size_; }
  /// Every real site as one box.
  [[nodiscard]] site_box<Dim> whole() const noexcept { return {coord<Dim>{}, extent_}; }
  /// Storage step of one site along `axis` (axis 0 is contiguous), and the padded extent.
  [[nodiscard]] std::int64_t stride(std::size_t axis) const noexcept { return stride_[axis]; }
  [[nodiscard]] int padded_extent(std::size_t axis) const noexcept { return padded_[axis]; }

  /// Storage index of a coordinate in [-halo, extent + halo) on every axis.
  [[nodiscard]] site_index index(const coord<Dim>& c) const noexcept {
    std::int64_t i = 0;
    for (std::size_t a = 0; a < Dim; ++a) i += static_cast<std::int64_t>(c[a] + halo) * stride_[a];
    return static_cast<site_index>(i);
  }

  /// Coordinate of a storage index (halo sites give coordinates outside [0, extent)).
  [[nodiscard]] coord<Dim> coordinate(site_index s) const noexcept {
    coord<Dim> c{};
    std::uint32_t rest = s;
    for (std::size_t a = 0; a < Dim; ++a) {
      const std::uint32_t q = divide_[a](rest);
      c[a] = static_cast<int>(rest - q * static_cast<std::uint32_t>(padded_[a])) - halo;
      rest = q;
    }
    return c;
  }

  /// Storage index of the k-th real site, k in [0, site_count()), axis 0 fastest.
  /// (One wide multiply per axis but the last, no division; equal to the plain k % extent,
  /// k / extent by construction.)
  [[nodiscard]] site_index real_site(std::size_t k) const noexcept {
    std::int64_t i = 0;
    auto rest = static_cast<std::uint32_t>(k);
    for (std::size_t a = 0; a + 1 < Dim; ++a) {
      const std::uint32_t q = extent_[a] == 1 ? rest : real_divide_[a](rest);
      i += static_cast<std::int64_t>(rest - q * static_cast<std::uint32_t>(extent_[a]) + halo) * stride_[a];
      rest = q;
    }
    return static_cast<site_index>(i + static_cast<std::int64_t>(rest + halo) * stride_[Dim - 1]);
  }

  [[nodiscard]] bool inside(const coord<Dim>& c) const noexcept {
    for (std::size_t a = 0; a < Dim; ++a)
      if (c[a] < 0 || c[a] >= extent_[a]) return false;
    return true;
  }

  /// Wraps periodic axes into [0, extent); bounded axes are left as they are.
  [[nodiscard]] coord<Dim> wrap(coord<Dim> c) const noexcept {
    for (std::size_t a = 0; a < Dim; ++a)
      if (periodic(a)) c[a] = ((c[a] % extent_[a]) + extent_[a]) % extent_[a];
    return c;
  }

  [[nodiscard]] std::int64_t linear_offset(const offset<Dim>& o) const noexcept {
    std::int64_t d = 0;
    for (std::size_t a = 0; a < Dim; ++a) d += static_cast<std::int64_t>(o[a]) * stride_[a];
    return d;
  }

  /// Linear offsets of a stencil in this layout, in the stencil's order.
  template <std::size_t N>
  [[nodiscard]] std::array<std::int32_t, N> linear_offsets(
      const std::array<offset<Dim>, N>& st) const noexcept {
    std::array<std::int32_t, N> out{};
    for (std::size_t k = 0; k < N; ++k) out[k] = static_cast<std::int32_t>(linear_offset(st[k]));
    return out;
  }

 private:
  /// Exact division of any 32-bit value by a fixed divisor with one wide multiply
  /// (Lemire, Kaser & Kurz 2019): coordinates are computed on every accepted copy.
  struct divisor {
    std::uint64_t m = 0;
    divisor() = default;
    explicit divisor(std::uint32_t d) : m(~std::uint64_t{0} / d + 1) {}
    std::uint32_t operator()(std::uint32_t n) const noexcept {
      return static_cast<std::uint32_t>(detail::multiply_wide(m, n).hi);
    }
  };

  coord<Dim> extent_{};
  std::array<divisor, Dim> divide_{};       ///< by the padded extents
  std::array<divisor, Dim> real_divide_{};  ///< by the extents (unused for an extent of 1)
  coord<Dim> padded_{};
  std::array<std::int64_t, Dim> stride_{};
  std::array<boundary, Dim> bc_{};
  std::size_t storage_size_ = 0;
  std::size_t site_count_ = 0;
};

/// A piece laid out for geometry `built` (stencil offsets, per-site arrays) on a lattice of
/// geometry `lattice`: they must be the same.
template <std::size_t Dim>
void require_same_geometry(std::string_view piece, const geometry<Dim>& built, const geometry<Dim>& lattice) {
  if (!(built == lattice)) invalid_parameter(piece, "geometry", built.describe(), "the lattice's, " + lattice.describe());
}

}  // namespace cellpotts
