// The uniform sampler's draws in lanes (mc/uniform_lanes.hpp, uniform_draws::lanes) against
// plain references kept here: eight scalar rng lanes and the digits of each number read one
// multiply at a time; every instruction set's kernels against the portable ones; the sampler's
// law (N attempts, every pair equally likely); and its visits of the live attempts only against
// visiting every attempt in turn.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "support/catch.hpp"
#include "support/tissues.hpp"

namespace cp = cellpotts;
using cp::boundary;

namespace {

constexpr std::array<cp::kernel_isa, 3> every_isa{cp::kernel_isa::portable, cp::kernel_isa::avx2, cp::kernel_isa::avx512};

struct candidate {
  cp::site_index source;
  std::size_t direction;
  bool ok;
  friend bool operator==(const candidate&, const candidate&) = default;
};

/// The reference: candidate c of step s from eight rng lanes seeded by g's next eight numbers;
/// its digits (x, row, k) read from 32 bits (or all 64 when n >= 2^32) one multiply at a time,
/// Lemire's rejection on the last fraction, the source from the row's coordinates.
template <std::size_t Dim>
std::vector<candidate> reference_candidates(const cp::geometry<Dim>& geo, const cp::site_box<Dim>& box, std::uint64_t directions,
                                            std::size_t steps, cp::rng& g) {
  std::vector<cp::rng> lanes;
  for (int l = 0; l < 8; ++l) lanes.emplace_back(g());
  std::uint64_t rows = 1;
  for (std::size_t a = 1; a < Dim; ++a) rows *= static_cast<std::uint64_t>(box.extent[a]);
  const std::uint64_t n = static_cast<std::uint64_t>(box.extent[0]) * rows * directions;
  const bool wide = n >= (std::uint64_t{1} << 32);
  const auto source_of = [&](std::uint64_t x, std::uint64_t r) {
    cp::coord<Dim> c = box.lo;
    c[0] += static_cast<int>(x);
    for (std::size_t a = Dim - 1; a > 0; --a) {  // r: the last axis fastest
      c[a] += static_cast<int>(r % static_cast<std::uint64_t>(box.extent[a]));
      r /= static_cast<std::uint64_t>(box.extent[a]);
    }
    return geo.index(c);
  };
  std::vector<candidate> out;
  for (std::size_t s = 0; s < steps; ++s) {
    std::array<std::uint64_t, 8> word{};
    for (int l = 0; l < 8; ++l) word[static_cast<std::size_t>(l)] = lanes[static_cast<std::size_t>(l)]();
    if (wide) {
      for (const std::uint64_t w : word) {
        const auto mx = cp::detail::multiply_wide(w, static_cast<std::uint64_t>(box.extent[0]));
        const auto mr = cp::detail::multiply_wide(mx.lo, rows);
        const auto mk = cp::detail::multiply_wide(mr.lo, directions);
        out.push_back({source_of(mx.hi, mr.hi), static_cast<std::size_t>(mk.hi), mk.lo >= (0 - n) % n});
      }
      continue;
    }
    for (int c = 0; c < 16; ++c) {
      const std::uint64_t u = c < 8 ? word[static_cast<std::size_t>(c)] & 0xffffffffu : word[static_cast<std::size_t>(c - 8)] >> 32;
      const std::uint64_t mx = u * static_cast<std::uint64_t>(box.extent[0]);
      const std::uint64_t mr = (mx & 0xffffffffu) * rows;
      const std::uint64_t mk = (mr & 0xffffffffu) * directions;
      out.push_back({source_of(mx >> 32, mr >> 32), static_cast<std::size_t>(mk >> 32), (mk & 0xffffffffu) >= ((std::uint64_t{1} << 32) - n) % n});
    }
  }
  return out;
}

/// lane_draw's candidates with the kernels of `isa`, `blocks` blocks of `steps` steps.
template <std::size_t Dim>
std::vector<candidate> lane_candidates(const cp::geometry<Dim>& geo, const cp::site_box<Dim>& box, std::uint64_t directions, std::size_t steps,
                                       std::size_t blocks, cp::rng& g, cp::kernel_isa isa) {
  const cp::lane_draw<Dim> draw(geo, directions, box);
  auto lanes = cp::generator_lanes::seeded_from(g);
  cp::lane_block b;
  std::vector<candidate> out;
  for (std::size_t k = 0; k < blocks; ++k) {
    draw.draw(cp::lane_kernels_for(isa), lanes, steps, b);
    for (std::size_t i = 0; i < steps * draw.per_step(); ++i) out.push_back({b.source[i], b.direction[i], ((b.ok[i / 64] >> (i % 64)) & 1u) != 0});
  }
  return out;
}

/// Every version's candidates against the reference; the share rejected.
template <std::size_t Dim>
double candidates_against_reference(const cp::geometry<Dim>& geo, const cp::site_box<Dim>& box, std::uint64_t directions, std::uint64_t seed) {
  const cp::lane_draw<Dim> draw(geo, directions, box);
  const std::size_t steps = 256 / draw.per_step(), blocks = 40;
  cp::rng r(seed);
  const auto expected = reference_candidates(geo, box, directions, steps * blocks, r);
  double rejected = 0;
  for (const auto& c : expected) rejected += c.ok ? 0.0 : 1.0;
  for (const auto isa : every_isa) {
    if (!cp::cpu_supports(isa)) continue;
    INFO("instruction set " << cp::name_of(isa));
    cp::rng g(seed);
    const auto got = lane_candidates(geo, box, directions, steps, blocks, g, isa);
    REQUIRE(got.size() == expected.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < got.size(); ++i) differ += !(got[i] == expected[i]);
    CHECK(differ == 0);
    CHECK(g == r);  // the lanes took eight numbers of the sweep's generator, no more
  }
  return rejected / static_cast<double>(expected.size());
}

}  // namespace

TEST_CASE("uniform lanes: eight rng lanes, each candidate the digits of 32 bits, Lemire's rejection; every instruction set alike",
          "[mc][sampler][lanes]") {
  const cp::geometry<3> cube({100, 100, 100}, {boundary::bounded, boundary::bounded, boundary::bounded});
  CHECK(candidates_against_reference(cube, cube.whole(), 18, 1) < 1.8e7 / 4.294967296e9);  // below n / 2^32
  const cp::geometry<3> odd({7, 5, 3}, {boundary::periodic, boundary::bounded, boundary::bounded});  // rows of unequal extents
  CHECK(candidates_against_reference(odd, odd.whole(), 26, 2) < 1e-3);
  cp::site_box<3> block{};  // a block of a parallel sweep: a box away from the origin
  block.lo = {3, 10, 20}, block.extent = {40, 13, 9};
  CHECK(candidates_against_reference(cube, block, 26, 3) < 1e-3);
  const cp::geometry<2> square({100, 100}, {boundary::bounded, boundary::bounded});
  CHECK(candidates_against_reference(square, square.whole(), 8, 4) < 1e-3);
  // n = 3.2·10^9 pairs: 2^32 mod n = 1.09·10^9, a third of the candidates rejected.
  const cp::geometry<2> large({40000, 40000}, {boundary::bounded, boundary::bounded});
  const double rejected = candidates_against_reference(large, large.whole(), 2, 5);
  CHECK(std::fabs(rejected - 1.094967296 / 4.294967296) < 0.01);
  // n >= 2^32: a whole 64-bit number per candidate.
  REQUIRE(cp::lane_draw<2>(large, 8, large.whole()).wide());
  CHECK(candidates_against_reference(large, large.whole(), 8, 6) < 1e-6);
  // Bad input: a direction is a byte of a block; an empty box draws nothing.
  CHECK_THROWS_WITH(cp::lane_draw<2>(square, 257, square.whole()), Catch::Matchers::Contains("directions") && Catch::Matchers::Contains("1..256"));
  CHECK_THROWS_AS(cp::lane_draw<2>(square, 0, square.whole()), std::invalid_argument);
  cp::site_box<2> empty{};
  empty.lo = {0, 0}, empty.extent = {0, 5};
  CHECK(cp::lane_draw<2>(square, 8, empty).sites() == 0);
}

namespace {

/// The uniform sampler in lanes with the kernels of one instruction set.
struct lanes_of_isa {
  static constexpr bool needs_boundary = false;
  cp::kernel_isa isa = cp::kernel_isa::portable;
  template <class Lattice, class Generator, class Visit>
  void sweep(const Lattice& lat, Generator& g, Visit&& visit) const {
    cp::uniform_sampler::in_lanes(lat, g, visit, lat.geo().whole(), cp::lane_kernels_for(isa));
  }
};
/// The reference of its visits: the same attempts, each visited in turn (a visitor that reports no copies).
struct every_lane_attempt {
  static constexpr bool needs_boundary = false;
  template <class Lattice, class Generator, class Visit>
  void sweep(const Lattice& lat, Generator& g, Visit&& visit) const {
    struct each {
      Visit& v;
      std::size_t directions() const { return v.directions(); }
      void pair(cp::site_index s, std::size_t d) { v.pair(s, d); }
    } e{visit};
    cp::uniform_sampler::in_lanes(lat, g, e, lat.geo().whole(), cp::lane_kernels_for(cp::kernel_isa::portable));
  }
};

/// `mcs` sweeps of copies of one lattice: each instruction set's lanes against every attempt
/// visited in turn; the sites that differ at the end, summed over the versions.
template <class Lattice, class Hamiltonian>
std::size_t lanes_against_every_attempt(const Lattice& start, const Hamiltonian& h, double temperature, int order, int mcs, std::uint64_t seed) {
  Lattice ref = start;
  Hamiltonian href = h;
  cp::metropolis<Lattice, Hamiltonian, every_lane_attempt> reference(ref, href, temperature, order);
  cp::rng gref(seed);
  std::vector<cp::sweep_counts> counts;
  for (int t = 0; t < mcs; ++t) counts.push_back(reference.sweep(gref));
  std::uint64_t accepted = 0;
  for (const auto& c : counts) accepted += c.accepted;
  CHECK(accepted > 10 * start.site_count() / 100);  // copies enough for later candidates of a block to read copied sites
  std::size_t differ = 0;
  for (const auto isa : every_isa) {
    if (!cp::cpu_supports(isa)) continue;
    INFO("instruction set " << cp::name_of(isa));
    Lattice a = start;
    Hamiltonian ha = h;
    cp::metropolis<Lattice, Hamiltonian, lanes_of_isa> fast(a, ha, temperature, order, lanes_of_isa{isa});
    cp::rng g(seed);
    for (int t = 0; t < mcs; ++t) {
      const auto c = fast.sweep(g);
      CHECK(c.evaluated == counts[static_cast<std::size_t>(t)].evaluated);
      CHECK(c.accepted == counts[static_cast<std::size_t>(t)].accepted);
    }
    CHECK(g == gref);
    for (std::size_t i = 0; i < a.geo().storage_size(); ++i) differ += a.data()[i] != ref.data()[i];
  }
  return differ;
}

}  // namespace

TEST_CASE("uniform lanes: visiting only the live attempts is visiting every attempt, on every instruction set", "[mc][sampler][lanes]") {
  // The null test reads a block's labels first (vector gathers on a lattice without periodic
  // axes, the canonical targets otherwise) and visits the live attempts only, plus those a copy
  // made live again: the same lattice, counts and generator as visiting all, bit for bit.
  SECTION("cellsort_3D on 70³ (beyond the caches: blocks of 256)") {
    const auto t = cp::testing::make_cellsort<3>(8, 70, 28);
    REQUIRE(t.s.lat.geo().storage_size() > cp::uniform_sampler::cached_sites);
    CHECK(lanes_against_every_attempt(t.s.lat, t.h, t.p.temperature, t.p.order, 8, 21) == 0);
  }
  SECTION("cellsort_2D (in cache: blocks of 64)") {
    const auto t = cp::testing::make_cellsort<2>(10);
    REQUIRE(t.s.lat.geo().storage_size() <= cp::uniform_sampler::cached_sites);
    CHECK(lanes_against_every_attempt(t.s.lat, t.h, t.p.temperature, t.p.order, 40, 23) == 0);
  }
  SECTION("cellsort_2D with 32-bit labels") {
    const auto t = cp::testing::make_cellsort<2, std::uint32_t>(12);
    CHECK(lanes_against_every_attempt(t.s.lat, t.h, t.p.temperature, t.p.order, 40, 25) == 0);
  }
  SECTION("a random lattice of 40³, periodic in x and y, with walls (targets across the seams)") {
    const auto t = cp::testing::make_random_tissue<3>({40, 40, 40}, {boundary::periodic, boundary::periodic, boundary::bounded}, 9);
    CHECK(lanes_against_every_attempt(t.sys.lat, t.h, 8.0, 2, 3, 22) == 0);
  }
  SECTION("a random bounded lattice of 30 x 40 x 20, order 4 (targets two sites away, into the halo corners)") {
    const auto t = cp::testing::make_random_tissue<3>({30, 40, 20}, {boundary::bounded, boundary::bounded, boundary::bounded}, 11);
    CHECK(lanes_against_every_attempt(t.sys.lat, t.h, 8.0, 4, 3, 24) == 0);
  }
}

TEST_CASE("uniform lanes: N attempts per MCS, every (real site, direction) pair equally likely", "[mc][sampler][lanes]") {
  cp::lattice<3> lat(cp::geometry<3>({14, 14, 8}, {boundary::periodic, boundary::periodic, boundary::bounded}));
  constexpr std::size_t k = 6;
  std::vector<double> count(lat.geo().storage_size() * k, 0.0);
  std::uint64_t attempts = 0, halo = 0;
  struct {
    std::vector<double>& count;
    std::uint64_t &attempts, &halo;
    const cp::lattice<3>& lat;
    std::size_t directions() const { return k; }
    void pair(cp::site_index s, std::size_t d) {
      ++attempts;
      halo += !lat.geo().inside(lat.geo().coordinate(s)) || d >= k;
      count[s * k + d] += 1;
    }
  } visit{count, attempts, halo, lat};
  cp::rng g(4);
  constexpr int mcs = 200;
  const cp::uniform_sampler lanes{cp::uniform_draws::lanes};
  for (int t = 0; t < mcs; ++t) lanes.sweep(lat, g, visit);
  CHECK(attempts == mcs * lat.site_count());
  CHECK(halo == 0);
  // Chi-square over the K·N pairs: mean K·N - 1, sd sqrt(2(K·N - 1)).
  const double pairs = static_cast<double>(k * lat.site_count()), expected = mcs / static_cast<double>(k);
  double chi2 = 0;
  lat.for_each_site([&](cp::site_index s) {
    for (std::size_t d = 0; d < k; ++d) chi2 += (count[s * k + d] - expected) * (count[s * k + d] - expected) / expected;
  });
  CHECK(std::fabs(chi2 - (pairs - 1)) < 5 * std::sqrt(2 * (pairs - 1)));
}
