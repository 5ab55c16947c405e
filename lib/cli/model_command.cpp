// `cellpotts run MODEL` for a model file (TOML or CompuCell3D XML), `cellpotts run --resume DIR`
// of such a run, and `cellpotts convert MODEL.xml MODEL.toml`. The run folder holds:
//   model.toml      the model resolved (every key; what --resume rebuilds the model from)
//   cells.csv       mcs,cell,type,volume,x,y[,z] per living cell every record_every MCS
//   contacts.csv    mcs and the face bonds between each pair of types (CompuCell3D's NeighborTracker)
//   frames/         mcs_N.png (by type; 3D: the section through the middle) and mcs_N.vti; frames.pvd
//   checkpoint.bin  every checkpoint_every MCS and at the end; summary.json at the end
#include <spdlog/spdlog.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arguments.hpp"
#include "cellpotts/core/memory.hpp"
#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/lattice_image.hpp"
#include "cellpotts/io/model_state.hpp"
#include "cellpotts/io/png.hpp"
#include "cellpotts/io/progress.hpp"
#include "cellpotts/io/trajectory.hpp"
#include "cellpotts/io/vti.hpp"
#include "cellpotts/lattice/contacts.hpp"
#include "cellpotts/model/model_file.hpp"
#include "cellpotts/model/tissue.hpp"
#include "cellpotts/run/driver.hpp"
#include "cellpotts/version.hpp"
#include "batch.hpp"  // launched_by_mpi
#include "commands.hpp"
#include "sweep_mpi.hpp"

namespace cellpotts::cli {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t model_interrupted = 0;
extern "C" void on_model_signal(int) { model_interrupted = 1; }

struct model_folder {
  fs::path dir;
  [[nodiscard]] fs::path model() const { return dir / "model.toml"; }
  [[nodiscard]] fs::path checkpoint() const { return dir / "checkpoint.bin"; }
  [[nodiscard]] fs::path summary() const { return dir / "summary.json"; }
  [[nodiscard]] fs::path frames() const { return dir / "frames"; }
};

/// cells.csv's header: mcs, cell, type and the chosen columns (output.cell_columns).
std::string cells_header(std::size_t dim, const std::vector<std::string>& columns) {
  std::string h = "mcs,cell,type";
  for (const auto& c : columns) h += c == "centre" ? (dim == 2 ? ",x,y" : ",x,y,z") : "," + c;
  return h + "\n";
}

/// What a record's rows read from the sites (only what the outputs ask for): contacts.csv's bonds
/// by type pair, and for cells.csv the neighbour table and the surfaces.
struct site_counts {
  std::vector<std::int64_t> bonds_by_type;
  std::vector<std::vector<neighbour_contact>> table;  ///< per label: neighbours, medium_contact
  std::vector<std::int64_t> surfaces;
};
/// `summed`: every process of a distributed run counts its own planes and rank 0 gets the sums
/// (tissue::summed_*: collective, follow_tissue makes the same calls); else rank 0's own lattice,
/// whole and current (the start, the end).
template <class Tissue>
site_counts counts_for_rows(Tissue& tissue, const model::model_outputs& o, bool summed) {
  const auto asks = [&](std::initializer_list<std::string_view> columns) {
    return std::any_of(o.cell_columns.begin(), o.cell_columns.end(),
                       [&](const std::string& c) { return std::find(columns.begin(), columns.end(), c) != columns.end(); });
  };
  const auto& lat = tissue.lattice();
  site_counts c;
  c.bonds_by_type = summed ? tissue.summed_contact_bonds_by_type() : contact_bonds_by_type(lat);
  if (asks({"neighbours", "medium_contact"})) c.table = summed ? tissue.summed_neighbour_table() : neighbour_table(lat);
  if (asks({"surface"})) c.surfaces = summed ? tissue.summed_surfaces() : tissue.surfaces();
  return c;
}

/// The rows of cells.csv at MCS t: every living cell of the followed types, the chosen columns.
template <class Tissue>
std::string cell_rows(const Tissue& tissue, const model::model_outputs& o, const site_counts& counts, std::uint64_t t) {
  const auto& lat = tissue.lattice();
  using label_type = typename std::decay_t<decltype(lat)>::label_type;
  const auto& table = counts.table;
  const auto& surfaces = counts.surfaces;
  std::string out;
  for (std::size_t l = 2; l < lat.label_count(); ++l) {
    const auto label = static_cast<label_type>(l);
    if (lat.cell_of(label) == environment || lat.volume(label) == 0) continue;
    const std::string& type = lat.type_name(lat.type_of(label));
    if (!o.cell_types.empty() && std::find(o.cell_types.begin(), o.cell_types.end(), type) == o.cell_types.end()) continue;
    out += std::to_string(t) + "," + std::to_string(index_of(lat.cell_of(label))) + "," + type;
    for (const auto& c : o.cell_columns) {
      if (c == "volume") out += "," + std::to_string(lat.volume(label));
      else if (c == "surface") out += "," + std::to_string(surfaces[l]);
      else if (c == "centre")
        for (const double x : lat.center_of_mass(label)) out += "," + format_value(x);
      else if (c == "target_volume") out += "," + format_value(tissue.cell_volume(label).second);
      else if (c == "lambda_volume") out += "," + format_value(tissue.cell_volume(label).first);
      else if (c == "target_surface") out += "," + format_value(tissue.cell_surface(label).second);
      else if (c == "lambda_surface") out += "," + format_value(tissue.cell_surface(label).first);
      else if (c == "chemotaxis_lambda") out += "," + format_value(tissue.cell_chemotaxis(label));
      else if (c == "neighbours") {
        std::size_t n = 0;
        for (const auto& x : table[l]) n += x.label >= 2;  // cells, not the medium (0) or outside (1)
        out += "," + std::to_string(n);
      } else if (c == "medium_contact") {
        std::int64_t bonds = 0;
        for (const auto& x : table[l]) bonds += x.label == 0 ? x.area : 0;
        out += "," + std::to_string(bonds);
      } else
        throw std::logic_error("cells.csv: an undeclared column '" + c + "'");
    }
    out += "\n";
  }
  return out;
}

/// The type pairs of contacts.csv: every unordered pair of types but `outside` (type 1).
template <class Lattice>
std::vector<std::pair<std::size_t, std::size_t>> type_pairs(const Lattice& lat) {
  std::vector<std::pair<std::size_t, std::size_t>> p;
  for (std::size_t a = 0; a < lat.type_count(); ++a)
    for (std::size_t b = a; b < lat.type_count(); ++b)
      if (a != 1 && b != 1) p.emplace_back(a, b);
  return p;
}
template <class Lattice>
std::string contacts_header(const Lattice& lat) {
  std::string h = "mcs";
  for (const auto& [a, b] : type_pairs(lat))
    h += "," + lat.type_name(type_id(static_cast<std::uint8_t>(a))) + "-" + lat.type_name(type_id(static_cast<std::uint8_t>(b)));
  return h + "\n";
}
/// contacts.csv's row at MCS t from the bonds by type pair (contact_bonds_by_type).
template <class Lattice>
std::string contacts_row(const Lattice& lat, const std::vector<std::int64_t>& m, std::uint64_t t) {
  std::string r = std::to_string(t);
  for (const auto& [a, b] : type_pairs(lat)) r += "," + std::to_string(m[a * lat.type_count() + b]);
  return r + "\n";
}

/// A distributed run's gathers before rank 0 writes rows at MCS `at` (collective: run_tissue and
/// follow_tissue alike): every cell's totals (what rows read from the sites is summed over the
/// processes' planes: counts_for_rows). Frames and checkpoints gather nothing: their sites are
/// sent to rank 0 a plane at a time as it writes (tissue::for_each_plane_at_writer).
template <class Tissue>
void gather_for_rows(Tissue& t, const model::model_file& m, std::uint64_t at) {
  if (run::every{m.output.record_every}(at)) t.gather_totals();
}

/// A process's tissue of a distributed run from its share of a whole tissue's state (as
/// tissue::save_share cuts it): `state(take)` hands take(std::string_view) the state's bytes in
/// pieces, then `sites(take)` the share's sites' pieces (io::emit_share_sites).
template <class Tissue, class State, class Sites>
std::unique_ptr<Tissue> tissue_from_share(const model::tissue_spec& spec, sweep_peers& peers, State&& state, Sites&& sites) {
  auto t = std::make_unique<Tissue>(spec, Tissue::window_of(spec, peers.rank(), peers.size()));
  t->spread_over(&peers, sharing::distributed);
  std::string share;
  state([&](std::string_view piece) { share += piece; });
  t->load(io::checkpoint_archive::decode(share, "rank 0's share of the state", Tissue::checkpoint_model()));
  share = std::string();
  std::size_t n = 0;  // then the planes' sites, a piece at a time
  sites([&](std::string_view piece) { n += io::take_share_sites(t->lattice(), n, piece); });
  if (n != t->lattice().share_size())
    throw std::logic_error("rank 0 sent " + std::to_string(n) + " sites of the " + std::to_string(t->lattice().share_size()) + " this rank keeps");
  return t;
}
/// A windowed tissue (spread over its peers) given its share of a checkpoint, read by this process.
template <class Tissue, class Share>
void load_share(Tissue& t, const Share& share) {
  t.load(share.archive());
  share.take_sites(t.lattice());
}
/// Each process of a distributed run starts from its own window (tissue::windows_set_up) when the
/// run is fresh and the model allows it: then no process builds the whole lattice.
template <class Tissue>
bool windows_start(const model::model_file& m, bool resumed) {
  return !resumed && Tissue::windows_set_up(m.spec);
}

/// What an MPI rank reports at the end of a run: its peak and final memory, its halo traffic.
template <class Tissue>
std::vector<std::uint64_t> rank_report(const Tissue& t) {
  const auto h = t.halo();
  return {static_cast<std::uint64_t>(peak_resident_bytes()), static_cast<std::uint64_t>(resident_bytes()), h.copies, h.copies_sent, h.words_sent,
          h.arrivals};
}

struct model_run_options {
  std::optional<fs::path> model, out, resume;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed, steps, threads;
};

/// `peers`: the MPI ranks of `mpirun -np N cellpotts run` (rank 0 runs this; follow_tissue the
/// others), or none.
template <class Tissue>
int run_tissue(const model::model_file& m, const model_folder& out, bool resume, mpi_sweep* peers) {
  constexpr std::size_t Dim = Tissue::dimension;
  const std::string model_text = model::to_toml(m);
  // Distributed where the model allows it: each rank keeps only the planes it sweeps, rank 0
  // too (it writes frames and checkpoints from the planes the others send it as it writes);
  // follow_tissue decides the same from the same spec.
  const std::string not_distributed = peers ? model::distributed_refusal(m.spec) : std::string();
  const bool distributed = peers && not_distributed.empty();
  const bool own_window = distributed && windows_start<Tissue>(m, resume);
  const bool read_share = distributed && resume;  // each rank reads its own share of the checkpoint
  {  // A lattice beyond this machine's memory is a clear error, not an allocation failure later.
    coord<Dim> e{};
    std::array<boundary, Dim> bc{};
    for (std::size_t a = 0; a < Dim; ++a) e[a] = m.spec.extent[a], bc[a] = m.spec.boundaries[a];
    const geometry<Dim> geo(e, bc);
    // The per-site arrays (of rank 0's window where it sets up only that), about as much again
    // for the boundary set and the sampler, 64 MB else.
    double share = 1;
    if (own_window || read_share) {
      const auto w = Tissue::window_of(m.spec, 0, peers->size());
      share = std::min(1.0, static_cast<double>(w.hi - w.lo) / static_cast<double>(geo.extent(Dim - 1)));
    }
    const double need = 2.0 * share * static_cast<double>(Tissue::lattice_type::bytes_needed(geo)) + 64e6;
    if (need > available_memory_bytes())
      throw io::config_error("potts.dimensions: the lattice " + geo.describe() + " needs about " +
                             std::to_string(static_cast<long long>(need / 1048576.0)) + " MiB" + (own_window || read_share ? " on rank 0" : "") + "; " +
                             available_memory_text() + " available");
  }
  // Built before anything is written: a model that cannot be made leaves nothing behind. A rank
  // that starts from its own window (set up by itself, or its share read from the checkpoint)
  // never builds the whole lattice; otherwise (a PIF, several initialisers) rank 0 builds it
  // once, to send every rank its share.
  std::unique_ptr<Tissue> whole, mine;
  if (own_window) mine = std::make_unique<Tissue>(m.spec, Tissue::window_of(m.spec, 0, peers->size()), Tissue::window_start::by_initialisers);
  else if (read_share) mine = std::make_unique<Tissue>(m.spec, Tissue::window_of(m.spec, 0, peers->size()));  // loaded below
  else whole = std::make_unique<Tissue>(m.spec);
  if (peers && !distributed) whole->spread_over(peers, sharing::replicated);
  const std::uint64_t total = m.spec.steps + m.spec.anneal;
  std::optional<io::folder_lock> lock;
  lock.emplace(out.dir);
  std::vector<std::uint64_t> frames;
  double wall_before = 0;
  std::optional<io::checkpoint_archive> saved;
  std::optional<io::checkpoint_share<Dim, typename Tissue::label_type>> share;
  const io::checkpoint_archive* from = nullptr;  // the checkpoint resumed from (saved, or this rank's share)
  if (resume) {
    if (fs::exists(out.dir / "cells.csv")) {
      std::printf("%s: the run is complete; nothing to resume\n", out.dir.string().c_str());
      return 0;
    }
    if (!fs::exists(out.checkpoint()))
      throw io::config_error(out.dir.string() + ": no checkpoint.bin to resume from (the run was killed before its first checkpoint)");
    if (read_share) {
      from = &share.emplace(out.checkpoint(), Tissue::checkpoint_model(), mine->lattice()).archive();
    } else {
      saved = io::read_checkpoint(out.checkpoint(), Tissue::checkpoint_model());
      from = &*saved;
    }
    auto r = from->read("run");
    if (r.get_string() != io::read_file(out.model())) throw io::config_error(out.model().string() + ": changed since the checkpoint was written");
    frames = r.template get_vector<std::uint64_t>();
    wall_before = r.template get<double>();
    r.finish();
    if (whole) whole->load(*saved);
    else load_share(*mine, *share);
  } else {
    if (fs::exists(out.checkpoint()) || fs::exists(out.dir / "cells.csv") || fs::exists(out.dir / "cells.csv.part"))
      throw io::config_error(out.dir.string() + ": already holds a run (use --resume, or another --out)");
    io::write_file_atomically(out.model(), model_text);
  }
  if (const auto n = io::remove_stale_temporaries(out.dir)) spdlog::info("removed {} temporary file(s) left by a killed run", n);
  std::error_code ec;
  fs::create_directories(out.frames(), ec);
  if (ec) throw io::io_error(out.frames().string() + ": cannot create the folder: " + ec.message());
  const std::string stored_model = io::read_file(out.model());

  {
    const Tissue& first = whole ? *whole : *mine;
    spdlog::info("cellpotts {} model '{}': {}D {} sites ({}-bit labels), {} types, {} cells, T = {}, seed {}, {} MCS{} -> {}", version_string,
                 m.spec.name, Dim, first.lattice().site_count(), 8 * sizeof(typename Tissue::label_type), m.spec.types.size(), first.cell_count(),
                 m.spec.temperature, m.spec.seed, m.spec.steps,
                 m.spec.anneal ? " + " + std::to_string(m.spec.anneal) + " at T = 0" : std::string(), out.dir.string());
    if (const auto layout = first.sweep_layout(); !layout.empty())
      spdlog::info("parallel sweep: {} on {} thread(s)", layout, std::min(m.spec.threads, m.spec.subdomains > 0 ? m.spec.subdomains : m.spec.threads));
  }
  if (peers) {
    peers->begin(true, resume);
    if (distributed) {
      if (own_window || read_share) {
        mine->spread_over(peers, sharing::distributed);
      } else {  // every rank starts from its share of the whole state, rank 0 too; then the whole goes
        const auto share_of = [&](int r) {
          const auto window = Tissue::window_of(m.spec, r, peers->size());
          return std::pair{[&, window](const mpi_sweep::piece_sink& emit) {
                             io::checkpoint_archive::stream(Tissue::checkpoint_model(), [&](io::checkpoint_archive& a) { whole->save_share(a, window); }, emit);
                           },
                           [&, window](const mpi_sweep::piece_sink& emit) { io::emit_share_sites(whole->lattice(), window, emit); }};
        };
        for (int r = 1; r < peers->size(); ++r) {  // streamed
          const auto [state, sites] = share_of(r);
          peers->send_pieces(r, state);
          peers->send_pieces(r, sites);
        }
        const auto [state, sites] = share_of(0);
        mine = tissue_from_share<Tissue>(m.spec, *peers, state, sites);
        whole.reset();
      }
      spdlog::info("spread over {} MPI ranks, distributed: each keeps the planes it sweeps{}", peers->size(),
                   own_window ? ", set up by itself" : read_share ? ", read from the checkpoint by itself" : ", sent by rank 0");
    } else {
      spdlog::info("spread over {} MPI ranks, replicated (each holds the whole model): {}", peers->size(), not_distributed);
    }
  }
  Tissue& t = whole ? *whole : *mine;
  const auto& lat = t.lattice();
  // The sites writers read: a distributed run's planes, sent to rank 0 as it writes (each
  // writer then ends the other ranks' serve_writer: frame, save), else its own lattice.
  const auto sites = distributed ? t.planes_at_writer() : lat.planes();

  io::trajectory_file cells(out.dir / "cells.csv.part"), contacts(out.dir / "contacts.csv.part");
  // A record's rows at MCS `at`, from counts summed over a distributed run's ranks (collective,
  // its totals gathered first: gather_for_rows) or from rank 0's own lattice.
  const auto write_rows = [&](std::uint64_t at) {
    const auto counts = counts_for_rows(t, m.output, distributed);
    cells.write(cell_rows(t, m.output, counts, at));
    contacts.write(contacts_row(lat, counts.bonds_by_type, at));
  };
  const std::uint64_t resumed_at = t.mcs();
  auto frame = [&](std::uint64_t at) {
    const std::string name = "mcs_" + std::to_string(at);
    std::vector<io::vti_field> fields;
    for (std::size_t k = 0; k < t.field_count(); ++k) {
      const auto f = t.field_storage(k);
      fields.push_back({m.spec.fields[k].name, [f](site_index s) { return f[s]; }});
    }
    io::write_file_streamed(out.frames() / (name + ".vti"),
                            [&](const auto& emit) { io::vti_to(lat, sites, fields, at, m.spec.name, {true, true, true}, emit); });
    const auto img = io::render(lat, sites, {io::view_kind::frame, -1, io::colour_mode::type, Dim == 2 ? 4 : 3, true, true});
    if (distributed) t.writer_done();
    io::write_png(out.frames() / (name + ".png"), img.width, img.height, img.pixels,
                  "cellpotts " + std::string(version_string) + ", " + m.spec.name + ", MCS " + std::to_string(at));
    if (frames.empty() || frames.back() != at) frames.push_back(at);
  };
  if (from) {
    io::load_observer(*from, "observer.cells", cells);
    io::load_observer(*from, "observer.contacts", contacts);
    from = nullptr, saved.reset(), share.reset();  // the whole file's bytes
    spdlog::info("resumed at MCS {}", resumed_at);
  } else {
    cells.start();
    contacts.start();
    cells.write(cells_header(Dim, m.output.cell_columns));
    contacts.write(contacts_header(lat));
    write_rows(0);  // collective (follow_tissue in step): every rank has every cell's totals now
    if (m.output.frame_every) frame(0);
  }
  io::progress_meter meter(total > t.mcs() ? total - t.mcs() : 0);
  auto save = [&] {
    const double wall = wall_before + meter.elapsed_seconds();  // one value for both passes of the stream
    io::write_checkpoint(out.checkpoint(), Tissue::checkpoint_model(), [&](io::checkpoint_archive& a) {
      io::save_observer(a, "observer.cells", cells);  // the rows on disk before the state that follows them
      io::save_observer(a, "observer.contacts", contacts);
      t.save(a, sites);
      auto& w = a.add("run");
      w.put_string(stored_model);
      w.put_vector(frames);
      w.put(wall);
    });
    if (distributed) t.writer_done();
  };
  model_interrupted = 0;
  std::signal(SIGINT, on_model_signal);
  std::signal(SIGTERM, on_model_signal);
  std::string status = "completed";
  run::run_until(
      t, total,
      // First: the cells' totals for rows, before anything reads them (follow_tissue in step).
      run::on(run::always{},
              [&](const auto&, std::uint64_t at) {
                if (distributed) gather_for_rows(t, m, at);
              }),
      run::on(run::every{m.output.record_every}, [&](const auto&, std::uint64_t at) { write_rows(at); }),  // collective (follow_tissue in step)
      run::on(run::every{m.output.frame_every}, [&](const auto&, std::uint64_t at) { frame(at); }),
      // Before the checkpoint: a run resumed from MCS k never skips the check at k.
      run::on(run::every{m.stop.check_every},
              [&, stops = m.stop.max_cells > 0 || m.stop.min_cells > 0](const auto& s, std::uint64_t) {
                if (!stops) return run::verdict::proceed;  // no condition: no count of the cells
                auto why = m.stop.met(s.cell_count());
                if (peers) (void)peers->rank0_says(!why.empty());  // the other ranks stop with this one (follow_tissue)
                if (why.empty()) return run::verdict::proceed;
                status = std::move(why);
                return run::verdict::stop;
              }),
      run::on(run::every{m.output.checkpoint_every}, [&](const auto&, std::uint64_t) { save(); }),
      run::stop_on_flag(model_interrupted,
                        [&] {
                          // Distributed: a checkpoint now would need the other ranks, which are
                          // still sweeping; the last periodic one stands (a resumed run gives the
                          // same bytes from it).
                          if (!distributed) save();
                          status = "interrupted";
                        }),
      run::on(run::always{}, [&](const auto&, std::uint64_t at) { meter.update(at - resumed_at); }));
  meter.finish();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (status == "interrupted") {
    spdlog::info("interrupted at MCS {}; `cellpotts run --resume {}` continues{}", t.mcs(), out.dir.string(),
                 distributed ? " from the last checkpoint" : "");
    return 130;
  }
  // A run that stopped early: its tables end at its final state. (Collective from here to the
  // report, follow_tissue in step.)
  if (t.mcs() % m.output.record_every != 0) {
    if (distributed) t.gather_totals();
    write_rows(t.mcs());
  }
  frame(t.mcs());
  std::vector<std::pair<double, std::string>> series;
  for (const auto f : frames) series.emplace_back(static_cast<double>(f), "frames/mcs_" + std::to_string(f) + ".vti");
  io::write_file_atomically(out.dir / "frames.pvd", io::pvd_of(series));
  save();
  const double energy = t.summed_total_energy();  // the totals are those of the last rows
  if (peers) {  // every rank's peak memory (follow_tissue's gather)
    std::string peaks, now;
    const auto mib = [](std::uint64_t b) { return std::to_string(static_cast<long long>(static_cast<double>(b) / 1048576.0 + 0.5)); };
    const auto all = peers->gather(rank_report(t));
    std::string shared, words;
    const auto add = [](std::string& list, const std::string& item) { list += (list.empty() ? "" : ", ") + item; };
    for (std::size_t r = 0; r < all.size(); ++r) {
      const auto w = all.of(r);
      if (w.size() != 6) throw std::logic_error("an MPI rank's report is not 6 words");
      add(peaks, mib(w[0])), add(now, mib(w[1])), add(words, mib(8 * w[4]));
      add(shared, std::to_string(w[2] ? static_cast<long long>(100.0 * static_cast<double>(w[3]) / static_cast<double>(w[2]) + 0.5) : 0) + " %");
    }
    spdlog::info("memory per MPI rank: peak {} MiB; at the end {} MiB", peaks, now);
    if (distributed) spdlog::info("halo exchange per MPI rank: copies that concerned another rank {}; sent point to point {} MiB", shared, words);
  }
  cells.finish(out.dir / "cells.csv");
  contacts.finish(out.dir / "contacts.csv");
  const auto& c = t.counts();
  const double wall = wall_before + meter.elapsed_seconds();
  char json[1024];
  std::snprintf(json, sizeof json,
                "{\n  \"cellpotts\": \"%s\",\n  \"model\": \"%s\",\n  \"status\": \"%s\",\n  \"mcs\": %llu,\n  \"cells\": %zu,\n"
                "  \"attempts\": %llu,\n  \"accepted\": %llu,\n  \"total_energy\": %.17g,\n  \"wall_seconds\": %.6f,\n"
                "  \"resumed_at\": %llu\n}\n",
                version_string, io::printable(m.spec.name).c_str(), status.c_str(), static_cast<unsigned long long>(t.mcs()),
                t.cell_count(), static_cast<unsigned long long>(c.attempts), static_cast<unsigned long long>(c.accepted),
                energy, wall, static_cast<unsigned long long>(resumed_at));
  io::write_file_atomically(out.summary(), json);
  if (!t.sweep_layout().empty())
    spdlog::info("parallel sweep: {} attempts held back this session (a cell in several blocks' zones, owned by another)", t.held_back());
  spdlog::info("{} after {} MCS: {} cells; outputs in {}", status, t.mcs(), t.cell_count(), out.dir.string());
  return 0;
}

/// The ranks of an MPI run but rank 0: rank 0 decides and writes; these hold the same model and
/// step it in lock-step (their share of the subdomains swept, the others' replayed or sent as
/// labels), making the same collectives as run_tissue in the same order. Signals are left to
/// rank 0, which checkpoints and then ends every rank.
template <class Tissue>
int follow_tissue(const model::model_file& m, const model_folder& out, mpi_sweep& peers) {
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_IGN);
  const auto start = peers.wait_for_start();
  if (!start.go) return 0;
  try {
    std::unique_ptr<Tissue> t;
    const bool distributed = model::distributed_refusal(m.spec).empty();  // as run_tissue decides
    if (distributed && windows_start<Tissue>(m, start.resumed)) {  // this rank's planes, set up here
      t = std::make_unique<Tissue>(m.spec, Tissue::window_of(m.spec, peers.rank(), peers.size()), Tissue::window_start::by_initialisers);
      t->spread_over(&peers, sharing::distributed);
    } else if (distributed && start.resumed) {  // this rank's planes, read from the checkpoint here
      t = std::make_unique<Tissue>(m.spec, Tissue::window_of(m.spec, peers.rank(), peers.size()));
      t->spread_over(&peers, sharing::distributed);
      const io::checkpoint_share<Tissue::dimension, typename Tissue::label_type> share(out.checkpoint(), Tissue::checkpoint_model(), t->lattice());
      load_share(*t, share);
    } else if (distributed) {  // this rank's planes, rank 0's state
      const auto from_rank0 = [&](const mpi_sweep::piece_sink& take) { peers.receive_pieces(take); };
      t = tissue_from_share<Tissue>(m.spec, peers, from_rank0, from_rank0);
    } else {
      t = std::make_unique<Tissue>(m.spec);
      t->spread_over(&peers, sharing::replicated);
      if (start.resumed) t->load(io::read_checkpoint(out.checkpoint(), Tissue::checkpoint_model()));
    }
    const auto rows = [&] { (void)counts_for_rows(*t, m.output, true); };  // rank 0's
    if (distributed && !start.resumed) {  // rank 0's outputs at MCS 0
      rows();
      if (m.output.frame_every) t->serve_writer();
    }
    const std::uint64_t total = m.spec.steps + m.spec.anneal;
    const bool stops = m.stop.max_cells > 0 || m.stop.min_cells > 0;
    while (t->mcs() < total) {  // rank 0's run_until, its stop condition included
      t->step();
      const std::uint64_t at = t->mcs();
      if (distributed) {
        gather_for_rows(*t, m, at);
        if (run::every{m.output.record_every}(at)) rows();
        if (run::every{m.output.frame_every}(at)) t->serve_writer();
      }
      // Rank 0's count decides: a distributed rank's totals of cells away from its planes are stale.
      if (stops && m.stop.check_every != 0 && at % m.stop.check_every == 0 && peers.rank0_says(false)) break;
      if (distributed && run::every{m.output.checkpoint_every}(at)) t->serve_writer();
    }
    if (distributed) {  // rank 0's final outputs
      if (t->mcs() % m.output.record_every != 0) t->gather_totals(), rows();
      t->serve_writer();  // the frame
      t->serve_writer();  // the checkpoint
      (void)t->summed_total_energy();
    }
    (void)peers.gather(rank_report(*t));  // rank 0's report
  } catch (const std::exception& e) {
    spdlog::error("MPI rank {}: {}", peers.rank(), e.what());
    peers.abort(2);
  }
  return 0;
}

constexpr const char* model_usage = R"(usage:
  cellpotts run MODEL.toml|MODEL.xml --out DIR [--set key=value]... [--seed N] [--steps N] [--threads N]
  cellpotts run --resume DIR [--threads N]
  cellpotts run --help-model-keys     every key of a model file
A model file (docs/models.md) describes any tissue the pieces make; CompuCell3D's XML is read
with its own semantics. DIR gets model.toml (resolved), cells.csv, contacts.csv, frames/,
checkpoint.bin and summary.json.
--threads N sweeps on N threads (potts.threads): the lattice in potts.subdomains pieces, one per
thread unless the file says otherwise. The output depends on the subdomains, not the threads, so
a run resumed with another --threads continues to the same bytes. `mpirun -np R cellpotts run ...`
spreads the subdomains over R processes (each with --threads threads): the same bytes again.
)";

}  // namespace

const char* model_run_usage() { return model_usage; }

int model_run_command(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "--help-model-keys") {
    std::fputs(model::describe_model_keys().c_str(), stdout);
    return 0;
  }
  model_run_options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw io::config_error(a + ": missing value\n" + model_usage);
      return args[++i];
    };
    if (a == "--out") o.out = next();
    else if (a == "--resume") o.resume = next();
    else if (a == "--set") o.sets.push_back(next());
    else if (a == "--seed") o.seed = parse_count(a, next());
    else if (a == "--steps" || a == "--mcs") o.steps = parse_count(a, next());
    else if (a == "--threads") o.threads = parse_count(a, next());
    else if (a.rfind("--", 0) == 0) throw io::config_error("unknown option '" + a + "'\n" + model_usage);
    else if (!o.model) o.model = a;
    else throw io::config_error("a second model file '" + a + "'\n" + model_usage);
  }
  model::model_file m;
  model_folder out;
  if (o.resume) {
    if (o.model || o.out || !o.sets.empty() || o.seed || o.steps) throw io::config_error("--resume DIR takes no other input but --threads");
    out.dir = *o.resume;
    // --threads N on a resumed run: the same subdomains (the same output) on N threads.
    m = model::read_run_model(out.model(), o.threads ? std::vector<std::string>{"potts.threads=" + std::to_string(*o.threads)}
                                                     : std::vector<std::string>{});
  } else {
    if (!o.out) throw io::config_error(std::string("--out DIR is required\n") + model_usage);
    if (o.out->empty()) throw io::config_error("--out: empty folder name");
    out.dir = *o.out;
    std::vector<std::string> sets = o.sets;
    if (o.seed) sets.push_back("potts.seed=" + std::to_string(*o.seed));
    if (o.steps) sets.push_back("potts.steps=" + std::to_string(*o.steps));
    if (o.threads) sets.push_back("potts.threads=" + std::to_string(*o.threads));
    m = model::read_model_file(*o.model, sets);
  }
  // Under mpirun: one model spread over the ranks (its subdomains), rank 0 writing.
  std::unique_ptr<mpi_sweep> peers = launched_by_mpi() ? mpi_sweep::start() : nullptr;
  if (peers && peers->size() > 1 && m.spec.subdomains == 0) {
    // The default counts every rank's threads (up to four subdomains per thread of the whole run):
    // `mpirun -np 2 ... --threads 1` cuts the lattice as one process on 2 threads does.
    auto whole_run = m.spec;
    whole_run.threads = std::min(1024, m.spec.threads * peers->size());
    m.spec.subdomains = model::resolved_subdomains(whole_run);
  }
  if (peers && peers->size() > 1 && peers->rank() > 0)
    return model::with_tissue_type(m.spec, [&]<class T>(std::type_identity<T>) { return follow_tissue<T>(m, out, *peers); });
  mpi_sweep* shared = peers && peers->size() > 1 ? peers.get() : nullptr;
  int code = 0;
  try {
    code = model::with_tissue_type(m.spec, [&]<class T>(std::type_identity<T>) { return run_tissue<T>(m, out, o.resume.has_value(), shared); });
  } catch (const std::exception& e) {
    if (!shared || !shared->begun()) throw;  // before the start the others are told to stop (~mpi_sweep)
    shared->abort(report_failure(e));          // after it they may wait in a collective: they end too
  }
  if (code == 130 && shared) shared->abort(130);  // interrupted: its checkpoint is written; the others wait in the sweep
  return code;
}

int convert_command(const std::vector<std::string>& args) {
  if (printed_help(args, "usage: cellpotts convert MODEL.xml|MODEL.toml OUT.toml\n"
                         "  a model file (CompuCell3D XML or TOML) written out resolved, as a TOML model file; never overwrites.\n"))
    return 0;
  if (args.size() != 2 || args[0].rfind("--", 0) == 0)
    throw io::config_error("usage: cellpotts convert MODEL.xml|MODEL.toml OUT.toml  (a model file written out resolved, as TOML)");
  const auto m = model::read_model_file(args[0]);
  if (fs::exists(args[1])) throw io::config_error(args[1] + ": exists already (cellpotts convert never overwrites)");
  io::write_file_atomically(args[1], model::to_toml(m));
  std::printf("%s -> %s\n", args[0].c_str(), args[1].c_str());
  return 0;
}

}  // namespace cellpotts::cli
