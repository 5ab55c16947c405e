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
// Every --checkpoint-every MCS the whole state goes to DIR/checkpoint.bin through the generic
// checkpoint sections (io/model_state.hpp); after a kill, `--resume DIR` continues the run and
// its outputs are those of an uninterrupted one, byte for byte.
//
// usage: 030-cell-sorting-2d [--dim 2|3] [--mcs N] [--seed S] [--out DIR] [--every K] [--surface-lambda X]
//                            [--checkpoint-every K]
//        030-cell-sorting-2d --resume DIR
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/lattice/contacts.hpp"
#include "cellpotts/io/lattice_image.hpp"
#include "cellpotts/io/model_state.hpp"
#include "cellpotts/io/png.hpp"
#include "cellpotts/io/trajectory.hpp"
#include "cellpotts/io/vti.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "cellpotts/run/driver.hpp"
#include "command_line.hpp"

namespace cp = cellpotts;
namespace fs = std::filesystem;

namespace {

struct contacts {
  double like = 0, unlike = 0, condensing_medium = 0, noncondensing_medium = 0;
};

// Face contacts between cells, by the types on both sides (lattice/contacts.hpp, CompuCell3D's
// NeighborTracker semantics: a bond is a shared pixel side).
template <class Lattice>
contacts count_contacts(const Lattice& lat, cp::type_id cond, cp::type_id noncond) {
  const auto m = cp::contact_bonds_by_type(lat);
  const std::size_t n = lat.type_count(), c = cp::index_of(cond), nc = cp::index_of(noncond), med = cp::index_of(cp::medium_type);
  return {static_cast<double>(m[c * n + c] + m[nc * n + nc]), static_cast<double>(m[c * n + nc]),
          static_cast<double>(m[c * n + med]), static_cast<double>(m[nc * n + med])};
}

struct options {
  long dim = 2, mcs = 10000, seed = 1, every = 100, checkpoint_every = 1000;
  double surface_lambda = 0.2;
  std::string out = "cell-sorting";
};

// What the run writes besides the model's state and its table (a resumable observer with a
// section of its own): the frames so far and the options (a resumed run takes them from here).
struct output_state {
  std::vector<std::uint64_t> frames;
};

template <std::size_t Dim>
int run(options opt, bool resume) {
  const fs::path out = opt.out, checkpoint = out / "checkpoint.bin";
  const cp::io::folder_lock lock(out);  // one process per output folder
  const std::string model_name = "cell-sorting-" + std::to_string(Dim) + "d";
  std::optional<cp::io::checkpoint_archive> saved;
  output_state state;
  if (resume && fs::exists(out / "contacts.csv")) {  // finished: contacts.csv is written last
    std::printf("%s: the run is complete; nothing to resume\n", out.string().c_str());
    return 0;
  }
  if (resume) {
    saved = cp::io::read_checkpoint(checkpoint, model_name);
    auto r = saved->read("example");
    opt.mcs = r.get<long>(), opt.seed = r.get<long>(), opt.every = r.get<long>(), opt.checkpoint_every = r.get<long>();
    opt.surface_lambda = r.get<double>();
    state.frames = r.get_vector<std::uint64_t>();
    r.finish();
  } else if (fs::exists(checkpoint) || fs::exists(out / "contacts.csv")) {
    throw cp::io::io_error(out.string() + ": already holds a run (--resume " + out.string() + " continues it)");
  }

  // The model, built from the options alone; a resumed run then loads its state over it.
  cp::rng g(static_cast<std::uint64_t>(opt.seed));
  cp::model::cell_sorting_params params = Dim == 2 ? cp::model::cell_sorting_params{} : cp::model::cellsort_3d_params();
  if constexpr (Dim == 3) params.extent = 40, params.radius = 16;
  auto s = cp::model::make_cell_sorting<Dim>(params, g);
  // The surface constraint holds every cell near the surface of its initial 5 × 5 square (5³
  // cube), counted over neighbour order 2 (in 2D the Moore neighbourhood, as Artistoo counts a
  // perimeter: 76 pairs), so that cells stay compact while they move.
  cp::surface_constraint<Dim, 2> surface(s.lat);
  for (std::size_t l = 2; l < s.lat.label_count(); ++l) surface.set(l, opt.surface_lambda, 0);
  surface.recount(s.lat);
  for (std::size_t l = 2; l < s.lat.label_count(); ++l) surface.set_target(l, static_cast<double>(surface.surface(l)));
  cp::hamiltonian<decltype(s.contact), cp::volume_constraint, cp::surface_constraint<Dim, 2>> h(s.contact, s.volume, surface);
  cp::metropolis<decltype(s.lat), decltype(h)> mc(s.lat, h, params.temperature, params.order);
  std::uint64_t start = 0;
  cp::sweep_counts counts{};
  if (saved) {  // the order of io/model_state.hpp: sweep, lattice, terms, then the rest
    cp::io::load_sweep(*saved, mc);
    cp::io::load_lattice(*saved, s.lat);
    cp::io::load_terms(*saved, h, s.lat);
    cp::io::load_generator(*saved, "rng", g);
    std::tie(start, counts) = cp::io::load_counters<cp::sweep_counts>(*saved);
  }
  cp::run::sweeper stepper(mc, g, start);

  fs::create_directories(out / "frames");
  cp::io::trajectory_file table(out / "contacts.csv.part");
  auto record = [&](const auto&, std::uint64_t t) {
    const auto c = count_contacts(s.lat, s.condensing, s.noncondensing);
    char row[160];
    std::snprintf(row, sizeof row, "%llu,%g,%g,%g\n", static_cast<unsigned long long>(t), c.like / (c.like + c.unlike),
                  c.condensing_medium, c.noncondensing_medium);
    table.write(row);
  };
  auto frame = [&](const auto&, std::uint64_t t) {
    const std::string name = "frames/mcs_" + std::to_string(t);
    cp::io::write_file_atomically(out / (name + ".vti"), cp::io::vti_of(s.lat, {}, t, "cell sorting", {true, true, true}));
    state.frames.push_back(t);
    // A PNG frame (in 3D the section z = middle), coloured by type, cell borders, a legend.
    const auto img = cp::io::render(s.lat, {cp::io::view_kind::frame, -1, cp::io::colour_mode::type, 4, true, true});
    cp::io::write_png(out / (name + ".png"), img.width, img.height, img.pixels, "cellpotts cell sorting, MCS " + std::to_string(t));
  };
  // A checkpoint: the table's rows on disk first (save_observer syncs it), then the state that
  // continues after them.
  auto save = [&](const auto&, std::uint64_t t) {
    cp::io::checkpoint_archive a(model_name);
    cp::io::save_observer(a, "observer.contacts", table);
    cp::io::save_sweep(a, mc);
    cp::io::save_lattice(a, s.lat);
    cp::io::save_terms(a, h, s.lat);
    cp::io::save_generator(a, "rng", g);
    auto total = counts;
    total += stepper.counts();
    cp::io::save_counters(a, t, total);
    auto& w = a.add("example");
    w.put(opt.mcs), w.put(opt.seed), w.put(opt.every), w.put(opt.checkpoint_every), w.put(opt.surface_lambda);
    w.put_vector(state.frames);
    cp::io::write_checkpoint(checkpoint, a);
  };
  if (saved) {
    cp::io::load_observer(*saved, "observer.contacts", table);
  } else {
    table.start();
    table.write("mcs,like_share,condensing_medium,noncondensing_medium\n");
    record(stepper, 0);
    frame(stepper, 0);
  }
  const auto k = static_cast<std::uint64_t>(opt.every);
  cp::run::run_until(stepper, static_cast<std::uint64_t>(opt.mcs), cp::run::on(cp::run::every{k}, record),
                     cp::run::on(cp::run::every{k * 10}, frame),
                     cp::run::on(cp::run::every{static_cast<std::uint64_t>(opt.checkpoint_every)}, save));
  std::vector<std::pair<double, std::string>> series;
  for (const auto t : state.frames) series.emplace_back(static_cast<double>(t), "frames/mcs_" + std::to_string(t) + ".vti");
  cp::io::write_file_atomically(out / "sorting.pvd", cp::io::pvd_of(series));
  table.finish(out / "contacts.csv");
  const auto c = count_contacts(s.lat, s.condensing, s.noncondensing);
  std::printf("cell sorting (%zuD): %zu cells, %ld MCS%s; like-like share of cell-cell contacts %.3f; contacts with medium: Condensing %g, NonCondensing %g\n",
              Dim, s.cells, opt.mcs, resume ? (" (resumed at MCS " + std::to_string(start) + ")").c_str() : "",
              c.like / (c.like + c.unlike), c.condensing_medium, c.noncondensing_medium);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  options opt;
  std::optional<std::string> resume;
  try {
    std::string resume_dir;
    example::command_line cl("030-cell-sorting-2d", "Graner-Glazier cell sorting (CompuCell3D's cellsort demo), resumable");
    cl.option("--dim", opt.dim, "2 or 3").option("--mcs", opt.mcs, "Monte Carlo steps").option("--seed", opt.seed, "random seed")
        .option("--out", opt.out, "output folder").option("--every", opt.every, "a contacts row every K MCS (a frame every 10 K)")
        .option("--surface-lambda", opt.surface_lambda, "lambda of the surface constraint")
        .option("--checkpoint-every", opt.checkpoint_every, "a checkpoint every K MCS")
        .option("--resume", resume_dir, "continue the run in this folder");
    if (!cl.parse(argc, argv)) return cl.exit_code();
    if (!resume_dir.empty()) resume = resume_dir;
    if (opt.mcs < 0 || opt.every < 1 || opt.checkpoint_every < 1) return std::fprintf(stderr, "--mcs >= 0, --every and --checkpoint-every >= 1\n"), 2;
    if (resume) {
      // The folder's checkpoint says which dimension and options the run had.
      opt.out = *resume;
      const auto a = cp::io::read_checkpoint(fs::path(*resume) / "checkpoint.bin");
      opt.dim = a.model() == "cell-sorting-3d" ? 3 : 2;
    }
    if (opt.dim == 2) return run<2>(opt, resume.has_value());
    if (opt.dim == 3) return run<3>(opt, resume.has_value());
    return std::fprintf(stderr, "--dim: 2 or 3\n"), 2;
  } catch (const std::exception& e) {
    return std::fprintf(stderr, "030-cell-sorting-2d: %s\n", e.what()), 1;
  }
}
