#include "cellpotts/io/checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <type_traits>

#include "cellpotts/io/files.hpp"

namespace cellpotts::io {

namespace {

// Version 02 added the trajectory hash.
constexpr char magic[8] = {'C', 'P', 'C', 'K', 'P', 'T', '0', '2'};

class writer {
 public:
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    out_ += s;
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class reader {
 public:
  reader(std::string_view data, const std::filesystem::path& path) : data_(data), path_(path) {}
  template <class T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, data_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > (data_.size() - pos_) / sizeof(T)) throw io_error(path_.string() + ": checkpoint is truncated (a vector longer than the file)");
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), data_.data() + pos_, n * sizeof(T));  // an empty vector's data() may be null
    pos_ += n * sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(data_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  [[nodiscard]] bool done() const { return pos_ == data_.size(); }

 private:
  void need(std::size_t n) const {
    if (n > data_.size() - pos_) throw io_error(path_.string() + ": checkpoint is truncated");
  }
  std::string_view data_;
  std::filesystem::path path_;
  std::size_t pos_ = 0;
};

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const checkpoint& c) {
  writer w;
  w.bytes().append(magic, sizeof magic);
  const auto& s = c.state;
  w.put(s.mcs);
  w.put(s.first_detachment);
  w.put(static_cast<std::uint8_t>(s.creation_finished));
  w.put(static_cast<std::uint8_t>(s.detached_now));
  w.put(s.counts);
  w.put(s.generator);
  w.put(s.targets);
  w.put_vector(s.labels);
  w.put_vector(s.images);
  w.put_vector(s.field);
  w.put_vector(s.boundary_order);
  w.put(c.trajectory_bytes);
  w.put(c.trajectory_hash);
  w.put(c.wall_seconds);
  w.put_string(c.config_toml);
  w.put(content_hash(w.bytes()));
  write_file_atomically(path, w.bytes());
}

checkpoint read_checkpoint(const std::filesystem::path& path) { return parse_checkpoint(read_file(path), path); }

checkpoint parse_checkpoint(std::string_view data, const std::filesystem::path& path) {
  if (data.size() < sizeof magic + 8 || std::memcmp(data.data(), magic, sizeof magic) != 0)
    throw io_error(path.string() + ": not a cellpotts checkpoint (or another format version)");
  std::uint64_t stored;
  std::memcpy(&stored, data.data() + data.size() - 8, 8);
  if (stored != content_hash(data.substr(0, data.size() - 8)))
    throw io_error(path.string() + ": checkpoint checksum mismatch (corrupt file)");
  reader r(data.substr(sizeof magic, data.size() - 8 - sizeof magic), path);
  checkpoint c;
  auto& s = c.state;
  s.mcs = r.get<std::uint64_t>();
  s.first_detachment = r.get<std::uint64_t>();
  s.creation_finished = r.get<std::uint8_t>() != 0;
  s.detached_now = r.get<std::uint8_t>() != 0;
  s.counts = r.get<sweep_counts>();
  s.generator = r.get<rng::state_type>();
  s.targets = r.get<std::array<double, 3>>();
  s.labels = r.get_vector<model::lattice3::label_type>();
  s.images = r.get_vector<model::lattice3::image_type>();
  s.field = r.get_vector<double>();
  s.boundary_order = r.get_vector<site_index>();
  c.trajectory_bytes = r.get<std::uint64_t>();
  c.trajectory_hash = r.get<std::uint64_t>();
  c.wall_seconds = r.get<double>();
  c.config_toml = r.get_string();
  if (!r.done()) throw io_error(path.string() + ": checkpoint has trailing data");
  // Fields that need no lattice to check; restore() checks the rest against its model.
  auto invalid = [&](const std::string& what) { throw io_error(path.string() + ": checkpoint is inconsistent: " + what); };
  if (s.generator == rng::state_type{}) invalid("the random generator state is all zero");
  if (s.first_detachment > s.mcs) invalid("first detachment after the current MCS");
  if (!(s.counts.accepted <= s.counts.evaluated && s.counts.evaluated <= s.counts.attempts))
    invalid("counters out of order (accepted <= evaluated <= attempts)");
  for (double t : s.targets)
    if (!std::isfinite(t) || t < 0) invalid("a target volume is negative or not finite");
  if (s.labels.empty() || s.labels.size() != s.images.size() || s.labels.size() != s.field.size())
    invalid("labels, images and field differ in length (" + std::to_string(s.labels.size()) + ", " +
            std::to_string(s.images.size()) + ", " + std::to_string(s.field.size()) + ")");
  for (double f : s.field)
    if (!std::isfinite(f) || f < 0) invalid("an F-actin value is negative or not finite");
  if (!std::isfinite(c.wall_seconds) || c.wall_seconds < 0) invalid("wall time is negative or not finite");
  return c;
}

}  // namespace cellpotts::io
