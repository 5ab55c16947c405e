// Where the copy attempts of one MCS come from. Every sampler produces, in distribution,
// the same sequence of Lx·Ly·Lz attempts (CompuCell3D's metropolisFast):
//
// A sampler's sweep(lat, g, visit) hands each attempt to `visit`, which offers
//   visit.directions()                 K, the number of copy directions;
//   visit.site(source)                 an attempt whose direction the Metropolis step draws;
//   visit.pair(source, direction)      an attempt fully drawn (direction: a stencil index);
//   visit.live_pair(source, direction) one fully drawn and known not to be null.
//
// uniform_sampler  — the reference: every attempt is a uniform (site, direction) pair over
//                    all N real sites, frozen ones included (the attempt skips them), and
//                    all K directions, drawn with one random number (uniform_digits);
//                    on a lattice beyond the caches, 256 attempts at a time.
// boundary_sampler — draws only sources that can change the lattice (the lattice's tracked
//                    boundary set B). Of N iid uniform draws, the ones landing in B are a
//                    Bernoulli(|B|/N) thinning, so the number of null attempts before the
//                    next hit is Geometric(|B|/N). B changes only at accepted copies, which
//                    happen at hits, so redrawing the gap with the current |B| after every
//                    hit is exact (memorylessness); so is dropping the gap that overruns the
//                    end of the MCS. The MCS clock therefore counts exactly N attempts —
//                    unlike a clock rescaled by |B|.
// pair_sampler     — the same argument one level down: an attempt is a uniform (site,
//                    direction) pair out of K·N; the non-null ones are the W = Σ weights
//                    pairs of the weighted boundary set. Gaps are Geometric(W/(K·N)) and each
//                    hit is a uniform non-null pair, so no drawn attempt is ever null. The
//                    default: about 70 % of boundary-sampler hits are null on the paper's cell.
// artistoo_sampler — not an N-attempt sampler: Artistoo's clock (its CPM.timeStep), offered so
//                    that Artistoo models port exactly. Attempts from uniform members of B (a
//                    uniform direction each) until the running sum of 1/|B| (|B| as it is at
//                    each attempt) reaches 1: about |B| attempts per MCS — on average as many
//                    per border site as the boundary sampler's Binomial(N, |B|/N), without its
//                    spread. A sampler may report its attempts (attempts(lat)); the others
//                    make N.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/lattice/geometry.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/mc/uniform_lanes.hpp"

namespace cellpotts {

/// Uniform (real site, direction) pairs, one random number each: the digits (x, y, z, k) of
/// uniform_digits over the radices (L0, L1, L2, K), axis 0 first (2D: (x, y, k)). They are
/// read as (x, r, k) over (L0, L1·L2, K), where r = y·L2 + z numbers the rows along axis 0:
/// the same digits with one wide multiply fewer (f·L1 = y·2^64 + f′ and f′·L2 = z·2^64 + f″
/// give f·(L1·L2) = (y·L2 + z)·2^64 + f″), and in 3D the row's first storage index comes
/// from a table (L1·L2 entries, built per sweep) instead of two multiplies by the strides
/// (measured in docs/benchmarks.md, seventh round).
/// Over a box of the lattice (a block of a parallel sweep), the same with the box's extents and
/// its corner's storage index.
template <std::size_t Dim>
class uniform_pair_draw {
 public:
  uniform_pair_draw(const geometry<Dim>& geo, std::uint64_t directions) : uniform_pair_draw(geo, directions, geo.whole()) {}
  uniform_pair_draw(const geometry<Dim>& geo, std::uint64_t directions, const site_box<Dim>& box)
      : radix_{static_cast<std::uint64_t>(box.extent[0]), 1, directions}, sites_(box.site_count()), pairs_(sites_ * directions) {
    for (std::size_t a = 1; a < Dim; ++a) radix_[1] *= static_cast<std::uint64_t>(box.extent[a]);
    if constexpr (Dim <= 2) {
      first_ = geo.index(box.lo);
      if constexpr (Dim == 2) stride_ = geo.stride(1);
    } else {
      rows_.resize(radix_[1]);
      coord<Dim> c = box.lo;  // the rows in the order of r: the last axis fastest
      for (site_index& row : rows_) {
        row = geo.index(c);
        for (std::size_t a = Dim - 1; a > 0 && ++c[a] == box.lo[a] + box.extent[a]; --a) c[a] = box.lo[a];
      }
    }
  }
  /// The next pair: the source's storage index and the direction's stencil index.
  template <class Generator>
  [[nodiscard, gnu::always_inline]] std::pair<site_index, std::size_t> operator()(Generator& g) const noexcept {
    const auto d = uniform_digits(g, radix_, pairs_);
    return {row_start(d[1]) + static_cast<site_index>(d[0]), static_cast<std::size_t>(d[2])};
  }
  /// The number of (site, direction) pairs, and of sites.
  [[nodiscard]] std::uint64_t pairs() const noexcept { return pairs_; }
  [[nodiscard]] std::size_t sites() const noexcept { return sites_; }

 private:
  [[nodiscard, gnu::always_inline]] site_index row_start(std::uint64_t r) const noexcept {
    if constexpr (Dim == 2) return first_ + static_cast<site_index>(r * static_cast<std::uint64_t>(stride_));
    else if constexpr (Dim > 2) return rows_[r];
    else return first_;
  }
  std::array<std::uint64_t, 3> radix_;
  std::size_t sites_;
  std::uint64_t pairs_;
  site_index first_ = 0;          ///< 1D, 2D: the storage index of site 0
  std::int64_t stride_ = 0;       ///< 2D: the storage step from one row to the next
  std::vector<site_index> rows_;  ///< 3D: the storage index of each row's site x = 0
};

/// The visits a sampler may make (metropolis's visitor offers them; samplers.hpp's top comment).
struct sampler_visit_archetype {
  [[nodiscard]] std::size_t directions() const noexcept;
  void site(site_index);
  bool pair(site_index, std::size_t);
  [[nodiscard]] site_index target(site_index, std::size_t) const noexcept;
  void prefetch(site_index, std::size_t) const noexcept;
  void live_pair(site_index, std::size_t);
};
/// A sampler: whether it needs the lattice's boundary set, and sweep(lattice, generator,
/// visit), which hands the attempts of one MCS to `visit`. tests/mc/test_samplers.cpp's
/// conformance suite runs every sampler against the uniform reference.
template <class S, class Lattice = lattice<3>>
concept Sampler = requires(S& s, const Lattice& lat, rng& g, sampler_visit_archetype& v) {
  { S::needs_boundary } -> std::convertible_to<bool>;
  s.sweep(lat, g, v);
};

/// How the uniform sampler draws its N attempts — the same law, two streams: `serial`, one
/// number of the sweep's generator per attempt (the stream of every uniform run before lanes
/// came); `lanes`, sixteen at a time from eight generators seeded by it (mc/uniform_lanes.hpp),
/// the vector units drawing them.
enum class uniform_draws : std::uint8_t { serial, lanes };
[[nodiscard]] constexpr std::string_view name_of(uniform_draws d) noexcept { return d == uniform_draws::lanes ? "lanes" : "serial"; }

struct uniform_sampler {
  static constexpr bool needs_boundary = false;
  uniform_draws draws = uniform_draws::serial;
  template <class Lattice, class Generator, class Visit>
  [[gnu::always_inline]] void sweep(const Lattice& lat, Generator& g, Visit&& visit) const {
    sweep_box(lat, g, visit, lat.geo().whole());
  }
  /// As many attempts as `box` has sites, each source uniform in the box (a block of a
  /// parallel sweep, mc/parallel_sweep.hpp); the targets may lie outside it.
  template <class Lattice, class Generator, class Visit>
  [[gnu::always_inline]] void sweep_box(const Lattice& lat, Generator& g, Visit&& visit, const site_box<Lattice::dimension>& box) const {
    if (draws == uniform_draws::lanes) return in_lanes(lat, g, visit, box, lane_kernels_for(chosen_kernel_isa()));
    const uniform_pair_draw<Lattice::dimension> draw(lat.geo(), visit.directions(), box);
    if (lat.geo().storage_size() <= cached_sites) plain(lat, g, visit, draw);
    else blocked(lat, g, visit, draw);
  }
  /// The lanes' sweep of `box` with the kernels of one instruction set (for tests: each gives
  /// the same attempts).
  template <class Lattice, class Generator, class Visit>
  static void in_lanes(const Lattice& lat, Generator& g, Visit&& visit, const site_box<Lattice::dimension>& box, const lane_kernels& k) {
    const lane_draw<Lattice::dimension> draw(lat.geo(), visit.directions(), box);
    // The block's size changes no attempt and no visit (only how many candidates wait): small
    // on lattices that stay in cache, where each copy rescans the rest of its block; large
    // beyond, where the block's label loads overlap.
    const std::size_t steps = (lat.geo().storage_size() <= cached_sites ? 64 : lane_block::most) / draw.per_step();
    generator_lanes lanes = generator_lanes::seeded_from(g);
    lane_block b;
    for (std::size_t left = draw.sites(); left > 0;) {
      draw.draw(k, lanes, steps, b);
      left -= visit_lane_block(lat, visit, b, steps * draw.per_step(), left, k);
    }
  }

  /// Labels of up to this many sites (512 KB at 16 bits) are taken to stay in cache, where
  /// blocks cost more than they save (cellsort_2D: 21 KB); larger ones (cellsort_3D: 2 MB) are
  /// sampled in blocks. Counted in sites, not bytes: the choice changes the random stream (a
  /// block's acceptance draws follow its pair draws), so it must not depend on the label width.
  static constexpr std::size_t cached_sites = 256 * 1024;
  static constexpr std::size_t block = 256;

 private:
  template <class Lattice, class Generator, class Visit, class Draw>
  [[gnu::always_inline]] static void plain(const Lattice& lat, Generator& g, Visit& visit, const Draw& draw) {
    if constexpr (std::is_trivially_copyable_v<Generator> && requires(site_index s, std::size_t k) { visit.target(s, k); }) {
      // Same-label attempts (most, in a tissue) are passed over here, with the generator in
      // a local copy that stays in registers; the visit (which may draw) sees the real one.
      // A null attempt draws nothing and changes nothing, so the run is unchanged.
      const auto* labels = lat.data();
      Generator local = g;
      for (std::size_t i = 0, n = draw.sites(); i < n; ++i) {
        const auto [source, direction] = draw(local);
        if (labels[source] == labels[visit.target(source, direction)]) continue;
        g = local;
        visit.pair(source, direction);
        local = g;
      }
      g = local;
    } else {
      for (std::size_t i = 0, n = draw.sites(); i < n; ++i) {
        const auto [source, direction] = draw(g);
        visit.pair(source, direction);
      }
    }
  }

  /// The attempts among a lane block's m candidates (at most `left`: the sweep's last block
  /// ends at its N-th attempt) visited in order, the null ones passed over as visit_block passes
  /// them (a copy flags the later candidates that read its target; the visit rejects one that
  /// stayed null). Returns the attempts it held.
  template <class Lattice, class Visit>
  static std::size_t visit_lane_block(const Lattice& lat, Visit& visit, lane_block& b, std::size_t m, std::size_t left, const lane_kernels& k) {
    constexpr std::size_t words = lane_block::most / 64;
    std::array<std::uint64_t, words> attempt{}, live{};
    if constexpr (requires { { visit.pair(b.source[0], b.direction[0]) } -> std::same_as<bool>; visit.target(b.source[0], b.direction[0]); }) {
      const auto* labels = lat.data();
      constexpr bool offsets_known = requires { visit.copy_offsets(); };
      if (offsets_known && !lat.has_periodic_axis() && (sizeof(*labels) == 2 || sizeof(*labels) == 4)) {
        if constexpr (offsets_known) k.null_test(b, m, visit.copy_offsets(), visit.directions(), labels, sizeof(*labels), live.data());
      } else {
        for (std::size_t i = 0; i < m; ++i) {
          const site_index t = visit.target(b.source[i], b.direction[i]);
          b.target[i] = t;
          live[i / 64] |= static_cast<std::uint64_t>(labels[b.source[i]] != labels[t]) << (i % 64);
        }
      }
      attempt = b.ok;
      const std::size_t held = keep_first(attempt, left);
      for (std::size_t w = 0; w < words; ++w) live[w] &= attempt[w];
      // No hints for the rows around the live candidates' targets: once the null test has
      // loaded each target's line they only queued behind the misses (cellsort_3D ran 0.95×
      // the time without them, docs/benchmarks.md).
      const std::size_t used = (m + 63) / 64;  // one word in cache-sized blocks
      for (std::size_t w = 0; w < used; ++w) {
        while (live[w] != 0) {
          const std::size_t i = 64 * w + static_cast<std::size_t>(std::countr_zero(live[w]));
          live[w] &= live[w] - 1;
          if (!visit.pair(b.source[i], b.direction[i]) || i + 1 == m) continue;
          std::array<std::uint64_t, words> reads{};
          k.later_readers(b, i + 1, m, b.target[i], reads.data());
          for (std::size_t v = w; v < used; ++v) live[v] |= reads[v] & attempt[v];
        }
      }
      return held;
    } else {  // a visitor that reports no copies: every attempt in turn
      attempt = b.ok;
      const std::size_t held = keep_first(attempt, left);
      for (std::size_t w = 0; w < words; ++w)
        for (std::uint64_t bits = attempt[w]; bits != 0; bits &= bits - 1) {
          const std::size_t i = 64 * w + static_cast<std::size_t>(std::countr_zero(bits));
          visit.pair(b.source[i], b.direction[i]);
        }
      return held;
    }
  }
  /// Clears the set bits after the first `n`; the number kept.
  template <std::size_t Words>
  static std::size_t keep_first(std::array<std::uint64_t, Words>& bits, std::size_t n) noexcept {
    std::size_t kept = 0;
    for (auto& w : bits) {
      const auto c = static_cast<std::size_t>(std::popcount(w));
      if (kept + c <= n) {
        kept += c;
        continue;
      }
      while (static_cast<std::size_t>(std::popcount(w)) > n - kept) w &= ~(std::uint64_t{1} << (63 - std::countl_zero(w)));
      kept = n;
    }
    return kept;
  }

  /// The pairs of one block, each one's labels requested as soon as it is drawn (the block's
  /// visits then find them loaded). The generator is held in a local copy meanwhile, so that
  /// its state stays in registers across the block's stores.
  template <class Generator, class Visit, class Draw>
  [[gnu::always_inline]] static void draw_block(Generator& g, Visit& visit, const Draw& draw, std::array<site_index, block>& source,
                                                std::array<std::uint8_t, block>& direction, std::size_t m) {
    with_local_copy(g, [&](Generator& from) {
      for (std::size_t i = 0; i < m; ++i) {
        const auto [s, d] = draw(from);
        source[i] = s;
        direction[i] = static_cast<std::uint8_t>(d);
        if constexpr (requires { visit.prefetch(source[i], direction[i]); }) visit.prefetch(source[i], direction[i]);
      }
    });
  }

  /// A filter for "does an attempt after the i-th of this block read site s?": per hashed
  /// site, the block and index of the last attempt that read a site of that hash. False
  /// answers are exact; true ones may be another site's (then the block is searched).
  class last_reader {
   public:
    void next_block() noexcept { stamp_ += block; }  // stamps of older blocks never match
    void note(site_index s, std::size_t i) noexcept { slot_[s & (slots - 1)] = stamp_ + static_cast<std::uint32_t>(i); }
    [[nodiscard]] bool maybe_after(site_index s, std::size_t i) const noexcept {
      const std::uint32_t e = slot_[s & (slots - 1)];
      return e - stamp_ < block && e - stamp_ > i;
    }

   private:
    static constexpr std::size_t slots = 4096;
    std::uint32_t stamp_ = 0;
    std::array<std::uint32_t, slots> slot_{};
  };

  /// Labels beyond the caches, where a random site's loads miss: the pairs do not depend on
  /// the lattice, so a block of them is drawn before any is visited, and the visits' label
  /// loads overlap instead of waiting behind the generator. (The acceptance draws of a block
  /// then follow its pair draws: another stream than plain()'s.) Out of line, so that the
  /// plain loop keeps its registers. The visits draw their acceptance numbers from `g`
  /// itself, so a block's draws (from a local copy) hand the generator back before any visit.
  template <class Lattice, class Generator, class Visit, class Draw>
  [[gnu::noinline]] static void blocked(const Lattice& lat, Generator& g, Visit& visit, const Draw& draw) {
    std::array<site_index, block> source;
    std::array<std::uint8_t, block> direction;
    last_reader readers;
    for (std::size_t done = 0, n = draw.sites(); done < n; done += block) {
      const std::size_t m = n - done < block ? n - done : block;
      draw_block(g, visit, draw, source, direction, m);
      if constexpr (requires { { visit.pair(source[0], direction[0]) } -> std::same_as<bool>; visit.target(source[0], direction[0]); })
        visit_block(lat, visit, source, direction, m, readers);
      else
        for (std::size_t i = 0; i < m; ++i) visit.pair(source[i], direction[i]);
    }
  }

  /// The visits of one block, for a visitor that reports copies: the labels of all its
  /// attempts are read first in one branch-free pass (their loads overlap instead of each
  /// waiting behind a mispredicted null branch), which flags the attempts that are not null
  /// now and starts loading the neighbourhoods of those; then the flagged ones are visited
  /// in order. A copy changes one site's label (its target), so it flags every later
  /// attempt of the block that reads that site: no attempt that is live at its turn is
  /// passed over, and a flagged one that has become null is rejected by the visit's own
  /// check. Null attempts draw nothing, so the visits, and their random numbers, are those
  /// of visiting every attempt in turn.
  template <class Lattice, class Visit>
  static void visit_block(const Lattice& lat, Visit& visit, const std::array<site_index, block>& source,
                          const std::array<std::uint8_t, block>& direction, std::size_t m, last_reader& readers) {
    std::array<site_index, block> target;
    std::array<std::uint64_t, block / 64> live{};
    const auto* labels = lat.data();
    readers.next_block();
    for (std::size_t i = 0; i < m; ++i) {
      target[i] = visit.target(source[i], direction[i]);
      live[i / 64] |= std::uint64_t{labels[source[i]] != labels[target[i]]} << (i % 64);
      readers.note(source[i], i);
      readers.note(target[i], i);
    }
    const std::size_t words = (m + 63) / 64;
    for (std::size_t w = 0; w < words; ++w) {
      while (live[w] != 0) {
        const std::size_t i = 64 * w + static_cast<std::size_t>(std::countr_zero(live[w]));
        live[w] &= live[w] - 1;
        if (!visit.pair(source[i], direction[i])) continue;
        const site_index t = target[i];
        if (!readers.maybe_after(t, i)) continue;  // (nearly always: no later attempt reads t)
        for (std::size_t j = i + 1; j < m;) {  // the later attempts that read t, a word at a time
          const std::size_t end = std::min(m, (j / 64 + 1) * 64);
          std::uint64_t reads = 0;
          for (std::size_t k = j; k < end; ++k) reads |= static_cast<std::uint64_t>((source[k] == t) | (target[k] == t)) << (k % 64);
          live[j / 64] |= reads;
          j = end;
        }
      }
    }
  }
};

/// The uniform sampler drawing in lanes (a sampler type of its own, for metropolis<…, Sampler>).
struct uniform_lanes_sampler : uniform_sampler {
  uniform_lanes_sampler() : uniform_sampler{uniform_draws::lanes} {}
};

/// Geometric(|B|/N) by inversion, floor(log U / log(1 − |B|/N)), with 1/log(1 − |B|/N)
/// remembered per |B|: |B| moves at nearly every accepted copy but within a narrow range,
/// so a small direct-mapped cache (4 096 sizes, 64 KB) stays hot and log1p is computed once
/// per size. (A table over every possible size would take 8 bytes per (site, direction)
/// pair: 144 MB for a 100³ lattice with 18 directions.)
class geometric_gaps {
 public:
  /// Gaps for hits among `slots` equally likely outcomes per attempt (N sites, or K·N pairs).
  void prepare(std::size_t slots) {
    if (slots == sites_) return;
    sites_ = slots;
    cache_.assign(cache_size, entry{});
  }
  /// Null attempts before the next hit, when `hits` of the slots are hits.
  template <class Generator>
  std::uint64_t operator()(Generator& g, std::size_t hits) noexcept {
    if (hits >= sites_) return 0;  // p = 1: every attempt hits
    entry& e = cache_[hits & (cache_size - 1)];
    if (e.hits != hits) e = {hits, 1.0 / std::log1p(-static_cast<double>(hits) / static_cast<double>(sites_))};
    const double k = std::floor(std::log(uniform01_open_low(g)) * e.inv_log_q);
    return k < 9.0e18 ? static_cast<std::uint64_t>(k) : std::uint64_t{9'000'000'000'000'000'000ULL};
  }

  /// One MCS of `attempts` attempts: between hits, the null attempts are drawn from the
  /// geometric law with hits() of the slots being hits (re-read after every hit, since a
  /// hit may change it); a gap that overruns the MCS ends it (memorylessness).
  template <class Generator, class Hits, class Visit>
  void run(std::uint64_t attempts, Generator& g, Hits&& hits, Visit&& visit) {
    std::uint64_t done = 0;
    while (done < attempts) {
      const std::uint64_t h = hits();
      if (h == 0) return;
      const std::uint64_t nulls = (*this)(g, h);
      if (nulls >= attempts - done) return;
      done += nulls + 1;
      visit();
    }
  }

 private:
  static constexpr std::size_t cache_size = 4096;
  struct entry {
    std::size_t hits = ~std::size_t{0};  ///< the size this entry holds (none at first)
    double inv_log_q = 0.0;
  };
  std::size_t sites_ = 0;
  std::vector<entry> cache_;
};

struct boundary_sampler {
  static constexpr bool needs_boundary = true;
  template <class Lattice, class Generator, class Visit>
  void sweep(const Lattice& lat, Generator& g, Visit&& visit) {
    const auto& b = lat.boundary_sites();
    gaps_.prepare(lat.site_count());
    gaps_.run(lat.site_count(), g, [&] { return b.size(); }, [&] { visit.site(b.sample(g)); });
  }

 private:
  geometric_gaps gaps_;
};

/// Artistoo's clock (CPM.timeStep, Artistoo 1.2): `delta_t += 1/|B|` before each attempt, until
/// delta_t >= 1; each attempt a uniform member of the boundary set and a uniform copy direction.
/// Artistoo draws the target from its border pixels and the source among the target's
/// neighbours; with a symmetric stencil the non-null pairs have the same probability either way,
/// and its border pixels are our boundary set's members when no label is frozen. Two differences
/// remain, both at things Artistoo does not have: next to a frozen label our set is smaller, and
/// beyond a bounded edge the direction is drawn over all K (Artistoo: over the in-grid neighbours).
struct artistoo_sampler {
  static constexpr bool needs_boundary = true;
  template <class Lattice, class Generator, class Visit>
  void sweep(const Lattice& lat, Generator& g, Visit&& visit) {
    const auto& b = lat.boundary_sites();
    attempts_ = 0;
    // An empty set: nothing can change (Artistoo would add 1/0 and stop after one attempt).
    for (double clock = 0.0; clock < 1.0 && b.size() > 0; ++attempts_) {
      clock += 1.0 / static_cast<double>(b.size());
      visit.site(b.sample(g));
    }
  }
  /// The attempts of the last sweep.
  template <class Lattice>
  [[nodiscard]] std::uint64_t attempts(const Lattice&) const noexcept { return attempts_; }

 private:
  std::uint64_t attempts_ = 0;
};

struct pair_sampler {
  static constexpr bool needs_boundary = true;
  template <class Lattice, class Generator, class Visit>
  void sweep(const Lattice& lat, Generator& g, Visit&& visit) {
    const auto& b = lat.boundary_sites();
    gaps_.prepare(lat.site_count() * lat.copy_offsets().size());
    gaps_.run(lat.site_count(), g, [&] { return b.total_weight(); }, [&] {
      const auto [source, direction] = b.sample_pair(g);
      visit.live_pair(source, static_cast<std::size_t>(direction));
    });
  }

 private:
  geometric_gaps gaps_;
};

/// Chooses between the two exact samplers from the share of non-null (site, direction)
/// pairs W/(K·N): the pair sampler while that share is small (a few cells in medium: ~0.5 %
/// on the paper's cell), the uniform one above `dense_share` (tissues: cellsort_3D ~10 %,
/// cellsort_2D ~17 %), where keeping and drawing from the weighted boundary set costs more
/// than the null attempts it avoids (the measured break-even is near 6 % in 2D and in 3D:
/// docs/benchmarks.md). It decides when the sweep is set up and reviews the choice
/// every `review_every` MCS (with 10 % hysteresis); the sweep then starts or stops the
/// lattice's boundary set. Every MCS is N exact attempts either way, and deciding uses no
/// random numbers, so while it stays with the pair sampler the random stream is the pair
/// sampler's. Measured in docs/benchmarks.md.
class auto_sampler {
 public:
  static constexpr bool needs_boundary = false;  // decided at run time: uses_boundary()
  static constexpr double dense_share = 0.06;
  static constexpr std::uint64_t review_every = 50;
  auto_sampler() = default;
  /// `draws`: how its uniform phases draw (uniform_draws).
  explicit auto_sampler(uniform_draws draws) : uniform_sampler_{draws} {}
  [[nodiscard]] uniform_draws draws() const noexcept { return uniform_sampler_.draws; }

  /// Decides from the lattice as it is now; `copy_offsets` are the copy directions.
  template <class Lattice>
  void choose(const Lattice& lat, const std::vector<std::int32_t>& copy_offsets) {
    uniform_ = live_share(lat, copy_offsets) > dense_share;
  }
  /// Called after every MCS: true when the choice changed (see uses_boundary()).
  template <class Lattice>
  bool review(const Lattice& lat, const std::vector<std::int32_t>& copy_offsets) {
    if (++since_review_ < review_every) return false;
    since_review_ = 0;
    const double share = uniform_ ? live_share(lat, copy_offsets)  // a scan: no boundary set kept
                                  : share_of(lat.boundary_sites().total_weight(), lat, copy_offsets);
    const bool uniform = uniform_ ? share > 0.9 * dense_share : share > 1.1 * dense_share;
    const bool changed = uniform != uniform_;
    uniform_ = uniform;
    return changed;
  }
  [[nodiscard]] bool uses_boundary() const noexcept { return !uniform_; }
  [[nodiscard]] bool chose_uniform() const noexcept { return uniform_; }

  /// Checkpoints: the choice and the MCS since the last review.
  template <class Writer>
  void save_state(Writer& w) const {
    w.put(static_cast<std::uint8_t>(uniform_));
    w.put(since_review_);
  }
  template <class Reader>
  void load_state(Reader& r) {
    const auto u = r.template get<std::uint8_t>();
    const auto since = r.template get<std::uint64_t>();
    if (u > 1 || since >= review_every) throw std::invalid_argument("auto_sampler: a choice or review count out of range");
    uniform_ = u == 1;
    since_review_ = since;
  }

  template <class Lattice, class Generator, class Visit>
  void sweep(const Lattice& lat, Generator& g, Visit&& visit) {
    if (uniform_) uniform_sampler_.sweep(lat, g, visit);
    else pairs_.sweep(lat, g, visit);
  }

  /// The share of non-null (site, direction) pairs: Σ lattice::copy_weight / (K·N). Without
  /// frozen labels (but `outside`) a pair is live when its labels differ and the target is
  /// not outside, counted a row at a time in a loop GCC vectorises (a loop over
  /// copy_weight made the review a visible share of cellsort_3D's MCS); the same integer either way.
  template <class Lattice>
  static double live_share(const Lattice& lat, const std::vector<std::int32_t>& copy_offsets) {
    using label = typename Lattice::label_type;
    bool frozen = false;
    for (std::size_t l = Lattice::outside + 1; l < lat.label_count(); ++l) frozen |= lat.frozen(static_cast<label>(l));
    std::uint64_t live = 0;
    if (frozen) {
      lat.for_each_site([&](site_index s) { live += static_cast<std::uint64_t>(lat.copy_weight(s, copy_offsets)); });
      return share_of(live, lat, copy_offsets);
    }
    const label* labels = lat.data();
    const std::size_t row = static_cast<std::size_t>(lat.geo().extent(0));
    for (std::size_t k = 0; k < lat.site_count(); k += row) {
      const label* a = labels + lat.geo().real_site(k);  // a row along axis 0 (contiguous)
      for (std::int32_t d : copy_offsets) {
        const label* b = a + d;
        std::uint32_t in_row = 0;
        for (std::size_t x = 0; x < row; ++x) in_row += static_cast<std::uint32_t>((a[x] != b[x]) & (b[x] != Lattice::outside));
        live += in_row;
      }
    }
    return share_of(live, lat, copy_offsets);
  }

 private:
  /// `live` non-null pairs as a share of all K·N (site, direction) pairs.
  template <class Lattice>
  static double share_of(std::uint64_t live, const Lattice& lat, const std::vector<std::int32_t>& copy_offsets) {
    return static_cast<double>(live) / (static_cast<double>(lat.site_count()) * static_cast<double>(copy_offsets.size()));
  }

  pair_sampler pairs_;
  uniform_sampler uniform_sampler_;
  bool uniform_ = false;
  std::uint64_t since_review_ = 0;
};

/// One of the samplers, chosen at run time once (a model's configuration), so that a model
/// holds one sweep object whatever its sampler: pairs, boundary or uniform, which never change,
/// automatic (auto_sampler: it reviews its choice between pairs and uniform), or Artistoo's clock.
class chosen_sampler {
 public:
  enum class kind : std::uint8_t { pairs, boundary, uniform, automatic, artistoo };
  static constexpr bool needs_boundary = false;  // decided at run time: uses_boundary()

  /// `draws`: how the uniform kinds (uniform, automatic's uniform phases, the parallel sweep's
  /// blocks) draw their attempts (uniform_draws).
  explicit chosen_sampler(kind k = kind::pairs, uniform_draws draws = uniform_draws::serial) : kind_(k), uniform_{draws}, automatic_(draws) {}
  [[nodiscard]] kind chosen() const noexcept { return kind_; }
  [[nodiscard]] uniform_draws draws() const noexcept { return uniform_.draws; }
  template <class Lattice>
  void choose(const Lattice& lat, const std::vector<std::int32_t>& copy_offsets) {
    if (kind_ == kind::automatic) automatic_.choose(lat, copy_offsets);
  }
  template <class Lattice>
  bool review(const Lattice& lat, const std::vector<std::int32_t>& copy_offsets) {
    return kind_ == kind::automatic && automatic_.review(lat, copy_offsets);
  }
  [[nodiscard]] bool uses_boundary() const noexcept {
    return kind_ == kind::automatic ? automatic_.uses_boundary() : kind_ != kind::uniform;
  }
  /// The attempts of the last sweep: N but for Artistoo's clock.
  template <class Lattice>
  [[nodiscard]] std::uint64_t attempts(const Lattice& lat) const noexcept {
    return kind_ == kind::artistoo ? artistoo_.attempts(lat) : lat.site_count();
  }
  /// Checkpoints: the automatic choice's state; the fixed kinds have none (and write nothing,
  /// so that their checkpoints are those of the samplers alone). The kind is configuration.
  template <class Writer>
  void save_state(Writer& w) const {
    if (kind_ == kind::automatic) automatic_.save_state(w);
  }
  template <class Reader>
  void load_state(Reader& r) {
    if (kind_ == kind::automatic) automatic_.load_state(r);
  }

  template <class Lattice, class Generator, class Visit>
  void sweep(const Lattice& lat, Generator& g, Visit&& visit) {
    switch (kind_) {
      case kind::pairs: pairs_.sweep(lat, g, visit); return;
      case kind::boundary: boundary_.sweep(lat, g, visit); return;
      case kind::uniform: uniform_.sweep(lat, g, visit); return;
      case kind::automatic: automatic_.sweep(lat, g, visit); return;
      case kind::artistoo: artistoo_.sweep(lat, g, visit); return;
    }
  }

 private:
  kind kind_;
  uniform_sampler uniform_;
  pair_sampler pairs_;
  boundary_sampler boundary_;
  auto_sampler automatic_;
  artistoo_sampler artistoo_;
};

/// The names configurations use: "pairs", "boundary", "uniform", "auto", "artistoo".
[[nodiscard]] constexpr std::string_view name_of(chosen_sampler::kind k) noexcept {
  switch (k) {
    case chosen_sampler::kind::pairs: return "pairs";
    case chosen_sampler::kind::boundary: return "boundary";
    case chosen_sampler::kind::uniform: return "uniform";
    case chosen_sampler::kind::automatic: return "auto";
    case chosen_sampler::kind::artistoo: return "artistoo";
  }
  return "pairs";
}
/// The draws called `name` ("serial", "lanes"); std::invalid_argument for another name.
[[nodiscard]] inline uniform_draws uniform_draws_named(std::string_view name) {
  for (auto d : {uniform_draws::serial, uniform_draws::lanes})
    if (name_of(d) == name) return d;
  throw std::invalid_argument("uniform_draws: \"" + std::string(name) + "\" is not allowed: serial or lanes");
}
/// How a sampler's uniform attempts are drawn: its draws() where it has them, else serially.
template <class S>
[[nodiscard]] constexpr uniform_draws uniform_draws_of(const S& s) noexcept {
  if constexpr (requires { { s.draws() } -> std::same_as<uniform_draws>; }) return s.draws();
  else if constexpr (std::is_base_of_v<uniform_sampler, S>) return s.draws;
  else return uniform_draws::serial;
}

/// The kind called `name`; std::invalid_argument for another name.
[[nodiscard]] inline chosen_sampler::kind sampler_named(std::string_view name) {
  for (auto k : {chosen_sampler::kind::pairs, chosen_sampler::kind::boundary, chosen_sampler::kind::uniform,
                 chosen_sampler::kind::automatic, chosen_sampler::kind::artistoo})
    if (name_of(k) == name) return k;
  throw std::invalid_argument("sampler: \"" + std::string(name) + "\" is not allowed: pairs, boundary, uniform, auto or artistoo");
}

}  // namespace cellpotts
