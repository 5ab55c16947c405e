#include "cellpotts/io/checkpoint.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>

namespace cellpotts::io {


void write_checkpoint(const std::filesystem::path& path, const checkpoint_archive& a) {
  // Streamed to the file: writing never holds a second copy of the sections.
  write_file_streamed(path, [&](const auto& emit) { a.encode_to(emit); });
}

void write_checkpoint(const std::filesystem::path& path, const std::string& model,
                      const std::function<void(checkpoint_archive&)>& save) {
  write_file_streamed(path, [&](const auto& emit) { checkpoint_archive::stream(model, save, emit); });
}

checkpoint_archive checkpoint_archive::read_skipping(const std::filesystem::path& path, std::string_view expected_model,
                                                     const std::vector<std::string>& skip, std::map<std::string, file_extent>& skipped) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io_error(file + ": cannot open for reading");
  in.seekg(0, std::ios::end);
  const auto end = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  std::uint64_t at = 0, hash = content_hash_basis;
  // The next n bytes: into `to` (hashed), or only hashed (to == nullptr); io_error past the
  // checksum's 8 bytes at the end.
  std::string chunk;
  const auto take = [&](std::uint64_t n, std::string* to) {
    if (n > end - 8 - std::min(at, end - 8)) throw io_error(file + ": checkpoint truncated or malformed (a size beyond the end of the file)");
    if (to) to->clear(), to->reserve(static_cast<std::size_t>(n));
    while (n > 0) {
      chunk.resize(static_cast<std::size_t>(std::min<std::uint64_t>(n, std::uint64_t{1} << 22)));
      if (!in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()))) throw io_error(file + ": read error");
      hash = content_hash(chunk, hash);
      if (to) *to += chunk;
      at += chunk.size(), n -= chunk.size();
    }
  };
  const auto size = [&] {
    std::string b;
    take(8, &b);
    std::uint64_t v;
    std::memcpy(&v, b.data(), 8);
    return v;
  };
  if (end < sizeof checkpoint_magic + 16) throw io_error(file + ": not a cellpotts checkpoint");
  std::string head;
  take(sizeof checkpoint_magic, &head);
  {
    std::string first = head;
    first.resize(16);  // check_magic's length test is of a whole file, which this one is
    check_magic(first, file);
  }
  std::string text;
  take(size(), &text);
  checkpoint_archive a(text, path);
  a.check_model(expected_model);
  const auto n = size();
  for (std::uint64_t i = 0; i < n; ++i) {
    take(size(), &text);
    const std::string name = text;
    if (a.has(name) || skipped.count(name)) throw io_error(file + ": section '" + name + "' appears twice");
    const auto bytes = size();
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) {
      skipped[name] = {at, bytes};
      take(bytes, nullptr);
    } else {
      take(bytes, &text);
      a.order_.push_back(name);
      a.sections_[name].put_bytes(text);
    }
  }
  if (at + 8 != end) throw io_error(file + ": checkpoint malformed (bytes after its last section)");
  std::uint64_t stored;
  if (!in.read(reinterpret_cast<char*>(&stored), 8)) throw io_error(file + ": read error");
  if (stored != hash) throw io_error(file + ": checkpoint checksum mismatch (corrupt file)");
  return a;
}

checkpoint_archive read_checkpoint(const std::filesystem::path& path, std::string_view expected_model) {
  return checkpoint_archive::decode(read_file(path), path, expected_model);
}

}  // namespace cellpotts::io
