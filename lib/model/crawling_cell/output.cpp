#include "cellpotts/model/crawling_cell/output.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "cellpotts/io/files.hpp"
#include "cellpotts/io/lattice_image.hpp"
#include "cellpotts/io/png.hpp"
#include "cellpotts/io/vti.hpp"
#include "cellpotts/run/trajectory.hpp"
#include "cellpotts/version.hpp"

namespace cellpotts::model {

namespace {

std::vector<io::rgb> snapshot_colours(const simulation& sim) {
  const auto& lat = sim.lattice();
  const auto& t = sim.cell().types;
  std::vector<io::rgb> c(lat.type_count(), io::rgb{255, 255, 255});
  c[index_of(t.lamellipodium)] = {60, 170, 60};  // green, as in the paper
  c[index_of(t.cytoplasm)] = {70, 110, 200};     // blue
  c[index_of(t.nucleus)] = {235, 200, 40};       // yellow
  c[index_of(t.substrate)] = {90, 90, 90};
  c[index_of(t.lid)] = {200, 200, 200};
  return c;
}

std::string provenance(const simulation& sim) {
  return std::string("cellpotts ") + version_string + ", variant " + sim.params().variant.name() + ", MCS " +
         std::to_string(sim.mcs());
}

}  // namespace

std::string trajectory_header() {
  return run::trajectory_header<3>({std::begin(trajectory_compartments), std::end(trajectory_compartments)});
}

std::string trajectory_row(const cell_record& r) {
  std::vector<run::group_sample<3>> groups;
  for (const auto* c : {&r.nucleus, &r.cytoplasm, &r.lamellipodium, &r.body, &r.cell}) groups.push_back({c->volume, c->com});
  return run::trajectory_row<3>(r.mcs, groups);
}

void write_vti(const std::filesystem::path& path, const simulation& sim) {
  const auto& field = sim.factin();
  io::write_file_streamed(path, [&](const auto& emit) {
    io::vti_to(sim.lattice(), {{"factin", [&](site_index s) { return field[s]; }}}, sim.mcs(), provenance(sim), {}, emit);
  });
}

void write_snapshot_png(const std::filesystem::path& path, const simulation& sim, int scale) {
  // The paper's Fig. 2: the top view over the vertical section through the centre of mass, the
  // cell kept in the middle, in the paper's colours; no borders, no legend.
  const auto& lat = sim.lattice();
  io::view_options o{io::view_kind::top, -1, io::colour_mode::type, scale, false, false,
                     io::centred_offset(lat.geo(), sim.record().cell.com), snapshot_colours(sim)};
  const auto top = io::render(lat, o);
  o.kind = io::view_kind::vertical_section;
  const auto section = io::render(lat, o);
  const auto img = io::stack_vertically({top, section}, 4 * scale, scale);
  io::write_png(path, img.width, img.height, img.pixels, provenance(sim));
}

void write_run_checkpoint(const std::filesystem::path& path, const simulation& sim, const run_position& at) {
  // Streamed: one section in memory at a time (a lattice of 10^6-10^7 sites).
  io::write_checkpoint(path, simulation::checkpoint_model, [&](io::checkpoint_archive& a) {
    sim.save(a);
    auto& w = a.add("run");
    w.put(at.trajectory_bytes);
    w.put(at.trajectory_hash);
    w.put(at.wall_seconds);
    w.put_string(at.config_toml);
  });
}

run_checkpoint read_run_checkpoint(const std::filesystem::path& path) {
  run_checkpoint c{io::read_checkpoint(path, simulation::checkpoint_model), {}};
  auto r = c.state.read("run");
  c.position.trajectory_bytes = r.get<std::uint64_t>();
  c.position.trajectory_hash = r.get<std::uint64_t>();
  c.position.wall_seconds = r.get<double>();
  c.position.config_toml = r.get_string();
  r.finish();
  if (!std::isfinite(c.position.wall_seconds) || c.position.wall_seconds < 0) r.fail("wall time is negative or not finite");
  return c;
}

}  // namespace cellpotts::model
