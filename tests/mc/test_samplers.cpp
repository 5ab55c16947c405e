// The boundary-set sampler against the uniform reference sampler.
//
// 1. With the lattice fixed, the number of boundary hits per MCS must be Binomial(N, |B|/N):
//    the exact law of how many of N uniform draws land in B.
// 2. With the real dynamics, statistics of independent replicas must agree between the two
//    samplers: the mean number of accepted copies per MCS (sensitive to the MCS clock: a
//    clock rescaled by |B|/N fails it), the mean volume and the mean interface area at
//    equilibrium. Welch's t-test on replica means, each at a false-alarm rate of 1e-4
//    (Bonferroni: 6 statistics, family rate 6e-4 for a random seed; the seeds are fixed).
// The pair sampler is held to the same two tests.
#include <boost/math/distributions/students_t.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <type_traits>
#include <vector>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "support/catch.hpp"
#include "support/random_system.hpp"
#include "support/tissues.hpp"

namespace cp = cellpotts;
using cp::boundary;

namespace {

struct blob_system {
  cp::lattice<3> lat;
  std::uint16_t core, shell;
  cp::hamiltonian<cp::interface_energy<3, 2>, cp::volume_constraint> h;
};

blob_system make_blob() {
  cp::lattice<3> lat(cp::geometry<3>({14, 14, 8}, {boundary::periodic, boundary::periodic, boundary::bounded}));
  const auto wall = lat.add_type("wall", true);
  const auto a = lat.add_type("core"), b = lat.add_type("shell");
  const auto cell = lat.new_cell();
  const auto core = lat.add_compartment(cell, a), shell = lat.add_compartment(cell, b);
  const auto floor_label = lat.add_compartment(cp::environment, wall);
  for (int y = 0; y < 14; ++y)
    for (int x = 0; x < 14; ++x) lat.set_label(lat.index({x, y, 0}), floor_label);
  for (int z = 1; z < 6; ++z)
    for (int y = 4; y < 10; ++y)
      for (int x = 4; x < 10; ++x)
        lat.set_label(lat.index({x, y, z}), (x > 5 && x < 8 && y > 5 && y < 8 && z < 4) ? core : shell);
  cp::interface_energy<3, 2> contact(lat.geo(), lat.type_count());
  contact.set_external(cp::medium_type, a, 6.0);
  contact.set_external(cp::medium_type, b, 3.0);
  contact.set_external(wall, b, 1.0);
  contact.set_external(wall, a, 6.0);
  contact.set_external(cp::medium_type, wall, 3.0);
  contact.set_internal(a, b, 2.0);
  cp::volume_constraint volume;
  volume.set(core, 2.0, 12.5);
  volume.set(shell, 2.0, 150.5);
  return {std::move(lat), core, shell, decltype(blob_system::h)(contact, volume)};
}

struct replica_means {
  double accepted_per_mcs = 0, shell_volume = 0, shell_medium_bonds = 0;
};

template <class Sampler>
replica_means run_replica(std::uint64_t seed) {
  auto sys = make_blob();
  cp::metropolis<cp::lattice<3>, decltype(sys.h), Sampler> mc(sys.lat, sys.h, 6.0);
  cp::rng g(seed);
  constexpr int warmup = 30, measured = 150;
  for (int t = 0; t < warmup; ++t) mc.sweep(g);
  replica_means m;
  for (int t = 0; t < measured; ++t) {
    m.accepted_per_mcs += static_cast<double>(mc.sweep(g).accepted) / measured;
    m.shell_volume += static_cast<double>(sys.lat.volume(sys.shell)) / measured;
    if (t % 5 == 0)
      m.shell_medium_bonds += static_cast<double>(sys.h.term<0>().contact_bonds(sys.lat, sys.shell, 0)) / (measured / 5);
  }
  return m;
}

/// Two-sided p-value of Welch's t-test for equal means.
double welch_p(const std::vector<double>& a, const std::vector<double>& b) {
  auto mean_var = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::pair{m, s / static_cast<double>(v.size() - 1)};
  };
  const auto [ma, va] = mean_var(a);
  const auto [mb, vb] = mean_var(b);
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  const double se2 = va / na + vb / nb;
  const double t = (ma - mb) / std::sqrt(se2);
  const double dof = se2 * se2 / (va * va / (na * na * (na - 1)) + vb * vb / (nb * nb * (nb - 1)));
  boost::math::students_t dist(dof);
  return 2.0 * boost::math::cdf(boost::math::complement(dist, std::fabs(t)));
}

}  // namespace

TEST_CASE("boundary sampler: hits per MCS follow Binomial(N, |B|/N)", "[mc][sampler]") {
  auto sys = make_blob();
  sys.lat.track_boundary(1);
  const double n = static_cast<double>(sys.lat.site_count());
  const double p = static_cast<double>(sys.lat.boundary_sites().size()) / n;
  REQUIRE(p > 0.05);
  REQUIRE(p < 0.5);
  cp::rng g(3);
  constexpr int mcs = 4000;
  double sum = 0, sum2 = 0;
  std::uint64_t outside_hits = 0;
  for (int t = 0; t < mcs; ++t) {
    double hits = 0;
    struct {
      double& hits;
      std::uint64_t& outside_hits;
      const cp::lattice<3>& lat;
      std::size_t directions() const { return 6; }
      void site(cp::site_index s) {
        hits += 1;
        outside_hits += !lat.boundary_sites().contains(s);
      }
      void pair(cp::site_index, std::size_t) { FAIL("the boundary sampler draws sites"); }
      void live_pair(cp::site_index, std::size_t) { FAIL("the boundary sampler draws sites"); }
    } visit{hits, outside_hits, sys.lat};
    cp::boundary_sampler{}.sweep(sys.lat, g, visit);
    sum += hits;
    sum2 += hits * hits;
  }
  const double mean = sum / mcs, var = sum2 / mcs - mean * mean;
  const double expected_mean = n * p, expected_var = n * p * (1 - p);
  INFO("mean " << mean << " (expected " << expected_mean << "), variance " << var << " (expected " << expected_var << ")");
  CHECK(outside_hits == 0);
  CHECK(std::fabs(mean - expected_mean) < 4.5 * std::sqrt(expected_var / mcs));
  // The sample variance of 4000 draws has a relative standard error of about sqrt(2/4000) = 2.2 %.
  CHECK(std::fabs(var / expected_var - 1.0) < 0.1);
}

TEST_CASE("pair sampler: non-null attempts per MCS follow Binomial(N, W/(6N)), each pair equally likely",
          "[mc][sampler]") {
  auto sys = make_blob();
  sys.lat.track_boundary(1);
  const auto& b = sys.lat.boundary_sites();
  const double n = static_cast<double>(sys.lat.site_count());
  const double p = static_cast<double>(b.total_weight()) / (6.0 * n);
  const auto faces = sys.lat.geo().linear_offsets(cp::stencil<3, 1>);
  cp::rng g(5);
  constexpr int mcs = 4000;
  double sum = 0, sum2 = 0;
  std::uint64_t null_pairs = 0;
  std::map<std::pair<cp::site_index, std::size_t>, double> per_pair;
  cp::pair_sampler sampler;
  for (int t = 0; t < mcs; ++t) {
    double hits = 0;
    struct {
      double& hits;
      std::uint64_t& null_pairs;
      std::map<std::pair<cp::site_index, std::size_t>, double>& per_pair;
      const cp::lattice<3>& lat;
      const std::array<std::int32_t, 6>& faces;
      std::size_t directions() const { return 6; }
      void site(cp::site_index) { FAIL("the pair sampler draws live pairs"); }
      void pair(cp::site_index, std::size_t) { FAIL("the pair sampler draws live pairs"); }
      void live_pair(cp::site_index s, std::size_t d) {
        hits += 1;
        const auto m = lat[lat.canonical(static_cast<cp::site_index>(s + faces[d]))];
        null_pairs += m == lat[s] || lat.frozen(m);
        per_pair[{s, d}] += 1;
      }
    } visit{hits, null_pairs, per_pair, sys.lat, faces};
    sampler.sweep(sys.lat, g, visit);
    sum += hits;
    sum2 += hits * hits;
  }
  const double mean = sum / mcs, var = sum2 / mcs - mean * mean, ev = n * p * (1 - p);
  CHECK(null_pairs == 0);
  CHECK(std::fabs(mean - n * p) < 4.5 * std::sqrt(ev / mcs));
  CHECK(std::fabs(var / ev - 1.0) < 0.1);
  // Every non-null pair is drawn, uniformly: chi-square over the W pairs.
  REQUIRE(per_pair.size() == b.total_weight());
  const double expected = sum / static_cast<double>(b.total_weight());
  double chi2 = 0;
  for (const auto& [pair, c] : per_pair) chi2 += (c - expected) * (c - expected) / expected;
  const double dof = static_cast<double>(b.total_weight()) - 1;
  CHECK(std::fabs(chi2 - dof) < 5 * std::sqrt(2 * dof));
}

TEST_CASE("uniform sampler: N attempts per MCS, every (real site, direction) pair equally likely", "[mc][sampler]") {
  auto sys = make_blob();
  constexpr std::size_t k = 6;
  std::vector<double> count(sys.lat.geo().storage_size() * k, 0.0);
  std::uint64_t attempts = 0, halo = 0;
  struct {
    std::vector<double>& count;
    std::uint64_t &attempts, &halo;
    const cp::lattice<3>& lat;
    std::size_t directions() const { return k; }
    void site(cp::site_index) { FAIL("the uniform sampler draws pairs"); }
    void pair(cp::site_index s, std::size_t d) {
      ++attempts;
      halo += !lat.geo().inside(lat.geo().coordinate(s)) || d >= k;
      count[s * k + d] += 1;
    }
    void live_pair(cp::site_index, std::size_t) { FAIL("the uniform sampler cannot know a pair is live"); }
  } visit{count, attempts, halo, sys.lat};
  cp::rng g(4);
  constexpr int mcs = 200;
  for (int t = 0; t < mcs; ++t) cp::uniform_sampler{}.sweep(sys.lat, g, visit);
  CHECK(attempts == mcs * sys.lat.site_count());
  CHECK(halo == 0);
  // Chi-square over the K·N pairs: mean K·N - 1, sd sqrt(2(K·N - 1)).
  const double pairs = static_cast<double>(k * sys.lat.site_count()), expected = mcs / static_cast<double>(k);
  double chi2 = 0;
  sys.lat.for_each_site([&](cp::site_index s) {
    for (std::size_t d = 0; d < k; ++d) chi2 += (count[s * k + d] - expected) * (count[s * k + d] - expected) / expected;
  });
  CHECK(std::fabs(chi2 - (pairs - 1)) < 5 * std::sqrt(2 * (pairs - 1)));
}

namespace {

/// The reference uniform (site, direction) pair: uniform_digits over every axis and the
/// direction, the storage index from the coordinate.
template <std::size_t Dim>
std::pair<cp::site_index, std::size_t> reference_pair(const cp::geometry<Dim>& geo, std::uint64_t directions, cp::rng& g) {
  std::array<std::uint64_t, Dim + 1> radix{};
  for (std::size_t a = 0; a < Dim; ++a) radix[a] = static_cast<std::uint64_t>(geo.extent(a));
  radix[Dim] = directions;
  const auto d = cp::uniform_digits(g, radix, geo.site_count() * directions);
  cp::coord<Dim> c{};
  for (std::size_t k = 0; k < Dim; ++k) c[k] = static_cast<int>(d[k]);
  return {geo.index(c), static_cast<std::size_t>(d[Dim])};
}

/// uniform_pair_draw against reference_pair: the pairs that differ, plus 1 if the two
/// generators end apart.
template <std::size_t Dim>
std::size_t pair_draw_against_digits(const cp::geometry<Dim>& geo, std::uint64_t directions, int draws, std::uint64_t seed) {
  const cp::uniform_pair_draw<Dim> draw(geo, directions);
  REQUIRE(draw.pairs() == geo.site_count() * directions);
  cp::rng a(seed), b(seed);
  std::size_t differ = 0;
  for (int i = 0; i < draws; ++i) differ += draw(a) != reference_pair(geo, directions, b);
  return differ + (a == b ? 0 : 1);
}

}  // namespace

TEST_CASE("uniform pair draw: the pairs of the digits over every axis, with one random number each", "[mc][sampler]") {
  // The draw reads the axes beyond the first as one digit (a row) and takes the row's storage
  // index from a table (3D) or a multiply (2D): the same pairs, and the same generator after.
  // {7, 5, 3}: L1·L2 = 15 rows of unequal extents (a row order with the axes swapped fails).
  CHECK(pair_draw_against_digits(cp::geometry<3>({100, 100, 100}, {boundary::bounded, boundary::bounded, boundary::bounded}), 18, 200000, 1) == 0);
  CHECK(pair_draw_against_digits(cp::geometry<3>({7, 5, 3}, {boundary::periodic, boundary::bounded, boundary::bounded}), 26, 100000, 2) == 0);
  CHECK(pair_draw_against_digits(cp::geometry<3>({120, 120, 31}, {boundary::periodic, boundary::periodic, boundary::bounded}), 6, 200000, 3) == 0);
  CHECK(pair_draw_against_digits(cp::geometry<3>({9, 1, 11}, {boundary::periodic, boundary::bounded, boundary::periodic}), 18, 50000, 4) == 0);
  CHECK(pair_draw_against_digits(cp::geometry<2>({100, 100}, {boundary::bounded, boundary::bounded}), 8, 200000, 5) == 0);
  CHECK(pair_draw_against_digits(cp::geometry<2>({13, 6}, {boundary::periodic, boundary::bounded}), 20, 50000, 6) == 0);
  CHECK(pair_draw_against_digits(cp::geometry<1>({17}, {boundary::periodic}), 2, 10000, 7) == 0);
}

TEST_CASE("uniform sampler on a lattice beyond the caches: the plain pairs, in blocks, and the visits' own draws after them",
          "[mc][sampler]") {
  // 70×70×70 labels take 1 MB: the blocked path. Its attempts must be exactly the plain sequence
  // of uniform_digits draws over (x, y, z, K), and a visitor that draws from the generator it
  // was given, as the Metropolis step does for its acceptance test, must see one stream:
  // [256 pair draws, the block's visit draws], block after block — no number used twice (a
  // sampler drawing its pairs from a copy of the generator would hand the visits the pair
  // draws' numbers again).
  cp::lattice<3> lat(cp::geometry<3>({70, 70, 70}, {boundary::periodic, boundary::periodic, boundary::bounded}));
  REQUIRE(lat.geo().storage_size() > cp::uniform_sampler::cached_sites);
  constexpr std::size_t k = 18;
  cp::rng g(6), h(6);
  std::vector<std::pair<cp::site_index, std::size_t>> visited;
  std::vector<std::uint64_t> drawn;
  struct {
    cp::rng& g;
    std::vector<std::pair<cp::site_index, std::size_t>>& visited;
    std::vector<std::uint64_t>& drawn;
    std::size_t directions() const { return k; }
    void site(cp::site_index) { FAIL("the uniform sampler draws pairs"); }
    void pair(cp::site_index s, std::size_t d) {
      visited.emplace_back(s, d);
      if (s % 3 == 0) drawn.push_back(g());  // every third attempt draws, like an uphill copy
    }
    void live_pair(cp::site_index, std::size_t) { FAIL("the uniform sampler cannot know a pair is live"); }
  } visit{g, visited, drawn};
  cp::uniform_sampler{}.sweep(lat, g, visit);
  const std::size_t n = lat.site_count(), block = cp::uniform_sampler::block;
  REQUIRE(visited.size() == n);
  std::size_t differ = 0, draws_differ = 0, at = 0;
  for (std::size_t done = 0; done < n; done += block) {
    const std::size_t m = std::min(block, n - done);
    for (std::size_t i = done; i < done + m; ++i) differ += visited[i] != reference_pair(lat.geo(), k, h);
    for (std::size_t i = done; i < done + m; ++i)
      if (visited[i].first % 3 == 0) draws_differ += at >= drawn.size() || drawn[at++] != h();
  }
  CHECK(differ == 0);
  CHECK(at == drawn.size());
  CHECK(draws_differ == 0);
  CHECK(g == h);
}

namespace {

/// The reference for the blocked sweep's visits (samplers.hpp, visit_block): the uniform
/// sampler with a visitor that reports no copies, so that it visits every attempt in turn.
struct every_attempt_uniform {
  static constexpr bool needs_boundary = false;
  template <class Lattice, class Generator, class Visit>
  void sweep(const Lattice& lat, Generator& g, Visit&& visit) const {
    struct each {
      Visit& v;
      std::size_t directions() const { return v.directions(); }
      void pair(cp::site_index s, std::size_t d) { v.pair(s, d); }
    } e{visit};
    cp::uniform_sampler{}.sweep(lat, g, e);
  }
};

/// `mcs` sweeps of two copies of one lattice, by the uniform sampler and by the reference;
/// the number of sites whose labels differ at the end (and that the runs agree in every count).
template <class Lattice, class Hamiltonian>
std::size_t uniform_against_every_attempt(const Lattice& start, const Hamiltonian& h, double temperature, int order, int mcs,
                                          std::uint64_t seed) {
  Lattice a = start, b = start;
  Hamiltonian ha = h, hb = h;
  cp::metropolis<Lattice, Hamiltonian, cp::uniform_sampler> fast(a, ha, temperature, order);
  cp::metropolis<Lattice, Hamiltonian, every_attempt_uniform> reference(b, hb, temperature, order);
  cp::rng ga(seed), gb(seed);
  std::uint64_t accepted = 0;
  for (int t = 0; t < mcs; ++t) {
    const auto ca = fast.sweep(ga), cb = reference.sweep(gb);
    CHECK(ca.evaluated == cb.evaluated);
    CHECK(ca.accepted == cb.accepted);
    accepted += cb.accepted;
  }
  CHECK(ga == gb);
  CHECK(accepted > 10 * a.site_count() / 100);  // copies enough for later attempts of a block to read copied sites
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.geo().storage_size(); ++i) differ += a.data()[i] != b.data()[i];
  return differ;
}

}  // namespace

TEST_CASE("uniform sampler: visiting only the attempts not null is visiting every attempt", "[mc][sampler]") {
  // The blocked path reads a block's labels first and visits only the attempts not null
  // then, plus those a copy of the block made live again; the plain loop passes over
  // same-label attempts before visiting. Either way: the same lattice, counts and generator
  // as visiting all, bit for bit. Tissues (bounded, integer J, both ΔE tables) and a random
  // lattice (periodic seams, frozen walls, random J and volumes).
  SECTION("cellsort_3D on 70³") {
    const auto t = cp::testing::make_cellsort<3>(8, 70, 28);
    REQUIRE(t.s.lat.geo().storage_size() > cp::uniform_sampler::cached_sites);
    REQUIRE(t.s.lat.label_count() > cp::interface_energy<3, 2>::max_dense_labels);
    CHECK(uniform_against_every_attempt(t.s.lat, t.h, t.p.temperature, t.p.order, 12, 21) == 0);
  }
  SECTION("cellsort_2D (labels in cache: the plain loop, which passes over same-label attempts itself)") {
    const auto t = cp::testing::make_cellsort<2>(10);
    REQUIRE(t.s.lat.geo().storage_size() <= cp::uniform_sampler::cached_sites);
    CHECK(uniform_against_every_attempt(t.s.lat, t.h, t.p.temperature, t.p.order, 60, 23) == 0);
  }
  SECTION("a random lattice of 72³, periodic in x and y, with walls") {
    const auto t = cp::testing::make_random_tissue<3>({72, 72, 72}, {boundary::periodic, boundary::periodic, boundary::bounded}, 9);
    REQUIRE(t.sys.lat.geo().storage_size() > cp::uniform_sampler::cached_sites);
    CHECK(uniform_against_every_attempt(t.sys.lat, t.h, 8.0, 2, 3, 22) == 0);
  }
}

namespace {
/// The reference's replicas (uniform sampler, seeds 1000..1015), run once for every sampler
/// checked against them.
const std::vector<replica_means>& uniform_replicas() {
  static const std::vector<replica_means> r = [] {
    std::vector<replica_means> v;
    for (int k = 0; k < 16; ++k) v.push_back(run_replica<cp::uniform_sampler>(1000 + k));
    return v;
  }();
  return r;
}
template <class Sampler>
constexpr std::uint64_t replica_seeds = std::is_same_v<Sampler, cp::boundary_sampler> ? 2000
                                       : std::is_same_v<Sampler, cp::pair_sampler>   ? 3000
                                       : std::is_same_v<Sampler, cp::auto_sampler>   ? 4000
                                                                                     : 5000;
}  // namespace

// The conformance suite of samplers: every sampler the library offers (add a new one to the
// list) must give the reference's dynamics in distribution on the same system.
TEMPLATE_TEST_CASE("every sampler gives dynamics indistinguishable from the uniform sampler", "[mc][sampler][conformance]",
                   cp::boundary_sampler, cp::pair_sampler, cp::auto_sampler, cp::uniform_lanes_sampler) {
  static_assert(cp::Sampler<TestType>);
  const auto& reference = uniform_replicas();
  std::vector<double> acc_u, acc_s, vol_u, vol_s, area_u, area_s;
  for (std::size_t r = 0; r < reference.size(); ++r) {
    const auto s = run_replica<TestType>(replica_seeds<TestType> + r);
    acc_u.push_back(reference[r].accepted_per_mcs), acc_s.push_back(s.accepted_per_mcs);
    vol_u.push_back(reference[r].shell_volume), vol_s.push_back(s.shell_volume);
    area_u.push_back(reference[r].shell_medium_bonds), area_s.push_back(s.shell_medium_bonds);
  }
  INFO("accepted/MCS uniform " << acc_u[0] << ", this sampler " << acc_s[0]);
  CHECK(welch_p(acc_u, acc_s) > 1e-4);
  CHECK(welch_p(vol_u, vol_s) > 1e-4);
  CHECK(welch_p(area_u, area_s) > 1e-4);
}

TEST_CASE("same seed, same lattice; different seed, different lattice", "[mc][reproducibility]") {
  auto run = [](std::uint64_t seed) {
    auto sys = make_blob();
    cp::metropolis<cp::lattice<3>, decltype(sys.h)> mc(sys.lat, sys.h, 6.0);
    cp::rng g(seed);
    for (int t = 0; t < 50; ++t) mc.sweep(g);
    std::vector<std::uint16_t> labels;
    sys.lat.for_each_site([&](cp::site_index s) { labels.push_back(sys.lat[s]); });
    return labels;
  };
  CHECK(run(77) == run(77));
  CHECK(run(77) != run(78));
}

TEST_CASE("auto sampler: the live share counted by rows is the sum of the copy weights", "[mc][sampler]") {
  const auto by_weights = [](const auto& lat, const std::vector<std::int32_t>& offsets) {
    std::uint64_t live = 0;
    lat.for_each_site([&](cp::site_index s) { live += static_cast<std::uint64_t>(lat.copy_weight(s, offsets)); });
    return static_cast<double>(live) / (static_cast<double>(lat.site_count()) * static_cast<double>(offsets.size()));
  };
  const auto offsets_of = [](const auto& lat, int order) {
    std::vector<std::int32_t> o;
    for (const auto& c : cp::stencil_of_order<std::remove_cvref_t<decltype(lat)>::dimension>(order))
      o.push_back(static_cast<std::int32_t>(lat.geo().linear_offset(c)));
    return o;
  };
  cp::rng g(12);
  {  // tissues on bounded lattices: the row count
    auto s2 = cp::model::make_cell_sorting<2>(cp::model::cell_sorting_params{}, g);
    cp::model::cell_sorting_params p = cp::model::cellsort_3d_params();
    p.extent = 30;
    p.radius = 12;
    auto s3 = cp::model::make_cell_sorting<3>(p, g);
    for (int order = 1; order <= 4; ++order) {
      const double a = cp::auto_sampler::live_share(s2.lat, offsets_of(s2.lat, order));
      CHECK(a == by_weights(s2.lat, offsets_of(s2.lat, order)));
      CHECK(a > 0.01);
      CHECK(cp::auto_sampler::live_share(s3.lat, offsets_of(s3.lat, order)) == by_weights(s3.lat, offsets_of(s3.lat, order)));
    }
  }
  for (const bool wall : {false, true}) {  // periodic seams; a frozen wall takes the weights' loop
    cp::lattice<3> lat(cp::geometry<3>({9, 7, 6}, {boundary::periodic, boundary::periodic, boundary::bounded}));
    const auto t = lat.add_type("cell");
    std::vector<std::uint16_t> labels{cp::lattice<3>::medium};
    for (int k = 0; k < 5; ++k) labels.push_back(lat.add_compartment(lat.new_cell(), t));
    if (wall) labels.push_back(lat.add_compartment(cp::environment, lat.add_type("wall", true)));
    lat.for_each_site([&](cp::site_index s) { lat.set_label(s, labels[cp::uniform_below(g, labels.size())]); });
    for (int order = 1; order <= 4; ++order)
      CHECK(cp::auto_sampler::live_share(lat, offsets_of(lat, order)) == by_weights(lat, offsets_of(lat, order)));
  }
}

TEST_CASE("auto sampler: pairs on a cell in medium (same stream as the pair sampler), uniform on a dense tissue",
          "[mc][sampler]") {
  // A cell in medium: the live share is small; the auto sampler must give the pair sampler's lattice exactly.
  auto a = make_blob();
  auto b = make_blob();
  cp::metropolis<cp::lattice<3>, decltype(a.h)> mc_auto(a.lat, a.h, 6.0);
  cp::metropolis<cp::lattice<3>, decltype(b.h), cp::pair_sampler> mc_pairs(b.lat, b.h, 6.0);
  REQUIRE_FALSE(mc_auto.sampler().chose_uniform());
  cp::rng ga(3), gb(3);
  for (int t = 0; t < 30; ++t) CHECK(mc_auto.sweep(ga).accepted == mc_pairs.sweep(gb).accepted);
  std::size_t differ = 0;
  a.lat.for_each_site([&](cp::site_index s) { differ += a.lat[s] != b.lat[s]; });
  CHECK(differ == 0);
  // A random tissue (every site a random label): most pairs are live, so uniform, and no boundary set is kept.
  cp::rng g(8);
  auto sys = cp::testing::make_random_system<3>({8, 8, 8}, {cp::boundary::periodic, cp::boundary::periodic, cp::boundary::bounded}, g);
  cp::hamiltonian<cp::interface_energy<3, 2>, cp::volume_constraint> h(cp::testing::random_contact<3, 2>(sys, g),
                                                                       cp::testing::random_volume<3>(sys, g));
  cp::metropolis<cp::lattice<3>, decltype(h)> mc_dense(sys.lat, h, 50.0);
  CHECK(mc_dense.sampler().chose_uniform());
  CHECK_FALSE(sys.lat.tracks_boundary());
  for (int t = 0; t < 5; ++t) mc_dense.sweep(g);
}

TEST_CASE("chosen sampler: each kind gives exactly the stream of the sampler it names", "[mc][sampler]") {
  auto same_as = [](auto fixed, cp::chosen_sampler::kind k) {
    auto a = make_blob();
    auto b = make_blob();
    cp::metropolis<cp::lattice<3>, decltype(a.h), cp::chosen_sampler> chosen(a.lat, a.h, 6.0, 1, cp::chosen_sampler(k));
    cp::metropolis<cp::lattice<3>, decltype(b.h), decltype(fixed)> named(b.lat, b.h, 6.0, 1, fixed);
    CHECK(a.lat.tracks_boundary() == (k != cp::chosen_sampler::kind::uniform));
    cp::rng ga(5), gb(5);
    std::uint64_t accepted = 0;
    for (int t = 0; t < 20; ++t) {
      const auto ca = chosen.sweep(ga), cb = named.sweep(gb);
      CHECK(ca.accepted == cb.accepted);
      CHECK(ca.evaluated == cb.evaluated);
      accepted += ca.accepted;
    }
    CHECK(accepted > 0);
    std::size_t differ = 0;
    a.lat.for_each_site([&](cp::site_index s) { differ += a.lat[s] != b.lat[s]; });
    CHECK(differ == 0);
  };
  same_as(cp::pair_sampler{}, cp::chosen_sampler::kind::pairs);
  same_as(cp::boundary_sampler{}, cp::chosen_sampler::kind::boundary);
  same_as(cp::uniform_sampler{}, cp::chosen_sampler::kind::uniform);
  same_as(cp::auto_sampler{}, cp::chosen_sampler::kind::automatic);
  same_as(cp::artistoo_sampler{}, cp::chosen_sampler::kind::artistoo);
  for (auto k : {cp::chosen_sampler::kind::pairs, cp::chosen_sampler::kind::boundary, cp::chosen_sampler::kind::uniform,
                 cp::chosen_sampler::kind::automatic, cp::chosen_sampler::kind::artistoo})
    CHECK(cp::sampler_named(cp::name_of(k)) == k);
  CHECK_THROWS_AS(cp::sampler_named("fast"), std::invalid_argument);
}

TEST_CASE("artistoo sampler: Artistoo's clock, attempts until the sum of 1/|B| reaches 1", "[mc][sampler]") {
  auto sys = make_blob();
  sys.lat.track_boundary(1);
  const auto& b = sys.lat.boundary_sites();
  const std::size_t border = b.size();
  REQUIRE(border > 100);
  // The clock's definition (Artistoo's CPM.timeStep) on a set that does not change: the
  // smallest n with 1/|B| + ... + 1/|B| (n terms, summed in doubles) >= 1 — |B| or |B| + 1.
  std::uint64_t expected = 0;
  for (double clock = 0.0; clock < 1.0; ++expected) clock += 1.0 / static_cast<double>(border);
  CHECK((expected == border || expected == border + 1));
  cp::rng g(9);
  std::map<cp::site_index, std::uint64_t> drawn;
  std::uint64_t outside = 0;
  constexpr int mcs = 400;
  for (int t = 0; t < mcs; ++t) {
    std::uint64_t visits = 0;
    struct {
      std::uint64_t& visits;
      std::uint64_t& outside;
      std::map<cp::site_index, std::uint64_t>& drawn;
      const cp::lattice<3>& lat;
      std::size_t directions() const { return 6; }
      void site(cp::site_index s) {
        ++visits;
        outside += !lat.boundary_sites().contains(s);
        ++drawn[s];
      }
      void pair(cp::site_index, std::size_t) { FAIL("Artistoo's clock draws sites"); }
      void live_pair(cp::site_index, std::size_t) { FAIL("Artistoo's clock draws sites"); }
    } visit{visits, outside, drawn, sys.lat};
    cp::artistoo_sampler clock;
    clock.sweep(sys.lat, g, visit);
    REQUIRE(visits == expected);
    REQUIRE(clock.attempts(sys.lat) == expected);
  }
  CHECK(outside == 0);
  // Each member equally likely: a chi-square over the members (|B| - 1 degrees of freedom).
  const double per = static_cast<double>(expected) * mcs / static_cast<double>(border);
  double chi2 = 0;
  for (const auto s : b.items()) {
    const double d = static_cast<double>(drawn[s]) - per;
    chi2 += d * d / per;
  }
  const double dof = static_cast<double>(border - 1);
  CHECK(std::fabs(chi2 - dof) < 5 * std::sqrt(2 * dof));
  // In a sweep, the metropolis reports the clock's attempts, not N; an empty set makes none.
  cp::metropolis<cp::lattice<3>, decltype(sys.h), cp::artistoo_sampler> mc(sys.lat, sys.h, 6.0, 1);
  const auto c = mc.sweep(g);
  CHECK(c.attempts >= border / 2);
  CHECK(c.attempts <= 2 * border);
  CHECK(c.attempts != sys.lat.site_count());
  cp::lattice<2> empty(cp::geometry<2>({8, 8}, {boundary::periodic, boundary::periodic}));
  empty.track_boundary(1);
  struct none {
    std::size_t directions() const { return 4; }
    void site(cp::site_index) { FAIL("no attempt on an empty boundary set"); }
  } v;
  cp::artistoo_sampler clock;
  clock.sweep(empty, g, v);
  CHECK(clock.attempts(empty) == 0);
}

TEST_CASE("geometric gaps: the cached 1/log(1 - p) is the one of the size asked for, also when sizes collide in the cache", "[mc][sampler]") {
  cp::geometric_gaps gaps;
  const std::size_t slots = 18'000'000;  // a 100³ lattice's (site, direction) pairs
  gaps.prepare(slots);
  cp::rng g(5), twin(5);
  int differ = 0;
  for (int i = 0; i < 20'000; ++i) {
    // Sizes 4 096 apart share a cache entry; alternate them, and wander as a boundary does.
    const std::size_t hits = 1'000'000 + static_cast<std::size_t>(i % 7) * 4096 + static_cast<std::size_t>(i / 7);
    const std::uint64_t got = gaps(g, hits);
    const double inv_log_q = 1.0 / std::log1p(-static_cast<double>(hits) / static_cast<double>(slots));
    const double k = std::floor(std::log(cp::uniform01_open_low(twin)) * inv_log_q);
    differ += got != static_cast<std::uint64_t>(k);
  }
  CHECK(differ == 0);
  CHECK(gaps(g, slots) == 0);  // every attempt hits
}
