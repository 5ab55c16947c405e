// Persistent migration: each cell has a preferred direction b, and copies along it cost less —
// Artistoo's PersistenceConstraint (the persistent-random-walk CPM of Beltman et al. 2007):
//   ΔE = −(x_target − x_source) · b        for copies by a cell (the source); 0 for medium,
// with the displacement taken across a periodic border the short way. After every MCS each
// cell records its centre of mass; once it has delta_t of them, its direction becomes
//   b ← λ_dir · normalize((1 − persist) · d̂ + persist · b̂),   d = c(now) − c(delta_t − 1 MCS ago),
// (persist = 1 keeps b). A cell starts with a random unit direction (drawn from this term's own
// generator, so runs are reproducible). CompuCell3D's ExternalPotential with a steppable that
// turns λ towards the recent displacement is the same model. Not conservative.
#pragma once

#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <stdexcept>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/core/checks.hpp"
#include "cellpotts/hamiltonian/copy_attempt.hpp"
#include "cellpotts/hamiltonian/scope.hpp"
#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts {

template <std::size_t Dim>
class persistence_constraint {
 public:
  struct parameters {
    double lambda = 0.0;   ///< LAMBDA_DIR
    double persist = 0.0;  ///< PERSIST in [0, 1]
    int delta_t = 10;      ///< DELTA_T: MCS over which the current direction is measured
  };
  using vector = std::array<double, Dim>;

  template <class Lattice>
  persistence_constraint(const Lattice& lat, std::uint64_t seed, scope s = scope::compartment)
      : scope_(s), by_type_(lat.type_count()), g_(seed) {}

  /// Sized for the lattice's types and sites when built: metropolis checks they still fit.
  template <class Lattice>
  void check(const Lattice& lat) const {
    require_types_covered("persistence_constraint", by_type_.size(), lat.type_count());
  }

  void set(type_id type, parameters p) {
    require_non_negative("persistence_constraint", "lambda", p.lambda);
    require_in("persistence_constraint", "persist", p.persist, 0.0, 1.0);
    if (p.delta_t < 2) invalid_parameter("persistence_constraint", "delta_t", std::to_string(p.delta_t), "an integer >= 2");
    by_type_.at(index_of(type)) = p;
  }
  /// The preferred direction of `key` (a label, or a cell number with scope::cell); zero if none yet.
  [[nodiscard]] vector direction(std::size_t key) const {
    const auto it = cells_.find(key);
    return it == cells_.end() ? vector{} : it->second.b;
  }
  void set_direction(std::size_t key, const vector& b) { cells_[key].b = b; }

  template <class Lattice>
  [[nodiscard]] double delta(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    const std::size_t key = scope_key(lat, a.new_label, scope_);
    if (key == 0) return 0.0;
    const auto it = cells_.find(key);
    if (it == cells_.end()) return 0.0;
    const auto& geo = lat.geo();
    const auto cs = geo.coordinate(a.source), ct = geo.coordinate(a.target);
    double dp = 0.0;
    for (std::size_t i = 0; i < Dim; ++i) {
      double d = ct[i] - cs[i];
      if (geo.periodic(i)) {
        const double half = geo.extent(i) / 2.0;
        if (d > half) d -= geo.extent(i);
        else if (d < -half) d += geo.extent(i);
      }
      dp += d * it->second.b[i];
    }
    return -dp;
  }

  template <class Lattice>
  void after_sweep(const Lattice& lat) {
    using Label = typename Lattice::label_type;
    // The constrained cells now alive, with their labels.
    std::map<std::size_t, std::pair<const parameters*, std::vector<Label>>> alive;
    for (std::size_t l = 2; l < lat.label_count(); ++l) {
      const auto label = static_cast<Label>(l);
      const std::size_t key = scope_key(lat, label, scope_);
      if (key == 0 || lat.volume(label) == 0) continue;
      const auto& p = by_type_[index_of(lat.type_of(label))];
      if (p.lambda == 0.0) continue;
      auto& e = alive[key];
      if (!e.first) e.first = &p;
      e.second.push_back(label);
    }
    for (auto it = cells_.begin(); it != cells_.end();) it = alive.count(it->first) ? std::next(it) : cells_.erase(it);
    for (auto& [key, entry] : alive) {
      const parameters& p = *entry.first;
      auto [it, fresh] = cells_.try_emplace(key);
      cell_state& c = it->second;
      if (fresh) c.b = random_direction();
      const auto com = lat.center_of_mass(std::span<const Label>(entry.second));  // unwrapped: no torus correction needed
      c.history.push_front(com);
      if (static_cast<int>(c.history.size()) < p.delta_t) continue;
      vector old{};
      while (static_cast<int>(c.history.size()) >= p.delta_t) old = c.history.back(), c.history.pop_back();
      if (p.persist >= 1.0) continue;
      vector d{};
      for (std::size_t i = 0; i < Dim; ++i) d[i] = com[i] - old[i];
      normalize(d);
      vector b = c.b;
      normalize(b);
      for (std::size_t i = 0; i < Dim; ++i) d[i] = (1 - p.persist) * d[i] + p.persist * b[i];
      normalize(d);
      for (auto& v : d) v *= p.lambda;
      c.b = d;
    }
  }

  // ----- checkpoints (io/model_state.hpp): directions, histories and the generator ---------
  template <class Writer>
  void save_state(Writer& w) const {
    w.put(static_cast<std::uint64_t>(cells_.size()));
    for (const auto& [key, c] : cells_) {
      w.put(static_cast<std::uint64_t>(key));
      w.put(c.b);
      w.put_vector(std::vector<vector>(c.history.begin(), c.history.end()));
    }
    w.put(g_.state());
  }
  template <class Reader, class Lattice>
  void load_state(Reader& r, const Lattice&) {
    std::map<std::size_t, cell_state> cells;
    const auto n = r.template get<std::uint64_t>();
    for (std::uint64_t i = 0; i < n; ++i) {
      const auto key = r.template get<std::uint64_t>();
      cell_state c;
      c.b = r.template get<vector>();
      const auto h = r.template get_vector<vector>();
      c.history.assign(h.begin(), h.end());
      for (double x : c.b)
        if (!std::isfinite(x)) throw std::invalid_argument("persistence_constraint: a direction is not finite");
      if (key == 0 || !cells.emplace(key, std::move(c)).second)
        throw std::invalid_argument("persistence_constraint: a cell key is 0 or repeated");
    }
    const auto g = r.template get<rng::state_type>();
    if (g == rng::state_type{}) throw std::invalid_argument("persistence_constraint: the generator state is all zero");
    cells_ = std::move(cells);
    g_.set_state(g);
  }

 private:
  struct cell_state {
    vector b{};
    std::deque<vector> history;
  };
  static void normalize(vector& v) noexcept {
    double n = 0;
    for (double x : v) n += x * x;
    n = std::sqrt(n);
    if (n > 0)
      for (double& x : v) x /= n;
  }
  vector random_direction() {
    vector v{};
    do {
      for (auto& x : v) x = standard_normal(g_);
      double n = 0;
      for (double x : v) n += x * x;
      if (n > 0) break;
    } while (true);
    normalize(v);
    return v;
  }

  scope scope_;
  std::vector<parameters> by_type_;
  std::map<std::size_t, cell_state> cells_;
  rng g_;
};

}  // namespace cellpotts
