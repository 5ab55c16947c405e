// One proposed Potts copy: the label of `source` would overwrite the label of `target`.
// Passed to every Hamiltonian term as one value, so no term can swap its arguments.
#pragma once

#include "cellpotts/lattice/geometry.hpp"

namespace cellpotts {

template <class Label>
struct copy_attempt {
  site_index source;  ///< real site whose label is copied
  site_index target;  ///< real site that would be overwritten (a neighbour of source)
  Label new_label;    ///< label of source: what target would become
  Label old_label;    ///< label of target now
};

}  // namespace cellpotts
