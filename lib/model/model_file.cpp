#include "cellpotts/model/model_file.hpp"

#include <pugixml.hpp>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "cellpotts/io/files.hpp"
#include "toml_input.hpp"

namespace cellpotts::model {

using io::config_error;

namespace {

// ----- TOML: a strict walk over one table ---------------------------------------------------------
/// Reads the keys of one table, each checked against its declaration; finish() refuses the
/// keys nobody asked for.
class fields {
 public:
  fields(const toml::table& t, std::string path, std::string_view source) : t_(t), path_(std::move(path)), source_(source) {}

  [[nodiscard]] std::string key(std::string_view name) const { return path_.empty() ? std::string(name) : path_ + "." + std::string(name); }
  [[nodiscard]] const toml::node* get(std::string_view name) {
    used_.insert(std::string(name));
    return t_.get(name);
  }
  [[noreturn]] void fail(const toml::node& n, std::string_view name, const std::string& why) const {
    throw config_error(toml_input::where(source_, n) + ": key '" + key(name) + "' = " + toml_input::show(n) + ": " + why);
  }
  [[noreturn]] void missing(std::string_view name, const std::string& why) const {
    throw config_error(toml_input::where(source_, t_) + ": [" + path_ + "] needs the key '" + key(name) + "'" + (why.empty() ? "" : ": " + why));
  }

  double number_of(const toml::node& n, std::string_view name, const parameter_info& p) const {
    if (!n.is_number()) fail(n, name, "not a number (allowed: " + allowed_text(p) + ")");
    const double v = n.is_integer() ? static_cast<double>(*n.value<std::int64_t>()) : *n.value<double>();
    if ((p.kind == parameter_kind::integer || p.kind == parameter_kind::integers) && !n.is_integer())
      fail(n, name, "not an integer (allowed: " + allowed_text(p) + ")");
    if (!allows(p, v)) fail(n, name, "out of range (allowed: " + allowed_text(p) + ")");
    return v;
  }
  template <class T>
  void number(std::string_view name, const parameter_info& p, T& out) {
    if (const auto* n = get(name)) out = static_cast<T>(number_of(*n, name, p));
  }
  void flag(std::string_view name, const parameter_info& p, bool& out) {
    if (const auto* n = get(name)) {
      if (!n->is_boolean()) fail(*n, name, "not true or false (allowed: " + allowed_text(p) + ")");
      out = *n->value<bool>();
    }
  }
  std::string text_of(const toml::node& n, std::string_view name, const parameter_info& p) const {
    if (!n.is_string()) fail(n, name, "not a string (allowed: " + allowed_text(p) + ")");
    const std::string v = *n.value<std::string>();
    if (!allows(p, std::string_view(v))) fail(n, name, "not an allowed value (allowed: " + allowed_text(p) + ")");
    return v;
  }
  void text(std::string_view name, const parameter_info& p, std::string& out) {
    if (const auto* n = get(name)) out = text_of(*n, name, p);
  }
  const toml::array* array(std::string_view name, const parameter_info& p) {
    const auto* n = get(name);
    if (!n) return nullptr;
    if (!n->is_array()) fail(*n, name, "not a list (allowed: " + allowed_text(p) + ")");
    return n->as_array();
  }
  template <class T>
  void numbers(std::string_view name, const parameter_info& p, std::vector<T>& out) {
    if (const auto* a = array(name, p)) {
      out.clear();
      for (const auto& e : *a) out.push_back(static_cast<T>(number_of(e, name, p)));
    }
  }
  void texts(std::string_view name, const parameter_info& p, std::vector<std::string>& out) {
    if (const auto* a = array(name, p)) {
      out.clear();
      for (const auto& e : *a) out.push_back(text_of(e, name, p));
    }
  }
  const toml::table* table(std::string_view name) {
    const auto* n = get(name);
    if (!n) return nullptr;
    if (!n->is_table()) fail(*n, name, "not a table");
    return n->as_table();
  }
  /// Refuses every key that was not read: a misspelt key is an error, never ignored.
  void finish(std::string_view known) const {
    for (const auto& [k, v] : t_)
      if (!used_.count(std::string(k.str())))
        throw config_error(toml_input::where(source_, v) + ": unknown key '" + key(k.str()) + "' (known here: " + std::string(known) + ")");
  }

 private:
  const toml::table& t_;
  std::string path_;
  std::string_view source_;
  std::set<std::string> used_;
};

template <std::size_t N>
const parameter_info& decl(const std::array<parameter_info, N>& ps, std::string_view name) {
  for (const auto& p : ps)
    if (p.name == name) return p;
  throw std::logic_error("model file: no declaration of " + std::string(name));
}
template <std::size_t N>
std::string names_of(const std::array<parameter_info, N>& ps, std::string_view prefix = "") {
  std::string s;
  for (const auto& p : ps)
    if (p.name.substr(0, prefix.size()) == prefix) s += (s.empty() ? "" : ", ") + std::string(p.name.substr(prefix.size()));
  return s;
}

// ----- --set overrides on the document -------------------------------------------------------------
/// Sets `path` (dots between keys; an element of an array of tables by its index or its name)
/// to `value` (TOML syntax; a bare word is a string).
void apply_override(toml::table& root, std::string_view assignment) {
  const auto eq = assignment.find('=');
  const std::string where = "--set " + std::string(assignment);
  if (eq == std::string_view::npos || eq == 0) throw config_error(where + ": expected key=value");
  std::string val(assignment.substr(eq + 1));
  const bool bare_word = !val.empty() && std::isalpha(static_cast<unsigned char>(val[0])) && val != "true" && val != "false" &&
                         val != "inf" && val != "nan";
  if (bare_word) val = "\"" + val + "\"";
  const toml::table doc = toml_input::parse("v = " + val + "\n", where);
  std::vector<std::string> parts;
  std::string key(assignment.substr(0, eq));
  for (std::size_t at = 0;;) {
    const auto dot = key.find('.', at);
    parts.push_back(key.substr(at, dot == std::string::npos ? std::string::npos : dot - at));
    if (dot == std::string::npos) break;
    at = dot + 1;
  }
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* n = t->get(parts[i]);
    if (!n) {
      t->insert_or_assign(parts[i], toml::table{});
      n = t->get(parts[i]);
    }
    if (auto* a = n->as_array()) {  // an array of tables: the next part names one element
      const std::string& pick = parts[++i];
      if (i + 1 >= parts.size()) throw config_error(where + ": '" + pick + "' needs a key after it");
      toml::node* chosen = nullptr;
      std::size_t index = 0;
      const auto [p, ec] = std::from_chars(pick.data(), pick.data() + pick.size(), index);
      if (ec == std::errc() && p == pick.data() + pick.size()) {
        if (index < a->size()) chosen = a->get(index);
      } else {
        for (auto& e : *a)
          if (auto* et = e.as_table(); et && et->get("name") && et->get("name")->value<std::string>() == pick) chosen = &e;
      }
      if (!chosen || !chosen->is_table()) throw config_error(where + ": '" + parts[i - 1] + "' has no element '" + pick + "'");
      n = chosen;
    }
    if (!n->is_table()) throw config_error(where + ": '" + parts[i] + "' is not a table");
    t = n->as_table();
  }
  doc.get("v")->visit([&](const auto& v) { t->insert_or_assign(parts.back(), v); });
}

// ----- TOML → model --------------------------------------------------------------------------------
boundary boundary_named(const std::string& s) { return s == "periodic" ? boundary::periodic : boundary::bounded; }

initializer_spec read_initializer(const toml::table& t, const std::string& path, std::string_view source,
                                  const std::filesystem::path& folder) {
  fields f(t, path, source);
  static constexpr parameter_info kind_decl{"kind", parameter_kind::text, 0, 0, "", "", "the initialiser", "", "", "blob|uniform|pif"};
  std::string kind;
  f.text("kind", kind_decl, kind);
  if (kind.empty()) f.missing("kind", "blob, uniform or pif");
  if (kind == "blob") {
    blob_spec b;
    const auto& P = blob_spec::parameters;
    f.numbers("centre", decl(P, "centre"), b.centre);
    f.number("radius", decl(P, "radius"), b.radius);
    if (!t.get("radius")) f.missing("radius", "");
    f.number("width", decl(P, "width"), b.width);
    f.number("gap", decl(P, "gap"), b.gap);
    f.texts("types", decl(P, "types"), b.types);
    f.finish("kind, " + names_of(P));
    return b;
  }
  if (kind == "uniform") {
    uniform_spec u;
    const auto& P = uniform_spec::parameters;
    f.numbers("box_min", decl(P, "box_min"), u.box_min);
    f.numbers("box_max", decl(P, "box_max"), u.box_max);
    f.number("width", decl(P, "width"), u.width);
    f.number("gap", decl(P, "gap"), u.gap);
    f.texts("types", decl(P, "types"), u.types);
    f.finish("kind, " + names_of(P));
    return u;
  }
  pif_spec p;
  f.text("file", decl(pif_spec::parameters, "file"), p.file);
  if (p.file.empty()) f.missing("file", "the PIF file");
  p.file = (folder / p.file).lexically_normal().string();
  f.finish("kind, file");
  return p;
}

rule_spec read_rule(const toml::table& t, const std::string& path, std::string_view source) {
  fields f(t, path, source);
  static constexpr parameter_info kind_decl{"kind", parameter_kind::text, 0, 0, "", "", "the rule", "", "", "growth|division|death"};
  std::string kind;
  f.text("kind", kind_decl, kind);
  if (kind.empty()) f.missing("kind", "growth, division or death");
  if (kind == "death") {
    death_rule d;
    const auto& P = death_rule::parameters;
    f.texts("types", decl(P, "types"), d.types);
    f.number("volume_below", decl(P, "volume_below"), d.volume_below);
    f.number("probability", decl(P, "probability"), d.probability);
    f.number("every", decl(P, "every"), d.every);
    f.finish("kind, " + names_of(P));
    return d;
  }
  if (kind == "growth") {
    growth_rule g;
    const auto& P = growth_rule::parameters;
    f.texts("types", decl(P, "types"), g.types);
    if (!t.get("rate")) f.missing("rate", "target volume change per MCS");
    f.number("rate", decl(P, "rate"), g.rate);
    f.number("every", decl(P, "every"), g.every);
    f.finish("kind, " + names_of(P));
    return g;
  }
  division_rule d;
  const auto& P = division_rule::parameters;
  f.texts("types", decl(P, "types"), d.types);
  if (!t.get("volume")) f.missing("volume", "the volume at which a cell divides");
  f.number("volume", decl(P, "volume"), d.volume);
  std::string axis = "random";
  f.text("axis", decl(P, "axis"), axis);
  d.axis = division_axis_named(axis);  // one of the declared choices
  f.number("every", decl(P, "every"), d.every);
  f.finish("kind, " + names_of(P));
  return d;
}

/// The [model] table's own keys (the conventions are tissue_spec's).
constexpr std::array<parameter_info, 2> model_header{{
    {"kind", parameter_kind::text, 0, 0, "tissue", "", "what the file describes: a tissue of the generic pieces (these keys), or "
     "a model with its own schema that the program provides (`cellpotts --help` lists them)", "", ""},
    {"name", parameter_kind::text, 0, 0, "tissue", "", "the model's name (outputs)", "", ""},
}};

field_spec read_field(const toml::table& t, const std::string& path, std::string_view source) {
  fields f(t, path, source);
  field_spec fs;
  const auto& P = field_spec::parameters;
  f.text("name", decl(P, "name"), fs.name);
  f.number("diffusion", decl(P, "diffusion"), fs.diffusion);
  f.number("decay", decl(P, "decay"), fs.decay);
  std::string algorithm = "regular";
  f.text("algorithm", decl(P, "algorithm"), algorithm);
  fs.algorithm = algorithm == "merks" ? chemotaxis_algorithm::merks
                 : algorithm == "reciprocated" ? chemotaxis_algorithm::reciprocated
                                               : chemotaxis_algorithm::regular;
  auto each = [&](std::string_view name, auto&& read) {
    const auto* n = f.get(name);
    if (!n) return;
    if (!n->is_array() || !(n->as_array()->empty() || n->is_array_of_tables()))
      f.fail(*n, name, "not a list of tables ([{ type = ..., ... }, ...])");
    std::size_t i = 0;
    for (const auto& e : *n->as_array()) read(fields(*e.as_table(), path + "." + std::string(name) + "[" + std::to_string(i++) + "]", source));
  };
  static constexpr parameter_info type_decl{"type", parameter_kind::text, 0, 0, "", "", "a type", "", ""};
  static constexpr parameter_info formula_decl{"formula", parameter_kind::text, 0, 0, "simple", "", "the chemotaxis formula", "", "",
                                               "simple|saturation|saturation_linear"};
  static constexpr parameter_info towards_decl{"towards", parameter_kind::texts, 0, 0, "", "", "ChemotactTowards", "", ""};
  each("secretion", [&](fields g) {
    field_secretion x;
    g.text("type", type_decl, x.type);
    if (x.type.empty()) g.missing("type", "the secreting type");
    g.number("rate", decl(P, "secretion.rate"), x.rate);
    g.text("on_contact_with", decl(P, "secretion.on_contact_with"), x.on_contact_with);
    g.finish("type, rate, on_contact_with");
    fs.secretion.push_back(x);
  });
  each("uptake", [&](fields g) {
    field_uptake x;
    g.text("type", type_decl, x.type);
    if (x.type.empty()) g.missing("type", "the uptaking type");
    g.number("max", decl(P, "uptake.max"), x.max);
    g.number("relative", decl(P, "uptake.relative"), x.relative);
    g.finish("type, max, relative");
    fs.uptake.push_back(x);
  });
  each("chemotaxis", [&](fields g) {
    field_chemotaxis x;
    g.text("type", type_decl, x.type);
    if (x.type.empty()) g.missing("type", "the chemotaxing type");
    g.number("lambda", decl(P, "chemotaxis.lambda"), x.lambda);
    std::string formula = "simple";
    g.text("formula", formula_decl, formula);
    x.formula = formula == "saturation" ? chemotaxis_formula::saturation
                : formula == "saturation_linear" ? chemotaxis_formula::saturation_linear
                                                 : chemotaxis_formula::simple;
    g.number("saturation", decl(P, "chemotaxis.saturation"), x.saturation);
    g.texts("towards", towards_decl, x.towards);
    g.finish("type, lambda, formula, saturation, towards");
    fs.chemotaxis.push_back(x);
  });
  f.finish("name, diffusion, decay, algorithm, secretion, uptake, chemotaxis");
  return fs;
}

model_file read_document(const toml::table& doc, std::string_view source, const std::filesystem::path& folder) {
  model_file m;
  auto& s = m.spec;
  const auto& P = tissue_spec::parameters;
  fields top(doc, "", source);
  std::optional<int> copy_order, contact_order, surface_order;
  if (const auto* t = top.table("model")) {
    fields f(*t, "model", source);
    const auto& name_decl = model_header[1];
    std::string kind = "tissue";
    f.text("kind", model_header[0], kind);
    if (kind != "tissue")
      throw config_error(std::string(source) + ": [model] kind = \"" + kind + "\" is not a tissue model (these keys): "
                         "it has its own schema; run it with `cellpotts run FILE`");
    f.text("name", name_decl, s.name);
    f.text("conventions", decl(P, "conventions"), m.conventions);
    f.finish("kind, name, conventions");
  } else {
    throw config_error(std::string(source) + ": a model file needs a [model] table (name, conventions)");
  }
  if (const auto* t = top.table("potts")) {
    fields f(*t, "potts", source);
    f.numbers("dimensions", decl(P, "dimensions"), s.extent);
    std::vector<std::string> bcs;
    f.texts("boundaries", decl(P, "boundaries"), bcs);
    for (const auto& b : bcs) s.boundaries.push_back(boundary_named(b));
    f.number("temperature", decl(P, "temperature"), s.temperature);
    int order = 0;
    if (t->get("copy_order")) f.number("copy_order", decl(P, "copy_order"), order), copy_order = order;
    std::string sampler = "auto";
    f.text("sampler", decl(P, "sampler"), sampler);
    s.sampler = sampler_named(sampler);
    std::string draws(name_of(s.draws));
    f.text("uniform_draws", decl(P, "uniform_draws"), draws);
    s.draws = uniform_draws_named(draws);
    f.number("steps", decl(P, "steps"), s.steps);
    f.number("anneal", decl(P, "anneal"), s.anneal);
    f.number("seed", decl(P, "seed"), s.seed);
    f.number("threads", decl(P, "threads"), s.threads);
    f.number("subdomains", decl(P, "subdomains"), s.subdomains);
    f.number("label_bits", decl(P, "label_bits"), s.label_bits);
    std::string mean = "geometric";
    f.text("act_mean", decl(P, "act_mean"), mean);
    s.act_mean = mean == "arithmetic" ? activity_mean::arithmetic : activity_mean::geometric;
    f.finish("dimensions, boundaries, temperature, copy_order, sampler, steps, anneal, seed, threads, subdomains, label_bits, act_mean");
    if (s.extent.empty()) f.missing("dimensions", "2 or 3 extents");
  } else {
    throw config_error(std::string(source) + ": a model file needs a [potts] table (dimensions, temperature, ...)");
  }
  if (s.boundaries.empty()) s.boundaries.assign(s.extent.size(), boundary::bounded);
  if (const auto* n = top.get("cell_types")) {
    if (!n->is_array_of_tables()) top.fail(*n, "cell_types", "not an array of tables ([[cell_types]])");
    std::size_t i = 0;
    for (const auto& e : *n->as_array()) {
      const auto& t = *e.as_table();
      fields f(t, "cell_types[" + std::to_string(i++) + "]", source);
      tissue_type ty;
      const auto& TP = tissue_type::parameters;
      f.text("name", decl(TP, "name"), ty.name);
      if (ty.name.empty()) f.missing("name", "");
      f.flag("frozen", decl(TP, "frozen"), ty.frozen);
      f.flag("connected", decl(TP, "connected"), ty.connected);
      if (const auto* sub = f.table("act")) {
        fields g(*sub, f.key("act"), source);
        g.number("lambda", decl(TP, "act.lambda"), ty.lambda_act);
        g.number("max", decl(TP, "act.max"), ty.max_act);
        g.finish("lambda, max");
      }
      for (const char* part : {"volume", "surface"}) {
        if (const auto* sub = f.table(part)) {
          fields g(*sub, f.key(part), source);
          const bool volume = std::string_view(part) == "volume";
          g.number("target", decl(TP, volume ? "volume.target" : "surface.target"), volume ? ty.target_volume : ty.target_surface);
          g.number("lambda", decl(TP, volume ? "volume.lambda" : "surface.lambda"), volume ? ty.lambda_volume : ty.lambda_surface);
          g.finish("target, lambda");
        }
      }
      f.finish("name, frozen, volume, surface, connected, act");
      s.types.push_back(std::move(ty));
    }
  }
  if (const auto* t = top.table("contact")) {
    fields f(*t, "contact", source);
    int order = 0;
    if (t->get("order")) f.number("order", decl(P, "contact_order"), order), contact_order = order;
    auto table = [&](std::string_view name, std::vector<type_pair_energy>& out) {
      const auto* n = f.get(name);
      if (!n) return;
      if (!n->is_array()) f.fail(*n, name, "not a list of [type, type, J]");
      for (const auto& e : *n->as_array()) {
        const auto* row = e.as_array();
        if (!row || row->size() != 3 || !(*row)[0].is_string() || !(*row)[1].is_string())
          f.fail(e, name, "each entry is [\"TypeA\", \"TypeB\", J]");
        out.push_back({*(*row)[0].value<std::string>(), *(*row)[1].value<std::string>(), f.number_of((*row)[2], name, decl(P, "J"))});
      }
    };
    table("energies", s.contact);
    table("internal", s.contact_internal);
    f.finish("order, energies, internal");
  }
  if (const auto* t = top.table("surface")) {
    fields f(*t, "surface", source);
    int order = 0;
    if (t->get("order")) f.number("order", decl(P, "surface_order"), order), surface_order = order;
    f.finish("order");
  }
  if (const auto* n = top.get("initializers")) {
    if (!n->is_array_of_tables()) top.fail(*n, "initializers", "not an array of tables ([[initializers]])");
    std::size_t i = 0;
    for (const auto& e : *n->as_array()) s.initializers.push_back(read_initializer(*e.as_table(), "initializers[" + std::to_string(i++) + "]", source, folder));
  }
  // One field as the table [field], several as the array of tables [[fields]] (not both).
  if (const auto* t = top.table("field")) s.fields.push_back(read_field(*t, "field", source));
  if (const auto* n = top.get("fields")) {
    if (!s.fields.empty()) top.fail(*n, "fields", "give [field] (one field) or [[fields]] (several), not both");
    if (!n->is_array_of_tables()) top.fail(*n, "fields", "not an array of tables ([[fields]])");
    std::size_t i = 0;
    for (const auto& e : *n->as_array()) {
      s.fields.push_back(read_field(*e.as_table(), "fields[" + std::to_string(i) + "]", source));
      ++i;
    }
  }
  if (const auto* n = top.get("rules")) {
    if (!n->is_array_of_tables()) top.fail(*n, "rules", "not an array of tables ([[rules]])");
    std::size_t i = 0;
    for (const auto& e : *n->as_array()) s.rules.push_back(read_rule(*e.as_table(), "rules[" + std::to_string(i++) + "]", source));
  }
  if (const auto* t = top.table("output")) {
    fields f(*t, "output", source);
    const auto& OP = model_outputs::parameters;
    f.number("record_every", decl(OP, "record_every"), m.output.record_every);
    f.number("frame_every", decl(OP, "frame_every"), m.output.frame_every);
    f.number("checkpoint_every", decl(OP, "checkpoint_every"), m.output.checkpoint_every);
    f.texts("cell_columns", decl(OP, "cell_columns"), m.output.cell_columns);
    f.texts("cell_types", decl(OP, "cell_types"), m.output.cell_types);
    f.finish(names_of(OP));
  }
  if (const auto* t = top.table("stop")) {
    fields f(*t, "stop", source);
    const auto& SP = stop_spec::parameters;
    f.number("max_cells", decl(SP, "max_cells"), m.stop.max_cells);
    f.number("min_cells", decl(SP, "min_cells"), m.stop.min_cells);
    f.number("check_every", decl(SP, "check_every"), m.stop.check_every);
    f.finish(names_of(SP));
  }
  top.finish("model, potts, cell_types, contact, surface, field, fields, initializers, rules, output, stop");
  // The conventions' neighbour orders where the file names none (docs/extending.md).
  const int moore = s.extent.size() == 3 ? 3 : 2;
  const int fallback = m.conventions == "artistoo" ? moore : 1;
  s.copy_order = copy_order.value_or(fallback);
  s.contact_order = contact_order.value_or(fallback);
  s.surface_order = surface_order.value_or(fallback);
  try {
    check(s);
  } catch (const std::invalid_argument& e) {
    throw config_error(std::string(source) + ": " + e.what());
  }
  for (const auto& name : m.output.cell_types)
    if (std::none_of(s.types.begin(), s.types.end(), [&](const tissue_type& t) { return t.name == name; }))
      throw config_error(std::string(source) + ": output.cell_types: \"" + io::printable(name) + "\" is not a cell type of the model");
  for (std::size_t i = 0; i < m.output.cell_columns.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (m.output.cell_columns[i] == m.output.cell_columns[j])
        throw config_error(std::string(source) + ": output.cell_columns: \"" + m.output.cell_columns[i] + "\" is given twice");
  return m;
}

// ----- CompuCell3D XML → model ---------------------------------------------------------------------
class cc3d_reader {
 public:
  cc3d_reader(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  std::string line_of(const pugi::xml_node& n) const {
    const auto offset = static_cast<std::size_t>(n.offset_debug());
    const auto line = 1 + std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(std::min(offset, text_.size())), '\n');
    return std::string(source_) + ":" + std::to_string(line);
  }
  [[noreturn]] void refuse(const pugi::xml_node& n, const std::string& why) const {
    throw config_error(line_of(n) + ": <" + std::string(n.name()) + ">: " + why);
  }
  /// Refuses attributes other than `allowed` (comma-separated).
  void only_attributes(const pugi::xml_node& n, std::initializer_list<std::string_view> allowed) const {
    for (const auto& a : n.attributes())
      if (std::find(allowed.begin(), allowed.end(), std::string_view(a.name())) == allowed.end())
        refuse(n, "the attribute " + std::string(a.name()) + " is not supported (cellpotts reads: " + join(allowed) + ")");
  }
  /// Refuses child elements other than `allowed`.
  void only_children(const pugi::xml_node& n, std::initializer_list<std::string_view> allowed) const {
    for (const auto& c : n.children()) {
      if (c.type() != pugi::node_element) continue;
      if (std::find(allowed.begin(), allowed.end(), std::string_view(c.name())) == allowed.end())
        refuse(c, "not supported inside <" + std::string(n.name()) + "> (cellpotts reads: " + join(allowed) + ")");
    }
  }
  static std::string join(std::initializer_list<std::string_view> xs) {
    std::string s;
    for (auto x : xs) s += (s.empty() ? "" : ", ") + std::string(x);
    return s.empty() ? "nothing" : s;
  }
  static std::string trimmed(std::string_view s) {
    const auto a = s.find_first_not_of(" \t\r\n");
    if (a == std::string_view::npos) return {};
    const auto b = s.find_last_not_of(" \t\r\n");
    return std::string(s.substr(a, b - a + 1));
  }
  double number(const pugi::xml_node& n, std::string_view text, std::string_view what) const {
    const std::string t = trimmed(text);
    double v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v))
      refuse(n, std::string(what) + " = \"" + t + "\" is not a finite number");
    return v;
  }
  double value(const pugi::xml_node& n) const { return number(n, n.child_value(), "its value"); }
  double attribute(const pugi::xml_node& n, const char* name) const {
    const auto a = n.attribute(name);
    if (!a) refuse(n, std::string("needs the attribute ") + name);
    return number(n, a.value(), name);
  }
  long long whole(const pugi::xml_node& n, double v, std::string_view what) const {
    if (std::floor(v) != v || std::fabs(v) > 1e15) refuse(n, std::string(what) + " = " + format_value(v) + " is not an integer");
    return static_cast<long long>(v);
  }

 private:
  std::string_view text_, source_;
};

}  // namespace

model_file parse_cc3d_xml(std::string_view text, std::string_view source, const std::filesystem::path& folder) {
  pugi::xml_document doc;
  const auto ok = doc.load_buffer(text.data(), text.size(), pugi::parse_default | pugi::parse_ws_pcdata_single);
  const cc3d_reader r(text, source);
  if (!ok) {
    const auto line = 1 + std::count(text.begin(), text.begin() + std::min<std::ptrdiff_t>(ok.offset, static_cast<std::ptrdiff_t>(text.size())), '\n');
    throw config_error(std::string(source) + ":" + std::to_string(line) + ": XML syntax error: " + ok.description());
  }
  const auto root = doc.child("CompuCell3D");
  if (!root) throw config_error(std::string(source) + ": not a CompuCell3D file (no <CompuCell3D> root element)");
  for (const auto& n : doc.children())
    if (n.type() == pugi::node_element && std::string_view(n.name()) != "CompuCell3D") r.refuse(n, "a second root element");
  r.only_attributes(root, {"Revision", "Version"});
  model_file m;
  m.conventions = "compucell3d";
  auto& s = m.spec;
  s.name = std::filesystem::path(std::string(source)).stem().string();
  // Volume and surface given for every type (the plugins' global form) or by type.
  std::optional<std::pair<double, double>> volume_all, surface_all;
  std::map<std::string, std::pair<double, double>> volume_by, surface_by;
  std::set<std::string> connected;
  std::optional<int> contact_order, surface_order, internal_order;
  pugi::xml_node internal_order_at;
  bool have_potts = false, connect_all = false;
  // The fields: CompuCell3D splits each over DiffusionSolverFE (the PDE, SecretionData), the
  // Secretion plugin and the Chemotaxis plugin; each names its field.
  std::vector<field_spec> solved;  // DiffusionSolverFE's fields, in its order
  std::map<std::string, std::vector<field_chemotaxis>> chemotaxes;
  std::map<std::string, std::vector<field_secretion>> secretions;
  std::map<std::string, std::vector<field_uptake>> uptakes;
  std::map<std::string, pugi::xml_node> named_at;  // where the plugins name a field
  // <Secretion Type=..>rate, <SecretionOnContact Type=.. SecreteOnContactWith=..>rate, <Uptake Type=.. MaxUptake=.. RelativeUptakeRate=../>
  auto secretion_of = [&](const pugi::xml_node& data, const std::string& field) {
    r.only_children(data, {"Secretion", "SecretionOnContact", "Uptake"});
    for (const auto& c : data.children()) {
      if (c.type() != pugi::node_element) continue;
      if (std::string_view(c.name()) == "Uptake") {
        r.only_attributes(c, {"Type", "MaxUptake", "RelativeUptakeRate"});
        if (!c.attribute("Type")) r.refuse(c, "needs the attribute Type");
        field_uptake u{c.attribute("Type").value(), 0, 0};
        if (c.attribute("MaxUptake")) u.max = r.attribute(c, "MaxUptake");
        if (c.attribute("RelativeUptakeRate")) u.relative = r.attribute(c, "RelativeUptakeRate");
        uptakes[field].push_back(u);
        continue;
      }
      const bool contact = std::string_view(c.name()) == "SecretionOnContact";
      if (contact) r.only_attributes(c, {"Type", "SecreteOnContactWith"});
      else r.only_attributes(c, {"Type"});
      if (!c.attribute("Type")) r.refuse(c, "needs the attribute Type");
      field_secretion x{c.attribute("Type").value(), r.value(c), contact ? c.attribute("SecreteOnContactWith").value() : ""};
      if (contact && x.on_contact_with.find(',') != std::string::npos)
        r.refuse(c, "SecreteOnContactWith names one type here (several are not supported)");
      secretions[field].push_back(x);
    }
  };
  int z_extent = 1;
  for (const auto& el : root.children()) {
    if (el.type() != pugi::node_element) continue;
    const std::string name = el.name();
    if (name == "Metadata") continue;  // CC3D's run-time settings (threads, output frequency): no dynamics
    if (name == "Potts") {
      have_potts = true;
      r.only_attributes(el, {});
      r.only_children(el, {"Dimensions", "Steps", "Anneal", "Temperature", "FluctuationAmplitude", "NeighborOrder", "Flip2DimRatio",
                           "Boundary_x", "Boundary_y", "Boundary_z", "RandomSeed", "LatticeType", "DebugOutputFrequency"});
      std::array<int, 3> ext{1, 1, 1};
      std::array<boundary, 3> bc{boundary::bounded, boundary::bounded, boundary::bounded};
      for (const auto& c : el.children()) {
        if (c.type() != pugi::node_element) continue;
        const std::string cn = c.name();
        if (cn == "Dimensions") {
          r.only_attributes(c, {"x", "y", "z"});
          const char* axes[] = {"x", "y", "z"};
          for (int a = 0; a < 3; ++a) {
            const double v = c.attribute(axes[a]) ? r.attribute(c, axes[a]) : 1.0;
            if (!(v >= 1 && v <= 65535)) r.refuse(c, std::string(axes[a]) + " = " + format_value(v) + " is not allowed: an integer in [1, 65535]");
            ext[static_cast<std::size_t>(a)] = static_cast<int>(r.whole(c, v, axes[a]));
          }
        } else if (cn == "Steps") {
          s.steps = static_cast<std::uint64_t>(std::max(0LL, r.whole(c, r.value(c), "Steps")));
        } else if (cn == "Anneal") {
          s.anneal = static_cast<std::uint64_t>(std::max(0LL, r.whole(c, r.value(c), "Anneal")));
        } else if (cn == "Temperature" || cn == "FluctuationAmplitude") {
          r.only_attributes(c, {});
          s.temperature = r.value(c);
          if (!(s.temperature > 0)) r.refuse(c, format_value(s.temperature) + " is not allowed: a temperature > 0");
        } else if (cn == "NeighborOrder") {
          const auto v = r.whole(c, r.value(c), "NeighborOrder");
          if (v < 1 || v > 4) r.refuse(c, std::to_string(v) + " is not allowed: 1 to 4");
          s.copy_order = static_cast<int>(v);
        } else if (cn == "Flip2DimRatio") {
          if (r.value(c) != 1.0) r.refuse(c, "only 1 is supported (N copy attempts per MCS, N the number of sites)");
        } else if (cn == "Boundary_x" || cn == "Boundary_y" || cn == "Boundary_z") {
          const std::string v = cc3d_reader::trimmed(c.child_value());
          if (v != "Periodic" && v != "NoFlux") r.refuse(c, "\"" + v + "\" is not allowed: Periodic or NoFlux");
          bc[static_cast<std::size_t>(cn.back() - 'x')] = v == "Periodic" ? boundary::periodic : boundary::bounded;
        } else if (cn == "RandomSeed") {
          const auto v = r.whole(c, r.value(c), "RandomSeed");
          if (v < 0) r.refuse(c, "a seed >= 0");
          s.seed = static_cast<std::uint64_t>(v);
        } else if (cn == "LatticeType") {
          if (cc3d_reader::trimmed(c.child_value()) != "Square") r.refuse(c, "only the Square (Cartesian) lattice is supported");
        }  // DebugOutputFrequency: console output only
      }
      z_extent = ext[2];
      const std::size_t dim = ext[2] == 1 ? 2 : 3;
      for (std::size_t a = 0; a < dim; ++a) s.extent.push_back(ext[a]), s.boundaries.push_back(bc[a]);
    } else if (name == "Plugin") {
      r.only_attributes(el, {"Name"});
      const std::string plugin = el.attribute("Name").value();
      if (plugin == "CellType") {
        r.only_children(el, {"CellType"});
        for (const auto& c : el.children("CellType")) {
          r.only_attributes(c, {"TypeName", "TypeId", "Freeze"});
          const std::string tn = c.attribute("TypeName").value();
          if (tn.empty()) r.refuse(c, "needs a TypeName");
          if (tn == "Medium") continue;
          tissue_type t;
          t.name = tn;
          t.frozen = static_cast<bool>(c.attribute("Freeze"));
          s.types.push_back(t);
        }
      } else if (plugin == "Volume" || plugin == "VolumeLocalFlex" || plugin == "Surface" || plugin == "SurfaceLocalFlex") {
        const bool volume = plugin.rfind("Volume", 0) == 0;
        const char* params = volume ? "VolumeEnergyParameters" : "SurfaceEnergyParameters";
        const char* target = volume ? "TargetVolume" : "TargetSurface";
        const char* lambda = volume ? "LambdaVolume" : "LambdaSurface";
        if (plugin.find("LocalFlex") != std::string::npos)
          r.refuse(el, plugin + " sets targets per cell from a script: not supported in a model file (use the by-type form)");
        r.only_children(el, {params, target, lambda});
        auto& all = volume ? volume_all : surface_all;
        auto& by = volume ? volume_by : surface_by;
        if (el.child(target) || el.child(lambda)) {
          if (!el.child(target) || !el.child(lambda)) r.refuse(el, std::string("the global form needs both ") + target + " and " + lambda);
          all = std::make_pair(r.value(el.child(target)), r.value(el.child(lambda)));
        }
        for (const auto& c : el.children(params)) {
          r.only_attributes(c, {"CellType", target, lambda});
          by[c.attribute("CellType").value()] = {r.attribute(c, target), r.attribute(c, lambda)};
        }
      } else if (plugin == "Contact" || plugin == "ContactInternal") {
        // ContactInternal: J between compartments of one cell; one interface term here, so its
        // neighbour order must be Contact's (checked below).
        const bool internal = plugin == "ContactInternal";
        r.only_children(el, {"Energy", "NeighborOrder"});
        for (const auto& c : el.children()) {
          if (c.type() != pugi::node_element) continue;
          if (std::string_view(c.name()) == "NeighborOrder") {
            const auto v = r.whole(c, r.value(c), "NeighborOrder");
            if (v < 1 || v > 4) r.refuse(c, std::to_string(v) + " is not allowed: 1 to 4");
            (internal ? internal_order : contact_order) = static_cast<int>(v);
            if (internal) internal_order_at = c;
          } else {
            r.only_attributes(c, {"Type1", "Type2"});
            (internal ? s.contact_internal : s.contact).push_back({c.attribute("Type1").value(), c.attribute("Type2").value(), r.value(c)});
          }
        }
      } else if (plugin == "ConnectivityGlobal" || plugin == "Connectivity") {
        r.only_children(el, {"Penalty", "FastAlgorithm", "DoNotPrecheckConnectivity"});
        if (plugin == "Connectivity") connect_all = true;  // CC3D's 2D plugin: every cell (a penalty; here a hard constraint)
        for (const auto& c : el.children("Penalty")) {
          r.only_attributes(c, {"Type"});
          if (plugin == "ConnectivityGlobal") {
            if (!c.attribute("Type")) r.refuse(c, "needs the attribute Type");
            connected.insert(c.attribute("Type").value());
          }
        }
      } else if (plugin == "Chemotaxis") {
        r.only_children(el, {"ChemicalField"});
        for (const auto& cf : el.children("ChemicalField")) {
          r.only_attributes(cf, {"Name", "Source"});
          const std::string field = cf.attribute("Name").value();
          if (field.empty()) r.refuse(cf, "needs the attribute Name");
          if (chemotaxes.count(field)) r.refuse(cf, "the chemical field \"" + field + "\" is given twice");
          chemotaxes[field];
          named_at.emplace(field, cf);
          r.only_children(cf, {"ChemotaxisByType"});
          for (const auto& c : cf.children("ChemotaxisByType")) {
            r.only_attributes(c, {"Type", "Lambda", "SaturationCoef", "SaturationLinearCoef", "ChemotactTowards"});
            field_chemotaxis x;
            x.type = c.attribute("Type").value();
            x.lambda = r.attribute(c, "Lambda");
            if (c.attribute("SaturationCoef") && c.attribute("SaturationLinearCoef")) r.refuse(c, "SaturationCoef or SaturationLinearCoef, not both");
            if (c.attribute("SaturationCoef")) x.formula = chemotaxis_formula::saturation, x.saturation = r.attribute(c, "SaturationCoef");
            if (c.attribute("SaturationLinearCoef"))
              x.formula = chemotaxis_formula::saturation_linear, x.saturation = r.attribute(c, "SaturationLinearCoef");
            std::stringstream list(c.attribute("ChemotactTowards").value());
            for (std::string t; std::getline(list, t, ',');)
              if (!cc3d_reader::trimmed(t).empty()) x.towards.push_back(cc3d_reader::trimmed(t));
            chemotaxes[field].push_back(x);
          }
        }
      } else if (plugin == "Secretion") {
        r.only_children(el, {"Field"});
        for (const auto& f : el.children("Field")) {
          r.only_attributes(f, {"Name"});
          const std::string field = f.attribute("Name").value();
          if (field.empty()) r.refuse(f, "needs the attribute Name");
          named_at.emplace(field, f);
          secretion_of(f, field);
        }
      } else if (plugin == "CenterOfMass" || plugin == "NeighborTracker" || plugin == "PixelTracker" || plugin == "BoundaryPixelTracker" ||
                 plugin == "VolumeTracker" || plugin == "SurfaceTracker" || plugin == "SimpleVolumeTracker" || plugin == "MomentOfInertia") {
        // Tracking only: no energy, no dynamics (cellpotts keeps these quantities anyway).
        if (plugin == "SurfaceTracker" || plugin == "BoundaryPixelTracker") {
          r.only_children(el, {"NeighborOrder"});
          if (const auto c = el.child("NeighborOrder")) {
            const auto v = r.whole(c, r.value(c), "NeighborOrder");
            if (v < 1 || v > 3) r.refuse(c, std::to_string(v) + " is not allowed: 1 to 3");
            if (plugin == "SurfaceTracker") surface_order = static_cast<int>(v);
          }
        } else {
          r.only_children(el, {});
        }
      } else {
        r.refuse(el, "the plugin \"" + plugin + "\" is not supported (supported: CellType, Volume, Surface, Contact, ContactInternal, ConnectivityGlobal, "
                     "Connectivity, Chemotaxis, Secretion, and the trackers CenterOfMass, NeighborTracker, PixelTracker, BoundaryPixelTracker, VolumeTracker, "
                     "SurfaceTracker, SimpleVolumeTracker, MomentOfInertia)");
      }
    } else if (name == "Steppable") {
      r.only_attributes(el, {"Type", "Frequency"});
      const std::string type = el.attribute("Type").value();
      if (type == "BlobInitializer" || type == "UniformInitializer") {
        r.only_children(el, {"Region"});
        if (!el.child("Region")) r.refuse(el, "needs at least one <Region> (the deprecated form without one is not supported)");
        for (const auto& reg : el.children("Region")) {
          const bool blob = type == "BlobInitializer";
          if (blob) r.only_children(reg, {"Center", "Radius", "Gap", "Width", "Types"});
          else r.only_children(reg, {"BoxMin", "BoxMax", "Gap", "Width", "Types"});
          std::vector<std::string> types;
          std::stringstream list(reg.child("Types").child_value());
          for (std::string t; std::getline(list, t, ',');)
            if (!cc3d_reader::trimmed(t).empty()) types.push_back(cc3d_reader::trimmed(t));
          if (types.empty()) r.refuse(reg, "needs <Types>");
          const int width = reg.child("Width") ? static_cast<int>(r.whole(reg.child("Width"), r.value(reg.child("Width")), "Width")) : 1;
          const int gap = reg.child("Gap") ? static_cast<int>(r.whole(reg.child("Gap"), r.value(reg.child("Gap")), "Gap")) : 0;
          const std::size_t dim = z_extent == 1 ? 2 : 3;
          auto point = [&](const pugi::xml_node& p) {
            r.only_attributes(p, {"x", "y", "z"});
            std::vector<double> v{r.attribute(p, "x"), r.attribute(p, "y")};
            if (dim == 3) v.push_back(r.attribute(p, "z"));
            return v;
          };
          if (blob) {
            blob_spec b;
            if (!reg.child("Radius")) r.refuse(reg, "needs <Radius>");
            b.radius = r.value(reg.child("Radius"));
            if (reg.child("Center")) b.centre = point(reg.child("Center"));
            b.width = width, b.gap = gap, b.types = types;
            s.initializers.push_back(b);
          } else {
            uniform_spec u;
            if (!reg.child("BoxMin") || !reg.child("BoxMax")) r.refuse(reg, "needs <BoxMin> and <BoxMax>");
            for (double v : point(reg.child("BoxMin"))) u.box_min.push_back(static_cast<int>(r.whole(reg, v, "BoxMin")));
            for (double v : point(reg.child("BoxMax"))) u.box_max.push_back(static_cast<int>(r.whole(reg, v, "BoxMax")));
            u.width = width, u.gap = gap, u.types = types;
            s.initializers.push_back(u);
          }
        }
      } else if (type == "DiffusionSolverFE") {
        r.only_children(el, {"DiffusionField"});
        for (const auto& df : el.children("DiffusionField")) {
          r.only_attributes(df, {"Name"});
          r.only_children(df, {"DiffusionData", "SecretionData"});
          const auto data = df.child("DiffusionData");
          if (!data) r.refuse(df, "needs <DiffusionData>");
          r.only_children(data, {"FieldName", "DiffusionConstant", "GlobalDiffusionConstant", "DecayConstant", "GlobalDecayConstant"});
          field_spec f;
          f.name = cc3d_reader::trimmed(data.child("FieldName").child_value());
          if (f.name.empty()) f.name = df.attribute("Name").value();
          if (f.name.empty()) r.refuse(data, "needs <FieldName>");
          for (const char* d : {"DiffusionConstant", "GlobalDiffusionConstant"})
            if (data.child(d)) f.diffusion = r.value(data.child(d));
          for (const char* d : {"DecayConstant", "GlobalDecayConstant"})
            if (data.child(d)) f.decay = r.value(data.child(d));
          for (const auto& other : solved)
            if (other.name == f.name) r.refuse(df, "the diffusion field \"" + f.name + "\" is given twice");
          if (const auto sd = df.child("SecretionData")) secretion_of(sd, f.name);
          solved.push_back(f);
        }
      } else if (type == "PIFInitializer") {
        r.only_children(el, {"PIFName"});
        const std::string file = cc3d_reader::trimmed(el.child("PIFName").child_value());
        if (file.empty()) r.refuse(el, "needs <PIFName>");
        s.initializers.push_back(pif_spec{(folder / file).lexically_normal().string()});
      } else {
        r.refuse(el, "the steppable \"" + type + "\" is not supported (supported: BlobInitializer, UniformInitializer, PIFInitializer, DiffusionSolverFE)");
      }
    } else {
      r.refuse(el, "not supported (cellpotts reads Potts, Plugin, Steppable, Metadata)");
    }
  }
  if (!have_potts) throw config_error(std::string(source) + ": no <Potts> element");
  for (const auto& [name, at] : named_at) {
    bool solved_here = false;
    for (const auto& f : solved) solved_here = solved_here || f.name == name;
    if (!solved_here) {
      std::string names;
      for (const auto& f : solved) names += (names.empty() ? "\"" : ", \"") + f.name + "\"";
      r.refuse(at, "the field \"" + name + "\" is not solved by DiffusionSolverFE" + (names.empty() ? std::string(" (it solves none)") : " (it solves " + names + ")"));
    }
  }
  for (auto& f : solved) {
    f.chemotaxis = chemotaxes[f.name];
    f.secretion = secretions[f.name];
    f.uptake = uptakes[f.name];
  }
  s.fields = solved;
  // CompuCell3D's Volume/Surface: the global form for every type, the by-type form per type.
  for (auto& t : s.types) {
    if (volume_all) t.target_volume = volume_all->first, t.lambda_volume = volume_all->second;
    if (auto it = volume_by.find(t.name); it != volume_by.end()) t.target_volume = it->second.first, t.lambda_volume = it->second.second;
    if (surface_all) t.target_surface = surface_all->first, t.lambda_surface = surface_all->second;
    if (auto it = surface_by.find(t.name); it != surface_by.end()) t.target_surface = it->second.first, t.lambda_surface = it->second.second;
    t.connected = connect_all || connected.count(t.name) > 0;
  }
  auto declared = [&](const std::string& n) {
    return n == "Medium" || std::any_of(s.types.begin(), s.types.end(), [&](const tissue_type& t) { return t.name == n; });
  };
  for (const auto* by : {&volume_by, &surface_by})
    for (const auto& [n, v] : *by)
      if (!declared(n)) throw config_error(std::string(source) + ": a Volume/Surface parameter names the type \"" + n + "\", which CellType does not declare");
  for (const auto& n : connected)
    if (!declared(n)) throw config_error(std::string(source) + ": ConnectivityGlobal names the type \"" + n + "\", which CellType does not declare");
  // CompuCell3D: Medium-Medium never touches a cell; a pair with Medium-Medium is dropped.
  s.contact.erase(std::remove_if(s.contact.begin(), s.contact.end(), [](const type_pair_energy& e) { return e.a == "Medium" && e.b == "Medium"; }),
                  s.contact.end());
  s.contact_order = contact_order.value_or(1);  // CompuCell3D's defaults
  if (internal_order && *internal_order != s.contact_order)
    r.refuse(internal_order_at, "ContactInternal's NeighborOrder " + std::to_string(*internal_order) + " differs from Contact's " +
                                    std::to_string(s.contact_order) + " (cellpotts has one interface term: give both the same order)");
  s.surface_order = surface_order.value_or(1);
  try {
    check(s);
  } catch (const std::invalid_argument& e) {
    throw config_error(std::string(source) + ": " + e.what());
  }
  return m;
}

model_file parse_model_toml(std::string_view text, std::string_view source, const std::filesystem::path& folder,
                            const std::vector<std::string>& overrides) {
  toml::table doc = toml_input::parse(text, source);
  for (const auto& o : overrides) apply_override(doc, o);
  return read_document(doc, source, folder);
}

bool is_model_file(const std::filesystem::path& path) {
  const auto ext = path.extension().string();
  if (ext == ".xml" || ext == ".cc3dml") return true;
  if (ext != ".toml") return false;
  try {
    const auto doc = toml_input::parse(toml_input::read_file(path.string(), "model file"), path.string());
    return doc.contains("model");
  } catch (const std::exception&) {
    return false;
  }
}

std::string kind_of_model_file(const std::filesystem::path& path, const std::vector<std::string>& known) {
  const auto ext = path.extension().string();
  if (ext == ".xml" || ext == ".cc3dml") return "tissue";
  const auto doc = toml_input::parse(toml_input::read_file(path.string(), "model file"), path.string());
  const toml::node* kind = doc.at_path("model.kind").node();
  if (!kind) return "tissue";
  const auto k = kind->value<std::string>();
  if (!k || k->empty())
    throw config_error(toml_input::where(path.string(), *kind) + ": key 'model.kind' = " + toml_input::show(*kind) +
                       ": must be a kind's name (\"tissue\", or one of `cellpotts --help`)");
  if (*k == "tissue" || known.empty() || std::find(known.begin(), known.end(), *k) != known.end()) return *k;
  std::string allowed = "\"tissue\"";
  for (const auto& n : known) allowed += " \"" + n + "\"";
  throw config_error(toml_input::where(path.string(), *kind) + ": key 'model.kind' = " + toml_input::show(*kind) +
                     ": not a kind of model this program runs (allowed: one of " + allowed + ")");
}

model_file read_model_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  const std::string text = toml_input::read_file(path.string(), "model file");
  const auto folder = std::filesystem::absolute(path).parent_path();
  const auto ext = path.extension().string();
  if (ext == ".xml" || ext == ".cc3dml") {
    const model_file m = parse_cc3d_xml(text, path.string(), folder);
    if (overrides.empty()) return m;
    return parse_model_toml(to_toml(m), path.string() + " (as TOML)", folder, overrides);
  }
  return parse_model_toml(text, path.string(), folder, overrides);
}

model_file read_run_model(const std::filesystem::path& path, std::vector<std::string> overrides) {
  // A model.toml written before potts.uniform_draws existed: its run drew serially.
  bool draws_given = false;
  try {
    const auto table = toml::parse(toml_input::read_file(path.string(), "model file"), path.string());
    draws_given = static_cast<bool>(table["potts"]["uniform_draws"]);
  } catch (const toml::parse_error&) {
    // (read_model_file names the error)
  }
  if (!draws_given) overrides.insert(overrides.begin(), "potts.uniform_draws=serial");
  return read_model_file(path, overrides);
}

namespace {
/// What a run folder's model.toml records of a key the spec may leave to the library (the
/// subdomains, the label width): the value resolved, so that a resumed run keeps the decomposition
/// and the lattice it saved whatever its --threads; or as given when the spec cannot be resolved
/// (it cannot run either; to_toml does not check).
template <class Resolve>
int written(Resolve&& resolve, int given) {
  try {
    return resolve();
  } catch (const std::invalid_argument&) {
    return given;
  }
}
}  // namespace

std::string to_toml(const model_file& m) {
  const auto& s = m.spec;
  auto q = [](const std::string& v) {
    std::string o = "\"";
    for (char c : v) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {  // checked names hold none; paths are checked too
        char u[8];
        std::snprintf(u, sizeof u, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
        o += u;
        continue;
      }
      if (c == '"' || c == '\\') o += '\\';
      o += c;
    }
    return o + "\"";
  };
  auto num = [](double v) {
    std::string t = format_value(v);
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
  };
  auto ints = [](const auto& v) {
    std::string o = "[";
    for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + std::to_string(v[i]);
    return o + "]";
  };
  auto words = [&](const std::vector<std::string>& v) {
    std::string o = "[";
    for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + q(v[i]);
    return o + "]";
  };
  const std::string sampler(name_of(s.sampler));
  std::ostringstream o;
  o << "# cellpotts model file (docs/models.md); every key written out\n";
  o << "[model]\nname = " << q(s.name) << "\nconventions = " << q(m.conventions) << "\n\n";
  std::vector<std::string> bcs;
  for (auto b : s.boundaries) bcs.push_back(b == boundary::periodic ? "periodic" : "bounded");
  o << "[potts]\ndimensions = " << ints(s.extent) << "\nboundaries = " << words(bcs) << "\ntemperature = " << num(s.temperature)
    << "\ncopy_order = " << s.copy_order << "\nsampler = " << q(sampler) << "\nuniform_draws = " << q(std::string(name_of(s.draws))) << "\nsteps = " << s.steps << "\nanneal = " << s.anneal
    << "\nseed = " << s.seed << "\nthreads = " << s.threads << "\nsubdomains = " << written([&] { return resolved_subdomains(s); }, s.subdomains)
    << "\nlabel_bits = " << written([&] { return label_bits_of(s); }, s.label_bits)
    << "\nact_mean = \"" << (s.act_mean == activity_mean::arithmetic ? "arithmetic" : "geometric") << "\"\n\n";
  for (const auto& t : s.types) {
    o << "[[cell_types]]\nname = " << q(t.name) << "\nfrozen = " << (t.frozen ? "true" : "false") << "\nvolume = { target = " << num(t.target_volume)
      << ", lambda = " << num(t.lambda_volume) << " }\nsurface = { target = " << num(t.target_surface) << ", lambda = " << num(t.lambda_surface)
      << " }\nconnected = " << (t.connected ? "true" : "false") << "\nact = { lambda = " << num(t.lambda_act) << ", max = " << num(t.max_act)
      << " }\n\n";
  }
  o << "[contact]\norder = " << s.contact_order << "\nenergies = [\n";
  for (const auto& e : s.contact) o << "  [" << q(e.a) << ", " << q(e.b) << ", " << num(e.j) << "],\n";
  o << "]\ninternal = [\n";
  for (const auto& e : s.contact_internal) o << "  [" << q(e.a) << ", " << q(e.b) << ", " << num(e.j) << "],\n";
  o << "]\n\n[surface]\norder = " << s.surface_order << "\n\n";
  for (const auto& init : s.initializers) {
    o << "[[initializers]]\n";
    if (const auto* b = std::get_if<blob_spec>(&init)) {
      o << "kind = \"blob\"\n";
      if (!b->centre.empty()) {
        o << "centre = [";
        for (std::size_t i = 0; i < b->centre.size(); ++i) o << (i ? ", " : "") << num(b->centre[i]);
        o << "]\n";
      }
      o << "radius = " << num(b->radius) << "\nwidth = " << b->width << "\ngap = " << b->gap << "\ntypes = " << words(b->types) << "\n\n";
    } else if (const auto* u = std::get_if<uniform_spec>(&init)) {
      o << "kind = \"uniform\"\nbox_min = " << ints(u->box_min) << "\nbox_max = " << ints(u->box_max) << "\nwidth = " << u->width
        << "\ngap = " << u->gap << "\ntypes = " << words(u->types) << "\n\n";
    } else {
      o << "kind = \"pif\"\nfile = " << q(std::get<pif_spec>(init).file) << "\n\n";
    }
  }
  for (const auto& f : s.fields) {
    const char* algorithm = f.algorithm == chemotaxis_algorithm::merks ? "merks" : f.algorithm == chemotaxis_algorithm::reciprocated ? "reciprocated" : "regular";
    o << (s.fields.size() == 1 ? "[field]" : "[[fields]]") << "\nname = " << q(f.name) << "\ndiffusion = " << num(f.diffusion) << "\ndecay = " << num(f.decay) << "\nalgorithm = \""
      << algorithm << "\"\nsecretion = [";
    for (std::size_t i = 0; i < f.secretion.size(); ++i) {
      const auto& x = f.secretion[i];
      o << (i ? ", " : "") << "{ type = " << q(x.type) << ", rate = " << num(x.rate) << ", on_contact_with = " << q(x.on_contact_with) << " }";
    }
    o << "]\nuptake = [";
    for (std::size_t i = 0; i < f.uptake.size(); ++i) {
      const auto& x = f.uptake[i];
      o << (i ? ", " : "") << "{ type = " << q(x.type) << ", max = " << num(x.max) << ", relative = " << num(x.relative) << " }";
    }
    o << "]\nchemotaxis = [";
    for (std::size_t i = 0; i < f.chemotaxis.size(); ++i) {
      const auto& x = f.chemotaxis[i];
      const char* formula = x.formula == chemotaxis_formula::saturation ? "saturation" : x.formula == chemotaxis_formula::saturation_linear ? "saturation_linear" : "simple";
      o << (i ? ", " : "") << "{ type = " << q(x.type) << ", lambda = " << num(x.lambda) << ", formula = \"" << formula
        << "\", saturation = " << num(x.saturation) << ", towards = " << words(x.towards) << " }";
    }
    o << "]\n\n";
  }
  for (const auto& rule : s.rules) {
    o << "[[rules]]\n";
    if (const auto* g = std::get_if<growth_rule>(&rule)) {
      o << "kind = \"growth\"\ntypes = " << words(g->types) << "\nrate = " << num(g->rate) << "\nevery = " << g->every << "\n\n";
    } else if (const auto* d = std::get_if<division_rule>(&rule)) {
      o << "kind = \"division\"\ntypes = " << words(d->types) << "\nvolume = " << num(d->volume) << "\naxis = \"" << name_of(d->axis)
        << "\"\nevery = " << d->every << "\n\n";
    } else {
      const auto& death = std::get<death_rule>(rule);
      o << "kind = \"death\"\ntypes = " << words(death.types) << "\nvolume_below = " << num(death.volume_below)
        << "\nprobability = " << num(death.probability) << "\nevery = " << death.every << "\n\n";
    }
  }
  o << "[output]\nrecord_every = " << m.output.record_every << "\nframe_every = " << m.output.frame_every
    << "\ncheckpoint_every = " << m.output.checkpoint_every << "\ncell_columns = " << words(m.output.cell_columns)
    << "\ncell_types = " << words(m.output.cell_types) << "\n";
  o << "\n[stop]\nmax_cells = " << m.stop.max_cells << "\nmin_cells = " << m.stop.min_cells << "\ncheck_every = " << m.stop.check_every
    << "\n";
  return o.str();
}

std::string describe_model_keys() {
  std::string out =
      "A model file (TOML; docs/models.md). Each table's keys, as declared by the piece that owns them;\n"
      "a key not listed is an error. `cellpotts run MODEL.xml` reads CompuCell3D's XML with the names in brackets.\n\n";
  std::vector<parameter_info> potts, contact;
  for (const auto& p : tissue_spec::parameters) {
    if (p.name == "J" || p.name == "contact_order") contact.push_back(p);
    else if (p.name != "surface_order" && p.name != "conventions") potts.push_back(p);
  }
  std::vector<parameter_info> header(model_header.begin(), model_header.end());
  for (const auto& p : tissue_spec::parameters)
    if (p.name == "conventions") header.push_back(p);
  out += describe_parameters("model", header);
  out += describe_parameters("potts", potts);
  out += describe_parameters("[cell_types]", tissue_type::parameters);
  out += describe_parameters("contact (order; energies = [[A, B, J], ...] between cells; internal = [[A, B, J], ...] between compartments of one cell, CompuCell3D's ContactInternal)", contact);
  for (const auto& p : tissue_spec::parameters)
    if (p.name == "surface_order") out += describe_parameters("surface (order)", std::span<const parameter_info>(&p, 1));
  out += describe_parameters("[initializers] kind = \"blob\"", blob_spec::parameters);
  out += describe_parameters("[initializers] kind = \"uniform\"", uniform_spec::parameters);
  out += describe_parameters("[initializers] kind = \"pif\"", pif_spec::parameters);
  out += describe_parameters("field, or [[fields]] for several (secretion = [{type, rate, on_contact_with}], uptake = [{type, max, relative}], chemotaxis = [{type, lambda, formula, saturation, towards}])",
                             field_spec::parameters);
  out += describe_parameters("[rules] kind = \"growth\"", growth_rule::parameters);
  out += describe_parameters("[rules] kind = \"division\"", division_rule::parameters);
  out += describe_parameters("[rules] kind = \"death\"", death_rule::parameters);
  out += describe_parameters("output", model_outputs::parameters);
  out += describe_parameters("stop", stop_spec::parameters);
  return out;
}

}  // namespace cellpotts::model

namespace cellpotts::model {

std::string stop_spec::met(std::size_t cells) const {
  if (max_cells > 0 && cells >= max_cells) return "stopped: " + std::to_string(cells) + " cells >= stop.max_cells = " + std::to_string(max_cells);
  if (min_cells > 0 && cells < min_cells) return "stopped: " + std::to_string(cells) + " cells < stop.min_cells = " + std::to_string(min_cells);
  return {};
}

}  // namespace cellpotts::model
