// VTK image data (.vti, ParaView) of any lattice, and ParaView's .pvd time series — header-only,
// standard library only. Point data, axis 0 fastest (VTK's order), in a raw appended block with
// 64-bit sizes: the site's type, label and cell number when asked for, then any named fields
// (one double per real site, read through a callable). A 2D lattice is one z-slice.
//
// read_vti_labels() reads back what vti_of() wrote (the `type` and `label` arrays of a raw
// appended file) into a lattice, so that a .vti image is an initial configuration too.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts::io {

struct vti_field {
  std::string name;
  std::function<double(site_index)> value;  ///< at a real site
};
struct vti_arrays {
  bool type = true, label = true, cell = false;
};

namespace detail {
template <class T>
constexpr const char* vtk_type() {
  if constexpr (std::is_same_v<T, std::uint8_t>) return "UInt8";
  else if constexpr (std::is_same_v<T, std::uint16_t>) return "UInt16";
  else if constexpr (std::is_same_v<T, std::uint32_t>) return "UInt32";
  else return "Float64";
}
}  // namespace detail

/// The .vti file in pieces to `emit(std::string_view)`, each array produced in chunks: a
/// snapshot of a large lattice (tens of MB) is never held whole. `comment` goes into an XML
/// comment after the declaration (provenance). The sites come from `planes` (one pass per
/// label array: a distributed run's planes, sent to its writer), `lat` giving the geometry and
/// the label table; the fields are read at the sites of `lat` (a lattice that keeps every plane).
template <std::size_t Dim, class Label, class Emit>
void vti_to(const lattice<Dim, Label>& lat, const typename lattice<Dim, Label>::planes_type& planes, const std::vector<vti_field>& fields,
            std::uint64_t mcs, const std::string& comment, vti_arrays arrays, Emit&& emit) {
  static_assert(Dim == 2 || Dim == 3);
  using image_type = typename lattice<Dim, Label>::image_type;
  const auto& ext = lat.geo().extent();
  const std::uint64_t n = lat.site_count();
  // The arrays in the file's order: visit(name, a value of the element type, each(value)).
  auto each_array = [&](auto&& visit) {
    const auto of_labels = [&](auto&& value_of) {
      return [&, value_of](auto&& put) {
        planes({}, [&](int, std::span<const Label> labels, std::span<const image_type>) {
          for (const Label l : labels) put(value_of(l));
        });
      };
    };
    if (arrays.type) visit("type", std::uint8_t{}, of_labels([&](Label l) { return static_cast<std::uint8_t>(index_of(lat.type_of(l))); }));
    if (arrays.label) visit("label", Label{}, of_labels([](Label l) { return l; }));
    if (arrays.cell) visit("cell", std::uint32_t{}, of_labels([&](Label l) { return index_of(lat.cell_of(l)); }));
    for (const auto& f : fields)
      visit(f.name, double{}, [&](auto&& put) { lat.for_each_site([&](site_index s) { put(f.value(s)); }); });
  };
  std::string entries;
  std::uint64_t offset = 0;
  each_array([&]<class T>(const std::string& name, T, auto&&) {
    entries += std::string("        <DataArray type=\"") + detail::vtk_type<T>() + "\" Name=\"" + name + "\" format=\"appended\" offset=\"" +
               std::to_string(offset) + "\"/>\n";
    offset += sizeof(std::uint64_t) + n * sizeof(T);
  });
  const int z = Dim == 3 ? ext[2] - 1 : 0;
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n<!-- " << comment << " -->\n"
      << "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <ImageData WholeExtent=\"0 " << ext[0] - 1 << " 0 " << ext[1] - 1 << " 0 " << z
      << "\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n"
      << "    <FieldData><DataArray type=\"UInt64\" Name=\"mcs\" NumberOfTuples=\"1\" format=\"ascii\">" << mcs
      << "</DataArray></FieldData>\n"
      << "    <Piece Extent=\"0 " << ext[0] - 1 << " 0 " << ext[1] - 1 << " 0 " << z << "\">\n"
      << "      <PointData Scalars=\"" << (arrays.type ? "type" : arrays.label ? "label" : "cell") << "\">\n"
      << entries << "      </PointData>\n    </Piece>\n  </ImageData>\n"
      << "  <AppendedData encoding=\"raw\">\n   _";
  emit(std::string_view(xml.str()));
  // Each array: its size, then its values a chunk at a time.
  each_array([&]<class T>(const std::string& name, T, auto&& each) {
    const std::uint64_t bytes = n * sizeof(T);
    emit(std::string_view(reinterpret_cast<const char*>(&bytes), sizeof bytes));
    std::vector<T> chunk;
    constexpr std::size_t chunk_size = 8192;
    chunk.reserve(chunk_size);
    auto out = [&] {
      emit(std::string_view(reinterpret_cast<const char*>(chunk.data()), chunk.size() * sizeof(T)));
      chunk.clear();
    };
    std::uint64_t values = 0;
    each([&](T v) {
      chunk.push_back(v);
      ++values;
      if (chunk.size() == chunk_size) out();
    });
    if (!chunk.empty()) out();
    if (values != n) throw std::logic_error("vti_to: the array '" + name + "' got " + std::to_string(values) + " values for " + std::to_string(n) + " sites");
  });
  emit(std::string_view("\n  </AppendedData>\n</VTKFile>\n"));
}
/// The same of `lat`'s own sites.
template <std::size_t Dim, class Label, class Emit>
void vti_to(const lattice<Dim, Label>& lat, const std::vector<vti_field>& fields, std::uint64_t mcs, const std::string& comment,
            vti_arrays arrays, Emit&& emit) {
  vti_to(lat, lat.planes(), fields, mcs, comment, arrays, std::forward<Emit>(emit));
}

/// The whole .vti file in one string (vti_to's bytes).
template <std::size_t Dim, class Label>
std::string vti_of(const lattice<Dim, Label>& lat, const std::vector<vti_field>& fields, std::uint64_t mcs,
                   const std::string& comment, vti_arrays arrays = {}) {
  std::string out;
  vti_to(lat, fields, mcs, comment, arrays, [&](std::string_view piece) { out += piece; });
  return out;
}

/// ParaView's collection file: the .vti files of a run as a time series (files relative to it).
inline std::string pvd_of(const std::vector<std::pair<double, std::string>>& frames) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, file] : frames) {
    std::ostringstream line;
    line << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << file << "\"/>\n";
    s += line.str();
  }
  return s + "  </Collection>\n</VTKFile>\n";
}

class vti_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads the `label` and `type` arrays of a .vti written by vti_of() into `lat` (same extent):
/// every distinct label of the file becomes a new one-compartment cell of the file's type
/// (types by number; missing types are created as "type<k>"); label 0 is medium, label 1
/// (outside) is not allowed. Returns the file's label → the new label.
template <std::size_t Dim, class Label>
std::map<std::uint64_t, Label> read_vti_labels(const std::string& bytes, const std::string& source, lattice<Dim, Label>& lat) {
  auto fail = [&](const std::string& what) { throw vti_error(source + ": " + what); };
  const auto appended = bytes.find("<AppendedData encoding=\"raw\">");
  if (appended == std::string::npos) fail("no raw AppendedData block (not a cellpotts .vti)");
  const auto underscore = bytes.find('_', appended);
  if (underscore == std::string::npos) fail("no '_' opening the appended data");
  const std::string header = bytes.substr(0, appended);
  auto attribute = [&](const std::string& from, const std::string& name) {
    const auto p = from.find(name + "=\"");
    if (p == std::string::npos) return std::string();
    const auto b = p + name.size() + 2, e = from.find('"', b);
    return e == std::string::npos ? std::string() : from.substr(b, e - b);
  };
  // WholeExtent must match the lattice.
  std::istringstream we(attribute(header, "WholeExtent"));
  std::vector<long long> w;
  for (long long v; we >> v;) w.push_back(v);
  if (w.size() != 6) fail("no WholeExtent");
  const auto& ext = lat.geo().extent();
  for (std::size_t a = 0; a < 3; ++a) {
    const long long want = a < Dim ? ext[a] - 1 : 0;
    if (w[2 * a] != 0 || w[2 * a + 1] != want) fail("extent does not match the lattice");
  }
  struct array {
    std::string type;
    std::uint64_t offset = 0;
  };
  std::map<std::string, array> arrays;
  for (std::size_t p = 0; (p = header.find("<DataArray", p)) != std::string::npos; ++p) {
    const auto end = header.find("/>", p);
    if (end == std::string::npos) break;
    const std::string tag = header.substr(p, end - p);
    if (attribute(tag, "format") != "appended") continue;
    std::uint64_t off = 0;
    const std::string o = attribute(tag, "offset");
    if (std::from_chars(o.data(), o.data() + o.size(), off).ec != std::errc{}) fail("bad offset '" + o + "'");
    arrays[attribute(tag, "Name")] = {attribute(tag, "type"), off};
  }
  const std::size_t n = lat.site_count(), base = underscore + 1;
  auto read = [&](const std::string& name, std::size_t width) {
    const auto it = arrays.find(name);
    if (it == arrays.end()) fail("no '" + name + "' array");
    const std::size_t at = base + it->second.offset;
    if (at + 8 > bytes.size()) fail("'" + name + "' array beyond the end of the file");
    std::uint64_t size = 0;
    std::memcpy(&size, bytes.data() + at, 8);
    if (size != n * width || at + 8 + size > bytes.size()) fail("'" + name + "' array has the wrong size");
    std::vector<std::uint64_t> out(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t v = 0;
      std::memcpy(&v, bytes.data() + at + 8 + i * width, width);  // little-endian host
      out[i] = v;
    }
    return out;
  };
  const auto lt = arrays.count("label") ? arrays["label"].type : std::string();
  const std::size_t label_width = lt == "UInt8" ? 1 : lt == "UInt16" ? 2 : lt == "UInt32" ? 4 : 0;
  if (!label_width) fail("the 'label' array is not UInt8/16/32");
  if (arrays.count("type") == 0 || arrays["type"].type != "UInt8") fail("no UInt8 'type' array");
  const auto labels = read("label", label_width), types = read("type", 1);
  std::map<std::uint64_t, Label> made;
  std::size_t k = 0;
  lat.for_each_site([&](site_index s) {
    const auto l = labels[k], t = types[k];
    ++k;
    if (l == 0) return;
    if (l == 1) fail("a site carries the reserved 'outside' label");
    if (t == index_of(outside_type)) fail("label " + std::to_string(l) + " has the reserved type 1 (outside)");
    while (lat.type_count() <= t) lat.add_type("type" + std::to_string(lat.type_count()));
    auto [it, fresh] = made.try_emplace(l, Label{});
    if (fresh) it->second = lat.add_compartment(lat.new_cell(), type_id(static_cast<std::uint8_t>(t)));
    else if (index_of(lat.type_of(it->second)) != t) fail("label " + std::to_string(l) + " has two types");
    lat.set_label(s, it->second);
  });
  return made;
}

}  // namespace cellpotts::io
