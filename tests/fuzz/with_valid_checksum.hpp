// The checkpoint harnesses' input: inputs whose first byte is odd get the right checksum in
// place of their last 8 bytes (and 'C' as their first), so that the fuzzer also reaches the
// checks behind the checksum.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "cellpotts/io/files.hpp"

inline std::string with_valid_checksum(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (size > 8 && (data[0] & 1)) {
    bytes[0] = 'C';
    bytes.resize(size - 8);
    const std::uint64_t h = cellpotts::io::content_hash(bytes);
    bytes.append(reinterpret_cast<const char*>(&h), 8);
  }
  return bytes;
}
