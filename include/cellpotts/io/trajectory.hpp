// trajectory.csv of a run: `mcs`, then V_, x_, y_, z_ for nucleus, cytoplasm,
// lamellipodium, body (cytoplasm + nucleus) and cell (all three); unwrapped centres of mass
// in lattice units; `nan` for an empty compartment.
#pragma once

#include <string>

#include "cellpotts/model/simulation.hpp"

namespace cellpotts::io {

inline constexpr const char* trajectory_compartments[] = {"nucleus", "cytoplasm", "lamellipodium", "body", "cell"};

[[nodiscard]] std::string trajectory_header();
[[nodiscard]] std::string trajectory_row(const model::cell_record& r);

}  // namespace cellpotts::io
