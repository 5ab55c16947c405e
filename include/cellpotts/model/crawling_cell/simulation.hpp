// The crawling cell, complete (docs/model.md): a short assembly of the set-up of
// cell.hpp, one copy sweep (the sampler chosen once), the F-actin field with the
// protrusion term, and the model rules of rules.hpp. The order of one MCS is step():
// copy sweep → F-actin update → lamellipodium creation → detachment check → (recording, by
// the driver).
//
// Header-only, standard library only. A simulation holds references between its own
// members (the sweep to the lattice, the protrusion term to the field), so it is neither
// copyable nor movable: create it in place or behind a pointer.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/hamiltonian/chemotaxis.hpp"
#include "cellpotts/io/model_state.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/crawling_cell/cell.hpp"
#include "cellpotts/model/crawling_cell/rules.hpp"
#include "cellpotts/pde/diffusion_solver.hpp"

namespace cellpotts::model {

/// The seven switches of docs/model.md §9; each is independent. All false: `cc3d`.
struct model_variant {
  setup_variant setup{};              ///< #1 internal J(C,L), #5 total volume, #6 lid, #7 nucleus
  bool paper_factin_source = false;   ///< #2: every lamellipodium site secretes (not only z = 1)
  bool paper_protrusion = false;      ///< #3: extension only (no retraction term)
  bool paper_creation = false;        ///< #4: p ∝ (1 − V_L / V_L,target) with current volume

  [[nodiscard]] static model_variant cc3d() { return {}; }
  [[nodiscard]] static model_variant paper() { return {{true, true, true, true}, true, true, true}; }
  [[nodiscard]] bool operator==(const model_variant& o) const {
    return setup.paper_internal_cl == o.setup.paper_internal_cl &&
           setup.paper_total_volume == o.setup.paper_total_volume && setup.no_lid == o.setup.no_lid &&
           setup.nucleus_sphere == o.setup.nucleus_sphere && paper_factin_source == o.paper_factin_source &&
           paper_protrusion == o.paper_protrusion && paper_creation == o.paper_creation;
  }
  /// "cc3d", "paper" or "mixed".
  [[nodiscard]] std::string name() const {
    if (*this == cc3d()) return "cc3d";
    if (*this == paper()) return "paper";
    return "mixed";
  }
};

/// pairs: non-null (site, direction) pairs (the default); boundary: boundary sites; uniform: the reference.
using sampler_kind = chosen_sampler::kind;

struct simulation_params {
  crawling_cell_params cell{};
  model_variant variant{};
  double temperature = 100.0;
  double lambda_factin = 200.0;
  double factin_diffusion = 1e-4;
  double factin_decay = 0.9;
  double factin_secretion = 0.9;
  double creation_prefactor = 0.1;
  int copy_order = 1;
  sampler_kind sampler = sampler_kind::pairs;
  solve_region pde_region = solve_region::restricted;
  /// Values of |F| at or below this are exactly 0 in the restricted solve.
  double pde_negligible = 1e-15;
  std::uint64_t detachment_after = 10;  ///< MCS before which a zero C–L contact is not a detachment
};

/// Volume and unwrapped centre of mass (NaN when empty) of one compartment or union.
struct compartment_record {
  std::int64_t volume;
  std::array<double, 3> com;
};

struct cell_record {
  std::uint64_t mcs;
  compartment_record nucleus, cytoplasm, lamellipodium, body, cell;
};

class simulation {
 public:
  using field_type = scalar_field<3>;
  using hamiltonian_type = hamiltonian<contact32, volume_constraint, chemotaxis<field_type>>;

  simulation(const simulation_params& p, std::uint64_t seed)
      : p_(with_variant_setup(p)), cell_(make_crawling_cell(p_.cell)), field_(cell_.lat.geo()),
        h_(cell_.contact, cell_.volume, make_protrusion()),
        sweep_(cell_.lat, h_, p_.temperature, p_.copy_order, chosen_sampler(p_.sampler)),
        factin_(diffusion_solver<3>(cell_.lat.geo(), pde_parameters(), p_.pde_region, p_.pde_negligible), field_),
        creation_(cell_.labels, p_.cell.phi, p_.creation_prefactor, p_.variant.paper_creation),
        detachment_(cell_.lat, cell_.labels, p_.detachment_after), rng_(seed) {
    if (!(p_.cell.phi > 0.0 && p_.cell.phi < 1.0)) throw std::invalid_argument("phi must be in (0, 1)");
    // The boundary set is kept for every sampler: checkpoints store its order.
    if (!cell_.lat.tracks_boundary()) cell_.lat.track_boundary(p_.copy_order);
    cell_.lat.track_members();
    if (p_.variant.paper_creation) {
      // Paper rule: the lamellipodium's share is its own target from the start.
      const double v = cell_.total_target;
      mutable_volume().set_target(cell_.labels.lamellipodium, std::floor(p_.cell.phi * v) + 0.5);
      mutable_volume().set_target(cell_.labels.cytoplasm, std::floor((0.85 - p_.cell.phi) * v) + 0.5);
    }
  }
  simulation(const simulation&) = delete;
  simulation& operator=(const simulation&) = delete;

  /// One MCS: copy sweep → F-actin update → lamellipodium creation → detachment check.
  void step() {
    counts_ += sweep_.sweep(rng_);
    rule_context<hamiltonian_type> ctx{cell_.lat, h_, rng_, mcs_};
    factin_.apply(ctx);
    if (field_solved_) field_solved_(*this);
    creation_.apply(ctx);
    ctx.mcs = ++mcs_;
    detachment_.apply(ctx);
  }

  /// Observer called inside every MCS right after the PDE step (before lamellipodium
  /// creation): the moment the field and the sources it was solved with agree. Empty by default.
  void on_field_solved(std::function<void(const simulation&)> f) { field_solved_ = std::move(f); }

  [[nodiscard]] cell_record record() const {
    const auto& l = cell_.labels;
    const lattice3::label_type body[] = {l.cytoplasm, l.nucleus};
    const lattice3::label_type all[] = {l.cytoplasm, l.nucleus, l.lamellipodium};
    return {mcs_, of({&l.nucleus, 1}), of({&l.cytoplasm, 1}), of({&l.lamellipodium, 1}), of(body), of(all)};
  }

  /// Face bonds between cytoplasm and lamellipodium sites (0: the lamellipodium is detached).
  [[nodiscard]] std::int64_t contact_cl() const { return detachment_.contact_cl(cell_.lat); }
  /// True when some lamellipodium site has a cytoplasm face neighbour (contact_cl() > 0).
  [[nodiscard]] bool touches_cytoplasm() const { return detachment_.touches_cytoplasm(cell_.lat); }

  [[nodiscard]] std::uint64_t mcs() const noexcept { return mcs_; }
  [[nodiscard]] bool detached_now() const noexcept { return detachment_.detached_now(); }
  /// MCS of the first detachment, 0 if none.
  [[nodiscard]] std::uint64_t first_detachment() const noexcept { return detachment_.first_detachment(); }
  [[nodiscard]] bool creation_finished() const noexcept { return creation_.finished(); }
  [[nodiscard]] const sweep_counts& counts() const noexcept { return counts_; }
  [[nodiscard]] const simulation_params& params() const noexcept { return p_; }
  /// The set-up record: lattice, types, labels, cell id, total target. Its `contact` and
  /// `volume` members are the *initial* terms; the live ones (targets move during creation)
  /// are energy() and volume().
  [[nodiscard]] const crawling_cell& cell() const noexcept { return cell_; }
  [[nodiscard]] const lattice3& lattice() const noexcept { return cell_.lat; }
  [[nodiscard]] const field_type& factin() const noexcept { return field_; }
  [[nodiscard]] const hamiltonian_type& energy() const noexcept { return h_; }
  [[nodiscard]] const volume_constraint& volume() const noexcept { return h_.term<volume_constraint>(); }
  [[nodiscard]] const diffusion_solver<3>& pde() const noexcept { return factin_.solver(); }
  [[nodiscard]] const rng& generator() const noexcept { return rng_; }

  // ----- checkpoints (io/model_state.hpp) ------------------------------------------------
  /// The name its checkpoints carry.
  static constexpr const char* checkpoint_model = "crawling-cell";

  /// Adds the whole dynamic state to `a`: the generic sections (lattice, label table, member
  /// and boundary orders, the terms' state, the F-actin field, the generator, the counters)
  /// and "crawling" (the rules' state).
  void save(io::checkpoint_archive& a) const {
    io::save_sweep(a, sweep_);
    io::save_lattice(a, cell_.lat);
    io::save_terms(a, h_, cell_.lat);
    io::save_field(a, "field.factin", cell_.lat, field_);
    io::save_generator(a, "rng", rng_);
    io::save_counters(a, mcs_, counts_);
    auto& w = a.add("crawling");
    w.put(first_detachment());
    w.put(static_cast<std::uint8_t>(creation_finished()));
    w.put(static_cast<std::uint8_t>(detached_now()));
  }

  /// Restores a saved state onto this freshly built simulation (same configuration). Every
  /// section is checked against the model (sizes, labels, frozen planes, images on bounded
  /// axes, targets adding up to the model's total, orders, counters); what does not fit is
  /// an io_error naming the file and section. After an error the simulation is unusable.
  void restore(const io::checkpoint_archive& a) {
    if (a.model() != checkpoint_model) throw io::io_error(a.where() + ": a checkpoint of model '" + a.model() + "', not of the crawling cell");
    const auto& l = cell_.labels;
    auto& lat = cell_.lat;
    double total = 0;
    for (auto x : {l.cytoplasm, l.nucleus, l.lamellipodium}) total += volume().target(x);
    // This model adds no labels and never moves a frozen site (substrate, lid): a checkpoint
    // that does is not of this configuration.
    const auto table_before = label_table();
    const auto frozen_before = frozen_sites();
    io::load_sweep(a, sweep_);
    io::load_lattice(a, lat);
    if (label_table() != table_before) throw io::io_error(a.where() + ": checkpoint does not fit this model: its label table differs");
    if (frozen_sites() != frozen_before) throw io::io_error(a.where() + ": checkpoint does not fit this model: a frozen site (substrate or lid) differs");
    io::load_terms(a, h_, lat);
    double saved = 0;
    for (auto x : {l.cytoplasm, l.nucleus, l.lamellipodium}) {
      const double t = volume().target(x);
      if (!(t >= 0)) throw io::io_error(a.where() + ": checkpoint is inconsistent: a target volume is negative");
      saved += t;
    }
    if (!(std::fabs(saved - total) <= 1e-9 * total))
      throw io::io_error(a.where() + ": checkpoint does not fit this model: its target volumes do not add up to the model's total");
    io::load_field(a, "field.factin", lat, field_);
    lat.for_each_site([&](site_index i) {
      if (field_[i] < 0) throw io::io_error(a.where() + ": checkpoint section 'field.factin': an F-actin value is negative");
    });
    const auto [mcs, counts] = io::load_counters<sweep_counts>(a);
    if (!(counts.accepted <= counts.evaluated && counts.evaluated <= counts.attempts))
      throw io::io_error(a.where() + ": checkpoint section 'counters': out of order (accepted <= evaluated <= attempts)");
    auto r = a.read("crawling");
    const auto first = r.get<std::uint64_t>();
    const auto finished = r.get<std::uint8_t>(), detached = r.get<std::uint8_t>();
    r.finish();
    if (first > mcs || finished > 1 || detached > 1) r.fail("inconsistent (a detachment after the current MCS, or a flag neither 0 nor 1)");
    io::load_generator(a, "rng", rng_);
    mcs_ = mcs;
    counts_ = counts;
    detachment_.restore(detached != 0, first);
    creation_.set_finished(finished != 0);
  }

 private:
  std::vector<std::array<std::uint32_t, 3>> label_table() const {
    std::vector<std::array<std::uint32_t, 3>> t;
    for (std::size_t x = 0; x < cell_.lat.label_count(); ++x) {
      const auto& i = cell_.lat.info(static_cast<lattice3::label_type>(x));
      t.push_back({index_of(i.cell), static_cast<std::uint32_t>(index_of(i.type)), i.frozen});
    }
    return t;
  }
  std::vector<std::pair<site_index, lattice3::label_type>> frozen_sites() const {
    std::vector<std::pair<site_index, lattice3::label_type>> f;
    cell_.lat.for_each_site([&](site_index i) {
      if (cell_.lat.frozen(cell_.lat[i])) f.emplace_back(i, cell_.lat[i]);
    });
    return f;
  }

  static simulation_params with_variant_setup(simulation_params p) {
    p.cell.variant = p.variant.setup;
    return p;
  }

  /// The F-actin protrusion is CompuCell3D's Chemotaxis as the authors' scripts set it:
  /// <ChemotaxisByType Type="Lamellipodium" Lambda="-lambda_F" ChemotactTowards="Medium"/>,
  /// ΔE = λ_F (F_t − F_s) for the lamellipodium extending into medium; algorithm merks (cc3d
  /// variant) also charges its retraction (medium into the lamellipodium, the losing cell's
  /// parameters), regular (paper variant) does not.
  chemotaxis<field_type> make_protrusion() const {
    chemotaxis<field_type> c(field_, cell_.lat.type_count(),
                             p_.variant.paper_protrusion ? chemotaxis_algorithm::regular : chemotaxis_algorithm::merks);
    c.set(cell_.types.lamellipodium, {-p_.lambda_factin, chemotaxis_formula::simple, 0.0, {medium_type}});
    return c;
  }

  diffusion_parameters pde_parameters() const {
    diffusion_parameters d{p_.factin_diffusion, p_.factin_decay, {}};
    d.sources.push_back({cell_.types.lamellipodium, p_.factin_secretion,
                         p_.variant.paper_factin_source ? std::nullopt : std::optional<type_id>(cell_.types.substrate)});
    return d;
  }

  volume_constraint& mutable_volume() noexcept { return h_.term<volume_constraint>(); }

  compartment_record of(std::span<const lattice3::label_type> ls) const {
    std::int64_t v = 0;
    for (auto l : ls) v += cell_.lat.volume(l);
    if (v == 0) {
      constexpr double nan = std::numeric_limits<double>::quiet_NaN();
      return {0, {nan, nan, nan}};
    }
    return {v, cell_.lat.center_of_mass(ls)};
  }

  simulation_params p_;
  crawling_cell cell_;
  field_type field_;
  hamiltonian_type h_;
  metropolis<lattice3, hamiltonian_type, chosen_sampler> sweep_;
  factin_update factin_;
  lamellipodium_creation creation_;
  detachment_check detachment_;
  rng rng_;
  sweep_counts counts_{};
  std::uint64_t mcs_ = 0;
  std::function<void(const simulation&)> field_solved_;
};

}  // namespace cellpotts::model
