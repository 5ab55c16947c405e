#include "tissue_impl.hpp"

#include <cctype>
#include <fstream>
#include <limits>
#include <set>
#include <stdexcept>

#include "cellpotts/core/checks.hpp"

namespace cellpotts::model {

using namespace tissue_detail;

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
  if (s.label_bits != 0 && s.label_bits != 16 && s.label_bits != 32)
    refuse("potts.label_bits", std::to_string(s.label_bits) + " is not allowed: 16, 32 or 0 (automatic)");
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

int resolved_subdomains(const tissue_spec& spec) {
  check(spec);
  return subdomains_of(spec);
}

std::string distributed_refusal(const tissue_spec& spec) {
  if (resolved_subdomains(spec) < 2) return "it has one subdomain (potts.subdomains)";
  if (!spec.fields.empty()) return "its fields read the cells' member lists, which a distributed process does not keep";
  for (const auto& r : spec.rules)
    if (!std::holds_alternative<growth_rule>(r))
      return std::string("its ") + (std::holds_alternative<division_rule>(r) ? "division" : "death") +
             " rule reads the cells' member lists, which a distributed process does not keep";
  for (const auto& t : spec.types) {
    if (t.lambda_surface > 0) return "the surface constraint of type " + t.name + " keeps a count of its own at every copy";
    if (t.lambda_act > 0 && t.max_act > 0) return "the Act model of type " + t.name + " keeps an activity of its own at every site";
  }
  return {};
}

namespace {

/// The cells the initialisers of a checked spec place, as the initialisers count them (a PIF
/// file: its lines, a bound; one that cannot be read counts none and fails later, named),
/// counted until more than `enough`.
template <std::size_t Dim>
std::uint64_t initial_cells(const tissue_spec& spec, std::uint64_t enough) {
  std::uint64_t cells = 0;
  for (const auto& init : spec.initializers) {
    if (const auto* u = std::get_if<uniform_spec>(&init)) {
      cells += uniform_cell_count(uniform_layout_of<Dim>(*u, {}));
    } else if (const auto* b = std::get_if<blob_spec>(&init)) {
      cells += blob_cell_count(extent_of<Dim>(spec), blob_layout_of(*b, {}));
    } else {
      std::ifstream in(std::get<pif_spec>(init).file);
      std::string line;
      while (cells <= enough && std::getline(in, line)) cells += line.find_first_not_of(" \t\r") != std::string::npos;
    }
    if (cells > enough) break;
  }
  return cells;
}

}  // namespace

int label_bits_of(const tissue_spec& spec) {
  check(spec);
  if (spec.label_bits != 0) return spec.label_bits;
  // Labels 0 and 1 are the medium and the outside; 16 bits hold 65 534 cells beside them.
  constexpr std::uint64_t narrow_cells = std::numeric_limits<std::uint16_t>::max() - 1;
  const auto cells = spec.extent.size() == 2 ? initial_cells<2>(spec, narrow_cells) : initial_cells<3>(spec, narrow_cells);
  return cells > narrow_cells ? 32 : 16;
}

template class tissue<2, std::uint16_t>;
template class tissue<3, std::uint16_t>;

}  // namespace cellpotts::model
