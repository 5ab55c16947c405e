// Contacts between labels, for any lattice: who touches whom and over how much, with the
// semantics of CompuCell3D's NeighborTracker plugin — two labels are neighbours when they
// share at least one face (a pixel side: stencil order 1), and their common surface area is
// the number of face bonds between them; medium is a neighbour like any cell; the outside
// beyond a bounded axis is not. Other stencil orders count bonds of that order instead.
//
//   const auto table = neighbour_table(lat);            // per label: (neighbour, area), by label
//   const auto by_type = contact_bonds_by_type(lat);     // types × types, each bond once
//
// Both are recounted from the lattice (O(sites · stencil)): for observers every K MCS, not for
// the sweep.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts {

struct neighbour_contact {
  std::size_t label = 0;   ///< the neighbouring label
  std::int64_t area = 0;   ///< bonds shared with it
  friend bool operator==(const neighbour_contact&, const neighbour_contact&) = default;
};

namespace detail {
/// Calls f(a, b) once for every bond {a, b} of stencil order `order` between two different
/// labels, neither of them `outside`.
template <class Lattice, class F>
void for_each_contact_bond(const Lattice& lat, int order, F&& f, const plane_window& planes = {}) {
  const auto st = stencil_of_order<Lattice::dimension>(order);
  if (st.empty()) throw std::invalid_argument("contacts: stencil order must be 1..4");
  std::vector<std::int32_t> half;  // one of each pair of opposite offsets: each bond once
  for (const auto& o : st) {
    const auto d = static_cast<std::int32_t>(lat.geo().linear_offset(o));
    if (d > 0) half.push_back(d);
  }
  lat.for_each_site_of(planes, [&](site_index s) {
    const auto a = lat[s];
    for (const std::int32_t d : half) {
      const auto b = lat[lat.neighbour(s, d)];
      if (a != b && b != Lattice::outside) f(a, b);
    }
  });
}
}  // namespace detail

/// `area` more bonds between labels a and b in a neighbour table's row of a (kept sorted by label).
inline void add_contact(std::vector<std::vector<neighbour_contact>>& table, std::size_t a, std::size_t b, std::int64_t area = 1) {
  auto& row = table[a];
  const auto it = std::lower_bound(row.begin(), row.end(), b, [](const neighbour_contact& c, std::size_t l) { return c.label < l; });
  if (it != row.end() && it->label == b) it->area += area;
  else row.insert(it, {b, area});
}

/// Per label (index = label): its neighbours and the area shared with each, sorted by label.
/// `planes`: the bonds from those planes' sites only (as contact_bonds_by_type's).
template <class Lattice>
std::vector<std::vector<neighbour_contact>> neighbour_table(const Lattice& lat, int order = 1, const plane_window& planes = {}) {
  std::vector<std::vector<neighbour_contact>> table(lat.label_count());
  detail::for_each_contact_bond(lat, order, [&](auto a, auto b) { add_contact(table, a, b), add_contact(table, b, a); }, planes);
  return table;
}

/// Bonds between different labels by the pair of their types: a symmetric types × types
/// matrix, row-major (entry [t·types + u]), each bond counted once (in both [t][u] and [u][t]
/// when t ≠ u; once on the diagonal when t = u).
/// `planes`: only the bonds from the sites of those planes (along the last axis) towards the
/// later ones — a share of the whole count, the shares of disjoint planes adding up to it (a
/// distributed sweep's processes each count their own: parallel_sweep::summed_over_layers).
template <class Lattice>
std::vector<std::int64_t> contact_bonds_by_type(const Lattice& lat, int order = 1, const plane_window& planes = {}) {
  const std::size_t n = lat.type_count();
  std::vector<std::int64_t> m(n * n, 0);
  detail::for_each_contact_bond(
      lat, order,
      [&](auto a, auto b) {
        const std::size_t t = index_of(lat.type_of(a)), u = index_of(lat.type_of(b));
        ++m[t * n + u];
        if (t != u) ++m[u * n + t];
      },
      planes);
  return m;
}

}  // namespace cellpotts
