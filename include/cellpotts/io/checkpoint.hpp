// Checkpoints of any model: a file of named sections of bytes (the lattice, the label table,
// each field, each term's state, the generator, the counters, and whatever a model or driver
// adds), tagged with the model's name, versioned, checksummed, written atomically.
// io/model_state.hpp fills and reads the sections every CPM has; a model adds its own
// (docs/design.md lists the users). Like Boost.Serialization's archives, a piece of
// state is written through `put` / `put_vector` and read back in the same order; unlike them,
// every read is bounds-checked and every error names the file and the section.
//
// File layout (format 03, little-endian, sizes as u64):
//   "CPCKPT03" · model name (size, bytes) · section count (u64) ·
//   per section: name (size, bytes), payload (size, bytes) · FNV-1a of all preceding bytes (u64)
#pragma once

#include <algorithm>
#include <functional>
#include <memory>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "cellpotts/io/files.hpp"

namespace cellpotts::io {

inline constexpr char checkpoint_magic[8] = {'C', 'P', 'C', 'K', 'P', 'T', '0', '3'};

class checkpoint_archive;

/// Appends plain data to a section.
class byte_writer {
 public:
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put(const T& v) {
    append(&v, sizeof v);
  }
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put_vector(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) append(v.data(), v.size() * sizeof(T));
  }
  /// put_vector's layout for the `n` values that `each(emit)` passes to emit(const T&), written
  /// in place: no temporary vector of a lattice's size (a checkpoint's peak memory).
  /// std::logic_error when `each` emits another count.
  template <class T, class Each>
    requires std::is_trivially_copyable_v<T>
  void put_sequence(std::size_t n, Each&& each) {
    put(static_cast<std::uint64_t>(n));
    if (state_ == state::discarding) {  // the count pass: the size is known without the values
      counted_ += n * sizeof(T);
      return;
    }
    // In memory the values go in place; streamed, out in pieces as they come (append).
    const bool in_place = writable() && state_ == state::open;
    const std::size_t start = bytes_.size();
    if (in_place) bytes_.resize(start + n * sizeof(T));
    std::size_t k = 0;
    each([&](const T& v) {
      if (k == n) throw std::logic_error("checkpoint: more values than declared");
      if (in_place) std::memcpy(bytes_.data() + start + k * sizeof(T), &v, sizeof v);
      else append(&v, sizeof v);
      ++k;
    });
    if (k != n) throw std::logic_error("checkpoint: fewer values than declared");
  }
  void put_string(std::string_view s) {
    put(static_cast<std::uint64_t>(s.size()));
    append(s.data(), s.size());
  }
  /// Raw bytes, no size before them.
  void put_bytes(std::string_view s) { append(s.data(), s.size()); }
  [[nodiscard]] const std::string& bytes() const noexcept { return bytes_; }
  void reserve(std::size_t n) {
    if (state_ == state::open) bytes_.reserve(n);
  }
  /// The bytes, moved out.
  [[nodiscard]] std::string take() && noexcept { return std::move(bytes_); }

 private:
  friend class checkpoint_archive;
  // A streamed checkpoint (checkpoint_archive::stream) sizes its sections first with counting
  // writers (`discarding`), then writes each section's bytes straight to the file (`direct`,
  // through a staging buffer of `spill_at` bytes), so that no section is ever held whole; a
  // writer used after the next section was added is a programming error, never a lost value.
  enum class state : std::uint8_t { open, discarding, direct, closed };
  static constexpr std::size_t spill_at = std::size_t{1} << 20;
  [[nodiscard]] bool writable() const {
    if (state_ == state::open || state_ == state::direct) [[likely]] return true;
    if (state_ == state::closed) throw std::logic_error("checkpoint: a section written to after the next one was added (streamed checkpoint)");
    return false;
  }
  void append(const void* p, std::size_t n) {
    if (state_ == state::open) [[likely]] {
      bytes_.append(static_cast<const char*>(p), n);
      return;
    }
    const bool writing = writable();  // (throws once closed)
    counted_ += n;
    if (!writing) return;  // counting
    if (n >= spill_at) {  // a large array goes to the file as it is, not through the buffer
      spill();
      (*sink_)(std::string_view(static_cast<const char*>(p), n));
      return;
    }
    bytes_.append(static_cast<const char*>(p), n);
    if (bytes_.size() >= spill_at) spill();
  }
  /// Direct: hands the staged bytes to the file.
  void spill() {
    if (!bytes_.empty()) (*sink_)(bytes_);
    bytes_.clear();
  }
  std::string bytes_;
  state state_ = state::open;
  std::uint64_t counted_ = 0;                                       ///< discarding, direct: the bytes written so far
  const std::function<void(std::string_view)>* sink_ = nullptr;    ///< direct: where the bytes go
};

/// Reads a section back; any read past its end is an io_error naming file and section,
/// and a vector is never allocated longer than the bytes that remain.
class byte_reader {
 public:
  byte_reader(std::string_view data, std::string where) : data_(data), where_(std::move(where)) {}
  template <class T>
    requires std::is_trivially_copyable_v<T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  template <class T>
    requires std::is_trivially_copyable_v<T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > (data_.size() - pos_) / sizeof(T)) fail("truncated (a vector longer than the section)");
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
  /// io_error when bytes are left over (a section of another layout).
  void finish() const {
    if (pos_ != data_.size()) fail("has trailing data");
  }
  [[noreturn]] void fail(const std::string& what) const { throw io_error(where_ + ": " + what); }
  [[nodiscard]] const std::string& where() const noexcept { return where_; }

 private:
  void need(std::size_t n) const {
    if (n > data_.size() - pos_) fail("truncated");
  }
  std::string_view data_;
  std::string where_;
  std::size_t pos_ = 0;
};

/// The sections of one checkpoint.
class checkpoint_archive {
 public:
  /// `model` names what wrote it (e.g. "cell-sorting-2d"): a reader checks it.
  explicit checkpoint_archive(std::string model, std::filesystem::path source = {})
      : model_(std::move(model)), source_(std::move(source)) {}

  /// A new section (io_error if the name is taken). In a streamed checkpoint (stream()) the
  /// writer returned is valid until the next add().
  byte_writer& add(const std::string& name) {
    if (mode_ != mode::memory) return add_streamed(name);
    if (sections_.count(name)) throw io_error("checkpoint: section '" + name + "' written twice");
    order_.push_back(name);
    return sections_[name];
  }
  [[nodiscard]] bool has(const std::string& name) const {
    in_memory("has");
    return sections_.count(name) != 0;
  }
  /// A reader of section `name`; io_error naming the file when it is missing.
  [[nodiscard]] byte_reader read(const std::string& name) const {
    in_memory("read");
    const auto it = sections_.find(name);
    if (it == sections_.end()) throw io_error(where() + ": checkpoint has no section '" + name + "'");
    return byte_reader(it->second.bytes(), where() + ": checkpoint section '" + name + "'");
  }
  /// The bytes of section `name` (io_error when missing), e.g. for tools that copy sections.
  [[nodiscard]] const std::string& raw(const std::string& name) const {
    in_memory("raw");
    const auto it = sections_.find(name);
    if (it == sections_.end()) throw io_error(where() + ": checkpoint has no section '" + name + "'");
    return it->second.bytes();
  }
  [[nodiscard]] const std::string& model() const noexcept { return model_; }
  [[nodiscard]] const std::filesystem::path& source() const noexcept { return source_; }
  [[nodiscard]] std::string where() const { return source_.empty() ? std::string("checkpoint") : source_.string(); }
  [[nodiscard]] const std::vector<std::string>& section_names() const noexcept { return order_; }

  /// The file's bytes, in pieces, to `emit(std::string_view)`: the magic, the model, the
  /// sections in the order they were added (each name and bytes with their sizes), then the
  /// FNV-1a checksum of everything before it. The sections are passed as they are, not copied.
  template <class Emit>
  void encode_to(Emit&& emit) const {
    in_memory("encode");
    file_layout<Emit> file{emit};
    file.header(model_, order_.size());
    for (const auto& name : order_) file.section(name, sections_.at(name).bytes());
    file.finish();
  }

  /// The checkpoint that `save(checkpoint_archive&)` fills, in pieces to `emit(std::string_view)`
  /// with one section in memory at a time: encode()'s bytes without holding the whole file.
  /// `save` runs twice — first with writers that discard (the layout needs the section count
  /// before the sections), then for real — and must add the same sections both times
  /// (std::logic_error otherwise).
  template <class Save, class Emit>
  static void stream(const std::string& model, Save&& save, Emit&& emit) {
    checkpoint_archive count(model);
    count.mode_ = mode::count;
    save(count);
    count.flush_streamed();
    file_layout<Emit> file{emit};
    file.header(model, count.order_.size());
    checkpoint_archive out(model);
    out.mode_ = mode::stream;
    out.sizes_ = count.sizes_;  // a section's size precedes its bytes in the file: known from the count
    out.begin_section_ = [&](const std::string& name, std::uint64_t size) { file.section_head(name, size); };
    out.emit_piece_ = [&](std::string_view piece) { file.piece(piece); };
    save(out);
    out.flush_streamed();
    if (out.order_ != count.order_) throw std::logic_error("checkpoint: the save added other sections on its second pass");
    file.finish();
  }

  /// The file's bytes in one string (write_checkpoint streams them to the file instead: the
  /// checkpoint of a large lattice is tens of MB, and a copy would double the peak memory).
  [[nodiscard]] std::string encode() const {
    std::string bytes;
    std::size_t size = 0;
    encode_to([&](std::string_view piece) { size += piece.size(); });
    bytes.reserve(size);
    encode_to([&](std::string_view piece) { bytes += piece; });
    return bytes;
  }

  /// Parses a file's bytes; `path` names it in errors. io_error when it is not a checkpoint,
  /// of another format version, corrupt (checksum), malformed, or written by another model
  /// than `expected_model` (empty: any).
  [[nodiscard]] static checkpoint_archive decode(std::string_view data, const std::filesystem::path& path,
                                                 std::string_view expected_model = {}) {
    const std::string file = path.string();
    check_magic(data, file);
    std::uint64_t stored;
    std::memcpy(&stored, data.data() + data.size() - 8, 8);
    if (stored != content_hash(data.substr(0, data.size() - 8)))
      throw io_error(file + ": checkpoint checksum mismatch (corrupt file)");
    byte_reader r(data.substr(sizeof checkpoint_magic, data.size() - 8 - sizeof checkpoint_magic), file);
    checkpoint_archive a(r.get_string(), path);
    a.check_model(expected_model);
    const auto n = r.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::string name = r.get_string();
      if (a.has(name)) r.fail("section '" + name + "' appears twice");
      a.order_.push_back(name);
      a.sections_[name].put_bytes(r.get_string());
    }
    r.finish();
    return a;
  }

  /// Where a section left out of memory lies in its file (read_skipping).
  struct file_extent {
    std::uint64_t offset = 0, size = 0;
  };
  /// Reads the file at `path` a piece at a time, its checksum checked over every byte, keeping
  /// every section in memory but those named in `skip`, whose place in the file `skipped` gets
  /// (what a process of a distributed run reads of a checkpoint whose lattice it cannot hold
  /// whole: io::read_checkpoint_share). decode()'s errors otherwise.
  [[nodiscard]] static checkpoint_archive read_skipping(const std::filesystem::path& path, std::string_view expected_model,
                                                        const std::vector<std::string>& skip, std::map<std::string, file_extent>& skipped);

 private:
  /// decode()'s first test of a file's first bytes (at least 16 of a whole file).
  static void check_magic(std::string_view first, const std::string& file) {
    if (first.size() >= 8 && std::memcmp(first.data(), "CPCKPT", 6) == 0 && std::memcmp(first.data(), checkpoint_magic, 8) != 0)
      throw io_error(file + ": a checkpoint of format " + std::string(first.substr(6, 2)) +
                     " (an older cellpotts); this version reads format 03: remove it and start the run again");
    if (first.size() < sizeof checkpoint_magic + 8 || std::memcmp(first.data(), checkpoint_magic, sizeof checkpoint_magic) != 0)
      throw io_error(file + ": not a cellpotts checkpoint");
  }
  void check_model(std::string_view expected_model) const {
    if (!expected_model.empty() && model_ != expected_model)
      throw io_error(where() + ": a checkpoint of model '" + model_ + "', not of '" + std::string(expected_model) + "'");
  }
  enum class mode : std::uint8_t { memory, count, stream };
  void in_memory(const char* what) const {
    if (mode_ != mode::memory) throw std::logic_error(std::string("checkpoint: ") + what + " of a streamed checkpoint");
  }
  byte_writer& add_streamed(const std::string& name) {
    if (std::find(order_.begin(), order_.end(), name) != order_.end())
      throw io_error("checkpoint: section '" + name + "' written twice");
    flush_streamed();
    auto& w = *streamed_.emplace_back(std::make_unique<byte_writer>());
    if (mode_ == mode::count) {
      w.state_ = byte_writer::state::discarding;
    } else {
      if (order_.size() >= sizes_.size()) throw std::logic_error("checkpoint: the save added other sections on its second pass");
      begin_section_(name, sizes_[order_.size()]);
      w.state_ = byte_writer::state::direct;
      w.sink_ = &emit_piece_;
    }
    order_.push_back(name);
    return w;
  }
  /// Ends the section being filled (count: notes its size; stream: writes its last bytes and
  /// checks that it is the size counted) and closes its writer.
  void flush_streamed() {
    if (streamed_.empty() || streamed_.back()->state_ == byte_writer::state::closed) return;
    byte_writer& w = *streamed_.back();
    if (mode_ == mode::count) {
      sizes_.push_back(w.counted_);
    } else {
      w.spill();
      if (w.counted_ != sizes_[order_.size() - 1])
        throw std::logic_error("checkpoint: section '" + order_.back() + "' has " + std::to_string(w.counted_) + " bytes on the save's second pass, " +
                               std::to_string(sizes_[order_.size() - 1]) + " on its first");
    }
    std::string().swap(w.bytes_);
    w.state_ = byte_writer::state::closed;
  }
  /// The file layout (format 03), piece by piece to `emit`, with the running checksum: the one
  /// writer of the layout, for encode_to() and stream() alike.
  template <class Emit>
  struct file_layout {
    Emit& emit;
    std::uint64_t hash = content_hash_basis;
    void piece(std::string_view p) {
      hash = content_hash(p, hash);
      emit(p);
    }
    void size(std::uint64_t n) { piece({reinterpret_cast<const char*>(&n), sizeof n}); }
    void header(const std::string& model, std::size_t sections) {
      piece({checkpoint_magic, sizeof checkpoint_magic});
      size(model.size());
      piece(model);
      size(sections);
    }
    void section_head(const std::string& name, std::uint64_t bytes) {
      size(name.size());
      piece(name);
      size(bytes);
    }
    void section(const std::string& name, const std::string& bytes) {
      section_head(name, bytes.size());
      piece(bytes);
    }
    void finish() { emit(std::string_view(reinterpret_cast<const char*>(&hash), sizeof hash)); }
  };

  std::string model_;
  std::filesystem::path source_;
  std::vector<std::string> order_;
  std::map<std::string, byte_writer> sections_;
  mode mode_ = mode::memory;
  std::vector<std::unique_ptr<byte_writer>> streamed_;  ///< stream / count: every section's writer, closed once written
  std::vector<std::uint64_t> sizes_;                    ///< count: the sections' sizes so far; stream: the count's
  std::function<void(const std::string&, std::uint64_t)> begin_section_;  ///< stream: a section's name and size to the file
  std::function<void(std::string_view)> emit_piece_;                      ///< stream: bytes of the open section to the file
};

/// Writes the archive atomically (temporary file, fsync, rename).
void write_checkpoint(const std::filesystem::path& path, const checkpoint_archive& a);
/// Writes the checkpoint that `save` fills (checkpoint_archive::stream: one section in memory at
/// a time, `save` called twice), atomically. What a driver uses for a large lattice.
void write_checkpoint(const std::filesystem::path& path, const std::string& model,
                      const std::function<void(checkpoint_archive&)>& save);
/// Reads and checks a checkpoint file (see checkpoint_archive::decode).
[[nodiscard]] checkpoint_archive read_checkpoint(const std::filesystem::path& path, std::string_view expected_model = {});

}  // namespace cellpotts::io
