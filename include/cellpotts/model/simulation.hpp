// The crawling cell, complete (docs/model.md): a short assembly of the set-up of
// crawling_cell.hpp, one copy sweep (the sampler chosen once), the F-actin field with the
// protrusion term, and the model rules of crawling_rules.hpp. The order of one MCS is step():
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
#include "cellpotts/hamiltonian/field_bias.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/crawling_cell.hpp"
#include "cellpotts/model/crawling_rules.hpp"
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
  using hamiltonian_type = hamiltonian<contact32, volume_constraint, field_bias<field_type>>;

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

  // ----- state for checkpoints (io/checkpoint) ----------------------------------------
  struct state {
    std::uint64_t mcs = 0, first_detachment = 0;
    bool creation_finished = false, detached_now = false;
    sweep_counts counts{};
    rng::state_type generator{};
    std::array<double, 3> targets{};  ///< cytoplasm, nucleus, lamellipodium
    std::vector<lattice3::label_type> labels;      ///< real sites in geometry order
    std::vector<lattice3::image_type> images;      ///< real sites in geometry order
    std::vector<double> field;                     ///< real sites in geometry order
    std::vector<site_index> boundary_order;
  };

  [[nodiscard]] state save() const {
    state s{mcs_, first_detachment(), creation_finished(), detached_now(), counts_, rng_.state(), {}, {}, {}, {}, {}};
    const auto& l = cell_.labels;
    s.targets = {volume().target(l.cytoplasm), volume().target(l.nucleus), volume().target(l.lamellipodium)};
    const auto& lat = cell_.lat;
    s.labels.reserve(lat.site_count());
    lat.for_each_site([&](site_index i) {
      s.labels.push_back(lat[i]);
      s.images.push_back(lat.image(i));
      s.field.push_back(field_[i]);
    });
    s.boundary_order = lat.boundary_sites().items();
    return s;
  }

  /// Restores a saved state onto this freshly built simulation. Every field is checked
  /// against the model first (sizes, labels, frozen planes, images on bounded axes, targets,
  /// the boundary-set order); a state that
  /// does not fit is std::invalid_argument naming what is wrong.
  void restore(const state& s) {
    auto& lat = cell_.lat;
    const auto& geo = lat.geo();
    auto invalid = [](const std::string& what) { throw std::invalid_argument("checkpoint does not fit this model: " + what); };
    if (s.labels.size() != lat.site_count() || s.images.size() != lat.site_count() || s.field.size() != lat.site_count())
      invalid("it holds " + std::to_string(s.labels.size()) + " sites, the lattice " + std::to_string(lat.site_count()));
    double total = 0, saved_total = 0;
    for (auto l : {cell_.labels.cytoplasm, cell_.labels.nucleus, cell_.labels.lamellipodium}) total += volume().target(l);
    for (double t : s.targets) saved_total += t;
    if (!(std::fabs(saved_total - total) <= 1e-9 * total)) invalid("its target volumes do not add up to the model's total");
    std::size_t k = 0;
    lat.for_each_site([&](site_index i) {
      const auto l = s.labels[k];
      if (l >= lat.label_count() || l == lattice3::outside) invalid("a label outside the label table");
      if ((lat.frozen(lat[i]) || lat.frozen(l)) && l != lat[i]) invalid("a frozen site (substrate or lid) differs");
      for (std::size_t a = 0; a < 3; ++a)
        if (!geo.periodic(a) && s.images[k][a] != 0) invalid("an image offset on a bounded axis");
      ++k;
    });
    k = 0;
    lat.for_each_site([&](site_index i) {
      lat.assign(i, s.labels[k], s.images[k]);
      field_[i] = s.field[k];
      ++k;
    });
    lat.restore_boundary_order(s.boundary_order);
    const auto& l = cell_.labels;
    mutable_volume().set_target(l.cytoplasm, s.targets[0]);
    mutable_volume().set_target(l.nucleus, s.targets[1]);
    mutable_volume().set_target(l.lamellipodium, s.targets[2]);
    mcs_ = s.mcs;
    detachment_.restore(s.detached_now, s.first_detachment);
    creation_.set_finished(s.creation_finished);
    counts_ = s.counts;
    rng_.set_state(s.generator);
  }

 private:
  static simulation_params with_variant_setup(simulation_params p) {
    p.cell.variant = p.variant.setup;
    return p;
  }

  field_bias<field_type> make_protrusion() const {
    field_bias<field_type> b(field_, p_.lambda_factin, cell_.lat.type_count());
    b.enable(cell_.types.lamellipodium, medium_type);                     // extension
    if (!p_.variant.paper_protrusion) b.enable(medium_type, cell_.types.lamellipodium);  // retraction
    return b;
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
