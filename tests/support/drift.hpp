// A non-conservative test term: a constant force along axis 0 on every label of one cell,
// ΔE = −f·(x_target − x_source) (minimum image) for copies that move the cell's boundary.
// It drives a cell across periodic edges for the unwrapping tests.
#pragma once

#include <cstdint>

#include "cellpotts/hamiltonian/concepts.hpp"
#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts::testing {

class constant_drift {
 public:
  constant_drift(cell_id cell, double force) : cell_(cell), force_(force) {}
  template <class Lattice>
  double delta(const Lattice& lat, const attempt_of<Lattice>& a) const {
    if (lat.cell_of(a.new_label) != cell_ && lat.cell_of(a.old_label) != cell_) return 0.0;
    const int l = lat.geo().extent(0);
    int dx = lat.coordinate(a.target)[0] - lat.coordinate(a.source)[0];
    if (dx > l / 2) dx -= l;
    if (dx < -l / 2) dx += l;
    return -force_ * dx;
  }

 private:
  cell_id cell_;
  double force_;
};

}  // namespace cellpotts::testing
