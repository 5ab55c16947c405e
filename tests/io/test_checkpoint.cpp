// Checkpoints: a state round-trips exactly; a file whose checksum is valid but whose content
// is inconsistent is refused on load (read_checkpoint) or on restore, never accepted,
// crashed on or hung on (docs/reliability.md).
#include <cmath>
#include <filesystem>
#include <functional>
#include <cstring>
#include <string>

#include <unistd.h>

#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/io/files.hpp"
#include "support/catch.hpp"

namespace m = cellpotts::model;
namespace io = cellpotts::io;
namespace fs = std::filesystem;

namespace {

m::simulation_params small_cell() {
  m::simulation_params p;
  p.cell.radius = 6;
  p.cell.lx = p.cell.ly = 24;
  return p;
}

struct scratch {
  fs::path dir = fs::temp_directory_path() / ("cellpotts-ckpt-" + std::to_string(::getpid()));
  scratch() { fs::create_directories(dir); }
  ~scratch() { fs::remove_all(dir); }
};

/// Writes `c` (with a valid checksum), reads it back and restores it into a fresh model.
void load(const fs::path& path, const io::checkpoint& c) {
  io::write_checkpoint(path, c);
  const auto back = io::read_checkpoint(path);
  m::simulation fresh(small_cell(), 1);
  fresh.restore(back.state);
}

}  // namespace

TEST_CASE("checkpoint: a saved state restores to an identical continuation", "[io][checkpoint]") {
  scratch s;
  m::simulation a(small_cell(), 7);
  for (int t = 0; t < 40; ++t) a.step();
  io::write_checkpoint(s.dir / "c.bin", {a.save(), 123, 456, 1.5, "seed = 7\n"});
  const auto back = io::read_checkpoint(s.dir / "c.bin");
  CHECK(back.trajectory_bytes == 123);
  CHECK(back.trajectory_hash == 456);
  CHECK(back.config_toml == "seed = 7\n");
  m::simulation b(small_cell(), 1);
  b.restore(back.state);
  for (int t = 0; t < 40; ++t) a.step(), b.step();
  CHECK(a.save().labels == b.save().labels);
  CHECK(a.save().field == b.save().field);
  CHECK(a.save().generator == b.save().generator);
}

TEST_CASE("checkpoint: inconsistent contents with a valid checksum are refused", "[io][checkpoint]") {
  scratch s;
  m::simulation sim(small_cell(), 3);
  for (int t = 0; t < 30; ++t) sim.step();
  const io::checkpoint good{sim.save(), 0, io::content_hash_basis, 0.0, ""};
  const auto& lat = sim.lattice();
  const std::size_t floor_site = 0;  // geometry order: the first real site is (0, 0, 0), substrate
  REQUIRE(lat.frozen(good.state.labels[floor_site]));
  std::size_t mid = 0;  // a non-frozen site
  while (lat.frozen(good.state.labels[mid])) ++mid;

  const std::vector<std::pair<std::string, std::function<void(io::checkpoint&)>>> damage = {
      {"an all-zero generator state", [](io::checkpoint& c) { c.state.generator = {}; }},
      {"empty site vectors", [](io::checkpoint& c) { c.state.labels.clear(), c.state.images.clear(), c.state.field.clear(); }},
      {"a labels vector one short", [](io::checkpoint& c) { c.state.labels.pop_back(); }},
      {"all vectors one short", [](io::checkpoint& c) { c.state.labels.pop_back(), c.state.images.pop_back(), c.state.field.pop_back(); }},
      {"a label outside the table", [&](io::checkpoint& c) { c.state.labels[mid] = 200; }},
      {"the reserved outside label", [&](io::checkpoint& c) { c.state.labels[mid] = m::lattice3::outside; }},
      {"a substrate site overwritten", [&](io::checkpoint& c) { c.state.labels[floor_site] = c.state.labels[mid]; }},
      {"a substrate label in the bulk", [&](io::checkpoint& c) { c.state.labels[mid] = c.state.labels[floor_site]; }},
      {"an image on the bounded z axis", [&](io::checkpoint& c) { c.state.images[mid][2] = 1; }},
      {"a boundary index out of range", [](io::checkpoint& c) { c.state.boundary_order.front() = 1u << 30; }},
      {"a duplicated boundary index", [](io::checkpoint& c) { c.state.boundary_order[1] = c.state.boundary_order[0]; }},
      {"a boundary list one short", [](io::checkpoint& c) { c.state.boundary_order.pop_back(); }},
      {"a negative target", [](io::checkpoint& c) { c.state.targets[0] = -5; }},
      {"a NaN target", [](io::checkpoint& c) { c.state.targets[1] = std::nan(""); }},
      {"targets that do not add up", [](io::checkpoint& c) { c.state.targets[0] += 10; }},
      {"a NaN in the field", [&](io::checkpoint& c) { c.state.field[mid] = std::nan(""); }},
      {"a negative field value", [&](io::checkpoint& c) { c.state.field[mid] = -1; }},
      {"counters out of order", [](io::checkpoint& c) { c.state.counts.accepted = c.state.counts.attempts + 1; }},
      {"a detachment after the current MCS", [](io::checkpoint& c) { c.state.first_detachment = c.state.mcs + 1; }},
      {"a negative wall time", [](io::checkpoint& c) { c.wall_seconds = -1; }},
  };
  load(s.dir / "good.bin", good);  // the undamaged state loads
  for (const auto& [what, change] : damage) {
    INFO(what);
    io::checkpoint bad = good;
    change(bad);
    bool refused = false;
    try {
      load(s.dir / "bad.bin", bad);
    } catch (const io::io_error&) {
      refused = true;
    } catch (const std::invalid_argument&) {
      refused = true;
    }
    CHECK(refused);
  }
}

TEST_CASE("checkpoint: truncated, corrupted or absurdly long files are refused without allocating", "[io][checkpoint]") {
  scratch s;
  m::simulation sim(small_cell(), 3);
  io::write_checkpoint(s.dir / "c.bin", {sim.save(), 0, 0, 0.0, "x"});
  const std::string bytes = io::read_file(s.dir / "c.bin");
  auto refused = [&](const std::string& content) {
    io::write_file_atomically(s.dir / "d.bin", content);
    try {
      (void)io::read_checkpoint(s.dir / "d.bin");
    } catch (const io::io_error&) {
      return true;
    }
    return false;
  };
  CHECK(refused(bytes.substr(0, bytes.size() / 2)));
  CHECK(refused(""));
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  CHECK(refused(flipped));
  // A vector length of 2^61 behind a recomputed (valid) checksum: refused before allocating.
  std::string huge = bytes.substr(0, bytes.size() - 8);
  const std::size_t labels_length_at = 8 + 8 + 8 + 1 + 1 + sizeof(cellpotts::sweep_counts) + 32 + 24;
  const std::uint64_t n = 1ULL << 61;
  std::memcpy(huge.data() + labels_length_at, &n, 8);
  const std::uint64_t h = io::content_hash(huge);
  huge.append(reinterpret_cast<const char*>(&h), 8);
  CHECK(refused(huge));
}
