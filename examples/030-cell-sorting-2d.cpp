// Cell sorting (Graner & Glazier 1992) written with the public API only: the cellsort_2D blob
// of two cell types in medium (CompuCell3D's demo: BlobInitializer, J table, T, V, λ), with a
// surface constraint, run by the driver with observers: every 100 MCS the like–like share of
// cell–cell contacts is written, and a .vti frame (ParaView: sorting.pvd) and a PNG frame.
//
// With the usual J table (Condensing–Condensing 2 < Condensing–NonCondensing 11 < NonCondensing–
// NonCondensing 16 = Medium–cell 16) the Condensing ("dark") cells gather inside and the
// NonCondensing ("light") ones envelop them: the like–like share rises from its random start
// to a plateau, and Condensing cells lose their contact with the medium.
//
// --dim 3 runs the same in 3D: a 40³ lattice, a blob of radius 16 of 5³ cubes (V = 125); the
// PNG frame is the section through the middle.
//
// usage: 030-cell-sorting-2d [--dim 2|3] [--mcs N] [--seed S] [--out DIR] [--every K] [--surface-lambda X]
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/io/lattice_image.hpp"
#include "cellpotts/io/snapshot.hpp"
#include "cellpotts/io/vti.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "cellpotts/run/driver.hpp"

namespace cp = cellpotts;
namespace fs = std::filesystem;

namespace {

struct contacts {
  double like = 0, unlike = 0, condensing_medium = 0, noncondensing_medium = 0;
};

// Face contacts between sites of different labels, by the types on both sides.
template <class Lattice>
contacts count_contacts(const Lattice& lat, cp::type_id cond) {
  contacts c;
  lat.for_each_site([&](cp::site_index s) {
    for (const auto& o : cp::stencil<Lattice::dimension, 1>) {
      const auto n = lat[static_cast<cp::site_index>(static_cast<std::int64_t>(s) + lat.geo().linear_offset(o))];
      const auto l = lat[s];
      if (n == l || n == Lattice::outside) continue;
      const bool lc = lat.cell_of(l) != cp::environment, nc = lat.cell_of(n) != cp::environment;
      if (lc && nc) (lat.type_of(l) == lat.type_of(n) ? c.like : c.unlike) += 0.5;  // each pair seen twice
      else if (lc) (lat.type_of(l) == cond ? c.condensing_medium : c.noncondensing_medium) += 1;
    }
  });
  return c;
}

template <std::size_t Dim>
int run(long mcs, long seed, long every, double surface_lambda, const std::string& out) {
  cp::rng g(static_cast<std::uint64_t>(seed));
  cp::model::cell_sorting_params params = Dim == 2 ? cp::model::cell_sorting_params{} : cp::model::cellsort_3d_params();
  if constexpr (Dim == 3) params.extent = 40, params.radius = 16;
  auto s = cp::model::make_cell_sorting<Dim>(params, g);
  // The surface constraint holds every cell near the surface of its initial 5 × 5 square (5³
  // cube), counted over neighbour order 2 (in 2D the Moore neighbourhood, as Artistoo counts a
  // perimeter: 76 pairs), so that cells stay compact while they move.
  cp::surface_constraint<Dim, 2> surface(s.lat);
  for (std::size_t l = 2; l < s.lat.label_count(); ++l) surface.set(l, surface_lambda, 0);
  surface.recount(s.lat);
  for (std::size_t l = 2; l < s.lat.label_count(); ++l) surface.set_target(l, static_cast<double>(surface.surface(l)));
  cp::hamiltonian<decltype(s.contact), cp::volume_constraint, cp::surface_constraint<Dim, 2>> h(s.contact, s.volume, surface);
  cp::metropolis<decltype(s.lat), decltype(h)> mc(s.lat, h, params.temperature, params.order);
  cp::run::sweeper stepper(mc, g);

  fs::create_directories(fs::path(out) / "frames");
  std::ofstream table(fs::path(out) / "contacts.csv");
  table << "mcs,like_share,condensing_medium,noncondensing_medium\n";
  std::vector<std::pair<double, std::string>> frames;
  auto record = [&](const auto&, std::uint64_t t) {
    const auto c = count_contacts(s.lat, s.condensing);
    table << t << ',' << c.like / (c.like + c.unlike) << ',' << c.condensing_medium << ',' << c.noncondensing_medium << '\n';
  };
  auto frame = [&](const auto&, std::uint64_t t) {
    const std::string name = "frames/mcs_" + std::to_string(t);
    std::ofstream(fs::path(out) / (name + ".vti"), std::ios::binary) << cp::io::vti_of(s.lat, {}, t, "cell sorting", {true, true, true});
    frames.emplace_back(static_cast<double>(t), name + ".vti");
    // A PNG frame (in 3D the section z = middle), coloured by type, cell borders, a legend.
    const auto img = cp::io::render(s.lat, {cp::io::view_kind::frame, -1, cp::io::colour_mode::type, 4, true, true});
    cp::io::write_png(fs::path(out) / (name + ".png"), img.width, img.height, img.pixels, "cellpotts cell sorting, MCS " + std::to_string(t));
  };
  record(stepper, 0);
  frame(stepper, 0);
  cp::run::run_until(stepper, static_cast<std::uint64_t>(mcs), cp::run::on(cp::run::every{static_cast<std::uint64_t>(every)}, record),
                     cp::run::on(cp::run::every{static_cast<std::uint64_t>(every) * 10}, frame));
  std::ofstream(fs::path(out) / "sorting.pvd") << cp::io::pvd_of(frames);
  const auto c = count_contacts(s.lat, s.condensing);
  std::printf("cell sorting (%zuD): %zu cells, %ld MCS; like-like share of cell-cell contacts %.3f; contacts with medium: Condensing %g, NonCondensing %g\n",
              Dim, s.cells, mcs, c.like / (c.like + c.unlike), c.condensing_medium, c.noncondensing_medium);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  long mcs = 10000, seed = 1, every = 100, dim = 2;
  double surface_lambda = 0.2;
  std::string out = "cell-sorting";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--mcs") mcs = std::stol(v);
    else if (a == "--seed") seed = std::stol(v);
    else if (a == "--out") out = v;
    else if (a == "--every") every = std::stol(v);
    else if (a == "--surface-lambda") surface_lambda = std::stod(v);
    else if (a == "--dim") dim = std::stol(v);
    else return std::fprintf(stderr, "unknown option %s\n", a.c_str()), 2;
  }
  if (dim == 2) return run<2>(mcs, seed, every, surface_lambda, out);
  if (dim == 3) return run<3>(mcs, seed, every, surface_lambda, out);
  return std::fprintf(stderr, "--dim: 2 or 3\n"), 2;
}
