// Models as data (model/tissue.hpp, model/model_file.hpp): CompuCell3D's own cellsort XML files
// and our TOML model files give, site for site, the lattice of the hand-assembled C++ model
// (make_cell_sorting + metropolis) at the start and after sweeps; the model's checkpoint resumes
// byte-identically (connectivity's constrained cells included); the anneal is at T = 0; every
// bad file is refused with its file, line and key.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>
#include <fstream>
#include <string>
#include <vector>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/model_state.hpp"
#include "cellpotts/io/pif.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/model/life_cycle.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "cellpotts/model/model_file.hpp"
#include "cellpotts/model/tissue.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;
namespace model = cellpotts::model;
namespace fs = std::filesystem;

namespace {

const fs::path data = fs::path(CELLPOTTS_TEST_DATA) / "cc3d";
const fs::path models = fs::path(CELLPOTTS_TEST_DATA).parent_path().parent_path() / "examples" / "models";

std::string text_of(const fs::path& p) { return cp::io::read_file(p); }

template <class A, class B>
bool same_labels(const A& a, const B& b) {
  if (a.site_count() != b.site_count() || a.label_count() != b.label_count()) return false;
  bool same = true;
  a.for_each_site([&](cp::site_index s) { same = same && a[s] == b[s]; });
  return same;
}

/// The hand assembly of examples/030 without its surface term: make_cell_sorting, then the
/// default sweep, `mcs` MCS with the generator that laid out the blob.
template <std::size_t Dim>
auto hand_cell_sorting(const model::cell_sorting_params& p, std::uint64_t seed, int mcs, cp::uniform_draws draws = cp::uniform_draws::lanes) {
  cp::rng g(seed);
  auto s = model::make_cell_sorting<Dim>(p, g);
  cp::hamiltonian<decltype(s.contact), cp::volume_constraint> h(s.contact, s.volume);
  // The tissue's sampler: auto, its uniform phases drawn as potts.uniform_draws says (default: lanes).
  cp::metropolis<decltype(s.lat), decltype(h)> mc(s.lat, h, p.temperature, p.order, cp::auto_sampler(draws));
  for (int i = 0; i < mcs; ++i) mc.sweep(g);
  return std::move(s.lat);
}

std::string error_of(const std::string& text, std::string_view source = "m.toml", const std::vector<std::string>& sets = {}) {
  try {
    (void)model::parse_model_toml(text, source, ".", sets);
  } catch (const cp::io::config_error& e) {
    return e.what();
  }
  return "";
}
std::string xml_error_of(const std::string& text) {
  try {
    (void)model::parse_cc3d_xml(text, "m.xml", ".");
  } catch (const cp::io::config_error& e) {
    return e.what();
  }
  return "";
}

const std::string small_model = R"([model]
name = "small"

[potts]
dimensions = [30, 30]
temperature = 10
copy_order = 2
steps = 40

[[cell_types]]
name = "A"
volume = { target = 16, lambda = 2 }
surface = { target = 16, lambda = 0.5 }
connected = true

[[cell_types]]
name = "B"
volume = { target = 16, lambda = 2 }

[contact]
order = 2
energies = [["Medium", "A", 10], ["Medium", "B", 12], ["A", "A", 4], ["B", "B", 6], ["A", "B", 8]]

[[initializers]]
kind = "uniform"
box_min = [5, 5]
box_max = [25, 25]
width = 4
types = ["A", "B"]
)";

}  // namespace

TEST_CASE("model file: CompuCell3D's cellsort_2D.xml is make_cell_sorting, site for site", "[model][model_file]") {
  const auto m = model::parse_cc3d_xml(text_of(data / "cellsort_2D.xml"), "cellsort_2D.xml", data);
  REQUIRE(m.spec.extent == std::vector<int>{100, 100});
  CHECK(m.spec.copy_order == 2);
  CHECK(m.spec.contact_order == 2);
  CHECK(m.spec.steps == 10000);
  CHECK(m.spec.anneal == 10);
  REQUIRE(m.spec.types.size() == 2);
  CHECK(m.spec.types[0].target_volume == 25);  // the Volume plugin's global form: every type
  CHECK(m.spec.types[1].lambda_volume == 2);
  model::tissue<2> t(m.spec);
  const model::cell_sorting_params p;
  CHECK(t.cell_count() == 193);
  CHECK(same_labels(t.lattice(), hand_cell_sorting<2>(p, 1, 0)));
  for (int i = 0; i < 30; ++i) t.step();
  CHECK(same_labels(t.lattice(), hand_cell_sorting<2>(p, 1, 30)));
  // potts.uniform_draws = "serial": the stream of every run before the key (cellpotts' metropolis default).
  auto serial = m.spec;
  serial.draws = cp::uniform_draws::serial;
  model::tissue<2> old(serial);
  for (int i = 0; i < 30; ++i) old.step();
  CHECK(same_labels(old.lattice(), hand_cell_sorting<2>(p, 1, 30, cp::uniform_draws::serial)));
  CHECK_FALSE(same_labels(old.lattice(), t.lattice()));
}

TEST_CASE("model file: cellsort_3D.xml (at 40^3) is make_cell_sorting in 3D", "[model][model_file]") {
  auto m = model::parse_cc3d_xml(text_of(data / "cellsort_3D.xml"), "cellsort_3D.xml", data);
  REQUIRE(m.spec.extent == std::vector<int>{100, 100, 100});
  CHECK(m.spec.types[0].target_volume == 125);
  // The demo's 100³ and 2 103 cells would take the suite seconds: the same model at 40³.
  m.spec.extent = {40, 40, 40};
  auto& blob = std::get<model::blob_spec>(m.spec.initializers.at(0));
  blob.centre = {20, 20, 20};
  blob.radius = 16;
  model::tissue<3> t(m.spec);
  auto p = model::cellsort_3d_params();
  p.extent = 40, p.radius = 16;
  CHECK(same_labels(t.lattice(), hand_cell_sorting<3>(p, 1, 0)));
  for (int i = 0; i < 5; ++i) t.step();
  CHECK(same_labels(t.lattice(), hand_cell_sorting<3>(p, 1, 5)));
}

TEST_CASE("model file: the example TOML models are the CompuCell3D demos", "[model][model_file]") {
  for (const char* d : {"2", "3"}) {
    const auto xml = model::read_model_file(data / ("cellsort_" + std::string(d) + "D.xml"));
    auto toml = model::read_model_file(models / ("cellsort_" + std::string(d) + "d.toml"));
    // The same model but for the name, the anneal (the TOML's have none) and the outputs.
    toml.spec.name = xml.spec.name;
    toml.spec.anneal = xml.spec.anneal;
    toml.output = xml.output;
    // The J table as a set of pairs (the files list them in different orders).
    auto canonical = [](model::model_file m) {
      for (auto& e : m.spec.contact)
        if (e.b < e.a) std::swap(e.a, e.b);
      std::sort(m.spec.contact.begin(), m.spec.contact.end(), [](const auto& x, const auto& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
      return model::to_toml(m);
    };
    CHECK(canonical(toml) == canonical(xml));
  }
}

TEST_CASE("model file: written out resolved and read back, the same model", "[model][model_file]") {
  const auto m = model::parse_model_toml(small_model, "small.toml", ".");
  const auto again = model::parse_model_toml(model::to_toml(m), "again.toml", ".");
  CHECK(model::to_toml(again) == model::to_toml(m));
  CHECK(m.spec.surface_order == 1);  // CompuCell3D's default
  // Artistoo's conventions: Moore everywhere unless named.
  std::string artistoo = small_model;
  artistoo.replace(artistoo.find("name = \"small\""), 14, "name = \"small\"\nconventions = \"artistoo\"");
  artistoo.replace(artistoo.find("copy_order = 2\n"), 15, "");
  artistoo.replace(artistoo.find("order = 2\n"), 10, "");
  const auto a = model::parse_model_toml(artistoo, "artistoo.toml", ".");
  CHECK(a.spec.copy_order == 2);
  CHECK(a.spec.contact_order == 2);
  CHECK(a.spec.surface_order == 2);
}

TEST_CASE("model file: --set overrides reach any key, array elements by name or index", "[model][model_file]") {
  const auto m = model::parse_model_toml(small_model, "small.toml", ".",
                                         {"potts.temperature=12", "cell_types.B.volume.target=20", "cell_types.0.frozen=true",
                                          "initializers.0.width=5", "potts.sampler=uniform"});
  CHECK(m.spec.temperature == 12);
  CHECK(m.spec.types[1].target_volume == 20);
  CHECK(m.spec.types[0].frozen);
  CHECK(std::get<model::uniform_spec>(m.spec.initializers[0]).width == 5);
  CHECK(m.spec.sampler == cp::chosen_sampler::kind::uniform);
  CHECK(m.spec.draws == cp::uniform_draws::lanes);  // the default
  CHECK(model::parse_model_toml(small_model, "small.toml", ".", {"potts.uniform_draws=serial"}).spec.draws == cp::uniform_draws::serial);
  CHECK_THAT(error_of(small_model, "m.toml", {"potts.uniform_draws=vector"}),
             Catch::Matchers::Contains("potts.uniform_draws") && Catch::Matchers::Contains("lanes") && Catch::Matchers::Contains("serial"));
  CHECK_THAT(error_of(small_model, "m.toml", {"cell_types.C.volume.target=1"}), Catch::Matchers::Contains("no element 'C'"));
  CHECK_THAT(error_of(small_model, "m.toml", {"potts.temperature=-1"}), Catch::Matchers::Contains("potts.temperature"));
}

TEST_CASE("model file: a run folder's model.toml without potts.uniform_draws (written before the key) draws serially", "[model][model_file]") {
  const fs::path dir = fs::temp_directory_path() / "cellpotts-run-model";
  fs::create_directories(dir);
  const auto path = dir / "model.toml";
  std::string text(small_model);
  cp::io::write_file_atomically(path, text);
  CHECK(model::read_run_model(path).spec.draws == cp::uniform_draws::serial);
  CHECK(model::read_model_file(path).spec.draws == cp::uniform_draws::lanes);  // a model file: the default
  CHECK(model::read_run_model(path, {"potts.threads=2"}).spec.threads == 2);
  const auto pos = text.find("[potts]");
  REQUIRE(pos != std::string::npos);
  text.insert(pos + 7, "\nuniform_draws = \"lanes\"");
  cp::io::write_file_atomically(path, text);
  CHECK(model::read_run_model(path).spec.draws == cp::uniform_draws::lanes);
  fs::remove_all(dir);
}

TEST_CASE("model file: bad files are refused with file, line and key", "[model][model_file][misuse]") {
  using Catch::Matchers::Contains;
  auto with = [](std::string from, const std::string& to) {
    std::string s = small_model;
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
  };
  // An unknown key (a misspelling) names file, line and the keys allowed there.
  CHECK_THAT(error_of(with("temperature = 10", "temprature = 10")), Contains("m.toml:6: unknown key 'potts.temprature'"));
  CHECK_THAT(error_of(with("volume = { target = 16, lambda = 2 }", "volume = { target = 16, lamda = 2 }")),
             Contains("unknown key 'cell_types[0].volume.lamda'"));
  // Wrong kind, out of range, NaN.
  CHECK_THAT(error_of(with("temperature = 10", "temperature = \"hot\"")), Contains("'potts.temperature' = \"hot\": not a number"));
  CHECK_THAT(error_of(with("temperature = 10", "temperature = 0")), Contains("out of range"));
  CHECK_THAT(error_of(with("temperature = 10", "temperature = nan")), Contains("potts.temperature"));
  CHECK_THAT(error_of(with("copy_order = 2", "copy_order = 2.5")), Contains("not an integer"));
  CHECK_THAT(error_of(with("lambda = 0.5", "lambda = -0.5")), Contains("cell_types[0].surface.lambda"));
  // Types: undeclared, twice, Medium as a cell type.
  CHECK_THAT(error_of(with("[\"A\", \"B\", 8]", "[\"A\", \"C\", 8]")), Contains("\"C\" is not a type of the model"));
  CHECK_THAT(error_of(with("[\"A\", \"B\", 8]", "[\"B\", \"A\", 8], [\"A\", \"B\", 8]")), Contains("given twice"));
  CHECK_THAT(error_of(with("name = \"B\"", "name = \"A\"")), Contains("named twice"));
  CHECK_THAT(error_of(with("types = [\"A\", \"B\"]", "types = [\"Medium\"]")), Contains("cannot be of type Medium"));
  // Geometry: axes, a periodic axis too short, a box outside the lattice, an order combination.
  CHECK_THAT(error_of(with("dimensions = [30, 30]", "dimensions = [30]")), Contains("2 or 3 axes"));
  CHECK_THAT(error_of(with("dimensions = [30, 30]", "dimensions = [30, 4]\nboundaries = [\"bounded\", \"periodic\"]")),
             Contains("too small for a periodic axis"));
  CHECK_THAT(error_of(with("box_max = [25, 25]", "box_max = [25, 31]")), Contains("initializers[0].box_max[1]"));
  CHECK_THAT(error_of(with("[contact]\norder = 2", "[surface]\norder = 2\n[contact]\norder = 3")), Contains("surface_order"));
  // Structure: no [model], no dimensions, an initializer of an unknown kind, TOML syntax.
  CHECK_THAT(error_of(with("[model]\nname = \"small\"\n", "")), Contains("needs a [model] table"));
  CHECK_THAT(error_of(with("kind = \"uniform\"", "kind = \"grid\"")), Contains("'initializers[0].kind' = \"grid\""));
  CHECK_THAT(error_of(with("steps = 40", "steps = [")), Contains("TOML syntax error"));
  CHECK(error_of(small_model).empty());
}

TEST_CASE("model file: CompuCell3D XML that cellpotts does not support is refused, never ignored", "[model][model_file][misuse]") {
  using Catch::Matchers::Contains;
  const std::string demo = text_of(data / "cellsort_2D.xml");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = demo;
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
  };
  CHECK_THAT(xml_error_of(with("<Plugin Name=\"Contact\">", "<Plugin Name=\"ExternalPotential\"/>\n    <Plugin Name=\"Contact\">")),
             Contains("m.xml:23: <Plugin>: the plugin \"ExternalPotential\" is not supported"));
  CHECK_THAT(xml_error_of(with("<Flip2DimRatio>1</Flip2DimRatio>", "<Flip2DimRatio>2</Flip2DimRatio>")),
             Contains("m.xml:7: <Flip2DimRatio>: only 1 is supported"));
  CHECK_THAT(xml_error_of(with("<Steps>10000</Steps>", "<Steps>10000</Steps><Offset>3</Offset>")),
             Contains("<Offset>: not supported inside <Potts>"));
  CHECK_THAT(xml_error_of(with("TypeName=\"Condensing\" TypeId=\"1\"", "TypeName=\"Condensing\" TypeId=\"1\" Color=\"red\"")),
             Contains("the attribute Color is not supported"));
  CHECK_THAT(xml_error_of(with("<Temperature>10</Temperature>", "<Temperature>hot</Temperature>")), Contains("not a finite number"));
  CHECK_THAT(xml_error_of(with("Type2=\"Condensing\">11", "Type2=\"Condensin\">11")), Contains("\"Condensin\" is not a type"));
  CHECK_THAT(xml_error_of(with("<Region>", "<Region><Shape>box</Shape>")), Contains("<Shape>: not supported inside <Region>"));
  CHECK_THAT(xml_error_of(with("</CompuCell3D>", "")), Contains("XML syntax error"));
  CHECK_THAT(xml_error_of(with("<Dimensions x=\"100\"", "<Dimensions x=\"0\"")), Contains("x = 0 is not allowed"));
  CHECK(xml_error_of(demo).empty());
}

TEST_CASE("tissue: one-call checkpoints resume to the same lattice, connectivity included", "[model][tissue]") {
  const auto m = model::parse_model_toml(small_model, "small.toml", ".");
  model::tissue<2> a(m.spec);
  for (int i = 0; i < 15; ++i) a.step();
  cp::io::checkpoint_archive saved(model::tissue<2>::checkpoint_model());
  a.save(saved);
  REQUIRE(saved.has("term.2"));  // the optional terms: surface, connectivity's constrained cells, chemotaxis, Act
  REQUIRE(!saved.has("term.3"));
  model::tissue<2> b(m.spec);
  b.load(saved);
  CHECK(b.mcs() == 15);
  for (int i = 0; i < 25; ++i) a.step(), b.step();
  CHECK(same_labels(a.lattice(), b.lattice()));
  CHECK(a.total_energy() == b.total_energy());
  // A checkpoint of another model is refused naming the section.
  auto other = m;
  other.spec.types.pop_back();
  other.spec.contact.clear();
  std::get<model::uniform_spec>(other.spec.initializers[0]).types = {"A"};
  model::tissue<2> c(other.spec);
  CHECK_THROWS_AS(c.load(saved), cp::io::io_error);
}

TEST_CASE("tissue: processes that set themselves up on their windows hold the whole tissue's sites and totals", "[model][tissue][distributed]") {
  // window_start::by_initialisers: each process paints every site, keeps only its window's, and
  // follows every paint in the totals — so every label's volume and centre sums, and every kept
  // site's label and image, are those of the tissue built whole (cellsort_2D's blob; the large
  // tissue's periodic box at 48³, cells across the seams).
  const auto check = [](const model::model_file& m, int ranks) {
    model::with_tissue_type(m.spec, [&]<class T>(std::type_identity<T>) {
      REQUIRE(T::windows_set_up(m.spec));
      const T whole(m.spec);
      const auto& all = whole.lattice();
      for (int r = 0; r < ranks; ++r) {
        INFO("process " << r << " of " << ranks);
        const T part(m.spec, T::window_of(m.spec, r, ranks), T::window_start::by_initialisers);
        const auto& lat = part.lattice();
        REQUIRE(lat.windowed());
        REQUIRE(lat.label_count() == all.label_count());
        std::size_t kept = 0;
        all.for_each_site([&](cp::site_index s) {
          if (!lat.keeps(s)) return;
          ++kept;
          REQUIRE(lat[s] == all[s]);
          REQUIRE(lat.image(s) == all.image(s));
        });
        CHECK(kept < all.site_count());
        for (std::size_t l = 0; l < all.label_count(); ++l) {
          const auto label = static_cast<typename T::label_type>(l);
          INFO("label " << l);
          REQUIRE(lat.stats(label) == all.stats(label));
          REQUIRE(lat.info(label).cell == all.info(label).cell);
          REQUIRE(lat.type_of(label) == all.type_of(label));
        }
        CHECK(part.cell_count() == whole.cell_count());
        if (r == 1) {  // a window alone has no labels beyond its planes' halo: it steps only spread distributed
          T alone(m.spec, T::window_of(m.spec, r, ranks), T::window_start::by_initialisers);
          CHECK_THROWS_WITH(alone.step(), Catch::Matchers::Contains("steps only spread distributed"));
        }
      }
    });
  };
  check(model::read_model_file(models / "cellsort_2d.toml", {"potts.subdomains=4"}), 4);
  check(model::read_model_file(models / "large_tissue_3d.toml", {"potts.dimensions=[48, 48, 48]", "initializers.0.box_max=[48, 48, 48]", "potts.subdomains=6"}),
        3);
  // A PIF, or two initialisers that may paint a site twice: the processes start from a share.
  auto two = model::read_model_file(models / "cellsort_2d.toml", {"potts.subdomains=4"});
  two.spec.initializers.push_back(two.spec.initializers.front());
  CHECK_FALSE(model::tissue<2>::windows_set_up(two.spec));
  CHECK_THROWS_WITH(model::tissue<2>(two.spec, model::tissue<2>::window_of(two.spec, 1, 2), model::tissue<2>::window_start::by_initialisers),
                    Catch::Matchers::Contains("start it from a whole tissue's share"));
  // A lattice that follows paints beyond its window refuses to paint a cell's site again.
  cp::lattice<2> lat(cp::geometry<2>({20, 20}, {cp::boundary::bounded, cp::boundary::bounded}), {0, 5});
  const auto type = lat.add_type("A");
  const auto a = lat.add_compartment(lat.new_cell(), type), b = lat.add_compartment(lat.new_cell(), type);
  CHECK_THROWS_WITH(lat.set_label(lat.index({3, 15}), a), Catch::Matchers::Contains("outside the planes"));
  lat.follow_paints_beyond_window(true);
  lat.set_label(lat.index({3, 15}), a);  // beyond: the totals only
  lat.set_label(lat.index({3, 2}), a);
  CHECK(lat.volume(a) == 2);
  CHECK(lat[lat.index({3, 15})] == cp::lattice<2>::medium);
  CHECK_THROWS_WITH(lat.set_label(lat.index({3, 2}), b), Catch::Matchers::Contains("paints each site once"));
}

TEST_CASE("tissue: by-type defaults reach every cell; connected types stay connected", "[model][tissue]") {
  const auto m = model::parse_model_toml(small_model, "small.toml", ".", {"potts.temperature=40"});
  model::tissue<2> t(m.spec);
  const auto& lat = t.lattice();
  REQUIRE(t.cell_count() == 25);
  for (int i = 0; i < 40; ++i) t.step();
  // Every A cell is one piece (a flood fill over faces), B cells at T = 40 need not be.
  std::size_t a_cells = 0;
  for (std::size_t l = 2; l < lat.label_count(); ++l) {
    const auto label = static_cast<cp::lattice<2>::label_type>(l);
    if (lat.type_name(lat.type_of(label)) != "A" || lat.volume(label) == 0) continue;
    ++a_cells;
    std::vector<char> seen(lat.geo().storage_size(), 0);
    std::vector<cp::site_index> todo;
    lat.for_each_site([&](cp::site_index s) {
      if (todo.empty() && lat[s] == label) todo.push_back(s), seen[s] = 1;
    });
    std::int64_t reached = 0;
    while (!todo.empty()) {
      const auto s = todo.back();
      todo.pop_back();
      ++reached;
      const auto c = lat.coordinate(s);
      for (int axis = 0; axis < 2; ++axis)
        for (int d : {-1, 1}) {
          auto n = c;
          n[static_cast<std::size_t>(axis)] += d;
          if (!lat.geo().inside(n)) continue;
          const auto ns = lat.index(n);
          if (!seen[ns] && lat[ns] == label) seen[ns] = 1, todo.push_back(ns);
        }
    }
    CHECK(reached == lat.volume(label));
  }
  CHECK(a_cells > 5);
}

TEST_CASE("tissue: the anneal steps run at T = 0 (CompuCell3D's Anneal)", "[model][tissue]") {
  auto m = model::parse_model_toml(small_model, "small.toml", ".", {"potts.steps=10", "potts.anneal=20"});
  model::tissue<2> t(m.spec);
  for (int i = 0; i < 10; ++i) t.step();
  double before = t.total_energy();
  // At T = 0 only copies with ΔE <= 0 are accepted, so the total never rises (connectivity
  // and volume keep every cell; the energy is the sum of conservative terms).
  for (int i = 0; i < 20; ++i) {
    t.step();
    const double now = t.total_energy();
    CHECK(now <= before + 1e-9);
    before = now;
  }
}

TEST_CASE("tissue: a checkpoint written during the anneal resumes at T = 0", "[model][tissue]") {
  const auto m = model::parse_model_toml(small_model, "small.toml", ".", {"potts.steps=10", "potts.anneal=30"});
  model::tissue<2> a(m.spec);
  for (int i = 0; i < 15; ++i) a.step();
  cp::io::checkpoint_archive saved(model::tissue<2>::checkpoint_model());
  a.save(saved);
  model::tissue<2> b(m.spec);
  b.load(saved);
  for (int i = 0; i < 25; ++i) a.step(), b.step();
  CHECK(same_labels(a.lattice(), b.lattice()));
  CHECK(a.counts().accepted == b.counts().accepted);
}

TEST_CASE("tissue: growth and division rules; a checkpoint mid-growth resumes identically", "[model][tissue]") {
  const auto m = model::read_model_file(models / "growing_tissue.toml");
  REQUIRE(m.spec.rules.size() == 2);
  CHECK(model::to_toml(model::parse_model_toml(model::to_toml(m), "again.toml", ".")) == model::to_toml(m));
  model::tissue<2> a(m.spec);
  const auto start = a.cell_count();
  for (int i = 0; i < 155; ++i) a.step();
  cp::io::checkpoint_archive saved(model::tissue<2>::checkpoint_model());
  a.save(saved);
  model::tissue<2> b(m.spec);
  b.load(saved);
  CHECK_FALSE(a.lattice().tracks_members());  // no division yet: no member lists
  for (int i = 0; i < 700; ++i) a.step(), b.step();
  CHECK(same_labels(a.lattice(), b.lattice()));
  CHECK(a.cell_count() > start + 3);  // the Dividing cells grew (25 -> 50 sites by MCS ~500) and divided
  CHECK(a.lattice().tracks_members());  // kept since the first division (tissue::divide reads them)
  cp::io::checkpoint_archive later(model::tissue<2>::checkpoint_model());
  a.save(later);
  model::tissue<2> c(m.spec);
  c.load(later);  // a checkpoint with member lists, into a model that has none yet
  for (int i = 0; i < 200; ++i) a.step(), b.step(), c.step();
  CHECK(same_labels(a.lattice(), c.lattice()));
  CHECK(a.lattice().member_order() == c.lattice().member_order());
  for (std::size_t l = 2; l < a.lattice().label_count(); ++l) {
    const auto label = static_cast<cp::lattice<2>::label_type>(l);
    CHECK(a.cell_volume(label) == b.cell_volume(label));  // targets (grown, halved) are part of the state
  }
  using Catch::Matchers::Contains;
  std::string bad = model::to_toml(m);
  const std::string growth_types = "types = [\"Dividing\"]\nrate";
  bad.replace(bad.find(growth_types), growth_types.size(), "types = [\"Medium\"]\nrate");
  CHECK_THAT(error_of(bad), Contains("rules[0].types: \"Medium\" is not a cell type"));
  bad = model::to_toml(m);
  bad.replace(bad.find("volume = 50.0"), 13, "volume = 1.0");
  CHECK_THAT(error_of(bad), Contains("'rules[1].volume' = 1.0: out of range"));
}

TEST_CASE("tissue: death rules by volume and by chance; a checkpoint between them resumes identically", "[model][tissue]") {
  using Catch::Matchers::Contains;
  auto base = model::to_toml(model::read_model_file(models / "growing_tissue.toml"));
  // The Quiescent cells shrink (a negative growth) and die below 10 sites; each Dividing cell dies
  // with probability 0.02 every 10 MCS.
  const std::string extra =
      "[[rules]]\nkind = \"growth\"\ntypes = [\"Quiescent\"]\nrate = -0.05\nevery = 10\n\n"
      "[[rules]]\nkind = \"death\"\ntypes = [\"Quiescent\"]\nvolume_below = 10\n\n"
      "[[rules]]\nkind = \"death\"\ntypes = [\"Dividing\"]\nprobability = 0.02\nevery = 10\n\n";
  const auto text = base.replace(base.find("[output]"), 0, extra);
  const auto m = model::parse_model_toml(text, "death.toml", ".");
  REQUIRE(m.spec.rules.size() == 5);
  CHECK(model::to_toml(model::parse_model_toml(model::to_toml(m), "again.toml", ".")) == model::to_toml(m));
  model::tissue<2> a(m.spec);
  const auto quiescent = a.type("Quiescent");
  auto count = [&](const model::tissue<2>& t, cp::type_id type) {
    std::size_t n = 0;
    for (std::size_t l = 2; l < t.lattice().label_count(); ++l) {
      const auto label = static_cast<cp::lattice<2>::label_type>(l);
      n += t.lattice().volume(label) > 0 && t.lattice().cell_of(label) != cp::environment && t.lattice().type_of(label) == type;
    }
    return n;
  };
  const auto q0 = count(a, quiescent);
  REQUIRE(q0 > 5);
  for (int i = 0; i < 150; ++i) a.step();
  cp::io::checkpoint_archive saved(model::tissue<2>::checkpoint_model());
  a.save(saved);
  model::tissue<2> b(m.spec);
  b.load(saved);
  for (int i = 0; i < 350; ++i) a.step(), b.step();
  CHECK(same_labels(a.lattice(), b.lattice()));  // the chances come from the saved generator
  // Target 25 - 0.05 x 500 = 0: every Quiescent cell fell below 10 sites and was removed; no
  // removed cell left a site behind.
  CHECK(count(a, quiescent) == 0);
  a.lattice().for_each_site([&](cp::site_index x) { CHECK(a.lattice().type_of(a.lattice()[x]) != quiescent); });
  // Without a condition, or with a probability above 1: refused with the key.
  std::string bad = text;
  bad.replace(bad.find("volume_below = 10"), 17, "every = 5");
  CHECK_THAT(error_of(bad), Contains("needs volume_below > 0 or probability > 0"));
  bad = text;
  bad.replace(bad.find("probability = 0.02"), 18, "probability = 1.5");
  CHECK_THAT(error_of(bad), Contains("probability"));
}

TEST_CASE("model file: stop conditions", "[model][model_file]") {
  model::stop_spec s;
  CHECK(s.met(0).empty());
  s.max_cells = 30, s.min_cells = 2;
  CHECK(s.met(29).empty());
  CHECK_THAT(s.met(30), Catch::Matchers::Contains("30 cells >= stop.max_cells = 30"));
  CHECK_THAT(s.met(1), Catch::Matchers::Contains("1 cells < stop.min_cells = 2"));
  auto m = model::read_model_file(models / "growing_tissue.toml", {"stop.max_cells=40", "stop.check_every=10"});
  CHECK(m.stop.max_cells == 40);
  CHECK(model::parse_model_toml(model::to_toml(m), "again.toml", ".").stop.check_every == 10);
  CHECK_THAT(error_of(model::to_toml(m) + "\n", "m.toml", {"stop.check_every=0"}), Catch::Matchers::Contains("check_every"));
}

TEST_CASE("tissue: a field with secretion and chemotaxis; checkpoints carry it", "[model][tissue]") {
  auto m = model::read_model_file(models / "chemotaxis_2d.toml");
  REQUIRE(m.spec.fields.size() == 1);
  CHECK(m.spec.fields.at(0).chemotaxis.at(0).lambda == 50);
  // Secretion alone (no diffusion, no decay): after k MCS every Source site holds k x rate.
  auto still = m;
  still.spec.fields.at(0).diffusion = 0, still.spec.fields.at(0).decay = 0;
  model::tissue<2> s(still.spec);
  for (int i = 0; i < 3; ++i) s.step();
  const auto f = s.field_storage();
  std::int64_t sources = 0;
  double total = 0;
  s.lattice().for_each_site([&](cp::site_index x) {
    total += f[x];
    if (s.lattice().type_name(s.lattice().type_of(s.lattice()[x])) == "Source") {
      ++sources;
      CHECK(f[x] == 3.0);
    }
  });
  CHECK(sources == 4 * 50);  // the box [2, 6) x [5, 55), the last row of cubes cut at y = 55
  CHECK(total == 3.0 * static_cast<double>(sources));
  // The whole model: saved at MCS 40 and resumed, the lattice and the field stay identical.
  model::tissue<2> a(m.spec);
  for (int i = 0; i < 40; ++i) a.step();
  cp::io::checkpoint_archive saved(model::tissue<2>::checkpoint_model());
  a.save(saved);
  REQUIRE(saved.has("field.attractant"));
  model::tissue<2> b(m.spec);
  b.load(saved);
  for (int i = 0; i < 60; ++i) a.step(), b.step();
  CHECK(same_labels(a.lattice(), b.lattice()));
  const auto fa = a.field_storage(), fb = b.field_storage();
  CHECK(std::equal(fa.begin(), fa.end(), fb.begin(), fb.end()));
  // set_field: values in site order, checked whole (a NaN or a negative value changes nothing).
  {
    const auto sites = a.lattice().geo().site_count();
    std::vector<double> values(sites);
    for (std::size_t k = 0; k < sites; ++k) values[k] = 0.5 * static_cast<double>(k % 7);
    a.set_field(values);
    const auto& g = a.lattice().geo();
    CHECK(a.field_storage()[g.index({3, 2})] == values[2 * static_cast<std::size_t>(g.extent(0)) + 3]);
    auto with_nan = values;
    with_nan[11] = std::nan("");
    CHECK_THROWS_AS(a.set_field(with_nan), std::invalid_argument);
    CHECK_THROWS_AS(a.set_field(std::vector<double>(sites - 1, 1.0)), std::invalid_argument);
    CHECK(a.field_storage()[g.real_site(11)] == values[11]);
    // The solver re-reads an edited field whole (its edge halos too): stepping on equals stepping
    // a copy restored from a checkpoint of the edited state (a restore re-reads the field).
    cp::io::checkpoint_archive edited(model::tissue<2>::checkpoint_model());
    a.save(edited);
    model::tissue<2> restored(m.spec);
    restored.load(edited);
    for (int i = 0; i < 3; ++i) a.step(), restored.step();
    const auto fa2 = a.field_storage(), fr = restored.field_storage();
    CHECK(std::equal(fa2.begin(), fa2.end(), fr.begin(), fr.end()));
  }
  // Bad fields are refused with the key.
  using Catch::Matchers::Contains;
  std::string bad = model::to_toml(m);
  bad.replace(bad.find("diffusion = 1.0"), 15, "diffusion = 1e9");
  CHECK_THAT(error_of(bad), Contains("field.diffusion"));
  bad = model::to_toml(m);
  bad.replace(bad.find("{ type = \"Mobile\", lambda"), 17, "{ type = \"Medium\"");
  CHECK_THAT(error_of(bad), Contains("the medium never chemotaxes"));
}

TEST_CASE("tissue: uptake by type (CompuCell3D's Uptake) balances the field's mass exactly", "[model][tissue][uptake]") {
  auto m = model::read_model_file(models / "chemotaxis_2d.toml");
  REQUIRE(m.spec.fields.size() == 1);
  // Without diffusion: a Source site that secretes 1 and takes up min(1, 1 x F) holds exactly 1
  // from the first MCS on (0 + 1 - min(1, 0), then 1 + 1 - min(1, 1)); the medium, taking up,
  // stays at 0.
  auto still = m;
  still.spec.fields.at(0).diffusion = 0, still.spec.fields.at(0).decay = 0;
  still.spec.fields.at(0).uptake = {{"Source", 1.0, 1.0}, {"Medium", 0.3, 0.5}};
  model::tissue<2> s(still.spec);
  std::int64_t medium_sites = 0;
  for (int k = 0; k < 4; ++k) {
    s.step();
    const auto f = s.field_storage();
    s.lattice().for_each_site([&](cp::site_index x) {
      const auto type = s.lattice().type_name(s.lattice().type_of(s.lattice()[x]));
      if (type == "Source") CHECK(f[x] == 1.0);
      else CHECK(f[x] == 0.0);
      if (s.lattice().type_of(s.lattice()[x]) == cp::medium_type) ++medium_sites;
    });
  }
  CHECK(medium_sites > 4 * 6000);
  // With diffusion (one substep: D <= 0.23 in 2D) on a no-flux lattice the total changes by
  // the secretion, minus the decay, minus the uptake read from the field before the MCS.
  auto moving = m;
  moving.spec.fields.at(0).diffusion = 0.2, moving.spec.fields.at(0).decay = 0.01;
  moving.spec.fields.at(0).uptake = {{"Mobile", 0.05, 0.2}, {"Medium", 0.002, 0.01}};
  model::tissue<2> t(moving.spec);
  for (int k = 0; k < 30; ++k) t.step();
  for (int k = 0; k < 5; ++k) {
    // The solver reads the sources after the sweep (and before the rules: none here), so the
    // types are the stepped lattice's and the field values those before the step.
    const std::vector<double> f(t.field_storage().begin(), t.field_storage().end());
    t.step();
    const auto g = t.field_storage();
    double before = 0, after = 0, change = 0;
    t.lattice().for_each_site([&](cp::site_index x) {
      before += f[x];
      after += g[x];
      const auto type = t.lattice().type_name(t.lattice().type_of(t.lattice()[x]));
      change -= 0.01 * f[x];
      if (type == "Source") change += 1.0;
      if (type == "Mobile") change -= std::min(0.05, 0.2 * f[x]);
      if (t.lattice().type_of(t.lattice()[x]) == cp::medium_type) change -= std::min(0.002, 0.01 * f[x]);
    });
    CHECK(after - before == Approx(change).margin(1e-9 * std::fabs(before)));
  }
  // Bad uptakes are refused with the key.
  using Catch::Matchers::Contains;
  auto bad = moving;
  bad.spec.fields.at(0).uptake = {{"Mobile", 0.05, 1.5}};
  CHECK_THAT(error_of(model::to_toml(bad)), Contains("field.uptake[0].relative"));
  bad.spec.fields.at(0).uptake = {{"Nobody", 0.05, 0.5}};
  CHECK_THAT(error_of(model::to_toml(bad)), Contains("field.uptake[0].type"));
  bad.spec.fields.at(0).uptake = {{"Mobile", 0.05, 0.5}, {"Mobile", 0.1, 0.5}};
  CHECK_THAT(error_of(model::to_toml(bad)), Contains("given twice"));
}

TEST_CASE("tissue: cells with compartments (PIF clusters) and internal J are the hand-assembled chain", "[model][tissue][compartments]") {
  // Six two-compartment cells (a Cytoplasm 4 x 6 beside a Nucleus 3 x 6) from a PIF with
  // clusters; J inside a cell from contact.internal (CompuCell3D's ContactInternal), between
  // cells from contact.energies. The tissue's chain is the hand assembly of the same pieces.
  const fs::path dir = fs::temp_directory_path() / "cellpotts-compartments";
  fs::create_directories(dir);
  {
    std::ofstream pif(dir / "cells.piff");
    pif << "Include Clusters\n";
    int id = 1;
    for (int k = 0; k < 6; ++k) {
      const int x0 = 4 + 11 * (k % 3), y0 = 6 + 14 * (k / 3);
      pif << k + 1 << " " << id++ << " Cytoplasm " << x0 << " " << x0 + 3 << " " << y0 << " " << y0 + 5 << " 0 0\n";
      pif << k + 1 << " " << id++ << " Nucleus " << x0 + 4 << " " << x0 + 6 << " " << y0 << " " << y0 + 5 << " 0 0\n";
    }
  }
  const std::string text = R"([model]
name = "compartments"
[potts]
dimensions = [40, 40]
temperature = 8
copy_order = 2
steps = 60
seed = 7
[[cell_types]]
name = "Cytoplasm"
volume = { target = 24, lambda = 2 }
[[cell_types]]
name = "Nucleus"
volume = { target = 18, lambda = 3 }
[contact]
order = 2
energies = [["Medium", "Cytoplasm", 14], ["Medium", "Nucleus", 20], ["Cytoplasm", "Cytoplasm", 10], ["Nucleus", "Nucleus", 16], ["Cytoplasm", "Nucleus", 16]]
internal = [["Cytoplasm", "Nucleus", 3], ["Nucleus", "Nucleus", 2]]
[[initializers]]
kind = "pif"
file = "cells.piff"
)";
  const auto m = model::parse_model_toml(text, "compartments.toml", dir);
  REQUIRE(m.spec.contact_internal.size() == 2);
  model::tissue<2> t(m.spec);
  REQUIRE(t.cell_count() == 12);
  // The hand assembly: the same lattice, J tables, volume constraints and generator.
  cp::lattice<2> lat(cp::geometry<2>({40, 40}, {cp::boundary::bounded, cp::boundary::bounded}));
  const auto cyto = lat.add_type("Cytoplasm"), nucleus = lat.add_type("Nucleus");
  {
    std::ifstream in(dir / "cells.piff");
    (void)cp::io::read_pif(in, "cells.piff", lat);
  }
  cp::interface_energy<2, 2> contact(lat.geo(), lat.type_count());
  contact.set_external(cp::medium_type, cyto, 14), contact.set_external(cp::medium_type, nucleus, 20);
  contact.set_external(cyto, cyto, 10), contact.set_external(nucleus, nucleus, 16), contact.set_external(cyto, nucleus, 16);
  contact.set_internal(cyto, nucleus, 3), contact.set_internal(nucleus, nucleus, 2);
  cp::volume_constraint volume;
  for (std::size_t l = 2; l < lat.label_count(); ++l) {
    const auto type = lat.type_of(static_cast<std::uint16_t>(l));
    volume.set(l, type == cyto ? 2.0 : 3.0, type == cyto ? 24.0 : 18.0);
  }
  cp::hamiltonian<decltype(contact), cp::volume_constraint> h(contact, volume);
  cp::metropolis<decltype(lat), decltype(h)> mc(lat, h, 8.0, 2, cp::auto_sampler(cp::uniform_draws::lanes));
  cp::rng g(7);
  CHECK(same_labels(t.lattice(), lat));
  CHECK(t.total_energy() == Approx(h.total(lat)).epsilon(1e-12));
  for (int i = 0; i < 60; ++i) t.step(), mc.sweep(g);
  CHECK(same_labels(t.lattice(), lat));
  CHECK(t.total_energy() == Approx(h.total(lat)).epsilon(1e-12));
  // Without the internal table the chain differs (the test sees internal J).
  auto plain = m;
  plain.spec.contact_internal.clear();
  model::tissue<2> u(plain.spec);
  for (int i = 0; i < 60; ++i) u.step();
  CHECK_FALSE(same_labels(u.lattice(), lat));
  // Division cuts every compartment: each pair gets half the mother's target.
  model::tissue<2> d(m.spec);
  const auto mother = cellpotts::model::labels_of(d.lattice(), d.lattice().cell_of(2));
  REQUIRE(mother.size() == 2);
  const auto daughter = d.divide(2, model::division_axis::major);
  REQUIRE(daughter);
  CHECK(d.cell_count() == 14);
  for (const auto l : mother) CHECK(d.cell_volume(l).second == (d.lattice().type_of(l) == cyto ? 12.0 : 9.0));
  // A division rule over both compartment types divides each cell once, not once per compartment.
  auto rule = m;
  rule.spec.rules.push_back(model::division_rule{{"Cytoplasm", "Nucleus"}, 10, model::division_axis::major, 1});
  model::tissue<2> r(rule.spec);
  r.step();
  CHECK(r.cell_count() == 24);  // 6 cells of 2 compartments -> 12 cells of 2
  // ContactInternal in CompuCell3D's XML is the same table; its NeighborOrder must be Contact's.
  using Catch::Matchers::Contains;
  const std::string xml_head = R"(<CompuCell3D><Potts><Dimensions x="40" y="40" z="1"/><NeighborOrder>2</NeighborOrder></Potts>
<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="Cytoplasm" TypeId="1"/><CellType TypeName="Nucleus" TypeId="2"/></Plugin>
<Plugin Name="Contact"><Energy Type1="Medium" Type2="Cytoplasm">14</Energy><NeighborOrder>2</NeighborOrder></Plugin>
<Plugin Name="ContactInternal"><Energy Type1="Cytoplasm" Type2="Nucleus">3</Energy>)";
  const std::string xml_tail = "<Steppable Type=\"PIFInitializer\"><PIFName>cells.piff</PIFName></Steppable></CompuCell3D>";
  const auto xml = model::parse_cc3d_xml(xml_head + "<NeighborOrder>2</NeighborOrder></Plugin>" + xml_tail, "c.xml", dir);
  REQUIRE(xml.spec.contact_internal.size() == 1);
  CHECK(xml.spec.contact_internal[0].j == 3.0);
  CHECK(model::to_toml(model::parse_model_toml(model::to_toml(xml), "again.toml", dir)) == model::to_toml(xml));
  CHECK_THAT(xml_error_of(xml_head + "<NeighborOrder>1</NeighborOrder></Plugin>" + xml_tail), Contains("differs from Contact's"));
  std::string bad = text;
  const std::string pair = "[\"Nucleus\", \"Nucleus\", 2]";
  bad.replace(bad.find(pair), pair.size(), "[\"Medium\", \"Nucleus\", 2]");
  CHECK_THAT(error_of(bad), Contains("contact.internal[1]"));
  fs::remove_all(dir);
}

TEST_CASE("tissue: several fields ([[fields]]), each with its sources, uptake and chemotaxis", "[model][tissue][fields]") {
  auto one = model::read_model_file(models / "chemotaxis_2d.toml");
  REQUIRE(one.spec.fields.size() == 1);
  // The attractant twice under two names, the chemotaxis split between them: the same energy
  // change for every copy (lambda/2 + lambda/2 of the same field values), so the same chain.
  auto two = one;
  two.spec.fields.push_back(one.spec.fields[0]);
  two.spec.fields[1].name = "copy";
  for (auto* f : {&two.spec.fields[0], &two.spec.fields[1]}) f->chemotaxis.at(0).lambda = one.spec.fields[0].chemotaxis.at(0).lambda / 2;
  const std::string text = model::to_toml(two);
  CHECK(text.find("[[fields]]") != std::string::npos);
  CHECK(text.find("[field]") == std::string::npos);
  const auto again = model::parse_model_toml(text, "two.toml", models);
  CHECK(model::to_toml(again) == text);
  model::tissue<2> a(one.spec), b(again.spec);
  REQUIRE(b.field_count() == 2);
  CHECK(b.field_index("copy") == 1);
  CHECK_THROWS_AS((void)b.field_index("nothing"), std::invalid_argument);
  // A gradient along x from the start, so that the chemotaxis acts at once.
  const auto& geo = a.lattice().geo();
  std::vector<double> gradient(geo.site_count());
  for (std::size_t k = 0; k < gradient.size(); ++k) gradient[k] = 50.0 - 0.4 * static_cast<double>(k % static_cast<std::size_t>(geo.extent(0)));
  a.set_field(gradient), b.set_field(gradient, 0), b.set_field(gradient, 1);
  for (int i = 0; i < 150; ++i) a.step(), b.step();
  CHECK(same_labels(a.lattice(), b.lattice()));
  const auto fa = a.field_storage(), f0 = b.field_storage(0), f1 = b.field_storage(1);
  CHECK(std::equal(fa.begin(), fa.end(), f0.begin(), f0.end()));
  CHECK(std::equal(fa.begin(), fa.end(), f1.begin(), f1.end()));
  // Without the copy's half the chain differs: the second field's chemotaxis is in the sum.
  auto half = again;
  half.spec.fields[1].chemotaxis.clear();
  model::tissue<2> c(half.spec);
  c.set_field(gradient, 0), c.set_field(gradient, 1);
  for (int i = 0; i < 150; ++i) c.step();
  CHECK_FALSE(same_labels(a.lattice(), c.lattice()));
  // Each field its own sources (no diffusion): after k MCS the Source sites hold k x rate in each.
  auto still = again;
  for (auto& f : still.spec.fields) f.diffusion = 0, f.decay = 0;
  still.spec.fields[1].secretion.at(0).rate = 2.5;
  model::tissue<2> d(still.spec);
  for (int i = 0; i < 4; ++i) d.step();
  d.lattice().for_each_site([&](cp::site_index x) {
    if (d.lattice().type_name(d.lattice().type_of(d.lattice()[x])) != "Source") return;
    CHECK(d.field_storage(0)[x] == 4.0);
    CHECK(d.field_storage(1)[x] == 10.0);
  });
  // A cell's own lambda per field, and every field in the checkpoint.
  const auto mobile = b.lattice()[b.lattice().index({95, 30})];
  REQUIRE(b.lattice().type_name(b.lattice().type_of(mobile)) == "Mobile");
  b.set_cell_chemotaxis(mobile, 80.0, 1);
  CHECK(std::isnan(b.cell_chemotaxis(mobile, 0)));
  CHECK(b.cell_chemotaxis(mobile, 1) == 80.0);
  cp::io::checkpoint_archive saved(model::tissue<2>::checkpoint_model());
  b.save(saved);
  CHECK(saved.has("field.attractant"));
  CHECK(saved.has("field.copy"));
  model::tissue<2> e(again.spec);
  e.load(saved);
  CHECK(e.cell_chemotaxis(mobile, 1) == 80.0);
  for (int i = 0; i < 40; ++i) b.step(), e.step();
  CHECK(same_labels(b.lattice(), e.lattice()));
  const auto g0 = b.field_storage(1), h0 = e.field_storage(1);
  CHECK(std::equal(g0.begin(), g0.end(), h0.begin(), h0.end()));
  // A checkpoint of the one-field model is refused by the two-field one, naming what differs.
  cp::io::checkpoint_archive single(model::tissue<2>::checkpoint_model());
  a.save(single);
  model::tissue<2> f(again.spec);
  CHECK_THROWS_AS(f.load(single), cp::io::io_error);
  // Bad files name the field's key.
  using Catch::Matchers::Contains;
  std::string bad = text;
  bad.replace(bad.find("name = \"copy\""), 13, "name = \"attractant\"");
  CHECK_THAT(error_of(bad), Contains("fields[1].name"));
  CHECK_THAT(error_of(text + "\n[field]\nname = \"x\"\n"), Contains("not both"));
}

TEST_CASE("model file: CompuCell3D's Chemotaxis, DiffusionSolverFE and Secretion read as the TOML field", "[model][model_file]") {
  const auto xml = model::read_model_file(data / "chemotaxis_2d.xml");
  auto toml = model::read_model_file(models / "chemotaxis_2d.toml");
  toml.spec.name = xml.spec.name;
  toml.output = xml.output;
  CHECK(model::to_toml(toml) == model::to_toml(xml));
  using Catch::Matchers::Contains;
  const std::string demo = text_of(data / "chemotaxis_2d.xml");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = demo;
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
  };
  CHECK_THAT(xml_error_of(with("<DecayConstant>0.0005</DecayConstant>", "<DecayConstant>0.0005</DecayConstant><DiffusionCoefficient CellType=\"Source\">0</DiffusionCoefficient>")),
             Contains("<DiffusionCoefficient>: not supported inside <DiffusionData>"));
  CHECK_THAT(xml_error_of(with("<ChemicalField Name=\"attractant\">", "<ChemicalField Name=\"other\">")),
             Contains("<ChemicalField>: the field \"other\" is not solved by DiffusionSolverFE (it solves \"attractant\")"));
  CHECK_THAT(xml_error_of(with("<NeighborOrder>2</NeighborOrder>\n    </Plugin>", "<Depth>2</Depth>\n    </Plugin>")),
             Contains("<Depth>: not supported inside <Plugin>"));
  CHECK_THAT(xml_error_of(with("Lambda=\"50\"", "Lambda=\"fifty\"")), Contains("Lambda = \"fifty\" is not a finite number"));
  // Two DiffusionFields: each plugin's entries go to the field they name.
  const std::string second_field =
      "<DiffusionField Name=\"repellent\"><DiffusionData><FieldName>repellent</FieldName><DiffusionConstant>0.1</DiffusionConstant>"
      "</DiffusionData></DiffusionField>\n    </Steppable>";
  std::string two = with("</DiffusionField>\n    </Steppable>", "</DiffusionField>\n" + second_field);
  two.replace(two.find("</ChemicalField>"), 16,
              "</ChemicalField><ChemicalField Name=\"repellent\"><ChemotaxisByType Type=\"Mobile\" Lambda=\"-30\"/></ChemicalField>");
  two.replace(two.find("<Plugin Name=\"Chemotaxis\">"), 26,
              "<Plugin Name=\"Secretion\"><Field Name=\"repellent\"><Secretion Type=\"Mobile\">0.2</Secretion></Field></Plugin>\n"
              "<Plugin Name=\"Chemotaxis\">");
  const auto fields2 = model::parse_cc3d_xml(two, "two.xml", data.string());
  REQUIRE(fields2.spec.fields.size() == 2);
  CHECK(fields2.spec.fields[0].name == "attractant");
  CHECK(fields2.spec.fields[0].chemotaxis.at(0).lambda == 50);
  CHECK(fields2.spec.fields[0].secretion.at(0).type == "Source");
  CHECK(fields2.spec.fields[1].name == "repellent");
  CHECK(fields2.spec.fields[1].diffusion == 0.1);
  CHECK(fields2.spec.fields[1].chemotaxis.at(0).lambda == -30);
  CHECK(fields2.spec.fields[1].secretion.at(0).type == "Mobile");
  CHECK(model::to_toml(model::parse_model_toml(model::to_toml(fields2), "two.toml", data.string())) == model::to_toml(fields2));
  CHECK_THAT(xml_error_of(with("</DiffusionField>\n    </Steppable>", "</DiffusionField>\n" +
                                   std::string("<DiffusionField Name=\"attractant\"><DiffusionData><FieldName>attractant</FieldName></DiffusionData></DiffusionField></Steppable>"))),
             Contains("the diffusion field \"attractant\" is given twice"));
  // <Uptake> in SecretionData: read, written out as the TOML field's uptake, read back the same.
  const std::string uptake = "<Secretion Type=\"Source\">1.0</Secretion>";
  const auto with_uptake = model::parse_cc3d_xml(
      with(uptake, uptake + "<Uptake Type=\"Mobile\" MaxUptake=\"0.5\" RelativeUptakeRate=\"0.1\"/><Uptake Type=\"Medium\" MaxUptake=\"0.01\"/>"),
      "m.xml", data.string());
  REQUIRE(with_uptake.spec.fields.at(0).uptake.size() == 2);
  CHECK(with_uptake.spec.fields.at(0).uptake[0].type == "Mobile");
  CHECK(with_uptake.spec.fields.at(0).uptake[0].max == 0.5);
  CHECK(with_uptake.spec.fields.at(0).uptake[0].relative == 0.1);
  CHECK(with_uptake.spec.fields.at(0).uptake[1].relative == 0.0);  // CompuCell3D's default: no uptake at all
  const auto again = model::parse_model_toml(model::to_toml(with_uptake), "again.toml", data.string());
  CHECK(model::to_toml(again) == model::to_toml(with_uptake));
  CHECK_THAT(xml_error_of(with(uptake, uptake + "<Uptake Type=\"Mobile\" MaxUptake=\"0.5\" MichaelisMentenCoef=\"2\"/>")),
             Contains("MichaelisMentenCoef"));
  CHECK_THAT(xml_error_of(with(uptake, uptake + "<Uptake Type=\"Mobile\" MaxUptake=\"-1\"/>")), Contains("uptake[0].max"));
}

TEST_CASE("tissue: the Act model (Artistoo's conventions); its activities are in the checkpoint", "[model][tissue]") {
  const auto m = model::read_model_file(models / "act_cell_2d.toml");
  CHECK(m.spec.copy_order == 2);  // conventions = "artistoo": Moore everywhere
  CHECK(m.spec.contact_order == 2);
  CHECK(m.spec.surface_order == 2);
  CHECK(m.spec.types.at(0).lambda_act == 300);
  model::tissue<2> a(m.spec);
  for (int i = 0; i < 60; ++i) a.step();
  cp::io::checkpoint_archive saved(model::tissue<2>::checkpoint_model());
  a.save(saved);
  model::tissue<2> b(m.spec);
  b.load(saved);
  for (int i = 0; i < 60; ++i) a.step(), b.step();
  CHECK(same_labels(a.lattice(), b.lattice()));
  // The cell moves: its centre leaves the start by more than a few sites in 120 MCS.
  const auto c = a.lattice().center_of_mass(static_cast<cp::lattice<2>::label_type>(2));
  CHECK(std::hypot(c[0] - 99.5, c[1] - 99.5) > 2.0);
}

TEST_CASE("model file: what the fuzzers found — an empty list of tables, names that no file can hold", "[model][model_file][fuzz]") {
  using Catch::Matchers::Contains;
  // fuzz_model_toml: a field without secretion was written back as `secretion = []`, which the
  // reader then refused (an empty array is no array of tables): the resolved form must read back.
  const auto m = model::read_model_file(models / "chemotaxis_2d.toml", {"field.secretion=[]"});
  CHECK(m.spec.fields.at(0).secretion.empty());
  CHECK(model::to_toml(model::parse_model_toml(model::to_toml(m), "again.toml", ".")) == model::to_toml(m));
  // fuzz_cc3d_xml: a TypeName of bytes that are not UTF-8 was accepted and written into TOML it
  // could not parse. Names are now letters, digits, '_', '-', '.' (they are CSV columns too).
  const std::string demo = text_of(data / "cellsort_2D.xml");
  std::string bad = demo;
  bad.replace(bad.find("TypeName=\"Condensing\""), 21, "TypeName=\"Cond\xff\xfe\"");
  CHECK_THAT(xml_error_of(bad), Contains("cell_types[0].name: \"Cond??\" is not allowed: letters, digits, '_', '-' and '.' only"));
  bad = demo;
  bad.replace(bad.find("TypeName=\"Condensing\""), 21, "TypeName=\"Cond,ensing\"");
  CHECK_THAT(xml_error_of(bad), Contains("is not allowed: letters, digits"));
}
