// Reaction–diffusion of one field on the Potts lattice with CompuCell3D's DiffusionSolverFE
// semantics (MODEL.md §5):
//   explicit forward Euler, dt = dx = 1, 7-point (2·Dim-point) Laplacian;
//   n = max(1, ceil(D / 0.14)) substeps per call, with D, the decay and the secretion
//   rates divided by n; in every substep
//     1. diffusion + decay:  F ← F + D (Σ_faces F_n − 2·Dim·F) − k_d F
//     2. secretion:          F ← F + k_s on the source sites;
//   periodic axes wrap, bounded axes are no-flux (a missing neighbour counts as F itself).
// Sources are given by compartment type, optionally only on sites with a face neighbour of
// another given type (the F-actin source: lamellipodium touching the substrate).
//
// Two regions, one kernel. `full` updates every site (the reference). `restricted` updates
// only the sites where F can be non-negligible: the sites with |F| > `negligible`, the
// sources, and their face neighbours; everything else is exactly 0 and stays 0, and a site
// whose |F| falls to `negligible` or below is set to 0. The two agree to within a small
// multiple of `negligible` (default 1e-15; tested to 1e-12 on the real model).
//
// Face halos of the field are kept valid (wrapped value on periodic axes, the edge value on
// bounded ones), so the Laplacian is branch-free. Changing the field by hand between steps
// needs invalidate().
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/stencil.hpp"
#include "cellpotts/pde/field.hpp"

namespace cellpotts {

struct secretion {
  type_id type;                         ///< sites of this compartment type secrete
  double rate;                          ///< amount added per MCS
  std::optional<type_id> only_touching; ///< if set: only sites with a face neighbour of this type
};

struct diffusion_parameters {
  double diffusion = 0.0;
  double decay = 0.0;
  std::vector<secretion> sources;
  /// CompuCell3D's stability bound for the explicit 3D solver: larger D is substepped.
  double max_stable_diffusion = 0.14;
};

enum class solve_region : std::uint8_t { full, restricted };

template <std::size_t Dim>
class diffusion_solver {
 public:
  diffusion_solver(const geometry<Dim>& geo, diffusion_parameters p, solve_region region = solve_region::full,
                   double negligible = 1e-15)
      : p_(std::move(p)), region_(region), negligible_(negligible),
        faces_(geo.linear_offsets(stencil<Dim, 1>)), next_(geo.storage_size(), 0.0),
        edge_(geo.storage_size(), 0), bits_((geo.storage_size() + 63) / 64, 0) {
    if (!(p_.diffusion >= 0.0)) throw std::invalid_argument("diffusion solver: D must be >= 0");
    if (!(p_.decay >= 0.0 && p_.decay <= 1.0)) throw std::invalid_argument("diffusion solver: decay must be in [0, 1]");
    if (!(negligible_ >= 0.0)) throw std::invalid_argument("diffusion solver: negligible must be >= 0");
    substeps_ = std::max(1, static_cast<int>(std::ceil(p_.diffusion / p_.max_stable_diffusion)));
    // Face halos hold what the Laplacian must see beyond an edge: the wrapped value on a
    // periodic axis, the edge site's own value on a bounded one (no flux).
    for (std::size_t a = 0; a < Dim; ++a) {
      offset<Dim> unit{};
      unit[a] = 1;
      const std::int64_t stride = geo.linear_offset(unit), l = geo.extent(a);
      mirror_[2 * a] = static_cast<std::int32_t>(geo.periodic(a) ? l * stride : -stride);
      mirror_[2 * a + 1] = static_cast<std::int32_t>(geo.periodic(a) ? -l * stride : stride);
    }
    for (std::size_t k = 0; k < geo.site_count(); ++k) {
      const site_index s = geo.real_site(k);
      const auto c = geo.coordinate(s);
      std::uint8_t bits = 0;
      for (std::size_t a = 0; a < Dim; ++a) {
        if (c[a] == 0) bits |= static_cast<std::uint8_t>(1u << (2 * a));
        if (c[a] == geo.extent(a) - 1) bits |= static_cast<std::uint8_t>(1u << (2 * a + 1));
      }
      edge_[s] = bits;
      if (bits) edge_sites_.push_back(s);
    }
  }

  [[nodiscard]] int substeps() const noexcept { return substeps_; }
  [[nodiscard]] solve_region region() const noexcept { return region_; }
  [[nodiscard]] const diffusion_parameters& parameters() const noexcept { return p_; }
  /// Sites updated by the last substep (all real sites for the full region).
  [[nodiscard]] std::size_t last_updated() const noexcept { return last_updated_; }
  /// Call after changing the field by hand between steps: the next step re-reads it whole.
  void invalidate() noexcept { primed_ = false; }

  /// One MCS of the PDE on `f`, with the sources read from `lat` (which must track members).
  template <class Lattice>
  void step(const Lattice& lat, scalar_field<Dim>& f) {
    if (&f.values() != primed_for_ || !primed_) prime(lat, f);
    collect_sources(lat);
    const double d = p_.diffusion / substeps_, k = p_.decay / substeps_;
    for (int n = 0; n < substeps_; ++n) {
      if (region_ == solve_region::full) full_substep(lat, f, d, k);
      else restricted_substep(lat, f, d, k);
    }
  }

  /// The source sites of the last step() with their rates per MCS (not divided by substeps).
  [[nodiscard]] const std::vector<std::pair<site_index, double>>& sources() const noexcept { return source_sites_; }

 private:
  template <class Lattice>
  void prime(const Lattice& lat, scalar_field<Dim>& f) {
    std::vector<double>& cur = f.values();
    for (site_index s : edge_sites_) write(cur, s, cur[s]);
    live_.clear();
    lat.for_each_site([&](site_index s) {
      if (std::fabs(cur[s]) > negligible_) live_.push_back(s);
    });
    primed_ = true;
    primed_for_ = &f.values();
  }

  template <class Lattice>
  void collect_sources(const Lattice& lat) {
    if (!lat.tracks_members()) throw std::logic_error("diffusion solver: the lattice must track members");
    source_sites_.clear();
    for (const secretion& src : p_.sources) {
      for (std::size_t l = 0; l < lat.label_count(); ++l) {
        const auto label = static_cast<typename Lattice::label_type>(l);
        if (lat.type_of(label) != src.type) continue;
        for (site_index s : lat.members(label)) {
          if (src.only_touching && !touches(lat, s, *src.only_touching)) continue;
          source_sites_.emplace_back(s, src.rate);
        }
      }
    }
  }

  template <class Lattice>
  bool touches(const Lattice& lat, site_index s, type_id t) const noexcept {
    for (std::int32_t d : faces_)
      if (lat.type_of(lat[static_cast<site_index>(static_cast<std::int64_t>(s) + d)]) == t) return true;
    return false;
  }

  /// F + D·Laplacian − k·F at one real site, reading current values (halos valid).
  double updated(const std::vector<double>& cur, site_index s, double d, double k) const noexcept {
    const double fs = cur[s];
    double sum = 0.0;
    for (std::int32_t off : faces_) sum += cur[static_cast<site_index>(static_cast<std::int64_t>(s) + off)];
    return fs + d * (sum - static_cast<double>(2 * Dim) * fs) - k * fs;
  }

  /// Stores v at real site s and in the face halos that mirror it.
  void write(std::vector<double>& v, site_index s, double value) const noexcept {
    v[s] = value;
    for (std::uint8_t bits = edge_[s]; bits; bits &= static_cast<std::uint8_t>(bits - 1)) {
      const int b = std::countr_zero(bits);
      v[static_cast<site_index>(static_cast<std::int64_t>(s) + mirror_[b])] = value;
    }
  }

  template <class Lattice>
  void full_substep(const Lattice& lat, scalar_field<Dim>& f, double d, double k) {
    std::vector<double>& cur = f.values();
    const auto& geo = lat.geo();
    for_each_row(geo, [&](site_index row) {
      for (int x = 0; x < geo.extent(0); ++x) next_[row + x] = updated(cur, row + x, d, k);
    });
    for (const auto& [s, rate] : source_sites_) next_[s] += rate / substeps_;
    for (site_index s : edge_sites_) write(next_, s, next_[s]);
    f.swap_storage(next_);
    primed_for_ = &f.values();
    last_updated_ = geo.site_count();
  }

  template <class Lattice>
  void restricted_substep(const Lattice& lat, scalar_field<Dim>& f, double d, double k) {
    std::vector<double>& cur = f.values();
    // Candidates: live sites and sources with their face neighbours, deduplicated in a
    // bitmap and read back in storage order, so the kernel streams through memory.
    auto mark = [&](site_index s) { bits_[s >> 6] |= std::uint64_t{1} << (s & 63); };
    auto mark_with_neighbours = [&](site_index s) {
      mark(s);
      const bool edge = edge_[s] != 0;
      for (std::int32_t off : faces_) {
        const auto raw = static_cast<site_index>(static_cast<std::int64_t>(s) + off);
        if (!edge) {
          mark(raw);
          continue;
        }
        const site_index n = lat.canonical(raw);
        if (lat[n] != Lattice::outside) mark(n);
      }
    };
    for (site_index s : live_) mark_with_neighbours(s);
    for (const auto& src : source_sites_) mark_with_neighbours(src.first);
    candidates_.clear();
    for (std::size_t w = 0; w < bits_.size(); ++w) {
      for (std::uint64_t word = bits_[w]; word; word &= word - 1)
        candidates_.push_back(static_cast<site_index>(w * 64 + static_cast<std::size_t>(std::countr_zero(word))));
      bits_[w] = 0;
    }
    for (site_index c : candidates_) next_[c] = updated(cur, c, d, k);
    for (const auto& [s, rate] : source_sites_) next_[s] += rate / substeps_;
    live_.clear();
    for (site_index c : candidates_) {
      const double v = next_[c];
      const bool live = std::fabs(v) > negligible_;
      write(cur, c, live ? v : 0.0);
      if (live) live_.push_back(c);
    }
    last_updated_ = candidates_.size();
  }

  /// Calls row(index of (0, y, z, …)) for every row of real sites along axis 0.
  template <class F>
  static void for_each_row(const geometry<Dim>& geo, F&& row) {
    coord<Dim> c{};
    for (;;) {
      row(geo.index(c));
      std::size_t a = 1;
      while (a < Dim && ++c[a] == geo.extent(a)) c[a++] = 0;
      if (a == Dim) return;
    }
  }

  diffusion_parameters p_;
  solve_region region_;
  double negligible_;
  int substeps_ = 1;
  std::array<std::int32_t, 2 * Dim> faces_;
  std::vector<double> next_;
  bool primed_ = false;
  std::vector<std::uint8_t> edge_;     ///< per real site: bit 2a low edge of axis a, 2a+1 high edge
  std::array<std::int32_t, 2 * Dim> mirror_{};
  std::vector<site_index> edge_sites_;
  const std::vector<double>* primed_for_ = nullptr;
  std::vector<std::uint64_t> bits_;      ///< candidate bitmap over the storage
  std::vector<site_index> candidates_;
  std::vector<site_index> live_;         ///< sites with |F| > negligible after the last substep
  std::vector<std::pair<site_index, double>> source_sites_;
  std::size_t last_updated_ = 0;
};

}  // namespace cellpotts
