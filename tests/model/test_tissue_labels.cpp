// The tissue's label width (model/tissue.hpp, potts.label_bits): 16-bit labels hold 65 534
// cells, 32-bit ones more. The automatic width is checked against the initialisers' own cell
// counts at the threshold; the two widths give the same run (labels, counts, energy, field)
// serially, in blocks and on the parallel sweep; a full 16-bit tissue refuses a new cell or a
// division with an error naming the key, its lattice unchanged.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/mc/samplers.hpp"
#include "cellpotts/model/model_file.hpp"
#include "cellpotts/model/tissue.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;
namespace model = cellpotts::model;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

/// A one-type tissue on `dims` whose initialiser is `init` (TOML keys of one [[initializers]]).
std::string tissue_text(const std::string& dims, const std::string& init, const std::string& potts_extra = "") {
  return "[model]\nname = \"labels\"\n\n[potts]\ndimensions = " + dims + "\ntemperature = 10\ncopy_order = 2\nsteps = 100\n" + potts_extra +
         "\n[[cell_types]]\nname = \"A\"\nvolume = { target = 4, lambda = 2 }\n\n"
         "[contact]\norder = 2\nenergies = [[\"Medium\", \"A\", 10], [\"A\", \"A\", 4]]\n\n[[initializers]]\n" + init;
}
model::tissue_spec spec_of(const std::string& text) { return model::parse_model_toml(text, "labels.toml", ".").spec; }

/// Every site's label, as integers (any width).
template <class Tissue>
std::vector<std::uint32_t> labels_of(const Tissue& t) {
  std::vector<std::uint32_t> out;
  t.lattice().for_each_site([&](cp::site_index s) { out.push_back(t.lattice()[s]); });
  return out;
}

/// A model with every term a tissue has: surface, connectivity, a field with secretion, uptake and
/// chemotaxis, growth and division.
std::string busy_model(const std::string& dims, const std::string& box_max, const std::string& potts_extra) {
  return "[model]\nname = \"busy\"\n\n[potts]\ndimensions = " + dims + "\ntemperature = 10\ncopy_order = 2\nsteps = 1000\n" + potts_extra + R"(
[[cell_types]]
name = "A"
volume = { target = 20, lambda = 2 }
surface = { target = 18, lambda = 0.5 }
connected = true

[[cell_types]]
name = "B"
volume = { target = 20, lambda = 2 }

[contact]
order = 2
energies = [["Medium", "A", 10], ["Medium", "B", 12], ["A", "A", 4], ["B", "B", 6], ["A", "B", 8]]

[field]
name = "signal"
diffusion = 0.1
decay = 0.01
secretion = [{ type = "A", rate = 0.5 }]
uptake = [{ type = "B", max = 0.2, relative = 0.1 }]
chemotaxis = [{ type = "B", lambda = 50 }]

[[rules]]
kind = "growth"
types = ["A"]
rate = 0.1

[[rules]]
kind = "division"
types = ["A"]
volume = 26

[[initializers]]
kind = "uniform"
box_min = )" + std::string(dims.find(',') == dims.rfind(',') ? "[2, 2]" : "[2, 2, 2]") + "\nbox_max = " + box_max +
         "\nwidth = 4\ntypes = [\"A\", \"B\"]\n";
}

/// Runs `mcs` MCS of `spec` with 16- and with 32-bit labels: the same labels, counts, energy and field.
template <std::size_t Dim>
void same_run_both_widths(model::tissue_spec spec, int mcs) {
  spec.label_bits = 16;
  model::tissue<Dim, std::uint16_t> narrow(spec);
  spec.label_bits = 32;
  model::tissue<Dim, std::uint32_t> wide(spec);
  REQUIRE(labels_of(narrow) == labels_of(wide));
  const auto start = labels_of(narrow);
  for (int i = 0; i < mcs; ++i) narrow.step(), wide.step();
  CHECK(labels_of(narrow) != start);  // the run moved
  CHECK(labels_of(narrow) == labels_of(wide));
  CHECK(narrow.cell_count() == wide.cell_count());
  CHECK(narrow.counts().attempts == wide.counts().attempts);
  CHECK(narrow.counts().accepted == wide.counts().accepted);
  CHECK(narrow.total_energy() == wide.total_energy());
  if (narrow.field_count() > 0) {
    const auto a = narrow.field_storage(0), b = wide.field_storage(0);
    CHECK(std::vector<double>(a.begin(), a.end()) == std::vector<double>(b.begin(), b.end()));
  }
}

}  // namespace

TEST_CASE("tissue: the automatic label width is 32 exactly when the initialisers place more than 65 534 cells", "[model][tissue][labels]") {
  // Uniform boxes, counted as the initialiser lays them: 2 x 32 767 = 65 534 cells fit 16 bits, 3 x 21 845 = 65 535 do not.
  const auto fits = spec_of(tissue_text("[4, 32800]", "kind = \"uniform\"\nbox_min = [0, 0]\nbox_max = [2, 32767]\nwidth = 1\ntypes = [\"A\"]\n"));
  const auto over = spec_of(tissue_text("[4, 32800]", "kind = \"uniform\"\nbox_min = [0, 0]\nbox_max = [3, 21845]\nwidth = 1\ntypes = [\"A\"]\n"));
  CHECK(model::label_bits_of(fits) == 16);
  CHECK(model::label_bits_of(over) == 32);
  model::tissue<2> full(fits);
  CHECK(full.cell_count() == 65534);
  model::tissue<2, std::uint32_t> many(over);
  CHECK(many.cell_count() == 65535);
  CHECK_THROWS_WITH(model::tissue<2>(over), Contains("potts.label_bits") && Contains("more than 65 534 cells"));
  auto forced = over;
  forced.label_bits = 16;  // asked for explicitly: the initialiser runs out of labels, named
  CHECK_THROWS_WITH(model::tissue<2>(forced), Contains("potts.label_bits") && Contains("set potts.label_bits = 32"));
  using wide_2d = model::tissue<2, std::uint32_t>;
  CHECK_THROWS_WITH(wide_2d(forced), Contains("asks for 16-bit labels"));
  // Uniform boxes with gaps, in 3D.
  CHECK(model::label_bits_of(spec_of(tissue_text("[130, 130, 130]", "kind = \"uniform\"\nbox_min = [0, 0, 0]\nbox_max = [130, 130, 130]\nwidth = 2\ngap = 1\ntypes = [\"A\"]\n"))) == 32);
  CHECK(model::label_bits_of(spec_of(tissue_text("[120, 120, 120]", "kind = \"uniform\"\nbox_min = [0, 0, 0]\nbox_max = [120, 120, 120]\nwidth = 2\ngap = 1\ntypes = [\"A\"]\n"))) == 16);

  // Blobs: the decision at the threshold agrees with the cells the initialiser makes (radius
  // about sqrt(65 534 / pi) = 144.4 for cells of one site; off-centre, and with gaps in 3D).
  bool saw_narrow = false, saw_wide = false;
  for (double r = 143.9; r < 145.0; r += 0.1) {
    const std::string blob = "kind = \"blob\"\nradius = " + std::to_string(r) + "\ncentre = [150.5, 149]\nwidth = 1\ntypes = [\"A\"]\n";
    auto s = spec_of(tissue_text("[300, 300]", blob));
    const int automatic = model::label_bits_of(s);
    s.label_bits = 32;
    const auto made = model::tissue<2, std::uint32_t>(s).cell_count();
    CHECK(automatic == (made > 65534 ? 32 : 16));
    (made > 65534 ? saw_wide : saw_narrow) = true;
  }
  CHECK((saw_narrow && saw_wide));  // the radii straddle the threshold
  for (double r : {60.0, 90.0}) {
    const std::string blob = "kind = \"blob\"\nradius = " + std::to_string(r) + "\nwidth = 2\ngap = 1\ntypes = [\"A\"]\n";
    auto s = spec_of(tissue_text("[200, 200, 200]", blob));
    const int automatic = model::label_bits_of(s);
    s.label_bits = 32;
    CHECK(automatic == (model::tissue<3, std::uint32_t>(s).cell_count() > 65534 ? 32 : 16));
  }
  // A PIF's lines bound its cells.
  const fs::path pif = fs::temp_directory_path() / "cellpotts_labels_test.pif";
  {
    std::ofstream out(pif);
    for (int i = 0; i < 65535; ++i) out << i + 1 << " A " << i % 256 << " " << i % 256 << " " << i / 256 << " " << i / 256 << " 0 0\n";
  }
  CHECK(model::label_bits_of(spec_of(tissue_text("[256, 256]", "kind = \"pif\"\nfile = \"" + pif.string() + "\"\n"))) == 32);
  fs::remove(pif);

  // The key itself: 16, 32 or 0; written out resolved.
  CHECK_THROWS_WITH(spec_of(tissue_text("[20, 20]", "kind = \"uniform\"\nbox_min = [0, 0]\nbox_max = [20, 20]\ntypes = [\"A\"]\n", "label_bits = 24\n")),
                    Contains("potts.label_bits: 24 is not allowed: 16, 32 or 0 (automatic)"));
  model::model_file written;
  written.spec = over;
  CHECK_THAT(model::to_toml(written), Contains("label_bits = 32"));
  written.spec = fits;
  CHECK_THAT(model::to_toml(written), Contains("label_bits = 16"));
}

TEST_CASE("tissue: a full 16-bit tissue refuses a new cell and a division by name, its lattice unchanged", "[model][tissue][labels]") {
  model::tissue<2> full(spec_of(tissue_text("[4, 32800]", "kind = \"uniform\"\nbox_min = [0, 0]\nbox_max = [2, 32767]\nwidth = 1\ntypes = [\"A\"]\n")));
  const auto before = labels_of(full);
  CHECK_THROWS_WITH(full.new_cell("A"), Contains("every 16-bit label is in use") && Contains("potts.label_bits = 32"));
  CHECK_THROWS_WITH(full.divide(2, model::division_axis::random), Contains("tissue::divide: every 16-bit label is in use"));
  CHECK(labels_of(full) == before);
  CHECK(full.cell_count() == 65534);
  full.remove(7);  // a freed label is taken again
  CHECK(full.new_cell("A") == 7);
}

TEST_CASE("tissue: 16- and 32-bit labels give the same run, serial, in blocks and parallel", "[model][tissue][labels]") {
  SECTION("2D, every term") {
    same_run_both_widths<2>(spec_of(busy_model("[60, 60]", "[58, 58]", "")), 120);
    same_run_both_widths<2>(spec_of(busy_model("[60, 60]", "[58, 58]", "sampler = \"uniform\"\n")), 60);
  }
  SECTION("2D, the parallel sweep on 2 threads") {
    same_run_both_widths<2>(spec_of(busy_model("[80, 80]", "[78, 78]", "threads = 2\nsubdomains = 4\n")), 80);
  }
  SECTION("3D beyond the uniform sampler's cached size (blocks)") {
    const auto s = spec_of(busy_model("[66, 66, 66]", "[30, 30, 30]", "sampler = \"uniform\"\n"));
    REQUIRE(model::tissue<3>(s).lattice().geo().storage_size() > cp::uniform_sampler::cached_sites);
    same_run_both_widths<3>(s, 6);
  }
  SECTION("3D whose 32-bit labels exceed 512 KB and 16-bit ones do not (one uniform sampler path for both)") {
    const auto s = spec_of(busy_model("[56, 56, 56]", "[30, 30, 30]", "sampler = \"uniform\"\n"));
    const auto storage = model::tissue<3>(s).lattice().geo().storage_size();
    REQUIRE(storage * 2 <= 512 * 1024);
    REQUIRE(storage * 4 > 512 * 1024);
    same_run_both_widths<3>(s, 6);
  }
}

TEST_CASE("tissue: more than 65 534 cells on 32-bit labels; their checkpoint resumes to the same lattice", "[model][tissue][labels]") {
  auto spec = spec_of(tissue_text("[600, 600]", "kind = \"uniform\"\nbox_min = [0, 0]\nbox_max = [600, 600]\nwidth = 2\ntypes = [\"A\"]\n"));
  REQUIRE(model::label_bits_of(spec) == 32);
  using wide = model::tissue<2, std::uint32_t>;
  wide a(spec);
  CHECK(a.cell_count() == 90000);
  for (int i = 0; i < 2; ++i) a.step();
  cp::io::checkpoint_archive saved(wide::checkpoint_model());
  a.save(saved);
  wide b(spec);
  b.load(saved);
  for (int i = 0; i < 2; ++i) a.step(), b.step();
  CHECK(labels_of(a) == labels_of(b));
  CHECK(a.cell_count() > 80000);  // most cells of 4 sites live through 4 MCS at T = 10
  std::uint32_t highest = 0;
  for (auto l : labels_of(a)) highest = std::max(highest, l);
  CHECK(highest > 65535);  // labels beyond 16 bits are on the lattice
  model::tissue<2> narrow_spec_check(spec_of(tissue_text("[20, 20]", "kind = \"uniform\"\nbox_min = [0, 0]\nbox_max = [20, 20]\ntypes = [\"A\"]\n")));
  cp::io::checkpoint_archive small(model::tissue<2>::checkpoint_model());
  narrow_spec_check.save(small);
  CHECK_THROWS(b.load(small));  // another lattice (and label width): refused
}
