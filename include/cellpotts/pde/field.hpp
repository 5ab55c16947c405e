// A scalar field on a lattice's sites, stored in the lattice's padded layout so that a term
// reads it with the same site_index as the labels. Halo entries are unused.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "cellpotts/core/memory.hpp"
#include "cellpotts/lattice/geometry.hpp"

namespace cellpotts {

/// A field's padded storage (and its solver's second buffer).
using field_storage = std::vector<double, zeroed_allocator<double>>;

template <std::size_t Dim>
class scalar_field {
 public:
  explicit scalar_field(const geometry<Dim>& geo, double value = 0.0)
      : geo_(geo), values_(geo.storage_size()) {  // zero, untouched
    if (value != 0.0) fill(value);
  }

  [[nodiscard]] double operator[](site_index s) const noexcept { return values_[s]; }
  [[nodiscard]] double& operator[](site_index s) noexcept { return values_[s]; }
  [[nodiscard]] double at(const coord<Dim>& c) const noexcept { return values_[geo_.index(c)]; }
  [[nodiscard]] double& at(const coord<Dim>& c) noexcept { return values_[geo_.index(c)]; }
  [[nodiscard]] const geometry<Dim>& geo() const noexcept { return geo_; }
  [[nodiscard]] std::span<double> storage() noexcept { return values_; }
  [[nodiscard]] std::span<const double> storage() const noexcept { return values_; }

  /// Sets every real site to `value`.
  void fill(double value) {
    for (std::size_t k = 0; k < geo_.site_count(); ++k) values_[geo_.real_site(k)] = value;
  }
  /// Sum over the real sites.
  [[nodiscard]] double total() const {
    double s = 0.0;
    for (std::size_t k = 0; k < geo_.site_count(); ++k) s += values_[geo_.real_site(k)];
    return s;
  }
  void swap_storage(field_storage& other) noexcept { values_.swap(other); }
  /// The padded storage itself, for solvers.
  [[nodiscard]] field_storage& values() noexcept { return values_; }

 private:
  geometry<Dim> geo_;
  field_storage values_;
};

}  // namespace cellpotts
