// The paper's crawling cell in the Python module: cellpotts.Simulation (as `cellpotts run`,
// stepped from Python, with numpy views of its lattice and F-actin field), presets() and
// read_runs() (run folders as the analysis's tracks). Registered into `cellpotts._core`
// (lib/python/bindings.hpp); compiled into the module, not the library.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "cellpotts/analysis/tracks.hpp"
#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/model/crawling_cell/config.hpp"
#include "cellpotts/model/crawling_cell/output.hpp"
#include "cellpotts/model/crawling_cell/simulation.hpp"
#include "cellpotts/model/crawling_cell/tracks.hpp"

namespace cellpotts::python {

namespace {

namespace a = cellpotts::analysis;
using namespace py::literals;

struct py_simulation {
  cellpotts::model::run_config config;
  std::unique_ptr<cellpotts::model::simulation> sim;

  py_simulation(const py::object& preset, const py::object& config_file, const std::vector<std::string>& overrides,
                std::int64_t seed)
      : config(cellpotts::model::default_config()) {
    // As `cellpotts run`: the file, then the preset's three keys over it, then the overrides.
    if (!config_file.is_none()) cellpotts::model::apply_file(config, text_arg("Simulation", "config", config_file, true));
    if (!preset.is_none()) cellpotts::model::apply_preset(config, text_arg("Simulation", "preset", preset, false));
    for (const auto& s : overrides) cellpotts::model::apply_override(config, s);
    cellpotts::model::set_count(config, "seed", count_arg("Simulation", "seed", seed), "Simulation(seed=...)");
    cellpotts::model::validate(config);
    sim = std::make_unique<cellpotts::model::simulation>(config.model, config.seed);
  }

  // A numpy view of `data` laid out like the lattice's padded storage, shaped (z, y, x).
  template <class T>
  py::array view(const T* data, const py::object& owner) const {
    return storage_view(sim->lattice().geo(), data, owner);
  }
};

py::dict compartment_dict(const cellpotts::model::compartment_record& c) {
  return py::dict("volume"_a = c.volume, "centre"_a = py::make_tuple(c.com[0], c.com[1], c.com[2]));
}

void bind_crawling_cell(py::module_& m) {
  m.def(
      "read_runs",
      [](const std::vector<std::string>& dirs, double warmup, const std::string& scale, const std::string& position) {
        if (scale.empty()) throw io::config_error("read_runs: scale: '' is not allowed: 'auto' or a number > 0");
        const double length = cellpotts::model::length_scale_named(scale, "read_runs: scale");  // 0: "auto"
        if (position.empty()) throw io::config_error("read_runs: position: '' is not allowed: cell or body");
        const auto point = cellpotts::model::followed_point_named(position, "read_runs: position");
        if (!(warmup >= 0)) throw py::value_error("warmup: a number >= 0");
        const std::vector<std::filesystem::path> paths(dirs.begin(), dirs.end());
        auto r = cellpotts::model::load_runs(paths, warmup, length, point);
        std::map<std::string, a::track_set> pol(std::make_move_iterator(r.polarized.begin()), std::make_move_iterator(r.polarized.end()));
        return py::make_tuple(std::move(r.tracks), pol);
      },
      "dirs"_a, "warmup"_a = 1000.0, "scale"_a = "auto", "position"_a = "cell",
      "Run folders of `cellpotts run` (one parameter set) as (tracks, {polarization kind: tracks}): "
      "cellpotts.analyze(*cellpotts.read_runs(dirs)) is `cellpotts analyze DIRS --scale auto`.");

  // The crawling cell.
  py::class_<py_simulation>(m, "Simulation", "The paper's crawling cell (as `cellpotts run`), stepped from Python.")
      .def(py::init<const py::object&, const py::object&, const std::vector<std::string>&, std::int64_t>(),
           "preset"_a = py::none(), "config"_a = py::none(), "set"_a = std::vector<std::string>{}, "seed"_a = 1,
           "The built-in default (R = 15, phi = 0.10, lambda_F = 200) or a preset (see presets()), an optional TOML file, KEY=VALUE overrides as `--set`, a seed.")
      .def(
          "step",
          [](py_simulation& s, std::int64_t count) { step_released(count, [&] { s.sim->step(); }); },
          "mcs"_a = 1, "Advance by `mcs` Monte Carlo steps (sweep, F-actin PDE, lamellipodium creation, detachment check).")
      .def_property_readonly("mcs", [](const py_simulation& s) { return s.sim->mcs(); })
      .def_property_readonly("detached", [](const py_simulation& s) { return s.sim->detached_now(); })
      .def_property_readonly("first_detachment", [](const py_simulation& s) { return s.sim->first_detachment(); })
      .def_property_readonly("seed", [](const py_simulation& s) { return s.config.seed; })
      .def_property_readonly("config_toml", [](const py_simulation& s) { return cellpotts::model::to_toml(s.config); })
      .def("record",
           [](const py_simulation& s) {
             const auto r = s.sim->record();
             return py::dict("mcs"_a = r.mcs, "nucleus"_a = compartment_dict(r.nucleus), "cytoplasm"_a = compartment_dict(r.cytoplasm),
                             "lamellipodium"_a = compartment_dict(r.lamellipodium), "body"_a = compartment_dict(r.body),
                             "cell"_a = compartment_dict(r.cell));
           },
           "Volumes and unwrapped centres of mass of the compartments (a trajectory row).")
      .def_property_readonly("labels",
                             [](py::object self) {
                               const auto& s = self.cast<const py_simulation&>();
                               return s.view(s.sim->lattice().data(), self);
                             },
                             "Read-only numpy view (z, y, x) of the lattice labels, no copy; valid while the simulation lives.")
      .def_property_readonly("factin",
                             [](py::object self) {
                               const auto& s = self.cast<const py_simulation&>();
                               return s.view(s.sim->factin().storage().data(), self);
                             },
                             "Read-only numpy view (z, y, x) of the F-actin field, no copy.")
      .def_property_readonly("compartment_labels",
                             [](const py_simulation& s) {
                               const auto& l = s.sim->cell().labels;
                               return py::dict("substrate"_a = l.substrate, "lid"_a = l.lid, "cytoplasm"_a = l.cytoplasm,
                                               "lamellipodium"_a = l.lamellipodium, "nucleus"_a = l.nucleus);
                             })
      .def("save",
           [](const py_simulation& s, const std::string& path) {
             cellpotts::model::write_run_checkpoint(path, *s.sim, {0, io::content_hash_basis, 0.0, cellpotts::model::to_toml(s.config)});
           },
           "path"_a, "Write a checkpoint (the format of `cellpotts run`), atomically.")
      .def_static(
          "load",
          [](const std::string& path) {
            const auto c = cellpotts::model::read_run_checkpoint(path);
            auto s = std::make_unique<py_simulation>(py::none(), py::none(), std::vector<std::string>{}, 1);
            cellpotts::model::apply_toml(s->config, c.position.config_toml, path);
            cellpotts::model::validate(s->config);
            s->sim = std::make_unique<cellpotts::model::simulation>(s->config.model, s->config.seed);
            s->sim->restore(c.state);
            return s;
          },
          "path"_a, "A simulation restored from a checkpoint: it continues exactly as the saved one would have.");
  m.def("presets", &cellpotts::model::preset_names, "The paper's 36 parameter sets, by name.");
}

const bool registered = register_bindings(bind_crawling_cell);

}  // namespace

}  // namespace cellpotts::python
