// Connectivity constraint: a hard constraint (an `allowed` veto) that keeps every constrained
// compartment — or whole cell — connected through faces (4-neighbours in 2D, 6 in 3D).
//
// A copy disconnects the set that loses the target site p when p was its only link, and — with
// copies beyond face neighbours (order ≥ 2) — the set that gains p when p touches it by an edge
// or a corner only. The rule is local: the copy is allowed when (1) the gaining set has a face
// neighbour of p and (2) the losing set's face neighbours of p are all
// connected to one another by face steps through the losing set's sites of p's full
// neighbourhood (8 sites in 2D, 26 in 3D), p excluded. Then every path that went through p has a detour, so the set stays
// connected: the veto never lets a connected set split. It is conservative: a copy whose
// detour runs outside p's neighbourhood (around a hole, say) is vetoed, as in CompuCell3D's
// local Connectivity plugin (its ConnectivityGlobal flood-fills instead). In 2D it is the
// classic simple-point test T4(p) ≤ 1 (docs/extending.md). Removing a set's last site is
// allowed (no neighbour to keep connected). Sets that are already disconnected stay so; the
// constraint prevents new splits.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/hamiltonian/copy_attempt.hpp"
#include "cellpotts/hamiltonian/scope.hpp"
#include "cellpotts/lattice/lattice.hpp"

namespace cellpotts {

template <std::size_t Dim>
class connectivity_constraint {
  static_assert(Dim == 2 || Dim == 3, "connectivity_constraint: 2D or 3D");
  static constexpr std::size_t ring = Dim == 2 ? 8 : 26;

 public:
  /// Built for one lattice's geometry (its stencil offsets): metropolis checks it is this one.
  template <class Lattice>
  void check(const Lattice& lat) const {
    require_same_geometry("connectivity_constraint", geo_, lat.geo());
  }
  template <class Lattice>
  explicit connectivity_constraint(const Lattice& lat, scope mode = scope::compartment) : mode_(mode), geo_(lat.geo()) {
    // p's full neighbourhood, and which of its sites are face neighbours of p and of each other.
    std::vector<offset<Dim>> around;
    offset<Dim> o{};
    auto visit = [&](auto&& self, std::size_t axis) -> void {
      if (axis == Dim) {
        bool zero = true;
        for (auto v : o) zero = zero && v == 0;
        if (!zero) around.push_back(o);
        return;
      }
      for (int v = -1; v <= 1; ++v) o[axis] = v, self(self, axis + 1);
    };
    visit(visit, 0);
    for (std::size_t i = 0; i < ring; ++i) {
      offsets_[i] = lat.geo().linear_offset(around[i]);
      int nonzero = 0;
      for (auto v : around[i]) nonzero += v != 0;
      if (nonzero == 1) face_mask_ |= 1u << i;
      for (std::size_t j = 0; j < ring; ++j) {
        int diff = 0;
        for (std::size_t a = 0; a < Dim; ++a) diff += std::abs(around[i][a] - around[j][a]);
        if (diff == 1) adjacent_[i] |= 1u << j;
      }
    }
    if constexpr (Dim == 2)  // the same answer for each of the 256 neighbourhoods, looked up
      for (std::uint32_t mine = 0; mine < 256; ++mine)
        if (face_neighbours_connected(mine)) keeps_connected_[mine >> 5] |= 1u << (mine & 31);
  }

  /// Keeps compartment `label` (mode compartment) or cell number `cell` (mode cell) connected.
  void constrain(std::size_t key) {
    if (key >= on_.size()) on_.resize(key + 1, 0);
    on_[key] = 1;
  }
  /// Stops keeping `key` connected (a removed cell whose label will be reused).
  void release(std::size_t key) noexcept {
    if (key < on_.size()) on_[key] = 0;
  }
  /// Every compartment / cell of `lat` that is not part of the environment.
  template <class Lattice>
  void constrain_all(const Lattice& lat) {
    for (std::size_t l = 0; l < lat.label_count(); ++l) {
      const auto label = static_cast<typename Lattice::label_type>(l);
      if (lat.cell_of(label) != environment) constrain(key_of(lat, label));
    }
  }
  [[nodiscard]] bool constrained(std::size_t key) const noexcept { return key != 0 && key < on_.size() && on_[key]; }

  // ----- checkpoints (io/model_state.hpp): which keys are kept connected — a run changes it
  // (every daughter of a division is constrained), so a resumed run must not lose it.
  template <class Writer>
  void save_state(Writer& w) const {
    w.put(static_cast<std::uint8_t>(mode_));
    w.put_vector(on_);
  }
  template <class Reader, class Lattice>
  void load_state(Reader& r, const Lattice&) {
    if (r.template get<std::uint8_t>() != static_cast<std::uint8_t>(mode_))
      throw std::invalid_argument("connectivity_constraint: saved with another scope");
    auto on = r.template get_vector<std::uint8_t>();
    for (const auto v : on)
      if (v > 1) throw std::invalid_argument("connectivity_constraint: a malformed table of constrained keys");
    on_ = std::move(on);
  }

  /// No energy: a pure veto.
  template <class Lattice>
  [[nodiscard]] double delta(const Lattice&, const copy_attempt<typename Lattice::label_type>&) const noexcept {
    return 0.0;
  }

  template <class Lattice>
  [[nodiscard]] bool allowed(const Lattice& lat, const copy_attempt<typename Lattice::label_type>& a) const noexcept {
    const std::size_t lose = key_of(lat, a.old_label), gain = key_of(lat, a.new_label);
    if (lose == gain) return true;
    const bool keep_lose = constrained(lose), keep_gain = constrained(gain);
    if (!keep_lose && !keep_gain) return true;
    std::uint32_t mine = 0, theirs = 0;  // neighbourhood sites of the losing and the gaining set
    const auto* site = lat.data() + a.target;
    if (mode_ == scope::compartment) {  // keys are labels: compare labels
#pragma GCC unroll 26
      for (std::size_t i = 0; i < ring; ++i) {
        const auto n = site[offsets_[i]];
        mine |= static_cast<std::uint32_t>(n == a.old_label) << i;
        theirs |= static_cast<std::uint32_t>(n == a.new_label) << i;
      }
    } else {
      for (std::size_t i = 0; i < ring; ++i) {
        const auto n = site[offsets_[i]];
        if (n == Lattice::outside) continue;
        const std::size_t k = key_of(lat, n);
        if (k == lose) mine |= 1u << i;
        else if (k == gain) theirs |= 1u << i;
      }
    }
    // (1) The source is in the gaining set; if no face neighbour of p is, p would join it by an
    // edge or a corner only: a separate piece.
    if (keep_gain && (theirs & face_mask_) == 0) return false;
    if (!keep_lose) return true;
    if constexpr (Dim == 2) return (keeps_connected_[mine >> 5] >> (mine & 31)) & 1u;  // 8 bits: a table
    else return face_neighbours_connected(mine);
  }

 private:
  /// The losing set's face neighbours of p are connected by face steps through `mine` (its
  /// sites of p's neighbourhood): grow the component of one of them, done when it reaches all.
  [[nodiscard]] bool face_neighbours_connected(std::uint32_t mine) const noexcept {
    const std::uint32_t faces = mine & face_mask_;
    if (std::popcount(faces) <= 1) return true;
    std::uint32_t reached = faces & (~faces + 1), frontier = reached;
    while (frontier) {
      const int i = std::countr_zero(frontier);
      frontier &= frontier - 1;
      const std::uint32_t next = adjacent_[static_cast<std::size_t>(i)] & mine & ~reached;
      reached |= next;
      frontier |= next;
      if ((reached & faces) == faces) return true;
    }
    return false;
  }

  template <class Lattice>
  [[nodiscard]] std::size_t key_of(const Lattice& lat, typename Lattice::label_type l) const noexcept {
    return scope_key(lat, l, mode_);
  }

  scope mode_;
  std::array<std::int64_t, ring> offsets_{};
  std::array<std::uint32_t, ring> adjacent_{};
  std::uint32_t face_mask_ = 0;
  std::array<std::uint32_t, 8> keeps_connected_{};  ///< 2D: face_neighbours_connected of each 8-bit set
  std::vector<std::uint8_t> on_;
  geometry<Dim> geo_;  ///< what the neighbourhood offsets were laid out for
};

}  // namespace cellpotts
