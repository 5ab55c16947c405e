// Interface (contact) energy over a neighbour stencil: the canonical, fully documented term.
//
//   E = ½ Σ_sites Σ_{n in stencil, inside} J(σ(s), σ(n))
//   J(a, a) = 0; J(a, b) = J_internal[type a][type b] when a and b are compartments of one
//   cell, J_external[type a][type b] otherwise (different cells, medium, frozen walls).
//
// ΔE of a copy (CC3D's ContactEnergy): Σ over the stencil neighbours n of the target of
// J(new, n) − J(old, n). Each bond is counted once; sites beyond a bounded axis hold the
// reserved `outside` label, whose J is zero, so they contribute nothing; frozen sites count.
// J is set per type pair; the hot path reads it per label pair from a dense cache (few
// labels) or from per-type rows and the labels' cell ids (many cells).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellpotts/hamiltonian/copy_attempt.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts {

template <std::size_t Dim, int Order = 4>
class interface_energy {
 public:
  static constexpr auto offsets = stencil<Dim, Order>;
  static constexpr int order = Order;
  /// Up to this many labels ΔE reads a dense label-pair table (at most 128² doubles).
  static constexpr std::size_t max_dense_labels = 128;

  /// `type_count` must cover every type of the lattice (lattice::type_count()).
  interface_energy(const geometry<Dim>& geo, std::size_t type_count)
      : types_(type_count), external_(type_count * type_count, 0.0), internal_(type_count * type_count, 0.0),
        linear_(geo.linear_offsets(offsets)) {}

  void set_external(type_id a, type_id b, double j) { set(external_, a, b, j); }
  void set_internal(type_id a, type_id b, double j) { set(internal_, a, b, j); }
  [[nodiscard]] double external(type_id a, type_id b) const { return external_[cell(a, b)]; }
  [[nodiscard]] double internal(type_id a, type_id b) const { return internal_[cell(a, b)]; }

  /// J between two labels.
  template <class Lattice>
  [[nodiscard]] double pair(const Lattice& lat, typename Lattice::label_type a,
                            typename Lattice::label_type b) const noexcept {
    if (a == b) return 0.0;
    const auto& ia = lat.info(a);
    const auto& ib = lat.info(b);
    const bool cluster = ia.cell == ib.cell && ia.cell != environment;
    return (cluster ? internal_ : external_)[index_of(ia.type) * types_ + index_of(ib.type)];
  }

  template <class Lattice>
  [[nodiscard]] double delta(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    const auto* site = lat.data() + a.target;
    if (lat.label_count() <= max_dense_labels) {
      // Few labels (the paper has 6): a dense label-pair table, one load per neighbour.
      refresh_dense(lat);
      const double* jn = dense_.data() + a.new_label * dense_labels_;
      const double* jo = dense_.data() + a.old_label * dense_labels_;
      double e = 0.0;
#pragma GCC unroll 32
      for (std::int32_t d : linear_) {
        const auto m = site[d];
        e += jn[m] - jo[m];
      }
      return e;
    }
    const label_info* info = lat.info_data();
    const side n = side_of(info, a.new_label);
    const side o = side_of(info, a.old_label);
    double e = 0.0;
    for (std::int32_t d : linear_) {
      const auto m = site[d];
      const label_info& im = info[m];
      e += n.energy(m, im, a.new_label) - o.energy(m, im, a.old_label);
    }
    return e;
  }

  /// Brute-force total over every bond of the lattice (the oracle for delta()).
  template <class Lattice>
  [[nodiscard]] double total(const Lattice& lat) const {
    double e = 0.0;
    const auto* labels = lat.data();
    lat.for_each_site([&](site_index s) {
      for (std::int32_t d : linear_) e += pair(lat, labels[s], labels[static_cast<std::int64_t>(s) + d]);
    });
    return 0.5 * e;
  }

  /// Number of stencil bonds between labels a and b (an interface area in bond units).
  template <class Lattice>
  [[nodiscard]] std::int64_t contact_bonds(const Lattice& lat, typename Lattice::label_type a,
                                           typename Lattice::label_type b) const {
    std::int64_t k = 0;
    const auto* labels = lat.data();
    lat.for_each_site([&](site_index s) {
      if (labels[s] != a) return;
      for (std::int32_t d : linear_) k += labels[static_cast<std::int64_t>(s) + d] == b;
    });
    return k;
  }

 private:
  /// One side of the copy (the new or the old label) with its rows of J pre-selected.
  struct side {
    const double* external_row;
    const double* internal_row;
    cell_id cell;
    bool clustered;
    template <class L>
    double energy(L m, const label_info& im, L self) const noexcept {
      const bool cluster = clustered && im.cell == cell;
      const double j = (cluster ? internal_row : external_row)[index_of(im.type)];
      return m == self ? 0.0 : j;
    }
  };

  template <class L>
  side side_of(const label_info* info, L l) const noexcept {
    const label_info& i = info[l];
    const std::size_t row = index_of(i.type) * types_;
    return {external_.data() + row, internal_.data() + row, i.cell, i.cell != environment};
  }

  [[nodiscard]] std::size_t cell(type_id a, type_id b) const {
    if (index_of(a) >= types_ || index_of(b) >= types_) throw std::out_of_range("interface_energy: type out of range");
    return index_of(a) * types_ + index_of(b);
  }
  void set(std::vector<double>& table, type_id a, type_id b, double j) {
    if (a == outside_type || b == outside_type)
      throw std::invalid_argument("interface_energy: the outside type has no interface energy");
    table[cell(a, b)] = j;
    table[cell(b, a)] = j;
    dense_labels_ = 0;  // stale
  }

  /// Rebuilds the label-pair table when labels were added or J changed. Labels never
  /// change cell or type once created, so the label count is the whole key.
  template <class Lattice>
  void refresh_dense(const Lattice& lat) const {
    const std::size_t n = lat.label_count();
    if (n == dense_labels_) return;
    dense_.resize(n * n);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b)
        dense_[a * n + b] = pair(lat, static_cast<typename Lattice::label_type>(a), static_cast<typename Lattice::label_type>(b));
    dense_labels_ = n;
  }

  std::size_t types_;
  std::vector<double> external_;
  std::vector<double> internal_;
  std::array<std::int32_t, offsets.size()> linear_;
  // Cache of J by label pair, filled on first use (a term object serves one sweep at a time).
  mutable std::vector<double> dense_;
  mutable std::size_t dense_labels_ = 0;
};

}  // namespace cellpotts
