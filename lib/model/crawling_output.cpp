#include "cellpotts/model/crawling_output.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <xtensor/xbuilder.hpp>
#include <xtensor/xmath.hpp>
#include <xtensor/xoperation.hpp>
#include <xtensor/xreducer.hpp>
#include <xtensor/xview.hpp>

#include "cellpotts/external/xtensor.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/png.hpp"
#include "cellpotts/io/vti.hpp"
#include "cellpotts/run/trajectory.hpp"
#include "cellpotts/version.hpp"

namespace cellpotts::model {

namespace {

using rgb = std::array<std::uint8_t, 3>;

rgb colour_of(const simulation& sim, lattice3::label_type l) {
  const auto& lab = sim.cell().labels;
  if (l == lab.lamellipodium) return {60, 170, 60};    // green, as in the paper
  if (l == lab.cytoplasm) return {70, 110, 200};       // blue
  if (l == lab.nucleus) return {235, 200, 40};         // yellow
  if (l == lab.substrate) return {90, 90, 90};
  if (l == lab.lid) return {200, 200, 200};
  return {255, 255, 255};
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
  io::write_file_atomically(path, io::vti_of(sim.lattice(), {{"factin", [&](site_index s) { return field[s]; }}}, sim.mcs(), provenance(sim)));
}

void write_snapshot_png(const std::filesystem::path& path, const simulation& sim, int scale) {
  const auto& lat = sim.lattice();
  const auto& ext = lat.geo().extent();
  const int lx = ext[0], ly = ext[1], lz = ext[2], gap = 4;
  const auto com = sim.record().cell.com;
  // Shift so that the cell's centre of mass sits in the middle of the picture.
  const int sx = std::isnan(com[0]) ? 0 : static_cast<int>(std::lround(com[0])) - lx / 2;
  const int sy = std::isnan(com[1]) ? 0 : static_cast<int>(std::lround(com[1])) - ly / 2;
  auto wrap = [](int v, int l) { return ((v % l) + l) % l; };
  const int width = lx * scale, height = (ly + gap + lz) * scale;
  std::vector<std::uint8_t> img(static_cast<std::size_t>(width) * height * 3, 255);
  auto put = [&](int px, int py, rgb c) {
    for (int dy = 0; dy < scale; ++dy)
      for (int dx = 0; dx < scale; ++dx) {
        const std::size_t i = (static_cast<std::size_t>(py * scale + dy) * width + px * scale + dx) * 3;
        img[i] = c[0], img[i + 1] = c[1], img[i + 2] = c[2];
      }
  };
  const auto& lab = sim.cell().labels;
  // Top view: the highest site of the cell in each column, else the substrate. The height
  // map is the largest z·[site belongs to the cell] along z.
  const auto labels = external::labels(lat);  // [z][y][x]
  xt::xtensor<int, 3> in_cell = xt::zeros<int>(labels.shape());
  for (const auto l : {lab.cytoplasm, lab.nucleus, lab.lamellipodium}) in_cell += xt::cast<int>(xt::equal(labels, l));
  const xt::xtensor<int, 3> z_index = xt::view(xt::arange<int>(lz), xt::all(), xt::newaxis(), xt::newaxis()) * xt::ones<int>(labels.shape());
  const xt::xtensor<int, 2> top = xt::amax(xt::where(in_cell > 0, z_index, -1), {0});
  for (int y = 0; y < ly; ++y)
    for (int x = 0; x < lx; ++x) {
      const int wx = wrap(x + sx, lx), wy = wrap(y + sy, ly);
      const int z = top(wy, wx);
      put(x, ly - 1 - y, z < 0 ? colour_of(sim, lab.substrate) : colour_of(sim, labels(z, wy, wx)));  // y up
    }
  for (int x = 0; x < lx; ++x) put(x, ly + gap / 2, {0, 0, 0});  // a separating line
  // Cross-section through the centre of mass, z up.
  const int wy = wrap(ly / 2 + sy, ly);
  for (int z = 0; z < lz; ++z)
    for (int x = 0; x < lx; ++x) put(x, ly + gap + (lz - 1 - z), colour_of(sim, lat.at({wrap(x + sx, lx), wy, z})));
  io::write_png(path, width, height, img, provenance(sim));
}


void write_run_checkpoint(const std::filesystem::path& path, const simulation& sim, const run_position& at) {
  io::checkpoint_archive a(simulation::checkpoint_model);
  sim.save(a);
  auto& w = a.add("run");
  w.put(at.trajectory_bytes);
  w.put(at.trajectory_hash);
  w.put(at.wall_seconds);
  w.put_string(at.config_toml);
  io::write_checkpoint(path, a);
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
