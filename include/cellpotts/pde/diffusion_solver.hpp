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
// multiple of `negligible` (tested on the real model).
#pragma once

#include <algorithm>
#include <array>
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
                   double negligible = 1e-30)
      : p_(std::move(p)), region_(region), negligible_(negligible),
        faces_(geo.linear_offsets(stencil<Dim, 1>)), next_(geo.storage_size(), 0.0),
        marked_(geo.storage_size(), 0) {
    if (!(p_.diffusion >= 0.0)) throw std::invalid_argument("diffusion solver: D must be >= 0");
    if (!(p_.decay >= 0.0 && p_.decay <= 1.0)) throw std::invalid_argument("diffusion solver: decay must be in [0, 1]");
    if (!(negligible_ >= 0.0)) throw std::invalid_argument("diffusion solver: negligible must be >= 0");
    substeps_ = std::max(1, static_cast<int>(std::ceil(p_.diffusion / p_.max_stable_diffusion)));
  }

  [[nodiscard]] int substeps() const noexcept { return substeps_; }
  [[nodiscard]] solve_region region() const noexcept { return region_; }
  [[nodiscard]] const diffusion_parameters& parameters() const noexcept { return p_; }
  /// Sites updated by the last substep (all real sites for the full region).
  [[nodiscard]] std::size_t last_updated() const noexcept { return last_updated_; }

  /// One MCS of the PDE on `f`, with the sources read from `lat` (which must track members).
  template <class Lattice>
  void step(const Lattice& lat, scalar_field<Dim>& f) {
    collect_sources(lat);
    const double d = p_.diffusion / substeps_, k = p_.decay / substeps_;
    for (int n = 0; n < substeps_; ++n) {
      if (region_ == solve_region::full) full_substep(lat, f, d, k);
      else restricted_substep(lat, f, d, k);
    }
  }

  /// The source sites of the last step() with their rates per MCS (not divided by substeps).
  [[nodiscard]] const std::vector<std::pair<site_index, double>>& sources() const noexcept { return source_sites_; }

  /// Sites the restricted region considers live after the last step.
  [[nodiscard]] const std::vector<site_index>& active_sites() const noexcept { return active_; }

 private:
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

  /// F + D·Laplacian − k·F at one real site, reading the current values.
  template <class Lattice>
  double updated(const Lattice& lat, const std::vector<double>& cur, site_index s, double d, double k) const noexcept {
    const double fs = cur[s];
    double lap = 0.0;
    for (std::int32_t off : faces_) {
      const site_index n = lat.canonical(static_cast<site_index>(static_cast<std::int64_t>(s) + off));
      if (lat[n] != Lattice::outside) lap += cur[n] - fs;  // beyond a bounded axis: no flux
    }
    return fs + d * lap - k * fs;
  }

  template <class Lattice>
  void full_substep(const Lattice& lat, scalar_field<Dim>& f, double d, double k) {
    std::vector<double>& cur = f.values();
    const auto& geo = lat.geo();
    for_each_row(geo, [&](site_index row) {
      for (int x = 0; x < geo.extent(0); ++x) next_[row + x] = updated(lat, cur, row + x, d, k);
    });
    for (const auto& [s, rate] : source_sites_) next_[s] += rate / substeps_;
    f.swap_storage(next_);
    last_updated_ = geo.site_count();
  }

  template <class Lattice>
  void restricted_substep(const Lattice& lat, scalar_field<Dim>& f, double d, double k) {
    std::vector<double>& cur = f.values();
    if (!primed_) {
      // Whatever the field holds at the first step (a restart, a user's initial profile).
      active_.clear();
      lat.for_each_site([&](site_index s) { if (std::fabs(cur[s]) > negligible_) active_.push_back(s); });
      primed_ = true;
    }
    candidates_.clear();
    auto mark_with_neighbours = [&](site_index s) {
      mark(s);
      for (std::int32_t off : faces_) {
        const site_index n = lat.canonical(static_cast<site_index>(static_cast<std::int64_t>(s) + off));
        if (lat[n] != Lattice::outside) mark(n);
      }
    };
    for (site_index s : active_) mark_with_neighbours(s);
    for (const auto& src : source_sites_) mark_with_neighbours(src.first);
    for (site_index c : candidates_) next_[c] = updated(lat, cur, c, d, k);
    for (const auto& [s, rate] : source_sites_) next_[s] += rate / substeps_;
    active_.clear();
    for (site_index c : candidates_) {
      marked_[c] = 0;
      const double v = next_[c];
      if (std::fabs(v) > negligible_) {
        cur[c] = v;
        active_.push_back(c);
      } else {
        cur[c] = 0.0;
      }
    }
    last_updated_ = candidates_.size();
  }

  void mark(site_index s) {
    if (marked_[s]) return;
    marked_[s] = 1;
    candidates_.push_back(s);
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
  std::vector<std::uint8_t> marked_;
  std::vector<site_index> candidates_;
  std::vector<site_index> active_;
  std::vector<std::pair<site_index, double>> source_sites_;
  std::size_t last_updated_ = 0;
};

}  // namespace cellpotts
