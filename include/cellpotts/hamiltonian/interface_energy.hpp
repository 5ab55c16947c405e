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
// labels), or, through per-label type and cell tables, from a table of J differences per
// pair of types (many one-label cells, up to 16 types) or from per-type rows: no cliff in
// cost, and no limit on the number of labels.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/hamiltonian/copy_attempt.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts {

template <std::size_t Dim, int Order = 4>
class interface_energy {
 public:
  static constexpr auto offsets = stencil<Dim, Order>;
  static constexpr int order = Order;
  /// Up to this many labels ΔE reads a dense label-pair table: at most 224² doubles (392 KB,
  /// within a core's L2), one load per neighbour; beyond, per-type tables (below).
  static constexpr std::size_t max_dense_labels = 224;
  /// Beyond, in a tissue of one-label cells with up to this many types, ΔE reads one
  /// precomputed J difference per bond (9·16³ doubles at most, 288 KB, of which one ΔE reads
  /// 9·types); otherwise two J per bond from per-type rows.
  static constexpr std::size_t max_difference_types = 16;

  /// `type_count` must cover every type of the lattice (lattice::type_count()).
  interface_energy(const geometry<Dim>& geo, std::size_t type_count)
      : types_(require_types(type_count)), external_(type_count * type_count, 0.0), internal_(type_count * type_count, 0.0),
        linear_(geo.linear_offsets(offsets)), geo_(geo) {}

  /// The table must cover every type of the lattice and be laid out for its geometry
  /// (metropolis checks it when it is assembled and whenever the lattice's types change).
  template <class Lattice>
  void check(const Lattice& lat) const {
    require_types_covered("interface_energy", types_, lat.type_count());
    require_same_geometry("interface_energy", geo_, lat.geo());
  }
  [[nodiscard]] std::size_t type_count() const noexcept { return types_; }

  void set_external(type_id a, type_id b, double j) { set(external_, a, b, j); }
  void set_internal(type_id a, type_id b, double j) { set(internal_, a, b, j); }
  [[nodiscard]] double external(type_id a, type_id b) const { return external_[cell(a, b)]; }
  [[nodiscard]] double internal(type_id a, type_id b) const { return internal_[cell(a, b)]; }

  /// True when ΔE may sum its bonds in any order (every J a small dyadic number: see
  /// sum_bonds); the many-label path then does.
  [[nodiscard]] bool sums_in_any_order() const noexcept { return any_order_; }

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

  /// The table delta() will read, made current (before blocks of a sweep run at once).
  template <class Lattice>
  void prepare(const Lattice& lat) const {
    if (lat.label_count() <= max_dense_labels) refresh_dense(lat);
    else refresh_rows(lat);
  }

  template <class Lattice>
  [[nodiscard]] double delta(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    const auto* site = lat.data() + a.target;
    if (lat.label_count() <= max_dense_labels) {
      // Few labels (the paper has 6): a dense label-pair table, one load per neighbour.
      refresh_dense(lat);
      const double* jn = dense_.data() + a.new_label * dense_stride_;
      const double* jo = dense_.data() + a.old_label * dense_stride_;
      const auto bond = [&](std::int32_t d) {
        const auto m = site[d];
        return jn[m] - jo[m];
      };
      // In stencil order whatever J: a second, reordered copy of this loop cost the paper's
      // cell more than it saved cellsort_2D (docs/benchmarks.md).
      return sum_bonds<false>(bond);
    }
    // Many labels (tissues): J per type, read through per-label type and cell tables.
    // `group` is the cell id for a cell's labels and a per-label id for the environment's,
    // so that group(m) == group(new) means "same cluster". A neighbour's relation to a label
    // is 0 (another cluster), 1 (same cluster, another label) or 2 (same label), computed by
    // arithmetic, not by branches, which a boundary site's mixed neighbours would mispredict.
    refresh_rows(lat);
    const std::uint8_t* ty = type_of_.data();
    const auto ln = a.new_label, lo = a.old_label;
    if (groups_are_labels_ && !differences_.empty()) {
      // Every cell has one label (cellsort): same cluster ⇔ same label, so m's relation to a
      // label is 2 (m is it) or 0, and J(new, m) − J(old, m) is read, precomputed, from the
      // block of this (type new, type old) pair: one load per bond, no group loads. (The
      // block's unused relation 1 keeps a layout that measured faster than a packed one:
      // docs/benchmarks.md, seventh round.)
      const double* dr = differences_.data() + (ty[ln] * types_ + ty[lo]) * 9 * types_;
      const auto bond = [&](std::int32_t d) {
        const auto m = site[d];
        return dr[9 * std::size_t{ty[m]} + 3 * 2 * static_cast<std::size_t>(m == ln) + 2 * static_cast<std::size_t>(m == lo)];
      };
      return any_order_ ? sum_bonds<true>(bond) : sum_bonds<false>(bond);
    }
    // Otherwise each type's row block holds its external J, its internal J and zeros, by relation.
    const std::uint32_t* grp = group_of_.data();
    const std::uint32_t gn = grp[ln], go = grp[lo];
    const auto relation = [](bool same_cluster, bool same_label) {
      return static_cast<std::size_t>(same_cluster) + static_cast<std::size_t>(same_label);
    };
    const double* rn = rows_.data() + ty[ln] * 3 * types_;
    const double* ro = rows_.data() + ty[lo] * 3 * types_;
    const auto bond = [&](std::int32_t d) {
      const auto m = site[d];
      const std::size_t t = ty[m];
      const std::uint32_t g = grp[m];
      return rn[t + types_ * relation(g == gn, m == ln)] - ro[t + types_ * relation(g == go, m == lo)];
    };
    return any_order_ ? sum_bonds<true>(bond) : sum_bonds<false>(bond);
  }

  /// Brute-force total over every bond of the lattice (the oracle for delta()).
  template <class Lattice>
  [[nodiscard]] double total(const Lattice& lat) const {
    return total_over(lat, plane_window{});
  }
  /// The share of total() of the sites in the planes of `planes` (each bond half from either
  /// end): shares of disjoint planes add up to total() — a distributed run sums its processes'
  /// (each reads its ghost planes; tissue::summed_total_energy).
  template <class Lattice>
  [[nodiscard]] double total_over(const Lattice& lat, const plane_window& planes) const {
    double e = 0.0;
    const auto* labels = lat.data();
    lat.for_each_site_of(planes, [&](site_index s) {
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
  [[nodiscard]] std::size_t cell(type_id a, type_id b) const {
    if (index_of(a) >= types_ || index_of(b) >= types_) throw std::out_of_range("interface_energy: type out of range");
    return index_of(a) * types_ + index_of(b);
  }
  /// Σ over the stencil of bond(d), in stencil order; or, when every J is a small dyadic
  /// number (any_order_), in four interleaved partial sums, which is the same double: every
  /// partial sum of such terms is exactly representable, so both orders give the exact sum.
  /// (Both start from +0, so neither can return −0.) Four chains of additions instead of one
  /// dependent chain (docs/benchmarks.md).
  template <bool AnyOrder, class Bond>
  [[nodiscard, gnu::always_inline]] double sum_bonds(Bond&& bond) const noexcept {
    if constexpr (AnyOrder) {
      std::array<double, 4> part{};
#pragma GCC unroll 32
      for (std::size_t i = 0; i < linear_.size(); ++i) part[i % 4] += bond(linear_[i]);
      return (part[0] + part[1]) + (part[2] + part[3]);
    } else {
      double e = 0.0;
#pragma GCC unroll 32
      for (std::int32_t d : linear_) e += bond(d);
      return e;
    }
  }
  /// True when every J is k/dyadic_scale with |J| ≤ dyadic_scale = 2^16 (integers, halves, …,
  /// the tissue demos' 2, 11, 16): then any sum of up to 2·max_bonds differences of them is a
  /// multiple of 2^−16 below 2^24 in magnitude, 40 significant bits, exact in a double.
  static constexpr double dyadic_scale = 0x1p16;
  static constexpr std::size_t max_bonds = 64;
  static_assert(offsets.size() <= max_bonds);
  [[nodiscard]] bool all_small_dyadic() const noexcept {
    const auto dyadic = [](double j) {
      const double scaled = j * dyadic_scale;  // exact: a power of two
      return std::fabs(j) <= dyadic_scale && scaled == std::trunc(scaled);
    };
    return std::all_of(external_.begin(), external_.end(), dyadic) && std::all_of(internal_.begin(), internal_.end(), dyadic);
  }

  void set(std::vector<double>& table, type_id a, type_id b, double j) {
    if (a == outside_type || b == outside_type)
      throw std::invalid_argument("interface_energy: the outside type has no interface energy");
    require_finite("interface_energy", "J", j);
    j += 0.0;  // −0 → +0 (one zero: the partial sums' argument needs no sign of zero)
    table[cell(a, b)] = j;
    table[cell(b, a)] = j;
    any_order_ = all_small_dyadic();
    dense_labels_ = 0;  // stale
    rows_.assign(3 * types_ * types_, 0.0);
    for (std::size_t x = 0; x < types_; ++x)
      for (std::size_t y = 0; y < types_; ++y) {
        rows_[3 * types_ * x + y] = external_[x * types_ + y];
        rows_[3 * types_ * x + types_ + y] = internal_[x * types_ + y];
      }
    if (types_ > max_difference_types) return;
    // The same subtraction of the same two J as the rows path makes: the same double per bond.
    differences_.assign(9 * types_ * types_ * types_, 0.0);
    for (std::size_t x = 0; x < types_; ++x)
      for (std::size_t y = 0; y < types_; ++y)
        for (std::size_t t = 0; t < types_; ++t)
          for (std::size_t rn = 0; rn < 3; ++rn)
            for (std::size_t ro = 0; ro < 3; ++ro)
              differences_[(x * types_ + y) * 9 * types_ + 9 * t + 3 * rn + ro] =
                  rows_[3 * types_ * x + types_ * rn + t] - rows_[3 * types_ * y + types_ * ro + t];
  }

  /// Keeps the label-pair table current when labels were added, released or reused (the
  /// lattice's label version) or J changed. Labels added or changed (division, death, reuse)
  /// refresh only their own row and column, so a tissue that divides often does not pay n²
  /// per division; J changes and growth past the row stride rebuild the table.
  template <class Lattice>
  void refresh_dense(const Lattice& lat) const {
    if (lat.label_count() != dense_labels_ || lat.label_version() != dense_version_) rebuild_dense(lat);
  }
  // Out of line: the rebuilds are rare, and kept out of delta() they leave its registers and
  // its code layout to the hot path.
  template <class Lattice>
  [[gnu::noinline, gnu::cold]] void rebuild_dense(const Lattice& lat) const {
    const std::size_t n = lat.label_count();
    using label = typename Lattice::label_type;
    const auto fill = [&](std::size_t x) {  // row and column of label x
      for (std::size_t b = 0; b < n; ++b) {
        dense_[x * dense_stride_ + b] = pair(lat, static_cast<label>(x), static_cast<label>(b));
        dense_[b * dense_stride_ + x] = pair(lat, static_cast<label>(b), static_cast<label>(x));
      }
    };
    const bool rebuild = dense_labels_ == 0 || n < dense_labels_ || n > dense_stride_;
    if (rebuild) {
      dense_stride_ = std::min(max_dense_labels, std::max<std::size_t>(n + n / 2, 16));
      dense_.assign(dense_stride_ * dense_stride_, 0.0);
      dense_info_.clear();
    }
    const std::size_t known = dense_info_.size();
    dense_info_.resize(n);
    for (std::size_t x = 0; x < n; ++x) {
      const auto& i = lat.info(static_cast<label>(x));
      const std::pair<std::uint32_t, std::uint32_t> key{index_of(i.cell), static_cast<std::uint32_t>(index_of(i.type))};
      if (x < known && dense_info_[x] == key) continue;
      dense_info_[x] = key;
      fill(x);
    }
    dense_labels_ = n;
    dense_version_ = lat.label_version();
  }

  /// Rebuilds the per-label type and group tables when labels were added.
  template <class Lattice>
  void refresh_rows(const Lattice& lat) const {
    if (lat.label_count() != row_labels_ || lat.label_version() != row_version_) rebuild_rows(lat);
  }
  template <class Lattice>
  [[gnu::noinline, gnu::cold]] void rebuild_rows(const Lattice& lat) const {
    const std::size_t n = lat.label_count();
    type_of_.resize(n);
    group_of_.resize(n);
    for (std::size_t l = 0; l < n; ++l) {
      const auto& i = lat.info(static_cast<typename Lattice::label_type>(l));
      type_of_[l] = static_cast<std::uint8_t>(index_of(i.type));
      group_of_[l] = i.cell == environment ? 0x80000000u | static_cast<std::uint32_t>(l) : index_of(i.cell);
    }
    std::vector<std::uint32_t> groups = group_of_;
    std::sort(groups.begin(), groups.end());
    groups_are_labels_ = std::adjacent_find(groups.begin(), groups.end()) == groups.end();
    row_labels_ = n;
    row_version_ = lat.label_version();
  }

  static std::size_t require_types(std::size_t n) {
    // medium and outside at least; type ids are 8-bit.
    if (n < 2 || n > 256) invalid_parameter("interface_energy", "type_count", std::to_string(n), "2 to 256 (lattice::type_count())");
    return n;
  }

  std::size_t types_;
  std::vector<double> external_;
  std::vector<double> internal_;
  std::vector<double> rows_ = std::vector<double>(3 * types_ * types_, 0.0);  ///< per type: external, internal, zero rows
  /// Up to max_difference_types: per (type new, type old), per type t and relations (rn, ro)
  /// of m to new and old, rows_[new][rn][t] − rows_[old][ro][t] (9·types³ doubles).
  std::vector<double> differences_ = std::vector<double>(types_ <= max_difference_types ? 9 * types_ * types_ * types_ : 0, 0.0);
  std::array<std::int32_t, offsets.size()> linear_;
  bool any_order_ = true;  ///< all_small_dyadic(): every J is 0 at construction
  // Cache of J by label pair, filled on first use (a term object serves one sweep at a time).
  mutable std::vector<double> dense_;
  mutable std::size_t dense_labels_ = 0;  ///< labels the table covers (0: stale)
  mutable std::size_t dense_stride_ = 0;  ///< row length, ≥ dense_labels_
  mutable std::uint64_t dense_version_ = 0;
  mutable std::vector<std::pair<std::uint32_t, std::uint32_t>> dense_info_;  ///< (cell, type) of each covered label
  // Per-label type index and cluster group, for the many-label path.
  mutable std::vector<std::uint8_t> type_of_;
  mutable std::vector<std::uint32_t> group_of_;
  mutable bool groups_are_labels_ = false;  ///< no two labels in one cluster (then the group table is not read)
  mutable std::size_t row_labels_ = 0;
  mutable std::uint64_t row_version_ = 0;
  geometry<Dim> geo_;  ///< what linear_ was laid out for (checked, never read by delta: kept last)
};

}  // namespace cellpotts
