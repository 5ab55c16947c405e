// Chemotaxis on a field, by cell type, in CompuCell3D's conventions (its Chemotaxis plugin).
//
// For a copy of the source's label onto the target, with c_s, c_t the field at the two sites:
//   simple             ΔE = λ (c_s − c_t)
//   saturation         ΔE = λ [c_s/(s + c_s) − c_t/(s + c_t)]         (SaturationCoef s)
//   saturation_linear  ΔE = λ [c_s/(s·c_s + 1) − c_t/(s·c_t + 1)]     (SaturationLinearCoef s)
// so λ > 0 makes copies up the gradient cost less: *attraction* to higher concentration, CC3D's
// sign (Lambda there is λ here). Which cell's parameters apply (CC3D's Algorithm):
//   regular       the gaining cell's (medium never chemotaxes);
//   merks         the gaining cell's if it chemotaxes towards the losing one, else the losing
//                 cell's if it chemotaxes towards the gaining one (the authors' setting);
//   reciprocated  both.
// "Towards" is CC3D's ChemotactTowards: a list of types the cell chemotaxes into; empty means
// every type. Medium is the label `medium` (CC3D's null cell); walls and other environment
// labels are cells of their type, as in CC3D. No total energy (not conservative).
//
// The crawling cell's F-actin protrusion (docs/model.md §5) is this term with λ = −λ_F for the
// lamellipodium, towards medium, formula simple: algorithm merks in the cc3d variant (extension
// and retraction), regular in the paper variant (extension only); tests/hamiltonian/
// test_chemotaxis.cpp checks it against λ_F (F_t − F_s) number for number.
#pragma once

#include <cmath>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/hamiltonian/copy_attempt.hpp"
#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts {

enum class chemotaxis_formula : std::uint8_t { simple, saturation, saturation_linear };
enum class chemotaxis_algorithm : std::uint8_t { regular, merks, reciprocated };

struct chemotaxis_parameters {
  double lambda = 0.0;
  chemotaxis_formula formula = chemotaxis_formula::simple;
  double saturation = 0.0;       ///< s of the saturation formulas
  std::vector<type_id> towards;  ///< ChemotactTowards; empty: every type
};

/// CellLambdas: cells may have their own λ (set_cell_lambda; the state then goes into
/// checkpoints). Off, ΔE is the by-type table alone and the term has no state (the paper's cell).
template <class Field, bool CellLambdas = false>
class chemotaxis {
 public:
  chemotaxis(const Field& field, std::size_t type_count, chemotaxis_algorithm algorithm = chemotaxis_algorithm::merks)
      : field_(&field), algorithm_(algorithm), types_(type_count), by_type_(type_count) {
    rebuild_rules();
  }

  /// CC3D's ChemotaxisByType: cells of `type` chemotax with `p`.
  void set(type_id type, chemotaxis_parameters p) {
    if (index_of(type) >= by_type_.size()) throw std::out_of_range("chemotaxis: unknown type");
    require_finite("chemotaxis", "lambda", p.lambda);
    if (p.formula != chemotaxis_formula::simple) require_non_negative("chemotaxis", "saturation", p.saturation);
    for (type_id t : p.towards)
      if (index_of(t) >= by_type_.size()) invalid_parameter("chemotaxis", "towards", std::to_string(index_of(t)), "a type below type_count");
    entry e{p, std::vector<std::uint8_t>(by_type_.size(), p.towards.empty() ? 1 : 0), p.lambda != 0.0};
    for (type_id t : p.towards) e.towards.at(index_of(t)) = 1;
    by_type_[index_of(type)] = std::move(e);
    rebuild_rules();
  }
  /// A cell's own λ (CompuCell3D: the cell's ChemotaxisData, cd.setLambda) for its label `key`;
  /// the formula, saturation and ChemotactTowards stay its type's (every type, formula simple,
  /// when its type has none). NaN gives the cell back its type's λ.
  void set_cell_lambda(std::size_t key, double lambda)
    requires CellLambdas
  {
    if (!std::isnan(lambda)) require_finite("chemotaxis", "cell lambda", lambda);
    if (key >= cell_lambda_.size()) {
      if (std::isnan(lambda)) return;
      cell_lambda_.resize(key + 1, NAN);
    }
    own_ += static_cast<std::size_t>(!std::isnan(lambda)) - static_cast<std::size_t>(!std::isnan(cell_lambda_[key]));
    cell_lambda_[key] = lambda;
  }
  /// The cell's own λ, NaN when it follows its type.
  [[nodiscard]] double cell_lambda(std::size_t key) const noexcept { return key < cell_lambda_.size() ? cell_lambda_[key] : NAN; }

  // ----- checkpoints (io/model_state.hpp): the cells' own λ are set while a model runs.
  template <class Writer>
  void save_state(Writer& w) const
    requires CellLambdas
  {
    w.put_vector(cell_lambda_);
  }
  template <class Reader, class Lattice>
  void load_state(Reader& r, const Lattice&)
    requires CellLambdas
  {
    auto v = r.template get_vector<double>();
    std::size_t own = 0;
    for (const double x : v) {
      if (std::isinf(x)) throw std::invalid_argument("chemotaxis: a saved cell lambda is infinite");
      own += !std::isnan(x);
    }
    cell_lambda_ = std::move(v), own_ = own;
  }

  [[nodiscard]] chemotaxis_algorithm algorithm() const noexcept { return algorithm_; }
  /// Every type of the lattice must have a rule (metropolis checks it).
  template <class Lattice>
  void check(const Lattice& lat) const {
    require_types_covered("chemotaxis", types_, lat.type_count());
  }
  void rebind(const Field& field) noexcept { field_ = &field; }

  template <class Lattice>
  [[nodiscard]] double delta(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    if constexpr (CellLambdas)
      if (own_ != 0) [[unlikely]]
        return delta_with_own(lat, a);
    const rule& r = rules_[index_of(lat.type_of(a.new_label)) * types_ + index_of(lat.type_of(a.old_label))];
    if (!r.has_gaining && !r.has_losing) return 0.0;
    // Medium (the label, CC3D's null cell) never chemotaxes.
    const bool new_is_cell = a.new_label != Lattice::medium, old_is_cell = a.old_label != Lattice::medium;
    const double cs = (*field_)[a.source], ct = (*field_)[a.target];
    return combine(r.has_gaining && new_is_cell, r.gaining, r.has_losing && old_is_cell, r.losing, cs, ct);
  }

 private:
  struct entry {
    chemotaxis_parameters p;
    std::vector<std::uint8_t> towards;  ///< by type index
    bool active = false;
  };
  /// What applies to a copy of one (new type, old type) pair: the gaining type's parameters
  /// if it chemotaxes into the old type, the losing type's if it chemotaxes into the new one
  /// (by the algorithm), flattened once in set() so that ΔE reads one entry.
  struct kernel {
    double lambda = 0.0, saturation = 0.0;
    chemotaxis_formula formula = chemotaxis_formula::simple;
  };
  struct rule {
    kernel gaining, losing;
    bool has_gaining = false, has_losing = false;
  };
  void rebuild_rules() {
    rules_.assign(types_ * types_, rule{});
    for (std::size_t tn = 0; tn < types_; ++tn)
      for (std::size_t to = 0; to < types_; ++to) {
        rule& r = rules_[tn * types_ + to];
        const auto of = [](const chemotaxis_parameters& p) { return kernel{p.lambda, p.saturation, p.formula}; };
        r.has_gaining = by_type_[tn].active && by_type_[tn].towards[to];
        r.has_losing = algorithm_ != chemotaxis_algorithm::regular && by_type_[to].active && by_type_[to].towards[tn];
        if (r.has_gaining) r.gaining = of(by_type_[tn].p);
        if (r.has_losing) r.losing = of(by_type_[to].p);
      }
  }
  /// delta() when some cell has its own λ: the kernels made per copy (the type's, λ replaced).
  template <class Lattice>
  [[nodiscard]] double delta_with_own(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    const std::size_t tn = index_of(lat.type_of(a.new_label)), to = index_of(lat.type_of(a.old_label));
    const auto kernel_of = [&](std::size_t label, std::size_t type, std::size_t other, kernel& k) {
      const entry& e = by_type_[type];
      const double own = cell_lambda(label);
      const double lambda = std::isnan(own) ? (e.active ? e.p.lambda : 0.0) : own;
      if (lambda == 0.0 || !(e.towards.empty() || e.towards[other])) return false;
      k = {lambda, e.p.saturation, e.p.formula};
      return true;
    };
    kernel kg, kl;
    const bool g = a.new_label != Lattice::medium && kernel_of(a.new_label, tn, to, kg);
    const bool l = algorithm_ != chemotaxis_algorithm::regular && a.old_label != Lattice::medium && kernel_of(a.old_label, to, tn, kl);
    if (!g && !l) return 0.0;
    return combine(g, kg, l, kl, (*field_)[a.source], (*field_)[a.target]);
  }
  /// The algorithm's ΔE from the gaining cell's kernel (if it chemotaxes here) and the losing one's.
  [[nodiscard]] double combine(bool g, const kernel& kg, bool l, const kernel& kl, double cs, double ct) const noexcept {
    switch (algorithm_) {
      case chemotaxis_algorithm::regular: return g ? energy(kg, cs, ct) : 0.0;
      case chemotaxis_algorithm::merks: return g ? energy(kg, cs, ct) : l ? energy(kl, cs, ct) : 0.0;
      case chemotaxis_algorithm::reciprocated: return (g ? energy(kg, cs, ct) : 0.0) + (l ? energy(kl, cs, ct) : 0.0);
    }
    return 0.0;
  }
  [[nodiscard]] static double energy(const kernel& p, double cs, double ct) noexcept {
    switch (p.formula) {
      case chemotaxis_formula::simple: return (cs - ct) * p.lambda;
      case chemotaxis_formula::saturation: return p.lambda * (cs / (p.saturation + cs) - ct / (p.saturation + ct));
      case chemotaxis_formula::saturation_linear:
        return p.lambda * (cs / (p.saturation * cs + 1.0) - ct / (p.saturation * ct + 1.0));
    }
    return 0.0;
  }

  const Field* field_;
  chemotaxis_algorithm algorithm_;
  std::size_t types_;
  std::vector<entry> by_type_;
  std::vector<rule> rules_;  ///< by new type × old type
  std::vector<double> cell_lambda_;  ///< by label: a cell's own λ, NaN: its type's
  std::size_t own_ = 0;              ///< cells with their own λ (0: the by-type fast path)
};

}  // namespace cellpotts
