#include "cellpotts/model/crawling_cell/config.hpp"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <variant>


#include "cellpotts/core/memory.hpp"
#include "../toml_input.hpp"
#include "cellpotts/version.hpp"

namespace cellpotts::model {

using namespace cellpotts::io;

namespace {

using toml_input::show;
using toml_input::where;
using value = std::variant<double, std::int64_t, std::string, bool>;
enum class kind { real, integer, text, flag };

struct key_spec {
  std::string key;
  kind type;
  double lo = 0, hi = 0;             ///< inclusive range for numbers
  std::vector<std::string> choices;  ///< allowed strings for text
  std::string help;
  std::function<void(run_config&, const value&)> set;
  std::function<value(const run_config&)> get;
  std::string hint = {};  ///< added to an out-of-range message: the likely mistake behind it
};

/// Shortest text that reads back as exactly v.
std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string allowed(const key_spec& k) {
  switch (k.type) {
    case kind::real: return "a number in [" + format_number(k.lo) + ", " + format_number(k.hi) + "]";
    case kind::integer:
      return "an integer in [" + std::to_string(static_cast<long long>(k.lo)) + ", " +
             std::to_string(static_cast<long long>(k.hi)) + "]";
    case kind::flag: return "true or false";
    case kind::text: {
      std::string s = "one of";
      for (const auto& c : k.choices) s += " \"" + c + "\"";
      return s;
    }
  }
  return {};
}

// ----- the schema ------------------------------------------------------------------------
template <class Get>
key_spec real_key(std::string key, double lo, double hi, std::string help, Get get) {
  return {std::move(key), kind::real, lo, hi, {}, std::move(help),
          [get](run_config& c, const value& v) { get(c) = std::get<double>(v); },
          [get](const run_config& c) { return value(get(const_cast<run_config&>(c))); }};
}
template <class Get>
key_spec int_key(std::string key, double lo, double hi, std::string help, Get get) {
  return {std::move(key), kind::integer, lo, hi, {}, std::move(help),
          [get](run_config& c, const value& v) {
            get(c) = static_cast<std::remove_reference_t<decltype(get(c))>>(std::get<std::int64_t>(v));
          },
          [get](const run_config& c) { return value(static_cast<std::int64_t>(get(const_cast<run_config&>(c)))); }};
}
/// A switch between two named settings stored as a bool (`second` = true).
template <class Get>
key_spec choice_key(std::string key, std::string first, std::string second, std::string help, Get get) {
  return {std::move(key), kind::text, 0, 0, {first, second}, std::move(help),
          [get, second](run_config& c, const value& v) { get(c) = std::get<std::string>(v) == second; },
          [get, first, second](const run_config& c) { return value(get(const_cast<run_config&>(c)) ? second : first); }};
}

const std::vector<key_spec>& schema() {
  static const std::vector<key_spec> keys = [] {
    std::vector<key_spec> k;
    k.push_back(int_key("seed", 0, 9.2e18, "random seed", [](run_config& c) -> std::uint64_t& { return c.seed; }));
    k.push_back(int_key("mcs", 0, 1e12, "Monte Carlo steps to run", [](run_config& c) -> std::uint64_t& { return c.mcs; }));
    k.push_back(int_key("record_every", 1, 1e12, "trajectory row every k MCS",
                        [](run_config& c) -> std::uint64_t& { return c.record_every; }));
    k.push_back(int_key("snapshot_every", 0, 1e12, "VTI + PNG snapshot every N MCS (0: final state only)",
                        [](run_config& c) -> std::uint64_t& { return c.snapshot_every; }));
    k.push_back(int_key("checkpoint_every", 0, 1e12, "checkpoint every N MCS (0: never)",
                        [](run_config& c) -> std::uint64_t& { return c.checkpoint_every; }));
    k.push_back({"on_detachment", kind::text, 0, 0, {"stop", "continue"},
                 "what to do when the lamellipodium detaches",
                 [](run_config& c, const value& v) {
                   c.on_detachment = std::get<std::string>(v) == "stop" ? detachment_policy::stop : detachment_policy::go_on;
                 },
                 [](const run_config& c) {
                   return value(std::string(c.on_detachment == detachment_policy::stop ? "stop" : "continue"));
                 }});
    k.push_back(real_key("cell.radius", 3, 100, "R, cell radius in sites",
                         [](run_config& c) -> double& { return c.model.cell.radius; }));
    k.push_back(real_key("cell.phi", 0.01, 0.9, "lamellipodium share of the total target volume",
                         [](run_config& c) -> double& { return c.model.cell.phi; }));
    k.push_back(real_key("cell.lambda_factin", 0, 1e6, "lambda_F of the protrusion term",
                         [](run_config& c) -> double& { return c.model.lambda_factin; }));
    k.back().hint = "CompuCell3D's Chemotaxis Lambda has the opposite sign: its Lambda = -200 is cell.lambda_factin = 200 "
                    "(docs/model.md section 5.1)";
    k.push_back(real_key("cell.lambda_volume", 0, 1e6, "lambda of every volume constraint",
                         [](run_config& c) -> double& { return c.model.cell.lambda_volume; }));
    k.push_back(real_key("cell.j0", -1e6, 1e6, "J0, the unit of the interface energies",
                         [](run_config& c) -> double& { return c.model.cell.j0; }));
    k.push_back(int_key("lattice.lx", 0, 4096, "lattice extent x (0: from R)", [](run_config& c) -> int& { return c.model.cell.lx; }));
    k.push_back(int_key("lattice.ly", 0, 4096, "lattice extent y (0: from R)", [](run_config& c) -> int& { return c.model.cell.ly; }));
    k.push_back(int_key("lattice.lz", 0, 4096, "lattice extent z (0: from R)", [](run_config& c) -> int& { return c.model.cell.lz; }));
    k.push_back(real_key("potts.temperature", 1e-9, 1e9, "T of the Metropolis acceptance",
                         [](run_config& c) -> double& { return c.model.temperature; }));
    k.push_back(int_key("potts.copy_order", 1, 4, "neighbour order of the copy target (1: 6 faces)",
                        [](run_config& c) -> int& { return c.model.copy_order; }));
    k.push_back({"potts.sampler", kind::text, 0, 0, {"pairs", "boundary", "uniform", "auto"},
                 "copy-attempt sampler, all exact (pairs: fastest; uniform: the reference; auto: pairs or uniform by the lattice)",
                 [](run_config& c, const value& v) {
                   const auto& x = std::get<std::string>(v);
                   c.model.sampler = sampler_named(x);
                 },
                 [](const run_config& c) { return value(std::string(name_of(c.model.sampler))); }});
    k.push_back(real_key("factin.diffusion", 0, 100, "D_F", [](run_config& c) -> double& { return c.model.factin_diffusion; }));
    k.push_back(real_key("factin.decay", 0, 1, "k_d", [](run_config& c) -> double& { return c.model.factin_decay; }));
    k.push_back(real_key("factin.secretion", 0, 1e6, "k_s", [](run_config& c) -> double& { return c.model.factin_secretion; }));
    k.push_back({"factin.solver", kind::text, 0, 0, {"restricted", "full"}, "PDE region (restricted equals full to 1e-12)",
                 [](run_config& c, const value& v) {
                   c.model.pde_region = std::get<std::string>(v) == "full" ? solve_region::full : solve_region::restricted;
                 },
                 [](const run_config& c) {
                   return value(std::string(c.model.pde_region == solve_region::full ? "full" : "restricted"));
                 }});
    k.push_back(real_key("factin.negligible", 0, 1e-13, "|F| treated as 0 by the restricted solver",
                         [](run_config& c) -> double& { return c.model.pde_negligible; }));
    k.push_back(real_key("lamellipodium.creation_prefactor", 0, 1, "prefactor of the creation probability",
                         [](run_config& c) -> double& { return c.model.creation_prefactor; }));
    k.push_back(int_key("lamellipodium.detachment_after", 0, 1e12, "MCS before which zero C-L contact is ignored",
                        [](run_config& c) -> std::uint64_t& { return c.model.detachment_after; }));
    k.push_back(choice_key("variant.internal_cl", "cc3d", "paper", "#1 internal J(C,L): 10 or 20",
                           [](run_config& c) -> bool& { return c.model.variant.setup.paper_internal_cl; }));
    k.push_back(choice_key("variant.factin_source", "cc3d", "paper", "#2 F-actin source: L on substrate, or all L",
                           [](run_config& c) -> bool& { return c.model.variant.paper_factin_source; }));
    k.push_back(choice_key("variant.protrusion", "cc3d", "paper", "#3 protrusion: both directions, or extension only",
                           [](run_config& c) -> bool& { return c.model.variant.paper_protrusion; }));
    k.push_back(choice_key("variant.creation", "cc3d", "paper", "#4 lamellipodium creation rule",
                           [](run_config& c) -> bool& { return c.model.variant.paper_creation; }));
    k.push_back(choice_key("variant.total_volume", "cc3d", "paper", "#5 total volume: 4.19 R^3 or 4/3 pi R^3",
                           [](run_config& c) -> bool& { return c.model.variant.setup.paper_total_volume; }));
    k.push_back(choice_key("variant.lid", "cc3d", "paper", "#6 frozen lid at z = Lz-1: present (cc3d) or absent",
                           [](run_config& c) -> bool& { return c.model.variant.setup.no_lid; }));
    k.push_back(choice_key("variant.nucleus", "cc3d", "paper", "#7 initial nucleus: 6^3 cube or sphere",
                           [](run_config& c) -> bool& { return c.model.variant.setup.nucleus_sphere; }));
    return k;
  }();
  return keys;
}

const key_spec* find_key(std::string_view key) {
  for (const auto& k : schema())
    if (k.key == key) return &k;
  return nullptr;
}

std::string known_keys_near(std::string_view key) {
  const auto dot = key.rfind('.');
  const std::string prefix = dot == std::string_view::npos ? "" : std::string(key.substr(0, dot + 1));
  std::string s;
  for (const auto& k : schema()) {
    const bool same_table = prefix.empty() ? k.key.find('.') == std::string::npos : k.key.rfind(prefix, 0) == 0;
    if (same_table) s += (s.empty() ? "" : ", ") + k.key;
  }
  return s.empty() ? "(see `cellpotts run --help-keys`)" : s;
}

/// Converts and checks one TOML value against its key; throws config_error.
value convert(const key_spec& k, const toml::node& node, std::string_view source) {
  auto fail = [&](std::string why) {
    throw config_error(where(source, node) + ": key '" + k.key + "' = " + show(node) + ": " + why + " (allowed: " +
                       allowed(k) + ")");
  };
  switch (k.type) {
    case kind::real: {
      if (!node.is_number()) fail("not a number");
      const double v = node.is_integer() ? static_cast<double>(*node.value<std::int64_t>()) : *node.value<double>();
      if (!std::isfinite(v) || v < k.lo || v > k.hi) fail(k.hint.empty() || v >= k.lo ? "out of range" : "out of range; " + k.hint);
      return v;
    }
    case kind::integer: {
      if (!node.is_integer()) fail("not an integer");
      const auto v = *node.value<std::int64_t>();
      if (static_cast<double>(v) < k.lo || static_cast<double>(v) > k.hi) fail("out of range");
      return v;
    }
    case kind::flag:
      if (!node.is_boolean()) fail("not true or false");
      return *node.value<bool>();
    case kind::text: {
      if (!node.is_string()) fail("not a string");
      const std::string v = *node.value<std::string>();
      for (const auto& c : k.choices)
        if (c == v) return v;
      fail("not an allowed value");
    }
  }
  return {};
}

void apply_table(run_config& c, const toml::table& t, const std::string& prefix, std::string_view source) {
  // `variant.all` first, so that single switches written next to it override it.
  if (prefix == "variant.") {
    if (const toml::node* all = t.get("all")) {
      if (!all->is_string() || (*all->value<std::string>() != "cc3d" && *all->value<std::string>() != "paper"))
        throw config_error(where(source, *all) + ": key 'variant.all' = " + show(*all) +
                           ": not an allowed value (allowed: one of \"cc3d\" \"paper\")");
      c.model.variant = *all->value<std::string>() == "paper" ? model::model_variant::paper() : model::model_variant::cc3d();
    }
  }
  for (auto&& [name, node] : t) {
    const std::string key = prefix + std::string(name.str());
    if (key == "variant.all") continue;
    if (key == "model") {
      // The model-file header (examples/models/crawling_cell.toml): this schema is the kind
      // "crawling_cell"; a name is free text.
      if (!node.is_table()) throw config_error(where(source, node) + ": 'model' must be a table (kind, name)");
      for (auto&& [field, v] : *node.as_table()) {
        const std::string f(field.str());
        if (f == "kind") {
          if (!v.is_string() || *v.value<std::string>() != "crawling_cell")
            throw config_error(where(source, v) + ": key 'model.kind' = " + show(v) +
                               ": not allowed here (the paper's cell's configuration is kind \"crawling_cell\"; a tissue model "
                               "file is run by `cellpotts run MODEL.toml`, its keys in --help-model-keys)");
        } else if (f == "name") {
          if (!v.is_string()) throw config_error(where(source, v) + ": key 'model.name' = " + show(v) + ": not a string");
        } else {
          throw config_error(where(source, v) + ": unknown key 'model." + f + "' (known here: model.kind, model.name)");
        }
      }
      continue;
    }
    if (key == "provenance") {
      if (!node.is_table()) throw config_error(where(source, node) + ": 'provenance' must be a table");
      // Written by cellpotts for the record, not an input to the model; the preset's name is
      // kept, so that a resumed run reports the preset it started from.
      if (const toml::node* p = node.as_table()->get("preset"); p && p->is_string()) c.preset = *p->value<std::string>();
      continue;
    }
    if (node.is_table()) {
      apply_table(c, *node.as_table(), key + ".", source);
      continue;
    }
    const key_spec* k = find_key(key);
    if (!k) throw config_error(where(source, node) + ": unknown key '" + key + "' (known here: " + known_keys_near(key) + ")");
    k->set(c, convert(*k, node, source));
  }
}

std::string toml_value(const value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>) return format_number(x);
        else if constexpr (std::is_same_v<T, std::int64_t>) return std::to_string(x);
        else if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else return "\"" + x + "\"";
      },
      v);
}

struct preset {
  double radius, phi, lambda;
};

std::map<std::string, preset> presets() {
  std::map<std::string, preset> out;
  for (double r : {10.0, 15.0, 20.0})
    for (double phi : {0.05, 0.10, 0.20, 0.30})
      for (double lambda : {150.0, 175.0, 200.0}) {
        char name[64];
        std::snprintf(name, sizeof name, "R%.0f-phi%.2f-lambda%.0f", r, phi, lambda);
        out[name] = {r, phi, lambda};
      }
  return out;
}

/// Memory a run on an lx × ly × lz lattice needs, in bytes: measured at about 130 bytes
/// per stored site (labels, images, two field buffers, boundary set, member lists), halo
/// of 2 included, rounded up.
// Every structure touched everywhere (a field nonzero on the whole lattice), per storage site:
// labels, images, canonical sites 12 B, members 8, boundary set 5, F-actin and its solver's
// second buffer 16, the solver's edges 1, the largest checkpoint section in flight 8
// (docs/benchmarks.md, "Memory per site"); with margin.
double run_memory_bytes(double lx, double ly, double lz) { return 64.0 * (lx + 4) * (ly + 4) * (lz + 4) + 64e6; }

}  // namespace

run_config default_config() { return run_config{}; }

namespace {
const key_spec& checked_count(std::string_view key, std::uint64_t v, std::string_view source) {
  const key_spec* k = find_key(key);
  if (!k || k->type != kind::integer) throw std::logic_error("check_count: no integer key " + std::string(key));
  if (static_cast<double>(v) > k->hi || static_cast<double>(v) < k->lo)
    throw config_error(std::string(source) + ": " + std::to_string(v) + ": out of range for '" + k->key + "' (allowed: " +
                       allowed(*k) + ")");
  return *k;
}
}  // namespace

void check_count(std::string_view key, std::uint64_t v, std::string_view source) { (void)checked_count(key, v, source); }

void set_count(run_config& c, std::string_view key, std::uint64_t v, std::string_view source) {
  checked_count(key, v, source).set(c, value(static_cast<std::int64_t>(v)));
}

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const auto& [name, p] : presets()) names.push_back(name);
  return names;
}

void apply_preset(run_config& c, std::string_view name) {
  const auto all = presets();
  const auto it = all.find(std::string(name));
  if (it == all.end())
    throw config_error("unknown preset '" + std::string(name) + "' (list them with `cellpotts presets`)");
  c.model.cell.radius = it->second.radius;
  c.model.cell.phi = it->second.phi;
  c.model.lambda_factin = it->second.lambda;
  c.preset = it->first;
}

void apply_toml(run_config& c, std::string_view text, std::string_view source) {
  apply_table(c, toml_input::parse(text, source), "", source);
}

void apply_file(run_config& c, const std::string& path) {
  apply_toml(c, toml_input::read_file(path, "config file"), path);
}

void apply_override(run_config& c, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw config_error("--set '" + std::string(assignment) + "': expected key=value");
  const std::string key(assignment.substr(0, eq));
  std::string val(assignment.substr(eq + 1));
  // Bare words are taken as strings: --set potts.sampler=uniform.
  const bool bare_word = !val.empty() && std::isalpha(static_cast<unsigned char>(val[0])) && val != "true" &&
                         val != "false" && val != "inf" && val != "nan";
  if (bare_word) val = "\"" + val + "\"";
  // Build a one-key document with the dotted key so tables nest as in a file.
  apply_toml(c, key + " = " + val + "\n", "--set " + std::string(assignment));
}

void validate(const run_config& c) {
  const auto ext = model::paper_extent(c.model.cell.radius, c.model.cell.phi);
  const int lx = c.model.cell.lx ? c.model.cell.lx : ext[0];
  const int ly = c.model.cell.ly ? c.model.cell.ly : ext[1];
  const int lz = c.model.cell.lz ? c.model.cell.lz : ext[2];
  const double r = c.model.cell.radius;
  if (lx < 2 * r + 4 || ly < 2 * r + 4)
    throw config_error("lattice.lx/lattice.ly = " + std::to_string(lx) + "/" + std::to_string(ly) +
                       ": too small for a cell of radius " + format_number(r) + " (need >= 2R + 4)");
  if (lz < 2 * std::floor(r) + 1)
    throw config_error("lattice.lz = " + std::to_string(lz) + ": too small for a cell of radius " + format_number(r) +
                       " (need >= 2 floor(R) + 1)");
  const double need = run_memory_bytes(lx, ly, lz), have = available_memory_bytes();
  if (need > have) {
    char msg[256];
    std::snprintf(msg, sizeof msg, "lattice %dx%dx%d needs about %.3g GiB of memory; %.3g GiB are available", lx, ly, lz,
                  need / 1073741824.0, have / 1073741824.0);
    throw config_error(msg);
  }
}

std::string to_toml(const run_config& c) {
  std::ostringstream os;
  os << "# Resolved configuration of a cellpotts run: every key, as used.\n";
  std::string table;
  std::vector<const key_spec*> top, nested;
  for (const auto& k : schema()) (k.key.find('.') == std::string::npos ? top : nested).push_back(&k);
  for (const auto* k : top) os << k->key << " = " << toml_value(k->get(c)) << "\n";
  os << "\n[model]\nkind = \"crawling_cell\"    # a model file: `cellpotts run` this file\n";
  for (const auto* k : nested) {
    const auto dot = k->key.find('.');
    const std::string t = k->key.substr(0, dot);
    if (t != table) {
      os << "\n[" << t << "]\n";
      table = t;
    }
    os << k->key.substr(dot + 1) << " = " << toml_value(k->get(c)) << "\n";
  }
  os << "\n[provenance]\nversion = \"" << version_string << "\"\nvariant = \"" << c.model.variant.name()
     << "\"\npreset = \"" << c.preset << "\"\n";
  return os.str();
}

std::string describe_keys() {
  std::ostringstream os;
  const run_config d = default_config();
  for (const auto& k : schema())
    os << k.key << " = " << toml_value(k.get(d)) << "    # " << k.help << "; " << allowed(k) << "\n";
  os << "variant.all = \"cc3d\"    # sets all seven variant switches at once; one of \"cc3d\" \"paper\"\n";
  os << "model.kind = \"crawling_cell\"    # the model-file header (examples/models/crawling_cell.toml); only \"crawling_cell\"\n";
  return os.str();
}

}  // namespace cellpotts::model
