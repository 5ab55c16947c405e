// The tissue model's code, compiled by lib/model/tissue.cpp (16-bit labels) and
// lib/model/tissue_wide_labels.cpp (32-bit labels): one engine per (contact, surface) order
// combination, and the model around it. Private to lib/model/.
#pragma once

#include <bit>
#include <cmath>
#include <algorithm>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "cellpotts/hamiltonian/connectivity_constraint.hpp"
#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/hamiltonian/switchable.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/io/model_state.hpp"
#include "cellpotts/io/pif.hpp"
#include "cellpotts/lattice/contacts.hpp"
#include "cellpotts/mc/parallel_sweep.hpp"
#include "cellpotts/model/initializers.hpp"
#include "cellpotts/model/tissue.hpp"
#include "cellpotts/pde/diffusion_solver.hpp"
#include "cellpotts/pde/field.hpp"

namespace cellpotts::model {

namespace tissue_detail {

inline bool is_medium(std::string_view name) { return name == "Medium" || name == "medium"; }

template <std::size_t Dim>
coord<Dim> extent_of(const tissue_spec& s) {
  coord<Dim> e{};
  for (std::size_t a = 0; a < Dim; ++a) e[a] = s.extent[a];
  return e;
}
/// The lattice's geometry (of a spec whose extents and boundaries are checked).
template <std::size_t Dim>
geometry<Dim> geometry_checked(const tissue_spec& s) {
  std::array<boundary, Dim> bc{};
  for (std::size_t a = 0; a < Dim; ++a) bc[a] = s.boundaries[a];
  return geometry<Dim>(extent_of<Dim>(s), bc);
}
/// The initialisers' layouts (model/initializers.hpp) of a checked spec, with the types given.
inline blob_layout blob_layout_of(const blob_spec& b, std::vector<type_id> types) {
  return blob_layout{b.radius, b.width, b.gap, std::move(types), b.centre};
}
template <std::size_t Dim>
uniform_layout<Dim> uniform_layout_of(const uniform_spec& u, std::vector<type_id> types) {
  uniform_layout<Dim> box;
  for (std::size_t a = 0; a < Dim; ++a) box.lo[a] = u.box_min[a], box.hi[a] = u.box_max[a];
  box.width = u.width, box.gap = u.gap, box.types = std::move(types);
  return box;
}
/// The whole spec checked, then its lattice's geometry.
template <std::size_t Dim>
geometry<Dim> geometry_of(const tissue_spec& s) {
  check(s);
  if (s.extent.size() != Dim) throw std::invalid_argument("tissue<" + std::to_string(Dim) + ">: the model has " + std::to_string(s.extent.size()) + " axes");
  return geometry_checked<Dim>(s);
}

template <std::size_t Dim>
int separation_of(int copy_order) { return block_separation(reach_of_order<Dim>(copy_order)); }
/// The subdomains of the parallel sweep (0: decomposition::default_count for the threads); 1: the
/// serial sweep. Of a spec whose extents, boundaries and copy order are checked.
inline int subdomains_of(const tissue_spec& s) {
  if (s.subdomains > 0) return s.subdomains;
  if (s.threads <= 1) return 1;
  if (s.extent.size() == 2) return decomposition<2>::default_count(geometry_checked<2>(s), s.threads, separation_of<2>(s.copy_order));
  return decomposition<3>::default_count(geometry_checked<3>(s), s.threads, separation_of<3>(s.copy_order));
}

}  // namespace tissue_detail

// ----- the engine: one Hamiltonian and sweep per order combination -------------------------------
template <std::size_t Dim, class Label>
class tissue_engine {
 public:
  using lattice_type = lattice<Dim, Label>;
  using label_type = Label;
  virtual ~tissue_engine() = default;
  /// MCS number `mcs` (it keys the parallel sweep's blocks).
  virtual sweep_counts sweep(rng& g, std::uint64_t mcs) = 0;
  virtual void set_threads(int threads) = 0;
  virtual void spread_over(sweep_peers* peers, sharing how) = 0;
  [[nodiscard]] virtual std::string sweep_layout() const = 0;
  [[nodiscard]] virtual std::uint64_t held_back() const = 0;
  [[nodiscard]] virtual halo_traffic halo() const = 0;
  virtual void gather_whole() = 0;
  virtual void gather_totals() = 0;
  /// parallel_sweep::summed_over_layers, and its parts (own_planes, words_at_writers): the whole
  /// lattice and nothing without a distributed sweep.
  [[nodiscard]] virtual std::vector<std::int64_t> summed_over_planes(const std::function<std::vector<std::int64_t>(const plane_window&)>& count) = 0;
  [[nodiscard]] virtual plane_window own_planes() const = 0;
  [[nodiscard]] virtual gathered words_at_writers(const std::vector<std::uint64_t>& mine) = 0;
  /// parallel_sweep::planes_at_writer, serve_writer, writer_done: the lattice's own planes and
  /// nothing without a distributed sweep.
  virtual void planes_at_writer(const plane_window& w, const plane_visitor<Label, typename lattice_type::image_type>& visit) = 0;
  virtual void serve_writer() = 0;
  virtual void writer_done() = 0;
  /// total() summed over a distributed run's processes at process 0 (collective); else total().
  [[nodiscard]] virtual double summed_total() = 0;
  virtual void quench() = 0;
  virtual void solve() = 0;  ///< one MCS of every field, in the spec's order
  [[nodiscard]] virtual std::span<const double> field_storage(std::size_t field) const noexcept = 0;
  virtual void set_field(std::size_t field, std::span<const double> values) = 0;
  virtual void set_chemotaxis(label_type l, double lambda, std::size_t field) = 0;
  [[nodiscard]] virtual double chemotaxis_of(label_type l, std::size_t field) const = 0;
  virtual void set_volume(label_type l, double lambda, double target) = 0;
  virtual void set_surface(label_type l, double lambda, double target) = 0;
  virtual void constrain(label_type l) = 0;
  virtual void release(label_type l) = 0;
  [[nodiscard]] virtual std::pair<double, double> volume_of(label_type l) const = 0;
  /// The surface the surface term keeps for label l, when it keeps one (the term on, l constrained).
  [[nodiscard]] virtual std::optional<std::int64_t> kept_surface(label_type l) const = 0;
  [[nodiscard]] virtual std::pair<double, double> surface_of(label_type l) const = 0;
  [[nodiscard]] virtual bool constrained(label_type l) const = 0;
  virtual void recount() = 0;
  [[nodiscard]] virtual double total() const = 0;
  /// The whole state, or (a window) what one process of a distributed run needs of it.
  /// `from`: the sites to save (a distributed run's writer: planes_at_writer), else the lattice's.
  virtual void save(io::checkpoint_archive& a, const plane_window& share, const typename lattice_type::planes_type* from = nullptr) const = 0;
  virtual void load_sweep(const io::checkpoint_archive& a) = 0;
  virtual void load_terms(const io::checkpoint_archive& a) = 0;
};

namespace {

/// The chemotaxis of every field as one term: ΔE summed over the fields' chemotaxis terms
/// (CompuCell3D's Chemotaxis plugin with one ChemicalField per field). Each term reads its own
/// field; the fields live in the engine, which outlives this term.
template <class Field>
class chemotaxis_on_fields {
 public:
  using term = chemotaxis<Field, true>;
  chemotaxis_on_fields() = default;
  void add(term t) { terms_.push_back(std::move(t)); }
  [[nodiscard]] std::size_t size() const noexcept { return terms_.size(); }
  [[nodiscard]] term& operator[](std::size_t i) { return terms_.at(i); }
  [[nodiscard]] const term& operator[](std::size_t i) const { return terms_.at(i); }

  template <class Lattice>
  [[nodiscard]] double delta(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    double e = 0.0;
    for (const auto& t : terms_) e += t.delta(lat, a);
    return e;
  }
  template <class Lattice>
  void check(const Lattice& lat) const {
    for (const auto& t : terms_) t.check(lat);
  }
  /// The number of fields, then each field's cells' own λ.
  template <class Writer>
  void save_state(Writer& w) const {
    w.put(static_cast<std::uint64_t>(terms_.size()));
    for (const auto& t : terms_) t.save_state(w);
  }
  template <class Reader, class Lattice>
  void load_state(Reader& r, const Lattice& lat) {
    if (r.template get<std::uint64_t>() != terms_.size())
      throw std::invalid_argument("chemotaxis: saved for another number of fields");
    for (auto& t : terms_) t.load_state(r, lat);
  }

 private:
  std::vector<term> terms_;
};

template <std::size_t Dim, class Label, int ContactOrder, int SurfaceOrder>
class engine_of final : public tissue_engine<Dim, Label> {
  using base = tissue_engine<Dim, Label>;
  using typename base::label_type;
  using typename base::lattice_type;
  using field_type = scalar_field<Dim>;
  // The terms a file may leave unused are one switchable set: all off, they cost a branch
  // (bench_model_file). Its members: 0 surface, 1 connectivity, 2 chemotaxis (every field's), 3 Act.
  using optional_terms = switchable_set<surface_constraint<Dim, SurfaceOrder>, connectivity_constraint<Dim>, chemotaxis_on_fields<field_type>,
                                        activity_constraint<Dim>>;
  using energy = hamiltonian<interface_energy<Dim, ContactOrder>, volume_constraint, optional_terms>;
  enum member : std::size_t { surface_term, connectivity_term, chemotaxis_term, act_term };

 public:
  engine_of(lattice_type& lat, const tissue_spec& s, const std::vector<type_id>& types)
      : lat_(lat),
        fields_(make_fields(lat, s.fields.size())),
        h_(interface_energy<Dim, ContactOrder>(lat.geo(), lat.type_count()), volume_constraint{},
           optional_terms(surface_constraint<Dim, SurfaceOrder>(lat), connectivity_constraint<Dim>(lat), chemotaxis_on_fields<field_type>{},
                          activity_constraint<Dim>(lat, s.act_mean))),
        // The parallel sweep draws its sources uniformly: no sampler that keeps the boundary set
        // (its checkpoint then says so, and a resumed run finds it so).
        mc_(lat, h_, s.temperature, s.copy_order, chosen_sampler(tissue_detail::subdomains_of(s) > 1 ? chosen_sampler::kind::uniform : s.sampler, s.draws)),
        block_seed_(s.seed ^ 0x6a09e667f3bcc909ULL) {
    if (const int n = tissue_detail::subdomains_of(s); n > 1) parallel_ = std::make_unique<parallel_type>(mc_, n, std::min(s.threads, n));
    auto type_of = [&](const std::string& name) {
      if (tissue_detail::is_medium(name)) return medium_type;
      for (std::size_t i = 0; i < s.types.size(); ++i)
        if (s.types[i].name == name) return types[i];
      throw std::logic_error("tissue: unchecked type name");
    };
    for (const auto& e : s.contact) h_.template term<0>().set_external(type_of(e.a), type_of(e.b), e.j);
    for (const auto& e : s.contact_internal) h_.template term<0>().set_internal(type_of(e.a), type_of(e.b), e.j);
    for (std::size_t i = 0; i < s.types.size(); ++i)  // the Act model is by type (Artistoo's): on for the whole run
      if (s.types[i].lambda_act > 0) {
        extras().template term<act_term>().set(types[i], s.types[i].lambda_act, s.types[i].max_act);
        extras().template switch_on<act_term>();
      }
    for (std::size_t k = 0; k < s.fields.size(); ++k) {
      const auto& f = s.fields[k];
      field_names_.push_back("field." + f.name);
      diffusion_parameters p{f.diffusion, f.decay, {}, std::nullopt};
      for (const auto& src : f.secretion)
        p.sources.push_back({type_of(src.type), src.rate,
                             src.on_contact_with.empty() ? std::optional<type_id>() : std::optional<type_id>(type_of(src.on_contact_with))});
      for (const auto& u : f.uptake) p.sinks.push_back({type_of(u.type), u.max, u.relative});
      solvers_.emplace_back(lat.geo(), std::move(p));
      chemotaxes().add(chemotaxis<field_type, true>(*fields_[k], lat.type_count(), f.algorithm));
      for (const auto& c : f.chemotaxis) {
        chemotaxis_parameters cp{c.lambda, c.formula, c.saturation, {}};
        for (const auto& t : c.towards) cp.towards.push_back(type_of(t));
        chemotaxes()[k].set(type_of(c.type), cp);
        extras().template switch_on<chemotaxis_term>();
      }
    }
  }
  sweep_counts sweep(rng& g, std::uint64_t mcs) override {
    // A window's halo beyond its planes holds no labels: only its own blocks may be swept.
    if (lat_.windowed() && !(parallel_ && parallel_->distributed()))
      throw std::logic_error("tissue: a process's window of the lattice steps only spread distributed over the run's processes (spread_over)");
    return parallel_ ? parallel_->sweep(block_seed_, mcs) : mc_.sweep(g);
  }
  void set_threads(int threads) override {
    if (!parallel_) return;  // one subdomain (threads 1, checked): the serial sweep
    held_before_ += parallel_->held_back();
    parallel_ = std::make_unique<parallel_type>(mc_, parallel_->layout(), std::min(threads, parallel_->layout().subdomains()));
    parallel_->spread_over(peers_, how_);
  }
  void spread_over(sweep_peers* peers, sharing how) override {
    if (!parallel_) {
      if (peers && peers->size() > 1)
        throw std::invalid_argument("tissue: the model has one subdomain (potts.subdomains): it cannot be spread over " +
                                    std::to_string(peers->size()) + " processes");
      return;
    }
    parallel_->spread_over(peers, how);
    peers_ = peers, how_ = how;
  }
  [[nodiscard]] std::string sweep_layout() const override { return parallel_ ? parallel_->layout().describe() : std::string(); }
  [[nodiscard]] std::uint64_t held_back() const override { return held_before_ + (parallel_ ? parallel_->held_back() : 0); }
  [[nodiscard]] halo_traffic halo() const override { return parallel_ ? parallel_->halo() : halo_traffic{}; }
  void gather_whole() override {
    if (parallel_) parallel_->gather_whole();
  }
  void gather_totals() override {
    if (parallel_) parallel_->gather_totals();
  }
  [[nodiscard]] std::vector<std::int64_t> summed_over_planes(const std::function<std::vector<std::int64_t>(const plane_window&)>& count) override {
    return parallel_ ? parallel_->summed_over_layers(count) : count(plane_window{});
  }
  [[nodiscard]] plane_window own_planes() const override { return parallel_ ? parallel_->own_planes() : plane_window{}; }
  [[nodiscard]] gathered words_at_writers(const std::vector<std::uint64_t>& mine) override {
    return parallel_ ? parallel_->words_at_writers(mine) : gathered{};
  }
  void planes_at_writer(const plane_window& w, const plane_visitor<Label, typename lattice_type::image_type>& visit) override {
    if (parallel_) parallel_->planes_at_writer(w, visit);
    else lat_.visit_planes(w, visit);
  }
  void serve_writer() override {
    if (parallel_) parallel_->serve_writer();
  }
  void writer_done() override {
    if (parallel_) parallel_->writer_done();
  }
  [[nodiscard]] double summed_total() override {
    if (!parallel_ || !parallel_->distributed()) return total();
    // The interface term over each process's own planes (it reads the ghost planes around
    // them), summed at process 0 in rank order; the other terms read totals, which process 0
    // has (gather_totals first): total()'s terms in its order, rounded in another.
    double contact = h_.template term<0>().total_over(lat_, parallel_->own_planes());
    const auto in = parallel_->words_at_writers({std::bit_cast<std::uint64_t>(contact)});
    for (std::size_t r = 0; r < in.size(); ++r)
      if (const auto theirs = in.of(r); !theirs.empty()) contact += std::bit_cast<double>(theirs[0]);
    double e = 0.0 + contact + h_.template term<1>().total(lat_);
    if constexpr (ConservativeTerm<optional_terms, lattice_type>) e += h_.template term<2>().total(lat_);
    return e;
  }
  void quench() override { mc_.quench(); }
  void solve() override {
    // On the parallel sweep's threads (the same field on any number of them); every MPI
    // process solves the whole field, as it holds the whole lattice.
    worker_team* team = parallel_ ? &parallel_->team() : nullptr;
    for (std::size_t k = 0; k < solvers_.size(); ++k) solvers_[k].step(lat_, *fields_[k], team);
  }
  [[nodiscard]] std::span<const double> field_storage(std::size_t field) const noexcept override {
    return field < fields_.size() ? fields_[field]->storage() : std::span<const double>();
  }
  void set_field(std::size_t field, std::span<const double> values) override {
    if (field >= fields_.size())
      throw std::invalid_argument("tissue::set_field: the model has " + std::to_string(fields_.size()) + " field(s), no field " + std::to_string(field));
    auto& f = *fields_[field];
    const auto& g = f.geo();
    if (values.size() != g.site_count())
      throw std::invalid_argument("tissue::set_field: " + std::to_string(values.size()) + " values for a field of " + std::to_string(g.site_count()) +
                         " sites (one per site, x fastest)");
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!(std::isfinite(values[k]) && values[k] >= 0))
        throw std::invalid_argument("tissue::set_field: value " + std::to_string(k) + " is " + std::to_string(values[k]) +
                           " (a concentration: finite and >= 0); the field is unchanged");
    for (std::size_t k = 0; k < values.size(); ++k) f[g.real_site(k)] = values[k];
    solvers_[field].invalidate();  // its halos (and restricted spans) are re-read from the new values
  }
  void set_chemotaxis(label_type l, double lambda, std::size_t field) override {
    if (field >= fields_.size())
      throw std::invalid_argument("tissue::set_cell_chemotaxis: the model has " + std::to_string(fields_.size()) + " field(s), no field " +
                                  std::to_string(field));
    chemotaxes()[field].set_cell_lambda(l, lambda);
    if (!std::isnan(lambda)) extras().template switch_on<chemotaxis_term>();
  }
  [[nodiscard]] double chemotaxis_of(label_type l, std::size_t field) const override {
    return field < fields_.size() ? extras().template term<chemotaxis_term>()[field].cell_lambda(l) : NAN;
  }
  void set_volume(label_type l, double lambda, double target) override { h_.template term<1>().set(l, lambda, target); }
  void set_surface(label_type l, double lambda, double target) override {
    extras().template term<surface_term>().set(l, lambda, target);
    if (lambda > 0 && !extras().template on<surface_term>())
      extras().template switch_on<surface_term>();  // recount() follows: it was not kept while off
  }
  void constrain(label_type l) override {
    extras().template term<connectivity_term>().constrain(l);
    extras().template switch_on<connectivity_term>();
  }
  void release(label_type l) override { extras().template term<connectivity_term>().release(l); }
  [[nodiscard]] std::pair<double, double> volume_of(label_type l) const override {
    return {h_.template term<1>().lambda(l), h_.template term<1>().target(l)};
  }
  [[nodiscard]] std::pair<double, double> surface_of(label_type l) const override {
    return {extras().template term<surface_term>().lambda(l), extras().template term<surface_term>().target(l)};
  }
  [[nodiscard]] bool constrained(label_type l) const override { return extras().template term<connectivity_term>().constrained(l); }
  [[nodiscard]] std::optional<std::int64_t> kept_surface(label_type l) const override {
    const auto& surface = extras().template term<surface_term>();
    if (!extras().template on<surface_term>() || !(surface.lambda(l) > 0)) return std::nullopt;
    return surface.surface(l);  // compartment scope: the key is the label
  }
  void recount() override { extras().template term<surface_term>().recount(lat_); }
  [[nodiscard]] double total() const override { return h_.total(lat_); }
  void save(io::checkpoint_archive& a, const plane_window& share, const typename lattice_type::planes_type* from) const override {
    io::save_sweep(a, mc_);
    if (from) io::save_lattice(a, lat_, *from);
    else if (share.whole()) io::save_lattice(a, lat_);
    else io::save_lattice_share(a, lat_, share);
    io::save_terms(a, h_);
    for (std::size_t k = 0; k < fields_.size(); ++k) io::save_field(a, field_names_[k], lat_, *fields_[k]);
  }
  void load_sweep(const io::checkpoint_archive& a) override { io::load_sweep(a, mc_); }
  void load_terms(const io::checkpoint_archive& a) override {
    io::load_terms(a, h_, lat_);
    // On exactly when the saved state uses them (a run may have switched them on).
    bool surface = false, connected = false;
    for (std::size_t l = 2; l < lat_.label_count(); ++l) {
      surface = surface || extras().template term<surface_term>().lambda(l) > 0;
      connected = connected || extras().template term<connectivity_term>().constrained(l);
    }
    extras().template switch_on<surface_term>(surface);
    extras().template switch_on<connectivity_term>(connected);
    bool own_chemotaxis = false;
    for (std::size_t k = 0; k < fields_.size(); ++k)
      for (std::size_t l = 2; l < lat_.label_count() && !own_chemotaxis; ++l)
        own_chemotaxis = !std::isnan(chemotaxes()[k].cell_lambda(l));
    if (own_chemotaxis) extras().template switch_on<chemotaxis_term>();
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      io::load_field(a, field_names_[k], lat_, *fields_[k]);
      solvers_[k].invalidate();
    }
  }

 private:
  /// The fields, each at a fixed address (the chemotaxis terms point at them).
  static std::vector<std::unique_ptr<field_type>> make_fields(const lattice_type& lat, std::size_t n) {
    std::vector<std::unique_ptr<field_type>> out;
    for (std::size_t k = 0; k < n; ++k) out.push_back(std::make_unique<field_type>(lat.geo()));
    return out;
  }
  [[nodiscard]] optional_terms& extras() noexcept { return h_.template term<2>(); }
  [[nodiscard]] const optional_terms& extras() const noexcept { return h_.template term<2>(); }
  [[nodiscard]] chemotaxis_on_fields<field_type>& chemotaxes() noexcept { return extras().template term<chemotaxis_term>(); }
  [[nodiscard]] const chemotaxis_on_fields<field_type>& chemotaxes() const noexcept { return extras().template term<chemotaxis_term>(); }

  lattice_type& lat_;
  std::vector<std::unique_ptr<field_type>> fields_;  // before h_: the chemotaxis terms keep their addresses
  std::vector<diffusion_solver<Dim>> solvers_;
  std::vector<std::string> field_names_;  // the checkpoint sections, "field.<name>"
  energy h_;
  using sweep_type = metropolis<lattice_type, energy, chosen_sampler>;
  using parallel_type = parallel_sweep<sweep_type>;
  sweep_type mc_;
  std::uint64_t block_seed_;                 ///< the parallel sweep's key: the seed, apart from the model generator's
  std::unique_ptr<parallel_type> parallel_;  ///< when the spec asks for more than one subdomain
  std::uint64_t held_before_ = 0;
  sweep_peers* peers_ = nullptr;
  sharing how_ = sharing::replicated;
};

template <std::size_t Dim, class Label>
std::unique_ptr<tissue_engine<Dim, Label>> make_engine(lattice<Dim, Label>& lat, const tissue_spec& s, const std::vector<type_id>& types) {
  const int c = s.contact_order, f = s.surface_order;
  if (f == 1) {
    switch (c) {
      case 1: return std::make_unique<engine_of<Dim, Label, 1, 1>>(lat, s, types);
      case 2: return std::make_unique<engine_of<Dim, Label, 2, 1>>(lat, s, types);
      case 3: return std::make_unique<engine_of<Dim, Label, 3, 1>>(lat, s, types);
      case 4: return std::make_unique<engine_of<Dim, Label, 4, 1>>(lat, s, types);
      default: break;
    }
  }
  constexpr int moore = Dim == 2 ? 2 : 3;
  if (c == moore && f == moore) return std::make_unique<engine_of<Dim, Label, moore, moore>>(lat, s, types);
  throw std::logic_error("tissue: unchecked neighbour orders");
}


}  // namespace

// ----- the model ---------------------------------------------------------------------------------
template <std::size_t Dim, class Label>
tissue<Dim, Label>::tissue(tissue_spec spec) : tissue(std::move(spec), plane_window{}, true, false) {}
template <std::size_t Dim, class Label>
tissue<Dim, Label>::tissue(tissue_spec spec, plane_window window) : tissue(std::move(spec), window, false, false) {}
template <std::size_t Dim, class Label>
tissue<Dim, Label>::tissue(tissue_spec spec, plane_window window, window_start start)
    : tissue(std::move(spec), window, start == window_start::by_initialisers, true) {}
template <std::size_t Dim, class Label>
bool tissue<Dim, Label>::windows_set_up(const tissue_spec& spec) {
  return spec.initializers.empty() || (spec.initializers.size() == 1 && !std::holds_alternative<pif_spec>(spec.initializers.front()));
}
template <std::size_t Dim, class Label>
plane_window tissue<Dim, Label>::window_of(const tissue_spec& spec, int rank, int ranks) {
  const auto geo = tissue_detail::geometry_of<Dim>(spec);
  const int reach = reach_of_order<Dim>(spec.copy_order);
  return decomposition<Dim>::of(geo, resolved_subdomains(spec), block_separation(reach)).window_of(rank, ranks, ghost_planes(reach));
}
template <std::size_t Dim, class Label>
tissue<Dim, Label>::tissue(tissue_spec spec, plane_window window, bool initialise, bool windowed_start)
    : spec_(std::move(spec)), lat_(tissue_detail::geometry_of<Dim>(spec_), window), g_(spec_.seed) {
  if (!initialise || windowed_start) require_distributable();  // a process of a distributed run
  if (initialise && windowed_start && !windows_set_up(spec_))
    throw std::invalid_argument("model: a process cannot set up its own window of this model (a PIF file, or several initialisers): "
                                "start it from a whole tissue's share");
  std::vector<type_id> types;
  for (const auto& t : spec_.types) types.push_back(lat_.add_type(t.name, t.frozen));
  if (!spec_.fields.empty()) lat_.track_members();  // the fields' sources are read from the members
  auto ids = [&](const std::vector<std::string>& names) {
    std::vector<type_id> out;
    for (const auto& n : names) out.push_back(type(n));
    return out;
  };
  constexpr int bits = 8 * sizeof(Label);
  if (const int wanted = label_bits_of(spec_); spec_.label_bits != 0 ? wanted != bits : wanted > bits)
    throw std::invalid_argument(spec_.label_bits != 0
                                    ? "model: potts.label_bits: the model asks for " + std::to_string(wanted) + "-bit labels, this tissue has " +
                                          std::to_string(bits) + "-bit ones (model::with_tissue_type builds the type a model needs)"
                                    : std::string("model: potts.label_bits: the initialisers place more than 65 534 cells, more than 16-bit "
                                                  "labels hold (model::with_tissue_type builds a tissue with 32-bit labels)"));
  std::vector<label_type> made;
  if (initialise && lat_.windowed()) lat_.follow_paints_beyond_window(true);  // every process paints every site
  try {  // an explicit 16 bits can still be too few (a PIF's lines only bound its cells): named
    for (std::size_t i = 0; initialise && i < spec_.initializers.size(); ++i) {
      const auto& init = spec_.initializers[i];
      std::vector<label_type> these;
      if (const auto* b = std::get_if<blob_spec>(&init)) {
        these = blob_initializer(lat_, tissue_detail::blob_layout_of(*b, ids(b->types)), g_);
      } else if (const auto* u = std::get_if<uniform_spec>(&init)) {
        these = uniform_initializer(lat_, tissue_detail::uniform_layout_of<Dim>(*u, ids(u->types)), g_);
      } else {
        const auto& file = std::get<pif_spec>(init).file;
        std::ifstream in(file);
        if (!in) throw std::invalid_argument("model: initializers[" + std::to_string(i) + "].file: cannot open " + file);
        const std::size_t labels_before = lat_.label_count(), types_before = lat_.type_count();
        io::read_pif(in, file, lat_);
        if (lat_.type_count() != types_before)
          throw std::invalid_argument("model: " + file + " names the type \"" +
                                      lat_.type_name(type_id(static_cast<std::uint8_t>(types_before))) +
                                      "\", which the model does not declare");
        for (std::size_t l = labels_before; l < lat_.label_count(); ++l) these.push_back(static_cast<label_type>(l));
      }
      made.insert(made.end(), these.begin(), these.end());
    }
  } catch (const std::length_error&) {  // the label registry full
    throw std::invalid_argument("model: potts.label_bits: the initialisers place more cells than " + std::to_string(bits) +
                                "-bit labels hold" + (bits < 32 ? std::string(": set potts.label_bits = 32") : std::string()));
  }
  if (lat_.windowed()) lat_.follow_paints_beyond_window(false);
  // The sweep is assembled on the initial lattice (an automatic sampler chooses from it, as a
  // hand-built metropolis does after its initialiser), then every cell gets its type's defaults.
  engine_ = make_engine<Dim, Label>(lat_, spec_, types);
  for (const auto l : made) adopt(l, false);
  engine_->recount();
}

template <std::size_t Dim, class Label>
tissue<Dim, Label>::~tissue() = default;


template <std::size_t Dim, class Label>
std::string tissue<Dim, Label>::sweep_layout() const {
  return engine_->sweep_layout();
}
template <std::size_t Dim, class Label>
std::uint64_t tissue<Dim, Label>::held_back() const {
  return engine_->held_back();
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::gather_whole() {
  engine_->gather_whole();
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::gather_totals() {
  engine_->gather_totals();
}
template <std::size_t Dim, class Label>
std::vector<std::int64_t> tissue<Dim, Label>::summed_contact_bonds_by_type() {
  return engine_->summed_over_planes([&](const plane_window& planes) { return contact_bonds_by_type(lat_, 1, planes); });
}
template <std::size_t Dim, class Label>
std::vector<std::int64_t> tissue<Dim, Label>::summed_surfaces() {
  return engine_->summed_over_planes([&](const plane_window& planes) { return surfaces_of(planes); });
}
template <std::size_t Dim, class Label>
std::vector<std::vector<neighbour_contact>> tissue<Dim, Label>::summed_neighbour_table() {
  auto table = neighbour_table(lat_, 1, engine_->own_planes());
  std::vector<std::uint64_t> mine;  // each pair once: (a, b, area) with a < b
  for (std::size_t a = 0; a < table.size(); ++a)
    for (const auto& [b, area] : table[a])
      if (a < b) mine.insert(mine.end(), {a, b, static_cast<std::uint64_t>(area)});
  const auto in = engine_->words_at_writers(mine);  // nothing arrives but at the writers
  if (in.words.size() % 3 != 0) throw std::logic_error("tissue: a process's contacts come in threes");
  for (std::size_t k = 0; k < in.words.size(); k += 3) {
    const auto a = static_cast<std::size_t>(in.words[k]), b = static_cast<std::size_t>(in.words[k + 1]);
    if (a >= table.size() || b >= table.size()) throw std::logic_error("tissue: a process sent a contact of a label that is not");
    const auto area = static_cast<std::int64_t>(in.words[k + 2]);
    add_contact(table, a, b, area), add_contact(table, b, a, area);
  }
  return table;
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::for_each_plane_at_writer(const plane_window& w, const plane_visitor<label_type, typename lattice_type::image_type>& visit) {
  engine_->planes_at_writer(w, visit);
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::serve_writer() {
  engine_->serve_writer();
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::writer_done() {
  engine_->writer_done();
}
template <std::size_t Dim, class Label>
typename tissue<Dim, Label>::lattice_type::planes_type tissue<Dim, Label>::planes_at_writer() {
  return [this](const plane_window& w, const plane_visitor<label_type, typename lattice_type::image_type>& visit) { for_each_plane_at_writer(w, visit); };
}
template <std::size_t Dim, class Label>
double tissue<Dim, Label>::summed_total_energy() {
  return engine_->summed_total();
}
template <std::size_t Dim, class Label>
halo_traffic tissue<Dim, Label>::halo() const {
  return engine_->halo();
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::spread_over(sweep_peers* peers, sharing how) {
  if (how == sharing::distributed) require_distributable();
  engine_->spread_over(peers, how);
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::require_distributable() const {
  if (const auto why = distributed_refusal(spec_); !why.empty()) throw std::invalid_argument("model: cannot be distributed: " + why);
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::set_threads(int threads) {
  auto changed = spec_;
  changed.threads = threads;
  if (changed.subdomains == 0) changed.subdomains = resolved_subdomains(spec_);  // the decomposition stays
  check(changed);  // in range, and no more than the subdomains
  spec_ = std::move(changed);
  engine_->set_threads(threads);
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::step() {
  if (mcs_ == spec_.steps && spec_.anneal > 0) engine_->quench();  // CompuCell3D's Anneal: the steps after Steps at T = 0
  counts_ += engine_->sweep(g_, mcs_);
  ++mcs_;
  engine_->solve();
  for (const auto& r : spec_.rules) apply(r);
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::apply(const rule_spec& r) {
  const auto& types = std::visit([](const auto& x) -> const std::vector<std::string>& { return x.types; }, r);
  const auto every = std::visit([](const auto& x) { return x.every; }, r);
  if (mcs_ % every != 0) return;
  std::vector<label_type> cells;  // the living cells of the rule's types, in label order, before it runs
  for (std::size_t l = 2; l < lat_.label_count(); ++l) {
    const auto label = static_cast<label_type>(l);
    if (lat_.cell_of(label) == environment || lat_.volume(label) == 0) continue;
    const auto& name = lat_.type_name(lat_.type_of(label));
    if (std::find(types.begin(), types.end(), name) != types.end()) cells.push_back(label);
  }
  if (const auto* g = std::get_if<growth_rule>(&r)) {
    for (const auto l : cells) {
      const auto [lambda, target] = engine_->volume_of(l);
      engine_->set_volume(l, lambda, std::max(0.0, target + g->rate * static_cast<double>(g->every)));
    }
  } else if (const auto* d = std::get_if<division_rule>(&r)) {
    // A cell divides at most once per run of the rule, however many of its compartments qualify
    // (a division cuts them all).
    std::set<cell_id> divided;
    for (const auto l : cells)
      if (static_cast<double>(lat_.volume(l)) >= d->volume && divided.insert(lat_.cell_of(l)).second) (void)divide(l, d->axis);
  } else {
    const auto& death = std::get<death_rule>(r);
    for (const auto l : cells)
      if (static_cast<double>(lat_.volume(l)) < death.volume_below || (death.probability > 0 && uniform01(g_) < death.probability))
        remove(l);
  }
}

template <std::size_t Dim, class Label>
type_id tissue<Dim, Label>::type(std::string_view name) const {
  if (tissue_detail::is_medium(name)) return medium_type;
  for (std::size_t t = 2; t < lat_.type_count(); ++t)
    if (lat_.type_name(type_id(static_cast<std::uint8_t>(t))) == name) return type_id(static_cast<std::uint8_t>(t));
  throw std::invalid_argument("tissue: no type called \"" + std::string(name) + "\"");
}

template <std::size_t Dim, class Label>
std::size_t tissue<Dim, Label>::cell_count() const {
  std::size_t n = 0;
  for (std::size_t l = 2; l < lat_.label_count(); ++l) {
    const auto label = static_cast<label_type>(l);
    n += lat_.cell_of(label) != environment && lat_.volume(label) > 0;
  }
  return n;
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::adopt(label_type l) {
  adopt(l, true);
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::adopt(label_type l, bool recount) {
  const type_id t = lat_.type_of(l);
  if (index_of(t) < 2) throw std::invalid_argument("tissue::adopt: label " + std::to_string(l) + " is no cell's");
  const auto& d = spec_.types[index_of(t) - 2];
  if (d.lambda_volume > 0) engine_->set_volume(l, d.lambda_volume, d.target_volume);
  if (d.lambda_surface > 0) {
    engine_->set_surface(l, d.lambda_surface, d.target_surface);
    if (recount) engine_->recount();
  }
  if (d.connected) engine_->constrain(l);
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::set_cell_volume(label_type l, double lambda, double target) {
  engine_->set_volume(l, lambda, target);
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::set_cell_surface(label_type l, double lambda, double target) {
  engine_->set_surface(l, lambda, target);
  engine_->recount();
}

template <std::size_t Dim, class Label>
std::pair<double, double> tissue<Dim, Label>::cell_volume(label_type l) const {
  return engine_->volume_of(l);
}
template <std::size_t Dim, class Label>
std::pair<double, double> tissue<Dim, Label>::cell_surface(label_type l) const {
  return engine_->surface_of(l);
}

template <std::size_t Dim, class Label>
std::vector<std::int64_t> tissue<Dim, Label>::surfaces() const {
  return surfaces_of({});
}
template <std::size_t Dim, class Label>
std::vector<std::int64_t> tissue<Dim, Label>::surfaces_of(const plane_window& planes) const {
  // CompuCell3D's SurfaceTracker: per label, the neighbours (of the surface order) of its sites
  // that belong to another label, the lattice's outside excluded; the surface term's own
  // count where it keeps one (the same number while its state is exact) — over the whole
  // lattice only: a share of planes counts sites (a distributed run keeps no surface term).
  std::vector<std::int64_t> out(lat_.label_count(), 0);
  std::vector<std::int32_t> offsets;
  for (const auto& o : stencil_of_order<Dim>(spec_.surface_order)) offsets.push_back(static_cast<std::int32_t>(lat_.geo().linear_offset(o)));
  std::vector<bool> kept(lat_.label_count(), false);
  if (planes.whole())
    for (std::size_t l = 2; l < lat_.label_count(); ++l)
      if (const auto k = engine_->kept_surface(static_cast<label_type>(l))) out[l] = *k, kept[l] = true;
  lat_.for_each_site_of(planes, [&](site_index s) {
    const auto l = lat_[s];
    if (kept[l]) return;
    for (const auto d : offsets) {
      const auto n = lat_[static_cast<site_index>(static_cast<std::int64_t>(s) + d)];
      if (n != lattice_type::outside && n != l) ++out[l];
    }
  });
  return out;
}

template <std::size_t Dim, class Label>
std::optional<typename tissue<Dim, Label>::label_type> tissue<Dim, Label>::divide(label_type l, division_axis axis) {
  if (!lat_.registry().contains(l) || lat_.cell_of(l) == environment || lat_.volume(l) == 0)
    throw std::invalid_argument("tissue::divide: label " + std::to_string(l) + " is no living cell's");
  const cell_id c = lat_.cell_of(l);
  require_labels(labels_of(lat_, c).size(), "tissue::divide");
  keep_members();
  const auto d = divide_cell(lat_, c, axis, g_);
  if (!d) return std::nullopt;
  // Every compartment is cut by the plane (model/life_cycle.hpp); each pair (mother's
  // compartment, daughter's) gets CompuCell3D's default update_attributes: the mother's target
  // volume halved, then copied, and the rest copied.
  label_type daughter = d->compartments.front().second;
  bool recount = false;
  for (const auto& [m, x] : d->compartments) {
    if (m == l) daughter = x;
    const auto [lv, tv] = engine_->volume_of(m);
    engine_->set_volume(m, lv, tv / 2.0);
    engine_->set_volume(x, lv, tv / 2.0);
    const auto [ls, ts] = engine_->surface_of(m);
    if (ls > 0) engine_->set_surface(x, ls, ts), recount = true;
    if (engine_->constrained(m)) engine_->constrain(x);
    for (std::size_t k = 0; k < spec_.fields.size(); ++k)
      if (const double own = engine_->chemotaxis_of(m, k); !std::isnan(own)) engine_->set_chemotaxis(x, own, k);
  }
  if (recount) engine_->recount();
  return daughter;
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::remove(label_type l) {
  if (!lat_.registry().contains(l) || lat_.cell_of(l) == environment)
    throw std::invalid_argument("tissue::remove: label " + std::to_string(l) + " is no cell's");
  keep_members();
  remove_cell(lat_, lat_.cell_of(l));
  engine_->set_volume(l, 0, 0);  // a reused label starts from its new type's defaults (adopt)
  if (engine_->surface_of(l).first > 0) engine_->set_surface(l, 0, 0);
  engine_->release(l);
  for (std::size_t k = 0; k < spec_.fields.size(); ++k)
    if (!std::isnan(engine_->chemotaxis_of(l, k))) engine_->set_chemotaxis(l, NAN, k);
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::set_type(label_type l, std::string_view type_name) {
  if (!lat_.registry().contains(l) || lat_.cell_of(l) == environment)
    throw std::invalid_argument("tissue::set_type: label " + std::to_string(l) + " is no cell's");
  const type_id t = type(type_name);
  if (t == medium_type) throw std::invalid_argument("tissue::set_type: a cell cannot become Medium (remove it instead)");
  lat_.set_type(l, t);
  const auto& d = spec_.types[index_of(t) - 2];
  engine_->set_volume(l, d.lambda_volume, d.target_volume);
  if (d.lambda_surface > 0 || engine_->surface_of(l).first > 0) engine_->set_surface(l, d.lambda_surface, d.target_surface);
  if (d.lambda_surface > 0) engine_->recount();
  if (d.connected) engine_->constrain(l);
  else engine_->release(l);
  for (std::size_t k = 0; k < spec_.fields.size(); ++k)  // the new type's chemotaxis
    if (!std::isnan(engine_->chemotaxis_of(l, k))) engine_->set_chemotaxis(l, NAN, k);
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::set_cell_chemotaxis(label_type l, double lambda, std::size_t field) {
  if (!lat_.registry().contains(l) || lat_.cell_of(l) == environment || lat_.volume(l) == 0)
    throw std::invalid_argument("tissue::set_cell_chemotaxis: label " + std::to_string(l) + " is no living cell's");
  engine_->set_chemotaxis(l, lambda, field);
}

template <std::size_t Dim, class Label>
double tissue<Dim, Label>::cell_chemotaxis(label_type l, std::size_t field) const {
  return engine_->chemotaxis_of(l, field);
}

template <std::size_t Dim, class Label>
std::span<const double> tissue<Dim, Label>::field_storage(std::size_t field) const noexcept {
  return engine_->field_storage(field);
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::set_field(std::span<const double> values, std::size_t field) {
  engine_->set_field(field, values);
}

template <std::size_t Dim, class Label>
std::size_t tissue<Dim, Label>::field_index(std::string_view name) const {
  for (std::size_t k = 0; k < spec_.fields.size(); ++k)
    if (spec_.fields[k].name == name) return k;
  std::string names;
  for (const auto& f : spec_.fields) names += (names.empty() ? "" : ", ") + f.name;
  throw std::invalid_argument("tissue: no field called \"" + std::string(name) + "\" (the model's fields: " + (names.empty() ? "none" : names) + ")");
}

template <std::size_t Dim, class Label>
typename tissue<Dim, Label>::label_type tissue<Dim, Label>::new_cell(std::string_view name) {
  const type_id t = type(name);
  if (index_of(t) < 2) throw std::invalid_argument("tissue::new_cell: \"" + std::string(name) + "\" is no cell type");
  require_labels(1, "tissue::new_cell");
  const label_type l = lat_.add_compartment(lat_.new_cell(), t);
  adopt(l, false);  // no sites yet: nothing to recount
  return l;
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::set_labels(std::span<const std::int64_t> labels) {
  const auto& g = lat_.geo();
  if (labels.size() != g.site_count())
    throw std::invalid_argument("tissue::set_labels: " + std::to_string(labels.size()) + " labels for a lattice of " +
                                std::to_string(g.site_count()) + " sites (one per site, x fastest)");
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const std::int64_t l = labels[k];
    const auto x = static_cast<label_type>(l);
    const bool released = l > lattice_type::outside && static_cast<std::uint64_t>(l) < lat_.label_count() && lat_.cell_of(x) == environment &&
                          lat_.type_of(x) == medium_type;  // a removed cell's label, free for reuse
    if (l < 0 || static_cast<std::uint64_t>(l) >= lat_.label_count() || x == lattice_type::outside || released)
      throw std::invalid_argument("tissue::set_labels: site " + std::to_string(k) + " has label " + std::to_string(l) +
                                  ", which is no label of the lattice (medium, a cell's from new_cell or the initialisers); "
                                  "the lattice is unchanged");
  }
  bool changed = false;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const site_index s = g.real_site(k);
    const auto l = static_cast<label_type>(labels[k]);
    if (lat_[s] != l) lat_.set_label(s, l), changed = true;
  }
  if (changed) engine_->recount();  // the surfaces of cells whose term was off are counted afresh too
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::keep_members() {
  // A division or a removal reads the cell's sites: from the member lists, O(sites of the cell),
  // rather than a scan of the lattice each time (a tissue of 10^4 dividing cells spent seconds
  // per MCS in those scans). Started at the first one, O(sites) once; the outputs are the same
  // (model/life_cycle.hpp reads the sites in storage order either way).
  if (!lat_.tracks_members()) lat_.track_members();
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::require_labels(std::size_t n, const char* what) const {
  if (lat_.registry().room() >= n) return;
  throw std::length_error(std::string(what) + ": every " + std::to_string(8 * sizeof(Label)) + "-bit label is in use (" +
                          std::to_string(std::size_t{std::numeric_limits<Label>::max()} - 1) + " cells at once at most)" +
                          (sizeof(Label) < 4 ? std::string("; set potts.label_bits = 32 for more") : std::string()));
}

template <std::size_t Dim, class Label>
double tissue<Dim, Label>::total_energy() const {
  return engine_->total();
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::save(io::checkpoint_archive& a) const {
  save_share(a, {});  // the whole lattice
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::save(io::checkpoint_archive& a, const typename lattice_type::planes_type& from) const {
  save_with(a, {}, &from);
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::save_share(io::checkpoint_archive& a, const plane_window& window) const {
  save_with(a, window, nullptr);
}
template <std::size_t Dim, class Label>
void tissue<Dim, Label>::save_with(io::checkpoint_archive& a, const plane_window& window, const typename lattice_type::planes_type* from) const {
  engine_->save(a, window, from);
  io::save_generator(a, "rng", g_);
  io::save_counters(a, mcs_, counts_);
}

template <std::size_t Dim, class Label>
void tissue<Dim, Label>::load(const io::checkpoint_archive& a) {
  engine_->load_sweep(a);  // the order of io/model_state.hpp: sweep, lattice, terms, the rest
  if (a.has("members")) keep_members();  // saved after a division had started them (keep_members)
  io::load_lattice(a, lat_);
  engine_->load_terms(a);
  io::load_generator(a, "rng", g_);
  std::tie(mcs_, counts_) = io::load_counters<sweep_counts>(a);
  if (mcs_ > spec_.steps && spec_.anneal > 0) engine_->quench();  // saved during the anneal
}


}  // namespace cellpotts::model
