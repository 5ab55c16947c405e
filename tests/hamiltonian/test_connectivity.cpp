// The connectivity constraint: every accepted copy of long, hot cell-sorting runs is checked by
// a global flood fill of the cell that lost a site (2D and 3D; compartments and whole cells);
// without the constraint the same runs do split cells (the check can fail); the 2D rule is the
// simple-point test on hand-made neighbourhoods.
#include <queue>

#include "cellpotts/hamiltonian/connectivity_constraint.hpp"
#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;

namespace {

// After every accepted copy: is the set that lost the site still one face-connected piece?
template <std::size_t Dim>
struct split_detector {
  cp::scope mode;
  std::size_t checks = 0, splits = 0;
  template <class Lattice>
  double delta(const Lattice&, const cp::attempt_of<Lattice>&) const noexcept { return 0.0; }
  template <class Lattice>
  void after_copy(const Lattice& lat, const cp::attempt_of<Lattice>& a) {
    check(lat, cp::scope_key(lat, a.old_label, mode));
    check(lat, cp::scope_key(lat, a.new_label, mode));  // copies along diagonals could attach a piece by a corner
  }
  template <class Lattice>
  void check(const Lattice& lat, std::size_t key) {
    if (key == 0) return;
    std::size_t size = 0;
    std::vector<cp::site_index> members;
    lat.for_each_site([&](cp::site_index s) {
      if (cp::scope_key(lat, lat[s], mode) == key) members.push_back(s);
    });
    ++checks;
    if (members.empty()) return;
    std::vector<char> seen(lat.geo().storage_size(), 0);
    std::queue<cp::site_index> q;
    q.push(members.front());
    seen[members.front()] = 1;
    const auto faces = cp::stencil<Dim, 1>;
    while (!q.empty()) {
      const auto s = q.front();
      q.pop();
      ++size;
      for (const auto& o : faces) {
        const auto n = lat.canonical(static_cast<cp::site_index>(static_cast<std::int64_t>(s) + lat.geo().linear_offset(o)));
        if (seen[n] || lat[n] == Lattice::outside || cp::scope_key(lat, lat[n], mode) != key) continue;
        seen[n] = 1;
        q.push(n);
      }
    }
    if (size != members.size()) ++splits;
  }
};

template <std::size_t Dim, bool Constrained>
std::pair<std::size_t, std::size_t> hot_sorting_run(int extent, double radius, double target, std::uint64_t attempts,
                                                    std::uint64_t seed) {
  cp::rng g(seed);
  cp::model::cell_sorting_params p;
  p.extent = extent, p.radius = radius, p.target_volume = target, p.temperature = 40;  // hot: cells fray
  auto s = cp::model::make_cell_sorting<Dim>(p, g);
  cp::connectivity_constraint<Dim> keep(s.lat);
  keep.constrain_all(s.lat);
  split_detector<Dim> check{cp::scope::compartment};
  if constexpr (Constrained) {
    cp::hamiltonian<decltype(s.contact), cp::volume_constraint, cp::connectivity_constraint<Dim>, split_detector<Dim>> h(
        s.contact, s.volume, keep, check);
    cp::metropolis<decltype(s.lat), decltype(h), cp::uniform_sampler> mc(s.lat, h, p.temperature, p.order);
    for (std::uint64_t done = 0; done < attempts; done += s.lat.site_count()) mc.sweep(g);
    const auto& d = h.template term<split_detector<Dim>>();
    return {d.checks, d.splits};
  } else {
    cp::hamiltonian<decltype(s.contact), cp::volume_constraint, split_detector<Dim>> h(s.contact, s.volume, check);
    cp::metropolis<decltype(s.lat), decltype(h), cp::uniform_sampler> mc(s.lat, h, p.temperature, p.order);
    for (std::uint64_t done = 0; done < attempts; done += s.lat.site_count()) mc.sweep(g);
    const auto& d = h.template term<split_detector<Dim>>();
    return {d.checks, d.splits};
  }
}

}  // namespace

TEST_CASE("connectivity 2D: no cell splits in 10^6 attempts, flood-filled after every copy", "[hamiltonian][connectivity]") {
  const auto [checks, splits] = hot_sorting_run<2, true>(40, 16, 25, 1000000, 3);
  CHECK(checks > 20000);
  CHECK(splits == 0);
  const auto [free_checks, free_splits] = hot_sorting_run<2, false>(40, 16, 25, 1000000, 3);
  CHECK(free_checks > 20000);
  CHECK(free_splits > 10);  // the same run without the constraint does split cells
}

TEST_CASE("connectivity 3D: no cell splits, flood-filled after every copy", "[hamiltonian][connectivity]") {
  const auto [checks, splits] = hot_sorting_run<3, true>(20, 8, 27, 400000, 5);
  CHECK(checks > 5000);
  CHECK(splits == 0);
  const auto [free_checks, free_splits] = hot_sorting_run<3, false>(20, 8, 27, 400000, 5);
  CHECK(free_splits > 10);
}

TEST_CASE("connectivity 2D: the simple-point test on hand-made neighbourhoods", "[hamiltonian][connectivity]") {
  // Cell A (label a) around the target p = (2, 2); the copy gives p to medium.
  auto allowed = [](const std::vector<std::string>& rows) {
    cp::lattice<2> lat(cp::geometry<2>({5, 5}, {cp::boundary::bounded, cp::boundary::bounded}));
    const auto a = lat.add_compartment(lat.new_cell(), lat.add_type("A"));
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x)
        if (rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] == '#') lat.set_label(lat.index({x, y}), a);
    cp::connectivity_constraint<2> c(lat);
    c.constrain(a);
    const cp::copy_attempt<std::uint16_t> m{lat.index({1, 2}), lat.index({2, 2}), cp::lattice<2>::medium, a};
    return c.allowed(lat, m);
  };
  CHECK(allowed({".....", ".....", ".###.", ".....", "....."}) == false);  // a bar cut in two
  CHECK(allowed({".....", ".##..", ".##..", ".....", "....."}) == true);   // a corner of a square
  CHECK(allowed({".....", "..#..", ".###.", "..#..", "....."}) == false);  // the centre of a plus
  CHECK(allowed({".....", ".###.", ".###.", ".###.", "....."}) == true);   // the centre of a block (a hole, no split)
  CHECK(allowed({".....", ".#.#.", ".###.", ".....", "....."}) == false);  // the bottom of a U: its arms meet only at p
  CHECK(allowed({".....", "..#..", "..#..", ".....", "....."}) == true);   // the end of a stick
  CHECK(allowed({".....", ".#...", "..#..", ".....", "....."}) == true);   // only a corner neighbour: already apart

  // The gaining side: a diagonal copy (order 2) that would attach p by a corner only is vetoed.
  cp::lattice<2> lat(cp::geometry<2>({5, 5}, {cp::boundary::bounded, cp::boundary::bounded}));
  const auto b = lat.add_compartment(lat.new_cell(), lat.add_type("B"));
  lat.set_label(lat.index({1, 1}), b);
  cp::connectivity_constraint<2> c(lat);
  c.constrain(b);
  CHECK_FALSE(c.allowed(lat, {lat.index({1, 1}), lat.index({2, 2}), b, cp::lattice<2>::medium}));
  lat.set_label(lat.index({2, 1}), b);  // now p = (2, 2) has B above it
  CHECK(c.allowed(lat, {lat.index({1, 1}), lat.index({2, 2}), b, cp::lattice<2>::medium}));
}
