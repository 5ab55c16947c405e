// Conformance checks for authors of terms, installed with the library (as OpenMM runs each
// force's test on every platform, the suite runs these on every term of the toolkit, and a
// custom term runs the same ones):
//
//   auto r = cellpotts::testing::check_energy_differences(h, lat, g, 10000);
//   assert(r.copies == 10000 && r.worst < 1e-12);
//
// A conservative term (delta and total) must predict, before every copy, the change of its
// total: ΔE = E(after) − E(before). The check draws random live copies (any real site, a
// neighbour of copy order 1..max_order, neither frozen, different labels, allowed by a hard
// constraint if the term has one), applies each as the sweep does (lattice::copy, then the
// term's after_copy when it listens) and reports the worst |ΔE − (E1 − E0)| / (1 + |E1|).
// The lattice is changed by the copies.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "cellpotts/core/random.hpp"
#include "cellpotts/hamiltonian/concepts.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts::testing {

/// A random copy attempt between a real site and one of its neighbours of order `order` that
/// would change the lattice (neither site frozen, different labels), or false after max(1000,
/// 4·sites) tries (a small cell in a large lattice has few live pairs).
template <class Lattice, class Generator>
bool random_attempt(const Lattice& lat, Generator& g, int order, copy_attempt<typename Lattice::label_type>& out) {
  const auto st = stencil_of_order<Lattice::dimension>(order);
  const std::size_t max_tries = std::max<std::size_t>(1000, 4 * lat.site_count());
  for (std::size_t tries = 0; tries < max_tries; ++tries) {
    const site_index s = lat.geo().real_site(uniform_below(g, lat.site_count()));
    const auto d = lat.geo().linear_offset(st[uniform_below(g, st.size())]);
    const site_index t = lat.canonical(static_cast<site_index>(static_cast<std::int64_t>(s) + d));
    if (lat.frozen(lat[s]) || lat.frozen(lat[t]) || lat[s] == lat[t]) continue;
    out = {s, t, lat[s], lat[t]};
    return true;
  }
  return false;
}

/// Applies `a` as the sweep does and returns ΔE predicted before it minus the change of the
/// term's total, relative to 1 + |E(after)|; `total` is E(before) on entry, E(after) on return.
template <class Term, class Lattice>
  requires ConservativeTerm<Term, Lattice>
double energy_difference_error(Term& term, Lattice& lat, const copy_attempt<typename Lattice::label_type>& a, double& total) {
  const double predicted = term.delta(lat, a);
  lat.copy(a.source, a.target);
  if constexpr (CopyListener<Term, Lattice>) term.after_copy(lat, a);
  const double after = term.total(lat);
  const double error = std::fabs(predicted - (after - total)) / (1.0 + std::fabs(after));
  total = after;
  return error;
}

struct energy_check_result {
  std::size_t copies = 0;  ///< copies checked (fewer than asked when no live copy was found)
  double worst = 0.0;      ///< the largest relative error of energy_difference_error
};

/// The check on up to `copies` random live copies of orders 1..max_order.
template <class Term, class Lattice, class Generator>
  requires ConservativeTerm<Term, Lattice>
energy_check_result check_energy_differences(Term& term, Lattice& lat, Generator& g, std::size_t copies, int max_order = 2) {
  energy_check_result r;
  double total = term.total(lat);
  for (std::size_t tries = 0; r.copies < copies && tries < 100 * copies + 1000; ++tries) {
    copy_attempt<typename Lattice::label_type> a{};
    if (!random_attempt(lat, g, 1 + static_cast<int>(uniform_below(g, static_cast<std::uint64_t>(max_order))), a)) break;
    if constexpr (HardConstraint<Term, Lattice>) {
      if (!term.allowed(lat, a)) continue;
    }
    r.worst = std::max(r.worst, energy_difference_error(term, lat, a, total));
    ++r.copies;
  }
  return r;
}

}  // namespace cellpotts::testing
