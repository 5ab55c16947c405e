// The Python module `cellpotts` (its compiled part, `cellpotts._core`): the analysis on tracks
// from numpy arrays or files, and tissue models from model files with numpy views of their
// lattices and fields; kinds of model with bindings of their own add them (bindings.hpp).
// Thin: every computation is the C++ library's; this file only converts.
// Errors keep the library's messages: analysis_error → cellpotts.AnalysisError (a ValueError),
// config_error → cellpotts.ConfigError (a ValueError), io_error → cellpotts.IOError (an OSError).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <variant>
#include <vector>

#include "cellpotts/analysis/furth.hpp"
#include "cellpotts/analysis/msd.hpp"
#include "cellpotts/analysis/pipeline.hpp"
#include "cellpotts/analysis/polarization.hpp"
#include "cellpotts/analysis/population.hpp"
#include "cellpotts/analysis/statistics.hpp"
#include "cellpotts/analysis/synthetic.hpp"
#include "cellpotts/analysis/theory.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/tracks_csv.hpp"
#include "cellpotts/io/tracks_trackmate.hpp"
#include "cellpotts/model/model_file.hpp"
#include "cellpotts/model/tissue.hpp"
#include "cellpotts/lattice/contacts.hpp"
#include "cellpotts/io/lattice_image.hpp"
#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/version.hpp"
#include "bindings.hpp"

namespace py = pybind11;
namespace a = cellpotts::analysis;
namespace io = cellpotts::io;
using namespace py::literals;

namespace {

using namespace cellpotts::python;
using f64 = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <class T>
py::array_t<T> to_numpy(const std::vector<T>& v) {
  py::array_t<T> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

// ----- tracks -------------------------------------------------------------------------------

// Rows (id, t, position[, polarization]) into tracks: grouped by id in order of first
// appearance, each track sorted by time when `sort` (else the times must increase, as in a
// CSV file); a repeated time is an error naming the track; one-point tracks are dropped.
a::track_set tracks_from_arrays(const py::sequence& ids, const f64& t, const f64& positions, const py::object& polarization,
                                bool sort, int dims, double dt) {
  const auto n = static_cast<std::size_t>(t.size());
  if (t.ndim() != 1) throw a::analysis_error("t must be one-dimensional");
  if (static_cast<std::size_t>(py::len(ids)) != n) throw a::analysis_error("ids and t differ in length");
  if (positions.ndim() != 2 || static_cast<std::size_t>(positions.shape(0)) != n || positions.shape(1) < 1 ||
      positions.shape(1) > 3)
    throw a::analysis_error("positions must have shape (len(t), 1..3)");
  const auto d = static_cast<std::size_t>(positions.shape(1));
  std::optional<f64> pol;
  if (!polarization.is_none()) {
    pol = polarization.cast<f64>();
    if (pol->ndim() != 2 || static_cast<std::size_t>(pol->shape(0)) != n || pol->shape(1) < 1 || pol->shape(1) > 3)
      throw a::analysis_error("polarization must have shape (len(t), 1..3)");
  }
  a::track_set s;
  s.dims = dims > 0 ? dims : static_cast<int>(std::min<std::size_t>(d, 3) >= 3 ? 3 : 2);
  s.dt = dt;
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<std::size_t>> rows;
  const auto tv = t.unchecked<1>();
  const auto pv = positions.unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string id = py::str(ids[i]);
    if (!std::isfinite(tv(static_cast<py::ssize_t>(i)))) throw a::analysis_error("row " + std::to_string(i) + ": time is not finite");
    auto [it, fresh] = index.emplace(id, rows.size());
    if (fresh) rows.emplace_back(), s.tracks.push_back({id, {}, {}, {}});
    rows[it->second].push_back(i);
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    auto& r = rows[k];
    if (sort) std::stable_sort(r.begin(), r.end(), [&](std::size_t x, std::size_t y) { return tv(x) < tv(y); });
    auto& tr = s.tracks[k];
    for (std::size_t i : r) {
      const double ti = tv(static_cast<py::ssize_t>(i));
      if (!tr.t.empty() && ti <= tr.t.back())
        throw a::analysis_error("row " + std::to_string(i) + ": track '" + tr.id + "' time " + std::to_string(ti) +
                                (ti == tr.t.back() ? " duplicates an earlier time" : " is before the previous row's"));
      a::point p{}, q{};
      for (std::size_t c = 0; c < d; ++c) {
        p[c] = pv(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(c));
        if (!std::isfinite(p[c])) throw a::analysis_error("row " + std::to_string(i) + ": position is not finite");
      }
      tr.t.push_back(ti);
      tr.r.push_back(p);
      if (pol) {
        const auto qv = pol->unchecked<2>();
        for (py::ssize_t c = 0; c < pol->shape(1); ++c) q[static_cast<std::size_t>(c)] = qv(static_cast<py::ssize_t>(i), c);
        tr.polarization.push_back(q);
      }
    }
  }
  std::erase_if(s.tracks, [](const a::track& tr) { return tr.size() < 2; });
  if (s.tracks.empty()) throw a::analysis_error("no track with two or more points");
  return s;
}

py::dict track_dict(const a::track& tr) {
  py::array_t<double> r({static_cast<py::ssize_t>(tr.size()), py::ssize_t{3}});
  auto rv = r.mutable_unchecked<2>();
  for (std::size_t i = 0; i < tr.size(); ++i)
    for (int c = 0; c < 3; ++c) rv(static_cast<py::ssize_t>(i), c) = tr.r[i][static_cast<std::size_t>(c)];
  py::dict d("id"_a = tr.id, "t"_a = to_numpy(tr.t), "r"_a = r);
  if (!tr.polarization.empty()) {
    py::array_t<double> p({static_cast<py::ssize_t>(tr.size()), py::ssize_t{3}});
    auto pv = p.mutable_unchecked<2>();
    for (std::size_t i = 0; i < tr.size(); ++i)
      for (int c = 0; c < 3; ++c) pv(static_cast<py::ssize_t>(i), c) = tr.polarization[i][static_cast<std::size_t>(c)];
    d["polarization"] = p;
  }
  return d;
}

a::track_set with_interval(a::track_set s) {
  if (!(s.dt > 0)) s.dt = a::infer_interval(s);
  return s;
}

// ----- tables as dicts of numpy arrays ---------------------------------------------------------

py::dict msd_table(const std::vector<a::msd_row>& rows) {
  std::vector<std::int64_t> lag;
  std::vector<double> lag_time, value, effective;
  std::vector<std::uint64_t> windows, tracks;
  for (const auto& r : rows) {
    lag.push_back(r.lag), lag_time.push_back(r.lag_time), value.push_back(r.value), windows.push_back(r.windows);
    tracks.push_back(r.tracks), effective.push_back(r.effective_n);
  }
  return py::dict("lag"_a = to_numpy(lag), "lag_time"_a = to_numpy(lag_time), "msd"_a = to_numpy(value),
                  "windows"_a = to_numpy(windows), "tracks"_a = to_numpy(tracks), "effective_n"_a = to_numpy(effective));
}

py::dict speed_table(const std::vector<a::speed_row>& rows) {
  std::vector<std::int64_t> lag;
  std::vector<double> delta, mean, sd, eps;
  std::vector<std::uint64_t> windows;
  for (const auto& r : rows)
    lag.push_back(r.lag), delta.push_back(r.delta), mean.push_back(r.mean_speed), sd.push_back(r.sd_speed),
        eps.push_back(r.relative_error), windows.push_back(r.windows);
  return py::dict("lag"_a = to_numpy(lag), "delta"_a = to_numpy(delta), "mean_speed"_a = to_numpy(mean),
                  "sd_speed"_a = to_numpy(sd), "relative_error"_a = to_numpy(eps), "windows"_a = to_numpy(windows));
}

py::dict polarization_table(const std::vector<a::polarization_row>& rows) {
  std::map<std::string, std::vector<double>> c;
  std::vector<std::int64_t> lag;
  std::vector<std::uint64_t> windows, excluded, pairs;
  for (const auto& r : rows) {
    lag.push_back(r.lag), windows.push_back(r.windows), excluded.push_back(r.excluded), pairs.push_back(r.pairs);
    c["speed_norm_r"].push_back(r.speed_norm_r);
    c["delta"].push_back(r.delta), c["mean_cos"].push_back(r.mean_cos), c["mean_abs_sin"].push_back(r.mean_abs_sin);
    c["xi"].push_back(r.xi), c["sd_angle"].push_back(r.sd_angle), c["circular_sd"].push_back(r.circular_sd);
    c["mean_parallel_speed"].push_back(r.mean_parallel_speed), c["rms_parallel_speed"].push_back(r.rms_parallel_speed);
    c["mean_norm"].push_back(r.mean_norm);
  }
  py::dict d("lag"_a = to_numpy(lag), "windows"_a = to_numpy(windows), "excluded"_a = to_numpy(excluded),
             "pairs"_a = to_numpy(pairs));
  for (const auto& [k, v] : c) d[py::str(k)] = to_numpy(v);
  return d;
}

a::fit_input fit_input_from(const f64& lag_time, const f64& msd, const py::object& windows, double sampling, int dims,
                            std::pair<double, double> window) {
  if (lag_time.ndim() != 1 || msd.ndim() != 1 || lag_time.size() != msd.size())
    throw a::analysis_error("lag_time and msd must be one-dimensional arrays of one length");
  std::vector<a::msd_row> rows;
  std::optional<f64> w;
  if (!windows.is_none()) {
    w = windows.cast<f64>();
    if (w->size() != lag_time.size()) throw a::analysis_error("windows must have the length of lag_time");
  }
  const double dt = sampling > 0 ? sampling : lag_time.at(0);
  for (py::ssize_t i = 0; i < lag_time.size(); ++i)
    rows.push_back({std::llround(lag_time.at(i) / dt), lag_time.at(i), msd.at(i),
                    w ? static_cast<std::uint64_t>(std::max(0.0, w->at(i))) : 1u, 1, 1});
  return a::fit_points(rows, {window.first, window.second}, dt, dims);
}

py::array_t<double> covariance_array(const std::array<std::array<double, 3>, 3>& c) {
  py::array_t<double> out({py::ssize_t{3}, py::ssize_t{3}});
  auto v = out.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v(i, j) = c[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  return out;
}

a::cell_parameter cell_parameter_from(const std::string& name) {
  for (auto p : a::all_cell_parameters)
    if (name == a::to_string(p)) return p;
  throw a::analysis_error("unknown cell parameter '" + name + "' (allowed: D, P, S, tau_opt, dt_opt)");
}

py::dict summary_dict(const a::distribution_summary& d) {
  return py::dict("n"_a = d.n, "mean"_a = d.mean, "sd"_a = d.sd, "min"_a = d.min, "q05"_a = d.q05, "q25"_a = d.q25,
                  "median"_a = d.median, "q75"_a = d.q75, "q95"_a = d.q95, "max"_a = d.max, "log_mean"_a = d.log_mean,
                  "log_sd"_a = d.log_sd);
}

// ----- the simulation -------------------------------------------------------------------------

/// The field a Python call means: `name` (None: the model's only field), as its number.
template <class Tissue>
std::size_t field_arg(const Tissue& t, const std::string& function, const py::object& name) {
  if (t.field_count() == 0) throw io::config_error(function + ": the model has no field");
  if (name.is_none()) {
    if (t.field_count() > 1) {
      std::string names;
      for (const auto& f : t.spec().fields) names += (names.empty() ? "" : ", ") + f.name;
      throw io::config_error(function + ": the model has several fields (" + names + "): name one (field=...)");
    }
    return 0;
  }
  try {
    return t.field_index(text_arg(function, "field", name, false));
  } catch (const std::invalid_argument& e) {
    throw io::config_error(function + ": " + e.what());
  }
}

// ----- a tissue model (model/tissue.hpp) from a model file, TOML text or a dict ----------------
namespace cm = cellpotts::model;

struct py_model {
  cm::model_file file;
  std::string toml;  ///< the model resolved (what save() stores and load() rebuilds from)
  /// The model, of its dimension and label width (model::with_tissue_type).
  std::variant<std::unique_ptr<cm::tissue<2>>, std::unique_ptr<cm::tissue<3>>, std::unique_ptr<cm::tissue<2, std::uint32_t>>,
               std::unique_ptr<cm::tissue<3, std::uint32_t>>>
      model;

  explicit py_model(cm::model_file f) : file(std::move(f)), toml(cm::to_toml(file)) {
    try {  // what only building the model finds (the initialisers' cells against potts.label_bits, a PIF's content)
      cm::with_tissue_type(file.spec, [&]<class T>(std::type_identity<T>) { model = std::make_unique<T>(file.spec); });
    } catch (const std::invalid_argument& e) {
      throw io::config_error(e.what());
    }
  }
  [[nodiscard]] std::size_t dimension() const { return file.spec.extent.size(); }
  /// Calls f(tissue) with the model.
  template <class F>
  decltype(auto) with(F&& f) {
    return std::visit([&](auto& t) -> decltype(auto) { return f(*t); }, model);
  }
  template <class F>
  decltype(auto) with(F&& f) const {
    return std::visit([&](const auto& t) -> decltype(auto) { return f(std::as_const(*t)); }, model);
  }
  /// A numpy view (z, y, x) or (y, x) of the padded label storage, read-only, owned by `owner`.
  py::array labels(const py::object& owner) const {
    return with([&](const auto& t) { return storage_view(t.lattice().geo(), t.lattice().data(), owner); });
  }
  /// The only field as a read-only view shaped like labels(); None without a field.
  py::object field(const py::object& owner) const {
    return with([&](const auto& t) -> py::object {
      if (t.field_count() == 0) return py::none();
      const auto f = t.field_storage(field_arg(t, "Model.field", py::none()));
      return storage_view(t.lattice().geo(), f.data(), owner);
    });
  }
  /// Every field by name, each a read-only view.
  py::dict fields(const py::object& owner) const {
    return with([&](const auto& t) {
      py::dict out;
      for (std::size_t k = 0; k < t.field_count(); ++k)
        out[py::str(t.spec().fields[k].name)] = storage_view(t.lattice().geo(), t.field_storage(k).data(), owner);
      return out;
    });
  }
  /// One row per living cell: label, cell, type, volume, centre, volume and surface (λ, target).
  py::dict cells() const {
    return with([&](const auto& t) {
      const auto& lat = t.lattice();
      std::vector<std::int64_t> label, cell, volume;
      std::vector<std::string> type;
      std::vector<double> centre, lv, tv, ls, ts, chem;
      std::vector<std::int64_t> surface;
      const auto surfaces = t.surfaces();
      std::vector<std::vector<double>> chem_by_field(t.field_count());
      for (std::size_t l = 2; l < lat.label_count(); ++l) {
        const auto x = static_cast<typename std::decay_t<decltype(lat)>::label_type>(l);
        if (lat.cell_of(x) == cellpotts::environment || lat.volume(x) == 0) continue;
        label.push_back(static_cast<std::int64_t>(l));
        cell.push_back(cellpotts::index_of(lat.cell_of(x)));
        type.push_back(lat.type_name(lat.type_of(x)));
        volume.push_back(lat.volume(x));
        surface.push_back(surfaces[l]);
        for (double c : lat.center_of_mass(x)) centre.push_back(c);
        const auto v = t.cell_volume(x), f = t.cell_surface(x);
        lv.push_back(v.first), tv.push_back(v.second), ls.push_back(f.first), ts.push_back(f.second);
        chem.push_back(t.field_count() ? t.cell_chemotaxis(x, 0) : NAN);
        for (std::size_t k = 1; k < t.field_count(); ++k) chem_by_field[k].push_back(t.cell_chemotaxis(x, k));
      }
      py::array_t<double> c({static_cast<py::ssize_t>(label.size()), static_cast<py::ssize_t>(dimension())});
      std::copy(centre.begin(), centre.end(), c.mutable_data());
      py::dict out("label"_a = to_numpy(label), "cell"_a = to_numpy(cell), "type"_a = type, "volume"_a = to_numpy(volume),
                      "surface"_a = to_numpy(surface),
                      "centre"_a = c, "lambda_volume"_a = to_numpy(lv), "target_volume"_a = to_numpy(tv),
                      "lambda_surface"_a = to_numpy(ls), "target_surface"_a = to_numpy(ts),
                      "chemotaxis_lambda"_a = to_numpy(chem));
      // With several fields: chemotaxis_lambda is the first field's, each other's is keyed by its name.
      for (std::size_t k = 1; k < t.field_count(); ++k) out[py::str("chemotaxis_lambda." + t.spec().fields[k].name)] = to_numpy(chem_by_field[k]);
      return out;
    });
  }
};

/// A label given from Python: an int that names a living cell's label.
template <class Tissue>
typename Tissue::label_type cell_label(const Tissue& t, std::int64_t l) {
  const auto& lat = t.lattice();
  if (l < 2 || static_cast<std::size_t>(l) >= lat.label_count() ||
      lat.cell_of(static_cast<typename Tissue::label_type>(l)) == cellpotts::environment)
    throw io::config_error("label " + std::to_string(l) + " is no cell's (labels of cells: Model.cells()['label'])");
  return static_cast<typename Tissue::label_type>(l);
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "cellpotts: cellular Potts simulations of migrating cells and the analysis of cell trajectories";
  m.attr("__version__") = cellpotts::version_string;
  static py::exception<a::analysis_error> analysis_exc(m, "AnalysisError", PyExc_ValueError);
  static py::exception<io::config_error> config_exc(m, "ConfigError", PyExc_ValueError);
  static py::exception<io::io_error> io_exc(m, "IOError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const a::analysis_error& e) {
      analysis_exc(e.what());
    } catch (const io::config_error& e) {
      config_exc(e.what());
    } catch (const io::io_error& e) {
      io_exc(e.what());
    }
  });

  // Tracks.
  py::class_<a::track_set>(m, "TrackSet", "Cell tracks: positions over time, one track per cell.")
      .def(py::init(&tracks_from_arrays), "ids"_a, "t"_a, "positions"_a, "polarization"_a = py::none(), "sort"_a = true,
           "dims"_a = 0, "dt"_a = 0.0,
           "Rows (id, t, position) grouped by id; `positions` has shape (n, 1..3); dims 0: 3 for 3 columns, else 2; "
           "dt 0: inferred when needed.")
      .def_readwrite("dims", &a::track_set::dims)
      .def_readwrite("dt", &a::track_set::dt)
      .def("__len__", [](const a::track_set& s) { return s.tracks.size(); })
      .def("__getitem__",
           [](const a::track_set& s, std::size_t i) {
             if (i >= s.tracks.size()) throw py::index_error("track index out of range");
             return track_dict(s.tracks[i]);
           })
      .def_property_readonly("ids",
                             [](const a::track_set& s) {
                               std::vector<std::string> v;
                               for (const auto& t : s.tracks) v.push_back(t.id);
                               return v;
                             })
      .def("infer_interval", [](const a::track_set& s) { return a::infer_interval(s); })
      .def("__repr__", [](const a::track_set& s) {
        return "<cellpotts.TrackSet: " + std::to_string(s.tracks.size()) + " tracks, " + std::to_string(s.dims) + "D, dt " +
               std::to_string(s.dt) + ">";
      });

  m.def(
      "read_tracks_csv",
      [](const std::string& path, const std::string& id, const std::string& time, const std::vector<std::string>& pos,
         const std::vector<std::string>& polarization, double time_scale) {
        io::csv_track_columns c;
        c.id = id, c.time = time, c.time_scale = time_scale;
        if (!pos.empty()) c.position = pos;
        c.polarization = polarization;
        return io::read_tracks_csv(path, c);
      },
      "path"_a, "id"_a = io::csv_track_columns{}.id, "time"_a = io::csv_track_columns{}.time,
      "pos"_a = std::vector<std::string>{}, "polarization"_a = std::vector<std::string>{}, "time_scale"_a = 1.0,
      "A CSV of tracks (or a TrackMate spots export), as `cellpotts analyze --tracks`.");
  m.def(
      "read_trackmate_xml",
      [](const std::string& path) {
        io::trackmate_report r;
        auto s = io::read_trackmate_xml(path, &r);
        if (r.frame_interval > 0 && !(s.dt > 0)) s.dt = r.frame_interval;
        py::dict report("spots"_a = r.spots, "tracks"_a = r.tracks, "segments"_a = r.segments, "splits"_a = r.splits,
                        "merges"_a = r.merges, "spatial_units"_a = r.spatial_units, "time_units"_a = r.time_units,
                        "frame_interval"_a = r.frame_interval);
        return py::make_tuple(s, report);
      },
      "path"_a, "A TrackMate XML model file: (TrackSet, report); tracks are cut at splits and merges.");

  // MSD and fits.
  m.def(
      "msd",
      [](const a::track_set& s, const std::string& convention, std::int64_t max_lag, const std::string& method, double tolerance) {
        a::msd_options o;
        o.convention = a::msd_convention_from(convention);
        o.max_lag = static_cast<std::int64_t>(count_arg("msd", "max_lag", max_lag, "0: every lag"));
        o.tolerance = tolerance;
        if (method == "auto") o.method = a::msd_method::automatic;
        else if (method == "direct") o.method = a::msd_method::direct;
        else if (method == "fft") o.method = a::msd_method::fft;
        else throw a::analysis_error("unknown MSD method '" + method + "' (allowed: auto, direct, fft)");
        return msd_table(a::msd(with_interval(s), o));
      },
      "tracks"_a, "convention"_a = "pooled", "max_lag"_a = 0, "method"_a = "auto", "tolerance"_a = 1e-3,
      "MSD at every lag: dict of arrays lag, lag_time, msd, windows, tracks, effective_n.");

  py::class_<a::classic_fit>(m, "ClassicFit")
      .def_readonly("D", &a::classic_fit::D)
      .def_readonly("P", &a::classic_fit::P)
      .def_readonly("se_D", &a::classic_fit::se_D)
      .def_readonly("se_P", &a::classic_fit::se_P)
      .def_readonly("rss", &a::classic_fit::rss)
      .def_readonly("points", &a::classic_fit::points)
      .def_readonly("converged", &a::classic_fit::converged)
      .def("__repr__", [](const a::classic_fit& f) {
        return "<ClassicFit D=" + std::to_string(f.D) + " P=" + std::to_string(f.P) + ">";
      });
  py::class_<a::modified_fit>(m, "ModifiedFit")
      .def_readonly("D", &a::modified_fit::D)
      .def_readonly("P", &a::modified_fit::P)
      .def_readonly("S", &a::modified_fit::S)
      .def_readonly("se_D", &a::modified_fit::se_D)
      .def_readonly("se_P", &a::modified_fit::se_P)
      .def_readonly("se_S", &a::modified_fit::se_S)
      .def_property_readonly("covariance", [](const a::modified_fit& f) { return covariance_array(f.covariance); })
      .def_readonly("rss", &a::modified_fit::rss)
      .def_readonly("points", &a::modified_fit::points)
      .def_readonly("converged", &a::modified_fit::converged)
      .def_readonly("flags", &a::modified_fit::flags)
      .def_property_readonly("diffusion_2d", &a::modified_fit::diffusion_2d)
      .def("__repr__", [](const a::modified_fit& f) {
        return "<ModifiedFit D=" + std::to_string(f.D) + " P=" + std::to_string(f.P) + " S=" + std::to_string(f.S) + ">";
      });
  m.def(
      "fit_classic",
      [](const f64& lag_time, const f64& msd, const py::object& windows, double sampling, int dims,
         std::pair<double, double> window, const std::string& weighting) {
        return a::fit_classic(fit_input_from(lag_time, msd, windows, sampling, dims, window), a::fit_weighting_from(weighting));
      },
      "lag_time"_a, "msd"_a, "windows"_a = py::none(), "sampling"_a = 0.0, "dims"_a = 2,
      "window"_a = std::pair<double, double>{0.0, INFINITY}, "weighting"_a = "none", "Eq. 1 fitted to an MSD curve.");
  m.def(
      "fit_modified",
      [](const f64& lag_time, const f64& msd, const py::object& windows, double sampling, int dims,
         std::pair<double, double> window, const std::string& weighting) {
        return a::fit_modified(fit_input_from(lag_time, msd, windows, sampling, dims, window), a::fit_weighting_from(weighting));
      },
      "lag_time"_a, "msd"_a, "windows"_a = py::none(), "sampling"_a = 0.0, "dims"_a = 2,
      "window"_a = std::pair<double, double>{0.0, INFINITY}, "weighting"_a = "none",
      "Eq. 3 (modified Fürth) fitted to an MSD curve; sampling 0: the first lag.");

  // The whole pipeline.
  m.def(
      "analyze",
      [](const a::track_set& s, const std::string& convention, const std::string& gap_policy, double fit_max_lag,
         const std::string& weighting, std::int64_t bootstrap_count, std::int64_t seed_value, double confidence, double threshold,
         std::int64_t max_lag, const std::map<std::string, a::track_set>& polarized_sets) {
        const auto bootstrap = count_arg<std::size_t>("analyze", "bootstrap", bootstrap_count);
        const auto seed = count_arg("analyze", "seed", seed_value);
        a::pipeline_options o;
        o.msd.convention = a::msd_convention_from(convention);
        o.msd.max_lag = static_cast<std::int64_t>(count_arg("analyze", "max_lag", max_lag, "0: every lag"));
        o.gaps = a::gap_policy_from(gap_policy);
        o.fit_max_lag = fit_max_lag;
        o.weighting = a::fit_weighting_from(weighting);
        o.bootstrap = bootstrap;
        o.seed = seed;
        o.confidence = confidence;
        o.polarization_threshold = threshold;
        std::vector<std::pair<std::string, a::track_set>> polarized;
        const auto data = with_interval(s);
        if (!data.tracks.empty() && !data.tracks.front().polarization.empty()) polarized.emplace_back("given", data);
        for (const auto& [name, set] : polarized_sets) {
          auto p = set;
          p.dt = data.dt;
          polarized.emplace_back(name, std::move(p));
        }
        a::pipeline_result r;
        {
          py::gil_scoped_release release;
          r = a::run_pipeline(data, polarized, o);
        }
        py::dict d("msd"_a = msd_table(r.msd), "classic"_a = r.classic, "modified"_a = r.modified, "tau_opt"_a = r.tau_opt,
                   "alpha_opt"_a = r.alpha_opt, "dt_opt"_a = r.dt_opt, "lag_opt"_a = r.lag_opt,
                   "fit_window"_a = py::make_tuple(r.window.min_lag, r.window.max_lag), "speed"_a = speed_table(r.speed),
                   "epsilon_opt"_a = r.epsilon_opt, "notes"_a = r.notes, "sampling_interval"_a = r.data.dt);
        if (r.ci) {
          auto iv = [](const a::interval& i) { return py::make_tuple(i.low, i.high); };
          d["ci"] = py::dict("D"_a = iv(r.ci->D), "P"_a = iv(r.ci->P), "S"_a = iv(r.ci->S),
                             "diffusion_2d"_a = iv(r.ci->diffusion_2d), "resamples"_a = r.ci->resamples,
                             "failed"_a = r.ci->failed, "confidence"_a = r.ci->confidence);
        } else {
          d["ci"] = py::none();
        }
        py::dict pol;
        for (const auto& [kind, rows] : r.polarization) pol[py::str(kind)] = polarization_table(rows);
        d["polarization"] = pol;
        return d;
      },
      "tracks"_a, "convention"_a = "pooled", "gap_policy"_a = "time-lags", "fit_max_lag"_a = 0.0,
      "weighting"_a = "relative", "bootstrap"_a = 1000, "seed"_a = 1, "confidence"_a = 0.95, "threshold"_a = 1e-9,
      "max_lag"_a = 0, "polarized"_a = std::map<std::string, a::track_set>{},
      "The paper's protocol (as `cellpotts analyze`): MSD, classic and modified Fürth fits with a bootstrap over "
      "tracks, dtau_opt, speeds, and polarization statistics when the tracks carry polarization vectors (and for "
      "each named set of `polarized`, as read_runs gives them).");

  m.def(
      "mean_speed",
      [](const a::track_set& s, const std::vector<std::int64_t>& lags) { return speed_table(a::mean_speed(with_interval(s), lags)); },
      "tracks"_a, "lags"_a, "<|u|>_delta at lags (in frames).");
  m.def(
      "polarization_statistics",
      [](const a::track_set& s, const std::vector<std::int64_t>& lags, double threshold) {
        return polarization_table(a::polarization_statistics(with_interval(s), lags, threshold));
      },
      "tracks"_a, "lags"_a, "threshold"_a = 1e-9, "xi, <cos theta>, sigma_theta, u_parallel at lags (in frames).");

  // Per-cell fits and population tests.
  py::class_<a::population_result>(m, "Population", "Per-cell modified Fürth fits and their distribution.")
      .def_readonly("fitted", &a::population_result::fitted)
      .def_readonly("flagged", &a::population_result::flagged)
      .def_readonly("not_converged", &a::population_result::not_converged)
      .def_readonly("too_short", &a::population_result::too_short)
      .def_readonly("reference_persistence", &a::population_result::reference_persistence)
      .def("values", [](const a::population_result& p, const std::string& q) { return to_numpy(p.values(cell_parameter_from(q))); },
           "parameter"_a, "The parameter (D, P, S, tau_opt, dt_opt) over the usable cells.")
      .def("summary", [](const a::population_result& p, const std::string& q) { return summary_dict(p.of(cell_parameter_from(q))); },
           "parameter"_a)
      .def_property_readonly("cells", [](const a::population_result& p) {
        py::list out;
        for (const auto& c : p.cells)
          out.append(py::dict("id"_a = c.id, "points"_a = c.points, "duration"_a = c.duration,
                              "status"_a = a::to_string(c.status), "D"_a = c.fit.D, "P"_a = c.fit.P, "S"_a = c.fit.S,
                              "tau_opt"_a = c.tau_opt, "dt_opt"_a = c.dt_opt, "flags"_a = c.fit.flags));
        return out;
      });
  m.def(
      "per_cell_fits",
      [](const a::track_set& s, std::int64_t min_points, double window_persistences, bool include_flagged,
         const std::string& weighting) {
        a::per_track_options o;
        o.min_points = count_arg<std::size_t>("per_cell_fits", "min_points", min_points);
        o.window_persistences = window_persistences;
        o.include_flagged = include_flagged;
        o.weighting = a::fit_weighting_from(weighting);
        const auto data = with_interval(s);
        py::gil_scoped_release release;
        return a::fit_per_track(data, o);
      },
      "tracks"_a, "min_points"_a = 50, "window_persistences"_a = 4.0, "include_flagged"_a = false, "weighting"_a = "relative",
      "The modified Fürth equation fitted to every track on its own (as `cellpotts analyze`).");
  m.def(
      "permutation_test",
      [](const f64& x, const f64& y, const std::string& statistic, std::int64_t permutations, std::int64_t seed) {
        const auto r = a::permutation_test({x.data(), static_cast<std::size_t>(x.size())}, {y.data(), static_cast<std::size_t>(y.size())},
                                           a::two_sample_statistic_from(statistic),
                                           count_arg<std::size_t>("permutation_test", "permutations", permutations),
                                           count_arg("permutation_test", "seed", seed));
        return py::dict("observed"_a = r.observed, "p_value"_a = r.p_value, "permutations"_a = r.permutations,
                        "exact"_a = r.exact, "n_a"_a = r.n_a, "n_b"_a = r.n_b);
      },
      "a"_a, "b"_a, "statistic"_a = "median-difference", "permutations"_a = 10000, "seed"_a = 1,
      "Two-sided two-sample permutation test (exact when there are fewer splits than permutations).");
  m.def(
      "summarize", [](const f64& x) { return summary_dict(a::summarize({x.data(), static_cast<std::size_t>(x.size())})); },
      "values"_a, "n, mean, sd, quantiles (numpy 'linear'), log mean and sd of the finite values.");

  // Theory.
  m.def("optimal_interval", &a::theory::optimal_interval, "S"_a, "dtau_opt(S) in units of P.");
  m.def("optimal_slope", &a::theory::optimal_slope, "S"_a, "alpha at dtau_opt.");
  m.def("theory_msd", &a::theory::msd, "tau"_a, "S"_a, "The modified Fürth MSD in natural units.");
  m.def("theory_slope", &a::theory::slope, "tau"_a, "S"_a, "Its local log-log slope.");
  m.def("power_law_interval", &a::theory::power_law_interval, "S"_a, "The paper's fit 1.932 S^0.455.");

  m.def(
      "generate_aou",
      [](double D, double P, double S, double dt, std::size_t points, std::size_t tracks, std::uint64_t seed,
         double rotational_share) {
        a::aou_parameters p;
        p.D = D, p.P = P, p.S = S, p.dt = dt, p.points = points, p.rotational_share = rotational_share;
        return a::generate_aou(p, tracks, seed);
      },
      "D"_a, "P"_a, "S"_a, "dt"_a = 0.1, "points"_a = 1000, "tracks"_a = 10, "seed"_a = 1, "rotational_share"_a = 0.5,
      "Synthetic tracks whose MSD is exactly the modified Fürth equation (anisotropic OU).");


  // Any tissue model (docs/models.md), stepped from Python; steppables are Python code between steps.
  py::class_<py_model>(m, "Model", "A tissue model from a model file (TOML or CompuCell3D XML) or TOML text, stepped from Python.")
      .def(py::init([](const py::object& path, const py::object& toml, const std::vector<std::string>& set) {
             if (path.is_none() == toml.is_none()) throw io::config_error("Model: give exactly one of path= and toml=");
             if (!path.is_none()) return std::make_unique<py_model>(cm::read_model_file(text_arg("Model", "path", path, true), set));
             return std::make_unique<py_model>(cm::parse_model_toml(text_arg("Model", "toml", toml, false), "Model(toml=...)", ".", set));
           }),
           "path"_a = py::none(), "toml"_a = py::none(), "set"_a = std::vector<std::string>{},
           "From a model file (path=, TOML or CompuCell3D XML) or TOML text (toml=; Model.from_dict builds it from a dict), with KEY=VALUE overrides as `cellpotts run --set`.")
      .def(
          "step",
          [](py_model& s, std::int64_t count) { s.with([&](auto& t) { step_released(count, [&] { t.step(); }); }); },
          "mcs"_a = 1, "Advance by `mcs` Monte Carlo steps (the last `anneal` of the model's steps at T = 0).")
      .def_property_readonly("mcs", [](const py_model& s) { return s.with([](const auto& t) { return t.mcs(); }); })
      .def_property(
          "threads", [](const py_model& s) { return s.with([](const auto& t) { return t.spec().threads; }); },
          [](py_model& s, std::int64_t n) {
            if (n < 1 || n > 1024) throw io::config_error("Model.threads = " + std::to_string(n) + " is not allowed: an integer in 1..1024");
            s.with([&](auto& t) { t.set_threads(static_cast<int>(n)); });
          },
          "Threads of the parallel sweep (as potts.threads / cellpotts run --threads): settable between steps; the output "
          "depends on potts.subdomains only, never on the threads.")
      .def_property_readonly("sweep_layout", [](const py_model& s) { return s.with([](const auto& t) { return t.sweep_layout(); }); },
                             "The parallel sweep's decomposition ('1 x 2 subdomains, 2 colours'), '' for the serial sweep.")
      .def_property_readonly("dimension", &py_model::dimension)
      .def_property_readonly("toml", [](const py_model& s) { return s.toml; }, "The model resolved, as a TOML model file.")
      .def_property_readonly("cell_count", [](const py_model& s) { return s.with([](const auto& t) { return t.cell_count(); }); })
      .def_property_readonly("types", [](const py_model& s) {
        std::vector<std::string> out{"Medium"};
        for (const auto& t : s.file.spec.types) out.push_back(t.name);
        return out;
      }, "The type names, Medium first (types[i] is type i of the lattice but for the reserved 'outside').")
      .def_property_readonly("labels", [](py::object self) { return self.cast<const py_model&>().labels(self); },
                             "Read-only numpy view of the labels ((y, x) or (z, y, x)), no copy; valid while the model lives.")
      .def_property_readonly("field", [](py::object self) { return self.cast<const py_model&>().field(self); },
                             "Read-only numpy view of the model's only field (shaped as labels), no copy; None without a field; "
                             "with several, Model.fields.")
      .def_property_readonly("fields", [](py::object self) { return self.cast<const py_model&>().fields(self); },
                             "Every field by name: read-only numpy views shaped as labels, no copy.")
      .def(
          "set_field",
          [](py_model& s, const py::array& values, const py::object& name) {
            s.with([&](auto& t) {
              const std::size_t field = field_arg(t, "set_field", name);
              const auto shape = numpy_shape(t.lattice().geo());
              if (values.ndim() != static_cast<py::ssize_t>(shape.size()) ||
                  !std::equal(shape.begin(), shape.end(), values.shape()))
                throw io::config_error("set_field: an array of the field's shape (that of Model.field) is needed");
              const auto c = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
              if (!c) throw io::config_error("set_field: the values must be numbers");
              t.set_field({c.data(), static_cast<std::size_t>(c.size())}, field);
            });
          },
          "values"_a, "field"_a = py::none(),
          "Replace the field (CompuCell3D: editing a field in a steppable): an array shaped as Model.field, every value finite "
          "and >= 0, checked before anything is written. Edit a copy: f = m.field.copy(); f[...] = ...; m.set_field(f).")
      .def(
          "new_cell",
          [](py_model& s, const std::string& type) {
            try {
              return s.with([&](auto& t) { return static_cast<std::int64_t>(t.new_cell(type)); });
            } catch (const std::invalid_argument& e) {
              throw io::config_error(e.what());
            } catch (const std::length_error& e) {  // every label in use: the message names potts.label_bits
              throw io::config_error(e.what());
            }
          },
          "type"_a,
          "A new cell of `type` with its type's defaults and no sites yet (CompuCell3D's self.new_cell): paint it with set_labels. "
          "Returns its label.")
      .def(
          "set_labels",
          [](py_model& s, const py::array& values) {
            s.with([&](auto& t) {
              const auto shape = numpy_shape(t.lattice().geo());
              if (values.ndim() != static_cast<py::ssize_t>(shape.size()) || !std::equal(shape.begin(), shape.end(), values.shape()))
                throw io::config_error("set_labels: an array of the lattice's shape (that of Model.labels) is needed");
              const char kind = values.dtype().kind();
              if (kind != 'i' && kind != 'u') throw io::config_error("set_labels: the labels must be integers (an integer numpy array)");
              const auto c = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(values);
              try {
                t.set_labels({c.data(), static_cast<std::size_t>(c.size())});
              } catch (const std::invalid_argument& e) {
                throw io::config_error(e.what());
              }
            });
          },
          "labels"_a,
          "Replace the labels (CompuCell3D: cell_field[x, y, z] = cell): an integer array shaped as Model.labels, every value a "
          "label of the lattice (0 the medium, a cell's from cells() or new_cell), checked before any site changes; the terms "
          "follow every change. Edit a copy: lab = m.labels.copy(); lab[5:10, 5:10] = m.new_cell('A'); m.set_labels(lab).")
      .def(
          "render",
          [](const py_model& s, const std::string& view, int level, const std::string& colours, int scale, bool borders, bool legend) {
            cellpotts::io::view_options o;
            o.kind = view == "frame" ? cellpotts::io::view_kind::frame
                     : view == "section" ? cellpotts::io::view_kind::section
                     : view == "top" ? cellpotts::io::view_kind::top
                     : view == "vertical_section" ? cellpotts::io::view_kind::vertical_section
                                                  : throw io::config_error("render: view = \"" + view + "\" is not allowed: frame, section, top or vertical_section");
            o.level = level;
            o.colours = colours == "type" ? cellpotts::io::colour_mode::type
                        : colours == "cell" ? cellpotts::io::colour_mode::cell
                                            : throw io::config_error("render: colours = \"" + colours + "\" is not allowed: type or cell");
            o.scale = scale, o.borders = borders, o.legend = legend;
            const auto img = s.with([&](const auto& t) { return cellpotts::io::render(t.lattice(), o); });
            py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(img.height), static_cast<py::ssize_t>(img.width), py::ssize_t{3}});
            std::copy(img.pixels.begin(), img.pixels.end(), out.mutable_data());
            return out;
          },
          "view"_a = "frame", "level"_a = -1, "colours"_a = "type", "scale"_a = 4, "borders"_a = true, "legend"_a = true,
          "The lattice as an RGB image, a numpy array (height, width, 3) of uint8 — the PNG frames' picture (io::render); "
          "show it with matplotlib's imshow.")
      .def("cells", &py_model::cells, "Every living cell: dict of arrays label, cell, type, volume, surface (CompuCell3D's SurfaceTracker count), centre (unwrapped), lambda_volume, target_volume, lambda_surface, target_surface, chemotaxis_lambda (nan: its type's).")
      .def("total_energy", [](const py_model& s) { return s.with([](const auto& t) { return t.total_energy(); }); },
           "Σ of the conservative terms' totals, counted from the lattice.")
      .def("set_volume",
           [](py_model& s, std::int64_t l, double lambda, double target) {
             s.with([&](auto& t) { t.set_cell_volume(cell_label(t, l), lambda, target); });
           },
           "label"_a, "lambda_"_a, "target"_a, "A cell's own volume constraint (CompuCell3D: cell.lambdaVolume, cell.targetVolume).")
      .def("set_surface",
           [](py_model& s, std::int64_t l, double lambda, double target) {
             s.with([&](auto& t) { t.set_cell_surface(cell_label(t, l), lambda, target); });
           },
           "label"_a, "lambda_"_a, "target"_a, "A cell's own surface constraint (recounts the surfaces: O(sites)).")
      .def("set_chemotaxis",
           [](py_model& s, std::int64_t l, double lambda, const py::object& field) {
             s.with([&](auto& t) { t.set_cell_chemotaxis(cell_label(t, l), lambda, field_arg(t, "set_chemotaxis", field)); });
           },
           "label"_a, "lambda_"_a, "field"_a = py::none(),
           "A cell's own chemotaxis lambda on the field (CompuCell3D: cd = chemotaxisPlugin.addChemotaxisData(cell, F); "
           "cd.setLambda(x)); formula, saturation and towards stay its type's; nan gives it back its type's. A daughter "
           "inherits it; set_type and remove clear it.")
      .def("divide",
           [](py_model& s, std::int64_t l, const std::string& axis) -> py::object {
             cm::division_axis a{};
             try {
               a = cm::division_axis_named(axis);
             } catch (const std::invalid_argument& e) {
               throw io::config_error(std::string("divide: ") + e.what());
             }
             return s.with([&](auto& t) -> py::object {
               std::optional<typename std::decay_t<decltype(t)>::label_type> d;
               try {
                 d = t.divide(cell_label(t, l), a);
               } catch (const std::length_error& e) {  // every label in use: the message names potts.label_bits
                 throw io::config_error(e.what());
               }
               return d ? py::object(py::int_(static_cast<std::int64_t>(*d))) : py::object(py::none());
             });
           },
           "label"_a, "axis"_a = "random",
           "Divide a cell (CompuCell3D's divideCellRandomOrientation / AlongMajorAxis / AlongMinorAxis); the mother's target volume is halved and copied to the daughter. Returns the daughter's label (None if a side would be empty).")
      .def("remove", [](py_model& s, std::int64_t l) { s.with([&](auto& t) { t.remove(cell_label(t, l)); }); }, "label"_a,
           "Remove a cell (its sites become medium; CompuCell3D's deleteCell).")
      .def("set_type",
           [](py_model& s, std::int64_t l, const std::string& type) { s.with([&](auto& t) { t.set_type(cell_label(t, l), type); }); },
           "label"_a, "type"_a,
           "Change a cell's type (CompuCell3D's cell.type = ...); it takes the new type's defaults, as CompuCell3D's by-type plugins do.")
      .def("neighbours",
           [](const py_model& s) {
             return s.with([&](const auto& t) {
               const auto& lat = t.lattice();
               const auto table = cellpotts::neighbour_table(lat);
               py::dict out;
               for (std::size_t l = 2; l < table.size(); ++l) {
                 const auto x = static_cast<typename std::decay_t<decltype(lat)>::label_type>(l);
                 if (lat.cell_of(x) == cellpotts::environment || lat.volume(x) == 0) continue;
                 py::list row;
                 for (const auto& c : table[l]) row.append(py::make_tuple(c.label, c.area));
                 out[py::int_(l)] = row;
               }
               return out;
             });
           },
           "Every living cell's neighbours and the area shared with each: {label: [(neighbour label, face bonds), ...]}, medium (label 0) included (CompuCell3D's NeighborTracker).")
      .def("save",
           [](const py_model& s, const std::string& path) {
             s.with([&](const auto& t) {
               io::write_checkpoint(path, t.checkpoint_model(), [&](io::checkpoint_archive& a) {
                 a.add("model").put_string(s.toml);
                 t.save(a);
               });
             });
           },
           "path"_a, "Write the whole model (its TOML and its state) to a checkpoint, atomically.")
      .def_static(
          "load",
          [](const std::string& path) {
            const auto a = io::read_checkpoint(path);
            // Model.save's "model" section, or the "run" section of `cellpotts run model.toml`'s
            // checkpoint.bin (the model text first): a CLI run continues in Python.
            if (!a.has("model") && !a.has("run")) throw io::io_error(path + ": a checkpoint without a model (neither Model.save's nor cellpotts run's)");
            auto r = a.read(a.has("model") ? "model" : "run");
            const std::string text = r.get_string();
            if (a.has("model")) r.finish();
            auto s = std::make_unique<py_model>(cm::parse_model_toml(text, path + " (its model)", "."));
            s->with([&](auto& t) {
              if (a.model() != t.checkpoint_model()) throw io::io_error(path + ": a checkpoint of '" + a.model() + "', not of a tissue model");
              t.load(a);
            });
            return s;
          },
          "path"_a, "A model restored from Model.save (or from `cellpotts run`'s checkpoint.bin): it continues exactly as the saved one would have.");
  add_registered_bindings(m);
}

namespace cellpotts::python {

namespace {
std::vector<binder>& binders() {
  static std::vector<binder> all;
  return all;
}
}  // namespace

bool register_bindings(binder b) {
  binders().push_back(b);
  return true;
}

void add_registered_bindings(py::module_& m) {
  for (binder b : binders()) b(m);
}

}  // namespace cellpotts::python
