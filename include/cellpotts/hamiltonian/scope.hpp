// What a per-cell term or constraint applies to: each compartment (label), or each whole cell
// (all its compartments together). The key of medium, walls and the rest of the environment
// is 0 and carries nothing.
#pragma once

#include <cstddef>
#include <cstdint>

#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts {

enum class scope : std::uint8_t {
  compartment,  ///< each label (CompuCell3D: each compartment is a cell of its own)
  cell,         ///< each cell; the faces and paths between its compartments are inside it
};

/// The key `label` counts under: the label itself, or its cell's number; 0 for the environment.
template <class Lattice>
[[nodiscard]] constexpr std::size_t scope_key(const Lattice& lat, typename Lattice::label_type label, scope s) noexcept {
  if (lat.cell_of(label) == environment) return 0;
  return s == scope::cell ? index_of(lat.cell_of(label)) : static_cast<std::size_t>(label);
}

}  // namespace cellpotts
