// Volume constraint per compartment: E = Σ_labels λ (V − V_target)².
//
// ΔE of a copy (CC3D's VolumePlugin): the gaining label changes by λ(1 + 2(V − V_t)), the
// losing one by λ(1 − 2(V − V_t)). Labels without a constraint (medium, walls) have λ = 0.
// Targets may change during a run (lamellipodium creation moves volume between targets).
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/hamiltonian/copy_attempt.hpp"
#include "cellpotts/lattice/label_registry.hpp"

namespace cellpotts {

class volume_constraint {
 public:
  struct parameters {
    double lambda = 0.0;
    double target = 0.0;
  };

  /// Constrains label `l` (any label type converts) to `target` with strength `lambda`.
  /// Both finite and >= 0 (CompuCell3D's VolumePlugin: LambdaVolume, TargetVolume).
  void set(std::size_t label, double lambda, double target) {
    require_non_negative("volume_constraint", "lambda", lambda);
    require_non_negative("volume_constraint", "target", target);
    if (label > max_label) invalid_parameter("volume_constraint", "label", std::to_string(label), "a label of the lattice");
    if (label >= params_.size()) params_.resize(label + 1);
    params_[label] = {lambda, target};
  }
  void set_target(std::size_t label, double target) {
    require_non_negative("volume_constraint", "target", target);
    at(label).target = target;
  }
  /// Every constrained label must be one of the lattice's (metropolis checks it when it is
  /// assembled and whenever the lattice's labels change).
  template <class Lattice>
  void check(const Lattice& lat) const {
    if (params_.size() > lat.label_count())
      invalid_parameter("volume_constraint", "label", std::to_string(params_.size() - 1),
                        "a label of the lattice (it has " + std::to_string(lat.label_count()) + ")");
  }
  /// A parallel sweep brings the environment's volumes up to date between blocks only: an
  /// environment label (medium, a wall) must not be constrained there.
  template <class Lattice>
  void check_parallel(const Lattice& lat) const {
    for (std::size_t l = 0; l < params_.size() && l < lat.label_count(); ++l)
      if (params_[l].lambda > 0 && lat.cell_of(static_cast<typename Lattice::label_type>(l)) == environment)
        invalid_parameter("volume_constraint", "lambda of label " + std::to_string(l), params_[l].lambda,
                          "0 for an environment label (medium, a wall) in a parallel sweep");
  }
  [[nodiscard]] double target(std::size_t label) const noexcept {
    return label < params_.size() ? params_[label].target : 0.0;
  }
  [[nodiscard]] double lambda(std::size_t label) const noexcept {
    return label < params_.size() ? params_[label].lambda : 0.0;
  }

  // Always inlined: a few loads and multiplies, which GCC left as a call (3 % of cellsort_2D) in
  // the larger model::tissue unit.
  template <class Lattice>
  [[nodiscard, gnu::always_inline]] double delta(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    double e = 0.0;
    if (a.new_label < params_.size()) {
      const parameters& p = params_[a.new_label];
      e += p.lambda * (1.0 + 2.0 * (static_cast<double>(lat.volume(a.new_label)) - p.target));
    }
    if (a.old_label < params_.size()) {
      const parameters& p = params_[a.old_label];
      e += p.lambda * (1.0 - 2.0 * (static_cast<double>(lat.volume(a.old_label)) - p.target));
    }
    return e;
  }

  template <class Lattice>
  [[nodiscard]] double total(const Lattice& lat) const {
    check(lat);
    double e = 0.0;
    for (std::size_t l = 0; l < params_.size(); ++l) {
      const double dv = static_cast<double>(lat.volume(static_cast<typename Lattice::label_type>(l))) - params_[l].target;
      e += params_[l].lambda * dv * dv;
    }
    return e;
  }

  // ----- checkpoints (io/model_state.hpp): what changes during a run ------------------
  template <class Writer>
  void save_state(Writer& w) const {
    w.put_vector(params_);
  }
  template <class Reader, class Lattice>
  void load_state(Reader& r, const Lattice&) {
    auto p = r.template get_vector<parameters>();
    for (const auto& x : p)
      if (!(x.lambda >= 0.0 && x.target >= 0.0) || !std::isfinite(x.lambda) || !std::isfinite(x.target))
        throw std::invalid_argument("volume_constraint: a lambda or target is negative or not finite");
    params_ = std::move(p);
  }

 private:
  static constexpr std::size_t max_label = 0xffffffffu;  ///< the widest label type's range
  parameters& at(std::size_t label) {
    if (label >= params_.size()) throw std::out_of_range("volume_constraint: label has no constraint");
    return params_[label];
  }
  std::vector<parameters> params_;
};

}  // namespace cellpotts
