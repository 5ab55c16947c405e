#include "model_kinds.hpp"

#include <stdexcept>

#include "cellpotts/io/files.hpp"
#include "cellpotts/model/model_file.hpp"

namespace cellpotts::cli {

namespace {
std::vector<model_kind>& registry() {
  static std::vector<model_kind> kinds;  // filled at static initialisation, read-only after
  return kinds;
}
}  // namespace

bool register_model_kind(model_kind k) {
  for (const auto& other : registry()) {
    if (other.name == k.name) throw std::logic_error("model kind '" + k.name + "' registered twice");
    if (other.runs_without_a_model_file && k.runs_without_a_model_file)
      throw std::logic_error("model kinds '" + other.name + "' and '" + k.name + "' both claim `cellpotts run` without a file");
  }
  if (k.name.empty() || k.name == "tissue" || !k.run) throw std::logic_error("a model kind needs a name other than 'tissue' and a run");
  registry().push_back(std::move(k));
  return true;
}

const std::vector<model_kind>& model_kinds() { return registry(); }

std::string kind_of_model_file(const std::filesystem::path& path) {
  std::vector<std::string> known;
  for (const auto& k : registry()) known.push_back(k.name);
  return model::kind_of_model_file(path, known);
}

const model_kind& model_kind_named(const std::string& name, const std::string& where) {
  for (const auto& k : registry())
    if (k.name == name) return k;
  std::string allowed = "\"tissue\"";
  for (const auto& k : registry()) allowed += ", \"" + k.name + "\"";
  throw io::config_error(where + ": [model] kind = \"" + name + "\": not a kind of model this program runs (allowed: " + allowed + ")");
}

const model_kind& default_model_kind() {
  for (const auto& k : registry())
    if (k.runs_without_a_model_file) return k;
  throw io::config_error("cellpotts run needs a model file (MODEL.toml or MODEL.xml)");
}

std::string kind_of_run_folder(const std::filesystem::path& dir) {
  if (std::filesystem::exists(dir / "model.toml")) return "tissue";  // model_command.cpp's folders
  const auto config = dir / "config.toml";
  // Folders written before configurations carried their kind are the default kind's.
  if (!std::filesystem::exists(config) || !model::is_model_file(config)) return "";
  return kind_of_model_file(config);
}

}  // namespace cellpotts::cli
