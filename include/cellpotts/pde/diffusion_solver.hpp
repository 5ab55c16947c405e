// Reaction–diffusion of one field on the Potts lattice with CompuCell3D's DiffusionSolverFE
// semantics (docs/model.md §5):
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
        edge_(geo.storage_size(), 0), bits_((geo.storage_size() + 63) / 64, 0), live_bits_(bits_.size(), 0),
        real_bits_(bits_.size(), 0), edge_bits_(bits_.size(), 0), fresh_bits_(bits_.size(), 0), stale_bits_(bits_.size(), 0),
        source_rate_(geo.storage_size(), 0.0) {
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
      if (bits) edge_sites_.push_back(s), set_bit(edge_bits_, s);
      set_bit(real_bits_, s);
    }
    for (std::size_t a = 0; a < Dim; ++a)
      if (geo.periodic(a)) periodic_edges_ |= static_cast<std::uint8_t>(3u << (2 * a));
    std::int64_t widest = 0;
    for (std::int32_t off : faces_) widest = std::max<std::int64_t>(widest, off > 0 ? off : -off);
    reach_words_ = static_cast<std::size_t>(widest / 64 + 2);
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
    std::fill(live_bits_.begin(), live_bits_.end(), 0);
    std::fill(stale_bits_.begin(), stale_bits_.end(), 0);
    std::fill(fresh_bits_.begin(), fresh_bits_.end(), 0);
    std::fill(next_.begin(), next_.end(), 0.0);  // the second buffer: exactly 0 off the live set
    edge_live_.clear();
    live_lo_ = live_bits_.size();
    live_hi_ = 0;
    stale_lo_ = 1;
    stale_hi_ = 0;
    lat.for_each_site([&](site_index s) {
      if (std::fabs(cur[s]) <= negligible_) {
        // The restricted solve's rule from the start: otherwise a tiny value left here
        // would sit in a buffer that no later substep updates or clears.
        if (region_ == solve_region::restricted && cur[s] != 0.0) write(cur, s, 0.0);
        return;
      }
      set_bit(live_bits_, s);
      note_word(s);
      if (edge_[s] & periodic_edges_) edge_live_.push_back(s);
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
    const double* p = cur.data() + s;
    const double fs = *p;
    double sum = 0.0;
#pragma GCC unroll 6
    for (std::int32_t off : faces_) sum += p[off];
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
    const std::vector<double>& cur = f.values();
    // Candidates = (live sites ∪ sources) and their face neighbours: a dilation of the live
    // bitmap by the face offsets, done word-wise over the storage index. Neighbours across a
    // periodic edge land in the halo; those few are marked at their real site instead, and
    // halo bits are masked off.
    for (const auto& [src, rate] : source_sites_) {
      set_bit(live_bits_, src);
      note_word(src);
      source_rate_[src] += rate / substeps_;
      if (edge_[src] & periodic_edges_) edge_live_.push_back(src);
    }
    if (live_lo_ > live_hi_) {
      last_updated_ = 0;
      return;
    }
    const std::size_t lo = live_lo_ > reach_words_ ? live_lo_ - reach_words_ : 0;
    const std::size_t hi = std::min(bits_.size() - 1, live_hi_ + reach_words_);
    for (std::size_t w = lo; w <= hi; ++w) bits_[w] = live_bits_[w];
    for (std::int32_t off : faces_) dilate(off, lo, hi);
    for (site_index s : edge_live_)
      for (std::int32_t off : faces_) {
        const site_index n = lat.canonical(static_cast<site_index>(static_cast<std::int64_t>(s) + off));
        if (lat[n] != Lattice::outside) set_bit(bits_, n);
      }
    edge_live_.clear();
    // One pass: the new value of every candidate goes straight into the other buffer,
    // already secreted and cut at `negligible`; the two buffers are swapped at the end.
    std::size_t updated_sites = 0;
    std::size_t new_lo = bits_.size(), new_hi = 0;
    double* out = next_.data();
    for (std::size_t w = lo; w <= hi; ++w) {
      const std::uint64_t word = bits_[w] & real_bits_[w];
      if (!word) continue;
      std::uint64_t live = 0;  // the word's new live set, stored whole
      for (std::uint64_t rest = word; rest; rest &= rest - 1) {
        const int bit = std::countr_zero(rest);
        const auto c = static_cast<site_index>(w * 64 + static_cast<std::size_t>(bit));
        const double v = updated(cur, c, d, k) + source_rate_[c];
        const bool keep = std::fabs(v) > negligible_;
        out[c] = keep ? v : 0.0;
        live |= static_cast<std::uint64_t>(keep) << bit;
        ++updated_sites;
      }
      fresh_bits_[w] = live;
      if (live) {
        new_lo = std::min(new_lo, w);
        new_hi = std::max(new_hi, w);
      }
      // The few sites on an edge: their face halos, and the periodic ones' neighbours next time.
      for (std::uint64_t e = word & edge_bits_[w]; e; e &= e - 1) {
        const int bit = std::countr_zero(e);
        const auto c = static_cast<site_index>(w * 64 + static_cast<std::size_t>(bit));
        write(next_, c, out[c]);
        if ((live >> bit & 1u) && (edge_[c] & periodic_edges_)) edge_live_.push_back(c);
      }
    }
    for (const auto& src : source_sites_) source_rate_[src.first] = 0.0;
    // The other buffer still holds the values of two substeps ago where they were not
    // candidates now: set those to 0, so that it is exactly 0 off the live set.
    for (std::size_t w = stale_lo_; w <= stale_hi_ && w < bits_.size(); ++w) {
      const std::uint64_t inside = (w >= lo && w <= hi) ? bits_[w] : 0;
      for (std::uint64_t word = stale_bits_[w] & ~inside & real_bits_[w]; word; word &= word - 1)
        write(next_, static_cast<site_index>(w * 64 + static_cast<std::size_t>(std::countr_zero(word))), 0.0);
      stale_bits_[w] = 0;
    }
    // Rotate: the input's nonzero set becomes the stale set of the buffer it turns into.
    std::swap(stale_bits_, live_bits_);
    stale_lo_ = live_lo_;
    stale_hi_ = live_hi_;
    std::swap(live_bits_, fresh_bits_);
    live_lo_ = new_lo;
    live_hi_ = new_hi;
    f.swap_storage(next_);
    last_updated_ = updated_sites;
  }

  static void set_bit(std::vector<std::uint64_t>& b, site_index s) noexcept { b[s >> 6] |= std::uint64_t{1} << (s & 63); }
  void note_word(site_index s) noexcept {
    live_lo_ = std::min<std::size_t>(live_lo_, s >> 6);
    live_hi_ = std::max<std::size_t>(live_hi_, s >> 6);
  }

  /// bits_ |= live_bits_ shifted by `off` sites (site s live → s + off a candidate), words lo..hi.
  void dilate(std::int32_t off, std::size_t lo, std::size_t hi) noexcept {
    const std::size_t n = bits_.size();
    const std::size_t q = static_cast<std::size_t>(off > 0 ? off : -off) / 64;
    const unsigned r = static_cast<unsigned>((off > 0 ? off : -off) % 64);
    for (std::size_t w = lo; w <= hi; ++w) {
      std::uint64_t v = 0;
      if (off > 0) {
        if (w >= q) v |= live_bits_[w - q] << r;
        if (r && w >= q + 1) v |= live_bits_[w - q - 1] >> (64 - r);
      } else {
        if (w + q < n) v |= live_bits_[w + q] >> r;
        if (r && w + q + 1 < n) v |= live_bits_[w + q + 1] << (64 - r);
      }
      bits_[w] |= v;
    }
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
  std::vector<std::uint64_t> bits_;       ///< candidates of the current substep
  std::vector<std::uint64_t> live_bits_;  ///< sites with |F| > negligible (and this step's sources)
  std::vector<std::uint64_t> real_bits_;  ///< real sites (halo sites are never updated)
  std::vector<std::uint64_t> edge_bits_;  ///< real sites on an edge (their face halos mirror them)
  std::vector<std::uint64_t> fresh_bits_; ///< live set being built by the current substep
  std::vector<std::uint64_t> stale_bits_; ///< nonzero sites of the second buffer (restricted)
  std::size_t stale_lo_ = 1, stale_hi_ = 0;
  std::vector<double> source_rate_;       ///< secretion per substep at each source site, else 0
  std::vector<site_index> edge_live_;     ///< live sites on a periodic edge
  std::size_t live_lo_ = 1, live_hi_ = 0; ///< word range holding live bits (empty when lo > hi)
  std::size_t reach_words_ = 1;           ///< words a face offset can shift a bit by, plus one
  std::uint8_t periodic_edges_ = 0;       ///< edge_ bits of the periodic axes
  std::vector<std::pair<site_index, double>> source_sites_;
  std::size_t last_updated_ = 0;
};

}  // namespace cellpotts
