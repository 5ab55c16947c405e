// Checkpoints of the crawling cell (the generic sections of io/model_state.hpp plus its own):
// a state round-trips exactly; a file whose checksum is valid but whose content is
// inconsistent is refused on load, never accepted, crashed on or hung on
// (docs/reliability.md). The damage is done byte by byte at the documented layout of each
// section, so the test also pins that layout.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include <unistd.h>

#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/model/crawling_cell/output.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;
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

/// A copy of `a` with section `name`'s bytes changed by `change` (or the section left out).
io::checkpoint_archive with_section(const io::checkpoint_archive& a, const std::string& name,
                                    const std::function<void(std::string&)>& change, bool drop = false) {
  io::checkpoint_archive b(a.model());
  for (const auto& n : a.section_names()) {
    std::string bytes = a.raw(n);
    if (n == name) {
      if (drop) continue;
      change(bytes);
    }
    b.add(n).put_bytes(bytes);
  }
  return b;
}

template <class T>
void poke(std::string& bytes, std::size_t at, T v) {
  REQUIRE(at + sizeof v <= bytes.size());
  std::memcpy(bytes.data() + at, &v, sizeof v);
}
template <class T>
T peek(const std::string& bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

}  // namespace

TEST_CASE("checkpoint: a saved state restores to an identical continuation", "[io][checkpoint]") {
  scratch s;
  m::simulation a(small_cell(), 7);
  for (int t = 0; t < 40; ++t) a.step();
  m::write_run_checkpoint(s.dir / "c.bin", a, {123, 456, 1.5, "seed = 7\n"});
  const auto back = m::read_run_checkpoint(s.dir / "c.bin");
  CHECK(back.position.trajectory_bytes == 123);
  CHECK(back.position.trajectory_hash == 456);
  CHECK(back.position.wall_seconds == 1.5);
  CHECK(back.position.config_toml == "seed = 7\n");
  m::simulation b(small_cell(), 1);
  b.restore(back.state);
  for (int t = 0; t < 40; ++t) a.step(), b.step();
  io::checkpoint_archive sa(m::simulation::checkpoint_model), sb(m::simulation::checkpoint_model);
  a.save(sa);
  b.save(sb);
  CHECK(sa.encode() == sb.encode());  // every section, byte for byte
  CHECK(a.generator() == b.generator());
}

TEST_CASE("checkpoint: inconsistent contents with a valid checksum are refused", "[io][checkpoint]") {
  scratch s;
  m::simulation sim(small_cell(), 3);
  for (int t = 0; t < 30; ++t) sim.step();
  io::checkpoint_archive good(m::simulation::checkpoint_model);
  sim.save(good);
  good.add("run").put_bytes(std::string(24, '\0') + std::string(8, '\0'));  // bytes, hash, wall, empty config
  const auto& lat = sim.lattice();
  const std::size_t n = lat.site_count();
  // "lattice": u32 dim, u32 label size, 3 × i32 extent, labels (u64 n, n × u16), images (u64 n, n × 3 × i16)
  const std::size_t labels_at = 4 + 4 + 12 + 8, images_at = labels_at + 2 * n + 8;
  const std::size_t floor_site = 0;  // geometry order: the first real site is (0, 0, 0), substrate
  REQUIRE(lat.frozen(lat[lat.index({0, 0, 0})]));
  std::size_t mid = 0;  // a cytoplasm site
  while (lat[lat.geo().real_site(mid)] != sim.cell().labels.cytoplasm) ++mid;
  const auto label_at = [&](std::size_t k) { return lat[lat.geo().real_site(k)]; };
  const std::size_t cytoplasm = sim.cell().labels.cytoplasm;

  using change = std::function<void(std::string&)>;
  struct damage {
    std::string what, section;
    change f;
    bool drop = false;
  };
  const std::vector<damage> damages = {
      {"a label outside the table", "lattice", [&](std::string& b) { poke<std::uint16_t>(b, labels_at + 2 * mid, 200); }},
      {"the reserved outside label", "lattice", [&](std::string& b) { poke<std::uint16_t>(b, labels_at + 2 * mid, 1); }},
      {"a substrate site overwritten", "lattice", [&](std::string& b) { poke<std::uint16_t>(b, labels_at + 2 * floor_site, label_at(mid)); }},
      {"a substrate label in the bulk", "lattice", [&](std::string& b) { poke<std::uint16_t>(b, labels_at + 2 * mid, label_at(floor_site)); }},
      {"an image on the bounded z axis", "lattice", [&](std::string& b) { poke<std::int16_t>(b, images_at + 6 * mid + 4, 1); }},
      {"another extent", "lattice", [&](std::string& b) { poke<std::int32_t>(b, 8, 25); }},
      {"another label type", "lattice", [&](std::string& b) { poke<std::uint32_t>(b, 4, 4); }},
      {"a labels vector one short", "lattice", [&](std::string& b) { poke<std::uint64_t>(b, labels_at - 8, n - 1); }},
      {"a vector of 2^61 elements", "lattice", [&](std::string& b) { poke<std::uint64_t>(b, labels_at - 8, 1ULL << 61); }},
      {"the lattice section cut short", "lattice", [&](std::string& b) { b.resize(b.size() / 2); }},
      {"trailing bytes in the lattice section", "lattice", [&](std::string& b) { b += "x"; }},
      // "labels": u32 type count, cells (u64 k, k × u32), types (u64 k, k × u8), frozen (u64 k, k × u8), free, last cell
      {"another number of types", "labels", [&](std::string& b) { poke<std::uint32_t>(b, 0, 9); }},
      {"a frozen flag of 2", "labels", [&](std::string& b) {
         const auto k = peek<std::uint64_t>(b, 4);
         poke<std::uint8_t>(b, 4 + 8 + 4 * k + 8 + k + 8 + 2, 2);
       }},
      {"an unknown type", "labels", [&](std::string& b) {
         const auto k = peek<std::uint64_t>(b, 4);
         poke<std::uint8_t>(b, 4 + 8 + 4 * k + 8 + 2, 200);
       }},
      {"a boundary index out of range", "boundary", [](std::string& b) { poke<std::uint32_t>(b, 8, 1u << 30); }},
      {"a duplicated boundary index", "boundary", [](std::string& b) { poke<std::uint32_t>(b, 12, peek<std::uint32_t>(b, 8)); }},
      {"a boundary list one short", "boundary", [](std::string& b) {
         poke<std::uint64_t>(b, 0, peek<std::uint64_t>(b, 0) - 1);
         b.resize(b.size() - 4);
       }},
      {"members of two labels swapped", "members", [&](std::string& b) {
         // label 0 (medium) comes first: its first member and the last entry (another label)
         const auto first = peek<std::uint32_t>(b, 8), last = peek<std::uint32_t>(b, b.size() - 4);
         poke<std::uint32_t>(b, 8, last);
         poke<std::uint32_t>(b, b.size() - 4, first);
       }},
      // "term.1" (the volume constraint): u64 k, k × (λ, target)
      {"a negative target", "term.1", [&](std::string& b) { poke<double>(b, 8 + 16 * cytoplasm + 8, -5.0); }},
      {"a NaN target", "term.1", [&](std::string& b) { poke<double>(b, 8 + 16 * cytoplasm + 8, std::nan("")); }},
      {"targets that do not add up", "term.1", [&](std::string& b) { poke<double>(b, 8 + 16 * cytoplasm + 8, peek<double>(b, 8 + 16 * cytoplasm + 8) + 10); }},
      {"a negative lambda", "term.1", [&](std::string& b) { poke<double>(b, 8 + 16 * cytoplasm, -1.0); }},
      {"a NaN in the field", "field.factin", [&](std::string& b) { poke<double>(b, 8 + 8 * mid, std::nan("")); }},
      {"a negative field value", "field.factin", [&](std::string& b) { poke<double>(b, 8 + 8 * mid, -1.0); }},
      {"a field one short", "field.factin", [&](std::string& b) {
         poke<std::uint64_t>(b, 0, n - 1);
         b.resize(b.size() - 8);
       }},
      {"an all-zero generator state", "rng", [](std::string& b) { b.assign(32, '\0'); }},
      // "counters": u64 mcs, attempts, evaluated, accepted
      {"counters out of order", "counters", [](std::string& b) { poke<std::uint64_t>(b, 24, peek<std::uint64_t>(b, 8) + 1); }},
      {"a detachment after the current MCS", "crawling", [](std::string& b) { poke<std::uint64_t>(b, 0, 1000); }},
      {"a flag of 7", "crawling", [](std::string& b) { poke<std::uint8_t>(b, 8, 7); }},
      {"another copy order", "sweep", [](std::string& b) { poke<std::int32_t>(b, 8, 2); }},
      {"a zero temperature", "sweep", [](std::string& b) { poke<double>(b, 0, 0.0); }},
      {"a negative wall time", "run", [](std::string& b) { poke<double>(b, 16, -1.0); }},
      {"no generator", "rng", {}, true},
      {"no boundary order", "boundary", {}, true},
      {"no lattice", "lattice", {}, true},
  };
  auto load = [&](const io::checkpoint_archive& a) {
    io::write_checkpoint(s.dir / "c.bin", a);
    const auto c = m::read_run_checkpoint(s.dir / "c.bin");
    m::simulation fresh(small_cell(), 1);
    fresh.restore(c.state);
  };
  load(good);  // the undamaged state loads
  for (const auto& d : damages) {
    INFO(d.what);
    std::string message;
    try {
      load(with_section(good, d.section, d.f, d.drop));
    } catch (const io::io_error& e) {
      message = e.what();
    }
    CHECK(message.find("c.bin") != std::string::npos);  // refused, naming the file
  }
}

TEST_CASE("checkpoint: truncated, corrupted, foreign or old files are refused", "[io][checkpoint]") {
  scratch s;
  m::simulation sim(small_cell(), 3);
  m::write_run_checkpoint(s.dir / "c.bin", sim, {0, 0, 0.0, "x"});
  const std::string bytes = io::read_file(s.dir / "c.bin");
  auto refusal = [&](const std::string& content) -> std::string {
    io::write_file_atomically(s.dir / "d.bin", content);
    // The reader a piece at a time (a distributed run's share) refuses the same files.
    std::map<std::string, io::checkpoint_archive::file_extent> skipped;
    CHECK_THROWS_AS(io::checkpoint_archive::read_skipping(s.dir / "d.bin", m::simulation::checkpoint_model, {"lattice"}, skipped), io::io_error);
    try {
      (void)m::read_run_checkpoint(s.dir / "d.bin");
    } catch (const io::io_error& e) {
      return e.what();
    }
    return "";
  };
  auto with_checksum = [](std::string b) {
    b.resize(b.size() - 8);
    const std::uint64_t h = io::content_hash(b);
    b.append(reinterpret_cast<const char*>(&h), 8);
    return b;
  };
  CHECK(refusal(bytes.substr(0, bytes.size() / 2)).find("d.bin") != std::string::npos);
  CHECK(refusal("").find("not a cellpotts checkpoint") != std::string::npos);
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  CHECK(refusal(flipped).find("checksum") != std::string::npos);
  // The format of earlier versions: refused with a message that says what to do.
  std::string old = bytes;
  old[7] = '2';
  CHECK(refusal(with_checksum(old)).find("format 02") != std::string::npos);
  // Another model's checkpoint.
  io::checkpoint_archive other("cell-sorting-2d");
  other.add("lattice").put(1);
  CHECK(refusal(other.encode()).find("cell-sorting-2d") != std::string::npos);
  // A section count of 2^40 behind a valid checksum: refused, nothing allocated for it.
  std::string many = bytes;
  const std::size_t count_at = 8 + 8 + std::strlen(m::simulation::checkpoint_model);
  const std::uint64_t huge = 1ULL << 40;
  std::memcpy(many.data() + count_at, &huge, 8);
  CHECK(refusal(with_checksum(many)).find("truncated") != std::string::npos);
}

TEST_CASE("checkpoint: read a piece at a time, the sections decode() reads, and where the skipped ones lie", "[io][checkpoint]") {
  scratch s;
  m::simulation sim(small_cell(), 3);
  for (int i = 0; i < 20; ++i) sim.step();
  m::write_run_checkpoint(s.dir / "c.bin", sim, {0, 0, 0.0, "x"});
  const std::string bytes = io::read_file(s.dir / "c.bin");
  const auto whole = io::checkpoint_archive::decode(bytes, s.dir / "c.bin");
  std::map<std::string, io::checkpoint_archive::file_extent> skipped;
  const auto part = io::checkpoint_archive::read_skipping(s.dir / "c.bin", whole.model(), {"lattice", "no such section"}, skipped);
  REQUIRE(skipped.size() == 1);
  const auto [offset, size] = skipped.at("lattice");
  CHECK(bytes.substr(offset, size) == whole.raw("lattice"));
  CHECK_FALSE(part.has("lattice"));
  std::vector<std::string> rest;
  for (const auto& n : whole.section_names())
    if (n != "lattice") {
      rest.push_back(n);
      CHECK(part.raw(n) == whole.raw(n));
    }
  CHECK(part.section_names() == rest);
  CHECK_THROWS_WITH(io::checkpoint_archive::read_skipping(s.dir / "c.bin", "another-model", {}, skipped), Catch::Matchers::Contains("another-model"));
  CHECK_THROWS_WITH(io::checkpoint_archive::read_skipping(s.dir / "none.bin", "", {}, skipped), Catch::Matchers::Contains("cannot open"));
}

TEST_CASE("checkpoint: the streamed file is encode()'s bytes, its checksum that of a plain FNV-1a over them", "[io][checkpoint]") {
  io::checkpoint_archive a("stream-test");
  std::string big(300000, '\0');  // larger than the writer's buffer: written past it
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>((i * 131) % 251);
  a.add("small").put(std::uint64_t{42});
  a.add("big").put_string(big);
  a.add("empty");
  const fs::path path = fs::temp_directory_path() / ("cellpotts-stream-" + std::to_string(::getpid()) + ".bin");
  io::write_checkpoint(path, a);
  const std::string file = io::read_file(path);
  fs::remove(path);
  CHECK(file == a.encode());
  // Independent of the encoder: the layout read by hand, and the checksum over the rest.
  REQUIRE(file.size() > 8);
  std::uint64_t stored = 0;
  std::memcpy(&stored, file.data() + file.size() - 8, 8);
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i + 8 < file.size(); ++i) h = (h ^ static_cast<unsigned char>(file[i])) * 0x100000001b3ULL;
  CHECK(stored == h);
  const auto back = io::checkpoint_archive::decode(file, "streamed", "stream-test");
  CHECK(back.section_names() == std::vector<std::string>{"small", "big", "empty"});
  CHECK(back.read("big").get_string() == big);
}

TEST_CASE("checkpoint: a streamed checkpoint is encode()'s bytes, one section in memory at a time", "[io][checkpoint]") {
  auto sim = m::simulation(small_cell(), 7);
  for (int i = 0; i < 30; ++i) sim.step();
  io::checkpoint_archive whole(m::simulation::checkpoint_model);
  sim.save(whole);
  whole.add("extra").put_string("after the model's sections");
  auto save = [&](io::checkpoint_archive& a) {
    sim.save(a);
    a.add("extra").put_string("after the model's sections");
  };
  std::string streamed;
  io::checkpoint_archive::stream(m::simulation::checkpoint_model, save, [&](std::string_view p) { streamed += p; });
  CHECK(streamed == whole.encode());
  const fs::path path = fs::temp_directory_path() / ("cellpotts-streamed-" + std::to_string(::getpid()) + ".bin");
  io::write_checkpoint(path, m::simulation::checkpoint_model, save);
  CHECK(io::read_file(path) == whole.encode());
  fs::remove(path);

  // Misuse is a logic_error, never a silently different file.
  auto stale_writer = [](io::checkpoint_archive& a) {
    auto& first = a.add("first");
    a.add("second").put(1);
    first.put(2);  // the first section was already written out
  };
  CHECK_THROWS_AS(io::checkpoint_archive::stream("m", stale_writer, [](std::string_view) {}), std::logic_error);
  int pass = 0;
  auto unsteady = [&](io::checkpoint_archive& a) { a.add(++pass == 1 ? "one" : "two").put(1); };
  CHECK_THROWS_AS(io::checkpoint_archive::stream("m", unsteady, [](std::string_view) {}), std::logic_error);
  auto reads_back = [](io::checkpoint_archive& a) { (void)a.has("x"); };
  CHECK_THROWS_AS(io::checkpoint_archive::stream("m", reads_back, [](std::string_view) {}), std::logic_error);
  pass = 0;
  auto growing = [&](io::checkpoint_archive& a) {  // the same section, longer on the second pass
    a.add("one").put_vector(std::vector<int>(++pass == 1 ? 3 : 4, 0));
  };
  CHECK_THROWS_WITH(io::checkpoint_archive::stream("m", growing, [](std::string_view) {}), Catch::Matchers::Contains("section 'one' has"));
  pass = 0;
  auto fewer = [&](io::checkpoint_archive& a) {
    a.add("one").put(1);
    if (++pass == 1) a.add("two").put(2);
  };
  CHECK_THROWS_AS(io::checkpoint_archive::stream("m", fewer, [](std::string_view) {}), std::logic_error);
}

TEST_CASE("checkpoint: a streamed section goes to the file in pieces, never held whole", "[io][checkpoint]") {
  // A lattice-sized section: small values, an 8 MB sequence written in place, a 3 MB vector.
  std::vector<std::uint16_t> big(1'500'000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint16_t>(i * 7);
  auto save = [&](io::checkpoint_archive& a) {
    auto& w = a.add("lattice");
    w.put(std::uint32_t{3});
    w.put_string("labels");
    w.put_sequence<std::uint32_t>(2'000'000, [](auto&& emit) {
      for (std::uint32_t i = 0; i < 2'000'000; ++i) emit(i * 2654435761u);
    });
    w.put_vector(big);
    w.put(2.5);
    a.add("small").put(std::uint64_t{42});
  };
  io::checkpoint_archive whole("pieces");
  save(whole);
  std::string streamed;
  std::size_t largest = 0;
  io::checkpoint_archive::stream("pieces", save, [&](std::string_view p) {
    streamed += p;
    largest = std::max(largest, p.size());
  });
  CHECK(streamed == whole.encode());
  CHECK(whole.raw("lattice").size() > 11'000'000);
  CHECK(largest <= big.size() * sizeof(std::uint16_t));  // the one vector passed as it is; the sequence in pieces
  CHECK(largest < whole.raw("lattice").size() / 3);
}
