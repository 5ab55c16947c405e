// What the parts of the Python module share: argument checks that name the function and the
// parameter, numpy views of lattice storage, stepping without the GIL, and the registry by
// which a kind of model with its own bindings (lib/model/<kind>/python.cpp) adds them to
// `cellpotts._core` without module.cpp naming it.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cellpotts/io/files.hpp"
#include "cellpotts/lattice/geometry.hpp"

namespace cellpotts::python {

namespace py = pybind11;
namespace io = cellpotts::io;

/// A count given from Python as an int: a negative one is a ConfigError naming the function and
/// the parameter (pybind11's unsigned conversion would raise a bare TypeError).
template <class T = std::uint64_t>
T count_arg(std::string_view function, std::string_view name, std::int64_t v, std::string_view meaning = "") {
  if (v < 0)
    throw io::config_error(std::string(function) + ": " + std::string(name) + " = " + std::to_string(v) +
                           " is not allowed: an integer >= 0" + (meaning.empty() ? "" : " (" + std::string(meaning) + ")"));
  return static_cast<T>(v);
}

/// Runs `one_mcs` `count` times without the GIL, in slices of 50 MCS so that Ctrl-C reaches Python.
template <class Step>
void step_released(std::int64_t count, Step&& one_mcs) {
  const auto n = count_arg("step", "mcs", count);
  for (std::uint64_t done = 0; done < n;) {
    const std::uint64_t k = std::min<std::uint64_t>(50, n - done);
    {
      py::gil_scoped_release release;
      for (std::uint64_t i = 0; i < k; ++i) one_mcs();
    }
    done += k;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
}

/// The (z, y, x) or (y, x) shape of a lattice's sites, as numpy orders them.
template <std::size_t Dim>
std::vector<py::ssize_t> numpy_shape(const cellpotts::geometry<Dim>& g) {
  std::vector<py::ssize_t> shape;
  for (std::size_t a = Dim; a-- > 0;) shape.push_back(g.extent(a));
  return shape;
}

/// A read-only numpy view of `data`, laid out like the padded storage of geometry `g`, shaped
/// (z, y, x) or (y, x); `owner` keeps the memory alive. No copy: the engine owns the data.
template <class T, std::size_t Dim>
py::array storage_view(const cellpotts::geometry<Dim>& g, const T* data, const py::object& owner) {
  const auto shape = numpy_shape(g);
  std::vector<py::ssize_t> strides;
  for (std::size_t a = Dim; a-- > 0;)
    strides.push_back(static_cast<py::ssize_t>((a == 0 ? 1 : g.stride(a)) * static_cast<std::int64_t>(sizeof(T))));
  py::array out(py::dtype::of<T>(), shape, strides, data + g.index(cellpotts::coord<Dim>{}), owner);
  py::detail::array_proxy(out.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return out;
}

/// A text argument given from Python: a str (or, with `path`, an os.PathLike such as
/// pathlib.Path); ConfigError naming the parameter otherwise.
inline std::string text_arg(const std::string& function, const std::string& name, const py::object& value, bool path) {
  py::object text = value;
  if (path) {
    try {
      text = py::module_::import("os").attr("fspath")(value);
    } catch (const py::error_already_set&) {
      text = py::none();
    }
  }
  if (!py::isinstance<py::str>(text))
    throw io::config_error(function + ": " + name + " = " + py::repr(value).cast<std::string>() + " is not allowed: " +
                           (path ? "a str or a pathlib.Path" : "a str"));
  return text.cast<std::string>();
}


/// Adds a part's bindings to the module when it is imported (registered at static
/// initialisation, called in registration order after the module's own).
using binder = void (*)(py::module_&);
bool register_bindings(binder b);
void add_registered_bindings(py::module_& m);

}  // namespace cellpotts::python
