// A non-conservative bias from a field (CompuCell3D's Chemotaxis plugin, algorithm "merks"):
//   ΔE = λ · (F(target) − F(source))
// for copies whose (new type, old type) pair is enabled. Sign: CompuCell3D writes
// ΔE = −Lambda·(c(target) − c(source)), so λ here is −Lambda there: λ > 0 favours copies
// down the field, and the authors' Lambda = −200 is λ = 200 (docs/model.md §5.1).
// The F-actin protrusion term of docs/model.md §5 is this with λ = λ_F, enabled for
// lamellipodium → medium (extension) and, in the cc3d variant, medium → lamellipodium
// (retraction). It has no total energy.
//
// Holds a pointer to the field: the field must outlive the term. The field is whatever the
// last PDE solve left; the driver decides when that happens (after the sweep, docs/model.md §8).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/hamiltonian/copy_attempt.hpp"
#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts {

template <class Field>
class field_bias {
 public:
  field_bias(const Field& field, double lambda, std::size_t type_count)
      : field_(&field), lambda_(require_finite("field_bias", "lambda", lambda)), types_(type_count),
        enabled_(type_count * type_count, 0) {}

  /// Applies the bias to copies where a site of `old_type` becomes `new_type`.
  void enable(type_id new_type, type_id old_type) { enabled_.at(index_of(new_type) * types_ + index_of(old_type)) = 1; }
  [[nodiscard]] bool enabled(type_id new_type, type_id old_type) const {
    return enabled_.at(index_of(new_type) * types_ + index_of(old_type)) != 0;
  }
  void set_lambda(double lambda) { lambda_ = require_finite("field_bias", "lambda", lambda); }
  /// Every type of the lattice must have a row (metropolis checks it).
  template <class Lattice>
  void check(const Lattice& lat) const {
    if (lat.type_count() > types_)
      invalid_parameter("field_bias", "type_count", std::to_string(types_), "at least the lattice's " + std::to_string(lat.type_count()) + " types");
  }
  [[nodiscard]] double lambda() const noexcept { return lambda_; }
  void rebind(const Field& field) noexcept { field_ = &field; }

  template <class Lattice>
  [[nodiscard]] double delta(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    const std::size_t pair = index_of(lat.type_of(a.new_label)) * types_ + index_of(lat.type_of(a.old_label));
    if (!enabled_[pair]) return 0.0;
    return lambda_ * ((*field_)[a.target] - (*field_)[a.source]);
  }

 private:
  const Field* field_;
  double lambda_;
  std::size_t types_;
  std::vector<unsigned char> enabled_;
};

}  // namespace cellpotts
