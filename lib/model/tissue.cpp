#include "cellpotts/model/tissue.hpp"

#include <cmath>
#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/hamiltonian/connectivity_constraint.hpp"
#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/hamiltonian/switchable.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/io/model_state.hpp"
#include "cellpotts/io/pif.hpp"
#include "cellpotts/mc/parallel_sweep.hpp"
#include "cellpotts/model/initializers.hpp"
#include "cellpotts/pde/diffusion_solver.hpp"
#include "cellpotts/pde/field.hpp"

namespace cellpotts::model {

namespace {

/// A name as an error message may quote it: bytes outside printable ASCII as '?'.
std::string printable_name(const std::string& s) {
  std::string o;
  for (const unsigned char c : s.substr(0, 100)) o += (c >= 0x20 && c < 0x7F) ? static_cast<char>(c) : '?';
  return o;
}

[[noreturn]] void refuse(const std::string& key, const std::string& what) {
  throw std::invalid_argument("model: " + key + ": " + what);
}

void require_number(const std::string& key, const parameter_info& p, double v) {
  if (!allows(p, v)) refuse(key, format_value(v) + " is not allowed: " + allowed_text(p));
}

const parameter_info& declared(std::span<const parameter_info> ps, std::string_view name) {
  for (const auto& p : ps)
    if (p.name == name) return p;
  throw std::logic_error("tissue: no declaration of " + std::string(name));
}

bool is_medium(std::string_view name) { return name == "Medium" || name == "medium"; }

/// Type and field names appear in CSV columns, TOML and VTI files: letters, digits, '_', '-', '.'.
void require_name(const std::string& key, const std::string& name) {
  if (name.empty() || name.size() > 100) refuse(key, "a name of 1 to 100 characters");
  for (const unsigned char c : name)
    if (!(std::isalnum(c) || c == '_' || c == '-' || c == '.'))
      refuse(key, "\"" + printable_name(name) + "\" is not allowed: letters, digits, '_', '-' and '.' only");
}
/// Free text (the model's name, a PIF path): valid UTF-8 without control characters.
void require_text(const std::string& key, const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = n > 0 && i + n <= text.size() && !(n == 1 && (c < 0x20 || c == 0x7F));
    for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (!ok) refuse(key, "holds a control character or bytes that are not UTF-8");
    i += n;
  }
}

/// The lattice's geometry (of a spec whose extents and boundaries are checked).
template <std::size_t Dim>
geometry<Dim> geometry_checked(const tissue_spec& s) {
  coord<Dim> e{};
  std::array<boundary, Dim> bc{};
  for (std::size_t a = 0; a < Dim; ++a) e[a] = s.extent[a], bc[a] = s.boundaries[a];
  return geometry<Dim>(e, bc);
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
int subdomains_of(const tissue_spec& s) {
  if (s.subdomains > 0) return s.subdomains;
  if (s.threads <= 1) return 1;
  if (s.extent.size() == 2) return decomposition<2>::default_count(geometry_checked<2>(s), s.threads, separation_of<2>(s.copy_order));
  return decomposition<3>::default_count(geometry_checked<3>(s), s.threads, separation_of<3>(s.copy_order));
}

/// The (contact, surface) neighbour orders a tissue can be compiled with.
bool supported_orders(std::size_t dim, int contact, int surface) {
  if (surface == 1) return contact >= 1 && contact <= 4;
  return contact == surface && surface == (dim == 2 ? 2 : 3);
}

}  // namespace

void check(const tissue_spec& s) {
  const auto& P = tissue_spec::parameters;
  require_text("model.name", s.name);
  const std::size_t dim = s.extent.size();
  if (dim != 2 && dim != 3) refuse("dimensions", "needs 2 or 3 axes, not " + std::to_string(dim));
  for (std::size_t a = 0; a < dim; ++a) require_number("dimensions[" + std::to_string(a) + "]", declared(P, "dimensions"), s.extent[a]);
  if (s.boundaries.size() != dim)
    refuse("boundaries", "needs one entry per axis (" + std::to_string(dim) + "), not " + std::to_string(s.boundaries.size()));
  for (std::size_t a = 0; a < dim; ++a)
    if (s.boundaries[a] == boundary::periodic && s.extent[a] < geometry<3>::min_periodic_extent)
      refuse("dimensions[" + std::to_string(a) + "]", std::to_string(s.extent[a]) + " is too small for a periodic axis: at least " +
                                                          std::to_string(geometry<3>::min_periodic_extent));
  try {  // the geometry's own limits (storage sites addressable by a site index)
    if (dim == 2) (void)geometry_checked<2>(s);
    else (void)geometry_checked<3>(s);
  } catch (const std::invalid_argument& e) {
    refuse("dimensions", e.what());
  }
  require_number("temperature", declared(P, "temperature"), s.temperature);
  require_number("copy_order", declared(P, "copy_order"), s.copy_order);
  require_number("threads", declared(P, "threads"), s.threads);
  require_number("subdomains", declared(P, "subdomains"), s.subdomains);
  if (s.subdomains > 0 && s.threads > s.subdomains)
    refuse("threads", std::to_string(s.threads) + " with subdomains = " + std::to_string(s.subdomains) + ": at most " +
                          std::to_string(s.subdomains) + " (a subdomain's block is swept by one thread; 1 subdomain: the serial sweep)");
  if (const int n = subdomains_of(s); n > 1) {
    if (s.sampler != chosen_sampler::kind::automatic && s.sampler != chosen_sampler::kind::uniform)
      refuse("sampler", std::string("\"") + std::string(name_of(s.sampler)) +
                            "\" with more than one subdomain: the parallel sweep draws its sources uniformly (auto or uniform)");
    try {  // the parallel sweep's decomposition fits the lattice
      if (dim == 2) (void)decomposition<2>::grid_for(geometry_checked<2>(s), n, separation_of<2>(s.copy_order));
      else (void)decomposition<3>::grid_for(geometry_checked<3>(s), n, separation_of<3>(s.copy_order));
    } catch (const std::invalid_argument& e) {
      refuse("subdomains", e.what());
    }
  }
  require_number("contact_order", declared(P, "contact_order"), s.contact_order);
  require_number("surface_order", declared(P, "surface_order"), s.surface_order);
  if (!supported_orders(dim, s.contact_order, s.surface_order))
    refuse("surface_order", std::to_string(s.surface_order) + " with contact_order " + std::to_string(s.contact_order) +
                                " is not offered: surface order 1 with any contact order, or " +
                                (dim == 2 ? std::string("2 with contact order 2 (Moore, Artistoo's)") : std::string("3 with contact order 3 (Artistoo's)")));
  // Types: unique names, not Medium, numbers in range.
  std::set<std::string> names;
  if (s.types.empty()) refuse("cell_types", "the model has no cell type");
  if (s.types.size() > 250) refuse("cell_types", std::to_string(s.types.size()) + " types; at most 250");
  for (std::size_t i = 0; i < s.types.size(); ++i) {
    const auto& t = s.types[i];
    const std::string key = "cell_types[" + std::to_string(i) + "]";
    require_name(key + ".name", t.name);
    if (is_medium(t.name) || t.name == "outside") refuse(key + ".name", "\"" + t.name + "\" is reserved (the medium is type 0 already)");
    if (!names.insert(t.name).second) refuse(key + ".name", "\"" + t.name + "\" is named twice");
    const auto& TP = tissue_type::parameters;
    require_number(key + ".volume.target", declared(TP, "volume.target"), t.target_volume);
    require_number(key + ".volume.lambda", declared(TP, "volume.lambda"), t.lambda_volume);
    require_number(key + ".surface.target", declared(TP, "surface.target"), t.target_surface);
    require_number(key + ".surface.lambda", declared(TP, "surface.lambda"), t.lambda_surface);
    require_number(key + ".act.lambda", declared(TP, "act.lambda"), t.lambda_act);
    require_number(key + ".act.max", declared(TP, "act.max"), t.max_act);
  }
  auto known = [&](const std::string& key, const std::string& name) {
    if (!is_medium(name) && !names.count(name)) refuse(key, "\"" + printable_name(name) + "\" is not a type of the model (nor Medium)");
  };
  auto check_pairs = [&](const std::vector<type_pair_energy>& table, const std::string& name) {
    std::set<std::pair<std::string, std::string>> pairs;
    for (std::size_t i = 0; i < table.size(); ++i) {
      const auto& e = table[i];
      const std::string key = name + "[" + std::to_string(i) + "]";
      known(key, e.a);
      known(key, e.b);
      require_number(key, declared(P, "J"), e.j);
      auto a = is_medium(e.a) ? std::string("Medium") : e.a, b = is_medium(e.b) ? std::string("Medium") : e.b;
      if (b < a) std::swap(a, b);
      if (!pairs.insert({a, b}).second) refuse(key, "the pair " + a + "-" + b + " is given twice");
    }
  };
  check_pairs(s.contact, "contact.energies");
  check_pairs(s.contact_internal, "contact.internal");
  for (std::size_t i = 0; i < s.contact_internal.size(); ++i)
    if (is_medium(s.contact_internal[i].a) || is_medium(s.contact_internal[i].b))
      refuse("contact.internal[" + std::to_string(i) + "]", "the medium is no compartment of a cell");
  for (std::size_t i = 0; i < s.rules.size(); ++i) {
    const std::string key = "rules[" + std::to_string(i) + "]";
    auto types = [&](const std::vector<std::string>& ts) {
      if (ts.empty()) refuse(key + ".types", "no type given");
      for (const auto& t : ts)
        if (is_medium(t) || !names.count(t)) refuse(key + ".types", "\"" + printable_name(t) + "\" is not a cell type of the model");
    };
    if (const auto* g = std::get_if<growth_rule>(&s.rules[i])) {
      types(g->types);
      require_number(key + ".rate", declared(growth_rule::parameters, "rate"), g->rate);
      require_number(key + ".every", declared(growth_rule::parameters, "every"), static_cast<double>(g->every));
    } else if (const auto* d = std::get_if<division_rule>(&s.rules[i])) {
      types(d->types);
      require_number(key + ".volume", declared(division_rule::parameters, "volume"), d->volume);
      require_number(key + ".every", declared(division_rule::parameters, "every"), static_cast<double>(d->every));
    } else {
      const auto& death = std::get<death_rule>(s.rules[i]);
      types(death.types);
      require_number(key + ".volume_below", declared(death_rule::parameters, "volume_below"), death.volume_below);
      require_number(key + ".probability", declared(death_rule::parameters, "probability"), death.probability);
      require_number(key + ".every", declared(death_rule::parameters, "every"), static_cast<double>(death.every));
      if (death.volume_below == 0 && death.probability == 0) refuse(key, "a death rule needs volume_below > 0 or probability > 0");
    }
  }
  // One field is the table [field] of a file, several the array [[fields]]: the keys follow.
  std::set<std::string> field_names;
  for (std::size_t k = 0; k < s.fields.size(); ++k) {
    const auto& f = s.fields[k];
    const std::string at = s.fields.size() == 1 ? std::string("field") : "fields[" + std::to_string(k) + "]";
    const auto& FP = field_spec::parameters;
    require_name(at + ".name", f.name);
    if (!field_names.insert(f.name).second) refuse(at + ".name", "\"" + f.name + "\" names two fields");
    require_number(at + ".diffusion", declared(FP, "diffusion"), f.diffusion);
    require_number(at + ".decay", declared(FP, "decay"), f.decay);
    for (std::size_t i = 0; i < f.secretion.size(); ++i) {
      const std::string key = at + ".secretion[" + std::to_string(i) + "]";
      known(key + ".type", f.secretion[i].type);
      if (!f.secretion[i].on_contact_with.empty()) known(key + ".on_contact_with", f.secretion[i].on_contact_with);
      require_number(key + ".rate", declared(FP, "secretion.rate"), f.secretion[i].rate);
    }
    std::set<std::string> uptaking;
    for (std::size_t i = 0; i < f.uptake.size(); ++i) {
      const std::string key = at + ".uptake[" + std::to_string(i) + "]";
      known(key + ".type", f.uptake[i].type);
      if (!uptaking.insert(f.uptake[i].type).second) refuse(key + ".type", "\"" + f.uptake[i].type + "\" is given twice");
      require_number(key + ".max", declared(FP, "uptake.max"), f.uptake[i].max);
      require_number(key + ".relative", declared(FP, "uptake.relative"), f.uptake[i].relative);
    }
    std::set<std::string> chemotaxing;
    for (std::size_t i = 0; i < f.chemotaxis.size(); ++i) {
      const auto& c = f.chemotaxis[i];
      const std::string key = at + ".chemotaxis[" + std::to_string(i) + "]";
      known(key + ".type", c.type);
      if (is_medium(c.type)) refuse(key + ".type", "the medium never chemotaxes (CompuCell3D's)");
      if (!chemotaxing.insert(c.type).second) refuse(key + ".type", "\"" + c.type + "\" is given twice");
      require_number(key + ".lambda", declared(FP, "chemotaxis.lambda"), c.lambda);
      require_number(key + ".saturation", declared(FP, "chemotaxis.saturation"), c.saturation);
      for (const auto& t : c.towards) known(key + ".towards", t);
    }
    // The solver's own limit (substeps per MCS), with the key named.
    const double bound = dim == 2 ? diffusion_solver<2>::cc3d_max_stable_diffusion : diffusion_solver<3>::cc3d_max_stable_diffusion;
    if (!(std::ceil(f.diffusion / bound) <= diffusion_solver<3>::max_substeps))
      refuse(at + ".diffusion", format_value(f.diffusion) + " needs more than " + format_value(diffusion_solver<3>::max_substeps) +
                                    " substeps per MCS (D / " + format_value(bound) + ")");
  }
  if (s.initializers.empty()) refuse("initializers", "the model has no initialiser (blob, uniform or pif)");
  for (std::size_t i = 0; i < s.initializers.size(); ++i) {
    const std::string key = "initializers[" + std::to_string(i) + "]";
    auto types = [&](const std::vector<std::string>& ts) {
      if (ts.empty()) refuse(key + ".types", "no type given");
      for (const auto& t : ts) {
        known(key + ".types", t);
        if (is_medium(t)) refuse(key + ".types", "cells cannot be of type Medium");
      }
    };
    if (const auto* b = std::get_if<blob_spec>(&s.initializers[i])) {
      if (!(b->radius > 0) || !std::isfinite(b->radius)) refuse(key + ".radius", format_value(b->radius) + " is not allowed: a number > 0");
      if (!b->centre.empty() && b->centre.size() != dim)
        refuse(key + ".centre", "needs one coordinate per axis (" + std::to_string(dim) + ")");
      for (std::size_t a = 0; a < b->centre.size(); ++a)
        if (!(b->centre[a] >= 0 && b->centre[a] <= s.extent[a] - 1))
          refuse(key + ".centre[" + std::to_string(a) + "]", format_value(b->centre[a]) + " is not on the lattice: [0, " +
                                                                 std::to_string(s.extent[a] - 1) + "]");
      require_number(key + ".width", declared(blob_spec::parameters, "width"), b->width);
      require_number(key + ".gap", declared(blob_spec::parameters, "gap"), b->gap);
      types(b->types);
    } else if (const auto* u = std::get_if<uniform_spec>(&s.initializers[i])) {
      if (u->box_min.size() != dim || u->box_max.size() != dim) refuse(key, "box_min and box_max need one entry per axis");
      for (std::size_t a = 0; a < dim; ++a)
        if (u->box_min[a] < 0 || u->box_max[a] > s.extent[a] || u->box_min[a] >= u->box_max[a])
          refuse(key + ".box_max[" + std::to_string(a) + "]", "the box [" + std::to_string(u->box_min[a]) + ", " +
                                                                 std::to_string(u->box_max[a]) + ") must be non-empty and inside [0, " +
                                                                 std::to_string(s.extent[a]) + ")");
      require_number(key + ".width", declared(uniform_spec::parameters, "width"), u->width);
      require_number(key + ".gap", declared(uniform_spec::parameters, "gap"), u->gap);
      types(u->types);
    } else {
      const auto& file = std::get<pif_spec>(s.initializers[i]).file;
      if (file.empty()) refuse(key + ".file", "is empty");
      require_text(key + ".file", file);
    }
  }
}

// ----- the engine: one Hamiltonian and sweep per order combination -------------------------------
template <std::size_t Dim>
class tissue_engine {
 public:
  using lattice_type = lattice<Dim>;
  using label_type = typename lattice_type::label_type;
  virtual ~tissue_engine() = default;
  /// MCS number `mcs` (it keys the parallel sweep's blocks).
  virtual sweep_counts sweep(rng& g, std::uint64_t mcs) = 0;
  virtual void set_threads(int threads) = 0;
  virtual void spread_over(sweep_peers* peers) = 0;
  [[nodiscard]] virtual std::string sweep_layout() const = 0;
  [[nodiscard]] virtual std::uint64_t held_back() const = 0;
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
  virtual void save(io::checkpoint_archive& a) const = 0;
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

template <std::size_t Dim, int ContactOrder, int SurfaceOrder>
class engine_of final : public tissue_engine<Dim> {
  using base = tissue_engine<Dim>;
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
        mc_(lat, h_, s.temperature, s.copy_order, chosen_sampler(subdomains_of(s) > 1 ? chosen_sampler::kind::uniform : s.sampler)),
        block_seed_(s.seed ^ 0x6a09e667f3bcc909ULL) {
    if (const int n = subdomains_of(s); n > 1) parallel_ = std::make_unique<parallel_type>(mc_, n, std::min(s.threads, n));
    auto type_of = [&](const std::string& name) {
      if (is_medium(name)) return medium_type;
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
  sweep_counts sweep(rng& g, std::uint64_t mcs) override { return parallel_ ? parallel_->sweep(block_seed_, mcs) : mc_.sweep(g); }
  void set_threads(int threads) override {
    if (!parallel_) return;  // one subdomain (threads 1, checked): the serial sweep
    held_before_ += parallel_->held_back();
    parallel_ = std::make_unique<parallel_type>(mc_, parallel_->layout(), std::min(threads, parallel_->layout().subdomains()));
    parallel_->spread_over(peers_);
  }
  void spread_over(sweep_peers* peers) override {
    if (!parallel_) {
      if (peers && peers->size() > 1)
        throw std::invalid_argument("tissue: the model has one subdomain (potts.subdomains): it cannot be spread over " +
                                    std::to_string(peers->size()) + " processes");
      return;
    }
    parallel_->spread_over(peers);
    peers_ = peers;
  }
  [[nodiscard]] std::string sweep_layout() const override { return parallel_ ? parallel_->layout().describe() : std::string(); }
  [[nodiscard]] std::uint64_t held_back() const override { return held_before_ + (parallel_ ? parallel_->held_back() : 0); }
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
  void save(io::checkpoint_archive& a) const override {
    io::save_sweep(a, mc_);
    io::save_lattice(a, lat_);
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
};

template <std::size_t Dim>
std::unique_ptr<tissue_engine<Dim>> make_engine(lattice<Dim>& lat, const tissue_spec& s, const std::vector<type_id>& types) {
  const int c = s.contact_order, f = s.surface_order;
  if (f == 1) {
    switch (c) {
      case 1: return std::make_unique<engine_of<Dim, 1, 1>>(lat, s, types);
      case 2: return std::make_unique<engine_of<Dim, 2, 1>>(lat, s, types);
      case 3: return std::make_unique<engine_of<Dim, 3, 1>>(lat, s, types);
      case 4: return std::make_unique<engine_of<Dim, 4, 1>>(lat, s, types);
      default: break;
    }
  }
  constexpr int moore = Dim == 2 ? 2 : 3;
  if (c == moore && f == moore) return std::make_unique<engine_of<Dim, moore, moore>>(lat, s, types);
  throw std::logic_error("tissue: unchecked neighbour orders");
}


}  // namespace

// ----- the model ---------------------------------------------------------------------------------
template <std::size_t Dim>
tissue<Dim>::tissue(tissue_spec spec) : spec_(std::move(spec)), lat_(geometry_of<Dim>(spec_)), g_(spec_.seed) {
  std::vector<type_id> types;
  for (const auto& t : spec_.types) types.push_back(lat_.add_type(t.name, t.frozen));
  if (!spec_.fields.empty()) lat_.track_members();  // the fields' sources are read from the members
  auto ids = [&](const std::vector<std::string>& names) {
    std::vector<type_id> out;
    for (const auto& n : names) out.push_back(type(n));
    return out;
  };
  std::vector<label_type> made;
  for (std::size_t i = 0; i < spec_.initializers.size(); ++i) {
    const auto& init = spec_.initializers[i];
    std::vector<label_type> these;
    if (const auto* b = std::get_if<blob_spec>(&init)) {
      these = blob_initializer(lat_, blob_layout{b->radius, b->width, b->gap, ids(b->types), b->centre}, g_);
    } else if (const auto* u = std::get_if<uniform_spec>(&init)) {
      uniform_layout<Dim> box;
      for (std::size_t a = 0; a < Dim; ++a) box.lo[a] = u->box_min[a], box.hi[a] = u->box_max[a];
      box.width = u->width, box.gap = u->gap, box.types = ids(u->types);
      these = uniform_initializer(lat_, box, g_);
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
  // The sweep is assembled on the initial lattice (an automatic sampler chooses from it, as a
  // hand-built metropolis does after its initialiser), then every cell gets its type's defaults.
  engine_ = make_engine<Dim>(lat_, spec_, types);
  for (const auto l : made) adopt(l, false);
  engine_->recount();
}

template <std::size_t Dim>
tissue<Dim>::~tissue() = default;

int resolved_subdomains(const tissue_spec& spec) {
  check(spec);
  return subdomains_of(spec);
}

template <std::size_t Dim>
std::string tissue<Dim>::sweep_layout() const {
  return engine_->sweep_layout();
}
template <std::size_t Dim>
std::uint64_t tissue<Dim>::held_back() const {
  return engine_->held_back();
}
template <std::size_t Dim>
void tissue<Dim>::spread_over(sweep_peers* peers) {
  engine_->spread_over(peers);
}
template <std::size_t Dim>
void tissue<Dim>::set_threads(int threads) {
  auto changed = spec_;
  changed.threads = threads;
  if (changed.subdomains == 0) changed.subdomains = resolved_subdomains(spec_);  // the decomposition stays
  check(changed);  // in range, and no more than the subdomains
  spec_ = std::move(changed);
  engine_->set_threads(threads);
}

template <std::size_t Dim>
void tissue<Dim>::step() {
  if (mcs_ == spec_.steps && spec_.anneal > 0) engine_->quench();  // CompuCell3D's Anneal: the steps after Steps at T = 0
  counts_ += engine_->sweep(g_, mcs_);
  ++mcs_;
  engine_->solve();
  for (const auto& r : spec_.rules) apply(r);
}

template <std::size_t Dim>
void tissue<Dim>::apply(const rule_spec& r) {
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

template <std::size_t Dim>
type_id tissue<Dim>::type(std::string_view name) const {
  if (is_medium(name)) return medium_type;
  for (std::size_t t = 2; t < lat_.type_count(); ++t)
    if (lat_.type_name(type_id(static_cast<std::uint8_t>(t))) == name) return type_id(static_cast<std::uint8_t>(t));
  throw std::invalid_argument("tissue: no type called \"" + std::string(name) + "\"");
}

template <std::size_t Dim>
std::size_t tissue<Dim>::cell_count() const {
  std::size_t n = 0;
  for (std::size_t l = 2; l < lat_.label_count(); ++l) {
    const auto label = static_cast<label_type>(l);
    n += lat_.cell_of(label) != environment && lat_.volume(label) > 0;
  }
  return n;
}

template <std::size_t Dim>
void tissue<Dim>::adopt(label_type l) {
  adopt(l, true);
}

template <std::size_t Dim>
void tissue<Dim>::adopt(label_type l, bool recount) {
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

template <std::size_t Dim>
void tissue<Dim>::set_cell_volume(label_type l, double lambda, double target) {
  engine_->set_volume(l, lambda, target);
}
template <std::size_t Dim>
void tissue<Dim>::set_cell_surface(label_type l, double lambda, double target) {
  engine_->set_surface(l, lambda, target);
  engine_->recount();
}

template <std::size_t Dim>
std::pair<double, double> tissue<Dim>::cell_volume(label_type l) const {
  return engine_->volume_of(l);
}
template <std::size_t Dim>
std::pair<double, double> tissue<Dim>::cell_surface(label_type l) const {
  return engine_->surface_of(l);
}

template <std::size_t Dim>
std::vector<std::int64_t> tissue<Dim>::surfaces() const {
  // CompuCell3D's SurfaceTracker: per label, the neighbours (of the surface order) of its sites
  // that belong to another label, the lattice's outside excluded; the surface term's own
  // count where it keeps one (the same number while its state is exact).
  std::vector<std::int64_t> out(lat_.label_count(), 0);
  std::vector<std::int32_t> offsets;
  for (const auto& o : stencil_of_order<Dim>(spec_.surface_order)) offsets.push_back(static_cast<std::int32_t>(lat_.geo().linear_offset(o)));
  std::vector<bool> kept(lat_.label_count(), false);
  for (std::size_t l = 2; l < lat_.label_count(); ++l)
    if (const auto k = engine_->kept_surface(static_cast<label_type>(l))) out[l] = *k, kept[l] = true;
  lat_.for_each_site([&](site_index s) {
    const auto l = lat_[s];
    if (kept[l]) return;
    for (const auto d : offsets) {
      const auto n = lat_[static_cast<site_index>(static_cast<std::int64_t>(s) + d)];
      if (n != lattice_type::outside && n != l) ++out[l];
    }
  });
  return out;
}

template <std::size_t Dim>
std::optional<typename tissue<Dim>::label_type> tissue<Dim>::divide(label_type l, division_axis axis) {
  if (!lat_.registry().contains(l) || lat_.cell_of(l) == environment || lat_.volume(l) == 0)
    throw std::invalid_argument("tissue::divide: label " + std::to_string(l) + " is no living cell's");
  const cell_id c = lat_.cell_of(l);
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

template <std::size_t Dim>
void tissue<Dim>::remove(label_type l) {
  if (!lat_.registry().contains(l) || lat_.cell_of(l) == environment)
    throw std::invalid_argument("tissue::remove: label " + std::to_string(l) + " is no cell's");
  remove_cell(lat_, lat_.cell_of(l));
  engine_->set_volume(l, 0, 0);  // a reused label starts from its new type's defaults (adopt)
  if (engine_->surface_of(l).first > 0) engine_->set_surface(l, 0, 0);
  engine_->release(l);
  for (std::size_t k = 0; k < spec_.fields.size(); ++k)
    if (!std::isnan(engine_->chemotaxis_of(l, k))) engine_->set_chemotaxis(l, NAN, k);
}

template <std::size_t Dim>
void tissue<Dim>::set_type(label_type l, std::string_view type_name) {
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

template <std::size_t Dim>
void tissue<Dim>::set_cell_chemotaxis(label_type l, double lambda, std::size_t field) {
  if (!lat_.registry().contains(l) || lat_.cell_of(l) == environment || lat_.volume(l) == 0)
    throw std::invalid_argument("tissue::set_cell_chemotaxis: label " + std::to_string(l) + " is no living cell's");
  engine_->set_chemotaxis(l, lambda, field);
}

template <std::size_t Dim>
double tissue<Dim>::cell_chemotaxis(label_type l, std::size_t field) const {
  return engine_->chemotaxis_of(l, field);
}

template <std::size_t Dim>
std::span<const double> tissue<Dim>::field_storage(std::size_t field) const noexcept {
  return engine_->field_storage(field);
}

template <std::size_t Dim>
void tissue<Dim>::set_field(std::span<const double> values, std::size_t field) {
  engine_->set_field(field, values);
}

template <std::size_t Dim>
std::size_t tissue<Dim>::field_index(std::string_view name) const {
  for (std::size_t k = 0; k < spec_.fields.size(); ++k)
    if (spec_.fields[k].name == name) return k;
  std::string names;
  for (const auto& f : spec_.fields) names += (names.empty() ? "" : ", ") + f.name;
  throw std::invalid_argument("tissue: no field called \"" + std::string(name) + "\" (the model's fields: " + (names.empty() ? "none" : names) + ")");
}

template <std::size_t Dim>
typename tissue<Dim>::label_type tissue<Dim>::new_cell(std::string_view name) {
  const type_id t = type(name);
  if (index_of(t) < 2) throw std::invalid_argument("tissue::new_cell: \"" + std::string(name) + "\" is no cell type");
  const label_type l = lat_.add_compartment(lat_.new_cell(), t);
  adopt(l, false);  // no sites yet: nothing to recount
  return l;
}

template <std::size_t Dim>
void tissue<Dim>::set_labels(std::span<const std::int64_t> labels) {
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

template <std::size_t Dim>
double tissue<Dim>::total_energy() const {
  return engine_->total();
}

template <std::size_t Dim>
void tissue<Dim>::save(io::checkpoint_archive& a) const {
  engine_->save(a);
  io::save_generator(a, "rng", g_);
  io::save_counters(a, mcs_, counts_);
}

template <std::size_t Dim>
void tissue<Dim>::load(const io::checkpoint_archive& a) {
  engine_->load_sweep(a);  // the order of io/model_state.hpp: sweep, lattice, terms, the rest
  io::load_lattice(a, lat_);
  engine_->load_terms(a);
  io::load_generator(a, "rng", g_);
  std::tie(mcs_, counts_) = io::load_counters<sweep_counts>(a);
  if (mcs_ > spec_.steps && spec_.anneal > 0) engine_->quench();  // saved during the anneal
}

template class tissue<2>;
template class tissue<3>;

}  // namespace cellpotts::model
