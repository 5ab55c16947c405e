// One lattice swept by several threads: a domain decomposition with checkerboard blocks
// (Chen, Glazier, Izaguirre & Alber, Comput. Phys. Commun. 176 (2007) 670, in its essentials).
//
// The lattice is cut into subdomains (a grid: `counts[a]` along axis a), and every subdomain
// into two halves along each cut axis: 2^k blocks of 2^k colours when k axes are cut. An MCS
// visits the colours in an order drawn for it; in the phase of one colour, the blocks of that
// colour — one per subdomain — are swept at once, each with as many attempts as it has sites,
// sources uniform in the block and targets anywhere the copy stencil reaches. Two blocks of one
// colour are a half apart along some cut axis, and a half is at least 2·(copy reach) + halo
// sites thick, so no attempt of one block reads a site another writes (docs/design.md).
//
// Cell-level state (volumes, centres, members, the terms' per-label and per-cell state) is
// changed by one block at a time: at the start of each phase the blocks' zones (block + copy
// reach) are scanned, and a cell with sites in several zones gets one owner among their blocks
// for the phase, drawn from (MCS, colour, cell); the other blocks' attempts that would change
// it are held back (rejected before anything of it is read: a fixed constraint of the phase).
// The terms read only labels around a target, which no other block writes. The environment's
// labels (medium, walls), which every block touches, are brought up to date after each phase
// (environment_changes). So a phase is exactly the serial sweep of its blocks one after the
// other — which of them goes first does not matter — and the outcome depends only on the seed,
// the MCS and the decomposition, never on the threads' timing or number: each block draws from
// its own generator, a pure function of (seed, MCS, colour, subdomain) (block_stream).
//
// Which chain this is (docs/design.md "Parallel sweep"): per phase, the serial modified Metropolis
// restricted to the colour's blocks, with the held-back cells fixed; each such kernel leaves the
// Boltzmann distribution as invariant as the serial one does, and so does their product, in the
// random order of the MCS. What differs from the serial sweep: each block gets exactly its
// number of sites in attempts per MCS (the serial sweep: Binomial), and a cell spanning several
// zones moves only at its owner's side in that phase — which slows cells that are large next to
// the gap between zones, so a decomposition's halves should be several cell diameters thick. The statistics are compared with the serial sweep's in
// tests/mc/test_parallel_sweep.cpp.
//
// The threads are a worker_team (core/worker_team.hpp), which the model's diffusion solvers share.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cellpotts/core/checks.hpp"
#include "cellpotts/core/random.hpp"
#include "cellpotts/core/worker_team.hpp"
#include "cellpotts/lattice/geometry.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/mc/sweep_peers.hpp"

namespace cellpotts {

/// The generator of one block of one phase: a pure function of its key, so that a run's
/// blocks are reproducible from the seed and the MCS alone (a checkpoint needs nothing more,
/// and may be resumed with another number of threads).
[[nodiscard]] inline rng block_stream(std::uint64_t seed, std::uint64_t mcs, std::uint64_t colour, std::uint64_t subdomain) noexcept {
  std::uint64_t key = seed;
  for (const std::uint64_t part : {mcs, colour, subdomain}) {
    std::uint64_t state = key ^ part;
    key = splitmix64(state);
  }
  return rng(key);
}

/// The least half thickness of a decomposition for copies reaching `copy_reach` sites per axis:
/// a target beyond each of two blocks, and the halo between them (what the terms read around a target).
[[nodiscard]] constexpr int block_separation(int copy_reach) noexcept { return 2 * copy_reach + stencil_reach; }
/// The planes beyond its layers that a process of a distributed sweep keeps: its zones reach
/// `copy_reach` beyond them, and the terms read `stencil_reach` around a target.
[[nodiscard]] constexpr int ghost_planes(int copy_reach) noexcept { return copy_reach + stencil_reach; }

/// How a lattice is cut for a parallel sweep (see the top of this file).
template <std::size_t Dim>
class decomposition {
 public:
  /// `counts[a]` subdomains along axis a (≥ 1); every half of a cut axis at least
  /// `separation` sites thick (std::invalid_argument naming the axis otherwise).
  decomposition(const geometry<Dim>& geo, const std::array<int, Dim>& counts, int separation) : counts_(counts), separation_(separation) {
    if (separation < 1) invalid_parameter("decomposition", "separation", std::to_string(separation), "an integer >= 1");
    for (std::size_t a = 0; a < Dim; ++a) {
      const int n = counts[a], L = geo.extent(a);
      if (n < 1) invalid_parameter("decomposition", "counts[" + std::to_string(a) + "]", std::to_string(n), "an integer >= 1");
      if (n > 1 && L / n / 2 < separation)
        invalid_parameter("decomposition", "counts[" + std::to_string(a) + "]", std::to_string(n),
                          "at most " + std::to_string(std::max(1, L / (2 * separation))) + " along an axis of " + std::to_string(L) +
                              " sites (each half of a subdomain at least " + std::to_string(separation) + " sites thick)");
      if (n > 1) cut_.push_back(a);
      cuts_[a].resize(static_cast<std::size_t>(n) + 1);
      for (int k = 0; k <= n; ++k) cuts_[a][static_cast<std::size_t>(k)] = static_cast<int>(static_cast<std::int64_t>(L) * k / n);
    }
    subdomains_ = 1;
    for (int n : counts) subdomains_ *= n;
  }

  /// The decomposition of `geo` into `subdomains` subdomains (grid_for's grid).
  [[nodiscard]] static decomposition of(const geometry<Dim>& geo, int subdomains, int separation) {
    return decomposition(geo, grid_for(geo, subdomains, separation), separation);
  }

  /// The grid for `subdomains` subdomains on `geo`: the fewest cut axes (fewest phases), then the
  /// thickest halves, then the slower axes cut. std::invalid_argument when no grid has halves
  /// `separation` thick, naming the most subdomains the lattice allows along one axis.
  [[nodiscard]] static std::array<int, Dim> grid_for(const geometry<Dim>& geo, int subdomains, int separation) {
    if (subdomains < 1) invalid_parameter("decomposition", "subdomains", std::to_string(subdomains), "an integer >= 1");
    std::array<int, Dim> best{}, grid{};
    bool found = false;
    int best_cut = 0, best_thin = 0;
    const auto consider = [&] {
      int cut = 0, thin = 1 << 30;
      for (std::size_t a = 0; a < Dim; ++a) {
        if (grid[a] == 1) continue;
        ++cut;
        thin = std::min(thin, geo.extent(a) / grid[a] / 2);
      }
      if (thin < separation) return;
      // Ties go to the first grid of the enumeration (axis 0's count rising slowest): the slower
      // axes cut, so that a block is one contiguous run of storage rows.
      if (!found || cut < best_cut || (cut == best_cut && thin > best_thin)) best = grid, best_cut = cut, best_thin = thin, found = true;
    };
    const auto fill = [&](auto&& self, std::size_t a, int rest) -> void {
      if (a + 1 == Dim) {
        grid[a] = rest;
        consider();
        return;
      }
      for (int n = 1; n <= rest; ++n)
        if (rest % n == 0) grid[a] = n, self(self, a + 1, rest / n);
    };
    fill(fill, 0, subdomains);
    if (!found) {
      int most = 1;
      for (std::size_t a = 0; a < Dim; ++a) most = std::max(most, geo.extent(a) / (2 * separation));
      invalid_parameter("decomposition", "subdomains", std::to_string(subdomains),
                        "a number this " + geo.describe() + " lattice can be cut into with halves at least " + std::to_string(separation) +
                            " sites thick (e.g. up to " + std::to_string(most) + " along its longest axis)");
    }
    return best;
  }

  /// The subdomains for `threads` threads when none are asked for: four per thread, else three
  /// or two, while every half stays at least `comfortable` sites thick (and `separation`), else one
  /// per thread. More blocks than threads even out their work (a blob's middle against its caps);
  /// thick halves keep rare the cells that span two zones (parallel_sweep.hpp's top comment).
  static constexpr int comfortable = 16;
  [[nodiscard]] static int default_count(const geometry<Dim>& geo, int threads, int separation) {
    if (threads <= 1) return 1;
    for (int per = 4; per > 1; --per) {
      try {
        const auto grid = grid_for(geo, per * threads, separation);
        int thin = 1 << 30;
        for (std::size_t a = 0; a < Dim; ++a)
          if (grid[a] > 1) thin = std::min(thin, geo.extent(a) / grid[a] / 2);
        if (thin >= std::max(comfortable, separation)) return per * threads;
      } catch (const std::invalid_argument&) {
      }
    }
    return threads;
  }

  [[nodiscard]] int subdomains() const noexcept { return subdomains_; }
  [[nodiscard]] int colours() const noexcept { return 1 << cut_.size(); }
  [[nodiscard]] const std::array<int, Dim>& counts() const noexcept { return counts_; }
  [[nodiscard]] int separation() const noexcept { return separation_; }

  /// Block `colour` of subdomain `subdomain` (subdomains numbered axis 0 fastest).
  [[nodiscard]] site_box<Dim> block(int subdomain, int colour) const {
    site_box<Dim> b{};
    int rest = subdomain;
    for (std::size_t a = 0; a < Dim; ++a) {
      const int k = rest % counts_[a];
      rest /= counts_[a];
      const int lo = cuts_[a][static_cast<std::size_t>(k)], hi = cuts_[a][static_cast<std::size_t>(k) + 1];
      b.lo[a] = lo, b.extent[a] = hi - lo;
      const auto bit = std::find(cut_.begin(), cut_.end(), a);
      if (bit == cut_.end()) continue;
      const int mid = lo + (hi - lo) / 2;
      if ((colour >> (bit - cut_.begin())) & 1) b.lo[a] = mid, b.extent[a] = hi - mid;
      else b.extent[a] = mid - lo;
    }
    return b;
  }
  /// The sites a block's attempts may write: the block grown by `reach` along the cut axes
  /// (coordinates beyond an edge stand for the halo: the periodic image, or outside).
  [[nodiscard]] site_box<Dim> zone(int subdomain, int colour, int reach) const {
    site_box<Dim> z = block(subdomain, colour);
    for (std::size_t a : cut_) z.lo[a] -= reach, z.extent[a] += 2 * reach;
    return z;
  }
  // ----- a distributed sweep: each process its own layers of the last axis -----------------
  /// The layer of subdomains (along the last axis, the slowest in storage) that `subdomain` is in.
  [[nodiscard]] int layer_of(int subdomain) const noexcept { return subdomain / (subdomains_ / counts_[Dim - 1]); }
  /// The layers [first, last) of process `rank` of `ranks`: contiguous, as even as they divide
  /// (std::invalid_argument when there are fewer layers than processes).
  [[nodiscard]] std::pair<int, int> layers_of(int rank, int ranks) const {
    const int n = counts_[Dim - 1];
    if (ranks < 1 || ranks > n)
      invalid_parameter("decomposition", "processes", std::to_string(ranks),
                        "at most the " + std::to_string(n) + " layers of subdomains along the last axis (a distributed sweep gives each process whole layers)");
    return {static_cast<int>(static_cast<std::int64_t>(n) * rank / ranks), static_cast<int>(static_cast<std::int64_t>(n) * (rank + 1) / ranks)};
  }
  /// The planes process `rank` of `ranks` keeps: its layers' planes and `ghost` more on either
  /// side (what its blocks' attempts read); one process keeps them all.
  [[nodiscard]] plane_window window_of(int rank, int ranks, int ghost) const {
    if (ranks == 1) return {};
    const auto [lo, hi] = planes_of(rank, ranks);
    return {lo - ghost, hi + ghost};
  }
  /// The planes [lo, hi) of process `rank`'s layers: the sites only its blocks change.
  [[nodiscard]] std::pair<int, int> planes_of(int rank, int ranks) const {
    const auto [first, last] = layers_of(rank, ranks);
    const auto& cuts = cuts_[Dim - 1];
    return {cuts[static_cast<std::size_t>(first)], cuts[static_cast<std::size_t>(last)]};
  }

  /// "2 x 1 x 1 subdomains, 2 colours".
  [[nodiscard]] std::string describe() const {
    std::string s;
    for (std::size_t a = 0; a < Dim; ++a) s += (a ? " x " : "") + std::to_string(counts_[a]);
    return s + " subdomains, " + std::to_string(colours()) + " colour" + (colours() > 1 ? "s" : "");
  }

 private:
  std::array<int, Dim> counts_{};
  std::array<std::vector<int>, Dim> cuts_{};
  std::vector<std::size_t> cut_;  ///< the axes cut (more than one subdomain), in axis order
  int subdomains_ = 1;
  int separation_ = 1;
};

/// The processes of a distributed sweep whose windows hold each cell, ascending: up to three in
/// the cell's own 8 bytes (almost every cell is in one window or two), more in a side table —
/// every process keeps it for every cell, so its size is per cell of the whole tissue.
class holder_table {
 public:
  static constexpr std::size_t most_processes = 65535;
  void assign(std::size_t cells) {
    small_.assign(cells, {});
    more_.clear();
  }
  [[nodiscard]] std::size_t size() const noexcept { return small_.size(); }
  [[nodiscard]] bool empty(std::size_t c) const noexcept { return small_[c].count == 0; }
  template <class F>
  void for_each(std::size_t c, F&& f) const {
    const auto& e = small_[c];
    if (e.count <= inline_count) {
      for (std::size_t k = 0; k < e.count; ++k) f(std::uint32_t{e.ranks[k]});
    } else {
      for (const std::uint32_t r : more_.at(static_cast<std::uint32_t>(c))) f(r);
    }
  }
  [[nodiscard]] std::uint32_t front(std::size_t c) const {
    const auto& e = small_[c];
    return e.count <= inline_count ? e.ranks[0] : more_.at(static_cast<std::uint32_t>(c)).front();
  }
  [[nodiscard]] bool contains(std::size_t c, std::uint32_t r) const {
    bool found = false;
    for_each(c, [&](std::uint32_t x) { found |= x == r; });
    return found;
  }
  void insert(std::size_t c, std::uint32_t r) {
    auto list = ranks_of(c);
    const auto at = std::lower_bound(list.begin(), list.end(), r);
    if (at != list.end() && *at == r) return;
    list.insert(at, r);
    store(c, list);
  }
  void erase(std::size_t c, std::uint32_t r) {
    auto list = ranks_of(c);
    const auto at = std::lower_bound(list.begin(), list.end(), r);
    if (at == list.end() || *at != r) return;
    list.erase(at);
    store(c, list);
  }

 private:
  static constexpr std::size_t inline_count = 3;
  struct entry {
    std::uint16_t count = 0;
    std::array<std::uint16_t, inline_count> ranks{};
  };
  [[nodiscard]] std::vector<std::uint32_t> ranks_of(std::size_t c) const {
    std::vector<std::uint32_t> list;
    for_each(c, [&](std::uint32_t r) { list.push_back(r); });
    return list;
  }
  void store(std::size_t c, const std::vector<std::uint32_t>& list) {
    if (list.size() > most_processes || (!list.empty() && list.back() >= most_processes))
      throw std::logic_error("holder_table: more than 65 535 processes");
    auto& e = small_[c];
    e.count = static_cast<std::uint16_t>(list.size());
    if (list.size() <= inline_count) {
      for (std::size_t k = 0; k < list.size(); ++k) e.ranks[k] = static_cast<std::uint16_t>(list[k]);
      more_.erase(static_cast<std::uint32_t>(c));
    } else {
      more_[static_cast<std::uint32_t>(c)] = list;
    }
  }
  std::vector<entry> small_;
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> more_;
};

/// A metropolis sweep (mc/metropolis.hpp) in blocks on several threads. Its MCS is another chain
/// than metropolis::sweep's, reproducible from (seed, MCS, decomposition) alone; the serial
/// sweep stays the reference.
template <class Metropolis>
class parallel_sweep {
 public:
  using lattice_type = std::remove_reference_t<decltype(std::declval<Metropolis&>().lattice())>;
  using label_type = typename lattice_type::label_type;
  static constexpr std::size_t dimension = lattice_type::dimension;

  [[nodiscard]] static int separation_for(const Metropolis& mc) { return block_separation(mc.copy_reach()); }
  [[nodiscard]] static int ghost_for(const Metropolis& mc) { return ghost_planes(mc.copy_reach()); }

  /// `subdomains` subdomains (decomposition::grid_for) on `threads` threads; holds a
  /// reference to `mc`, which must outlive it. The terms are checked (check_parallel), and the
  /// lattice's boundary set is dropped (blocks draw their sources uniformly).
  parallel_sweep(Metropolis& mc, int subdomains, int threads)
      : parallel_sweep(mc, decomposition<dimension>::of(mc.lattice().geo(), subdomains, separation_for(mc)), threads) {}
  parallel_sweep(Metropolis& mc, decomposition<dimension> layout, int threads)
      : mc_(mc), layout_(std::move(layout)), team_(threads), blocks_(static_cast<std::size_t>(layout_.subdomains())) {
    // Each block's environment changes in an allocation of their own, beyond its few entries:
    // small buffers of two blocks side by side would share a cache line written at every copy.
    for (auto& b : blocks_) b.env.stats.reserve(64);
    for (std::size_t d = 0; d < blocks_.size(); ++d) local_.push_back(d);  // alone until spread_over
    if (layout_.separation() < separation_for(mc))
      invalid_parameter("parallel_sweep", "separation", std::to_string(layout_.separation()),
                        "at least " + std::to_string(separation_for(mc)) + " sites for this sweep (2 x copy reach + halo)");
    if constexpr (requires { mc.energy().check_parallel(mc.lattice()); }) mc.energy().check_parallel(mc.lattice());
  }

  /// From now on this process sweeps its share of the subdomains and learns of the others'
  /// copies (sweep_peers, sharing); `peers` must outlive the sweep or be replaced (nullptr: this
  /// process alone). Replicated: subdomain d is process d mod size's. Distributed: each process
  /// sweeps whole layers of subdomains along the last axis (decomposition::layers_of) and its
  /// lattice keeps at least decomposition::window_of's planes (a windowed lattice exactly them).
  void spread_over(sweep_peers* peers, sharing how = sharing::replicated) {
    if (peers && peers->size() > layout_.subdomains())
      invalid_parameter("parallel_sweep", "processes", std::to_string(peers->size()),
                        "at most the number of subdomains (" + std::to_string(layout_.subdomains()) + ")");
    const auto& lat = mc_.lattice();
    const int ranks = peers ? peers->size() : 1, rank = peers ? peers->rank() : 0;
    if (how == sharing::distributed) {
      const auto window = layout_.window_of(rank, ranks, ghost_for(mc_));  // checks the layers
      if (lat.windowed() && !(lat.window() == window))
        invalid_parameter("parallel_sweep", "window", std::to_string(lat.window().lo) + ".." + std::to_string(lat.window().hi),
                          "the planes " + std::to_string(window.lo) + ".." + std::to_string(window.hi) + " of process " + std::to_string(rank) +
                              " of " + std::to_string(ranks) + " (decomposition::window_of)");
      if (lat.tracks_members())
        throw std::invalid_argument("parallel_sweep: a distributed sweep keeps no member lists (the model's fields or its divisions need them): "
                                    "spread it replicated");
      if constexpr (requires { mc_.energy().template keeps_copy_state<lattice_type>(); })
        if (mc_.energy().template keeps_copy_state<lattice_type>())
          throw std::invalid_argument("parallel_sweep: a term keeps state of its own at every copy (a surface constraint, the Act model): "
                                      "a distributed sweep cannot share it yet; spread it replicated");
    } else if (lat.windowed()) {
      throw std::invalid_argument("parallel_sweep: a lattice that keeps a window of its planes can only be spread distributed");
    }
    peers_ = peers && peers->size() > 1 ? peers : nullptr;
    distributed_ = peers_ && how == sharing::distributed;
    halo_painted_ = unhaloed, halo_ = {};
    local_.clear();
    const auto layers = distributed_ ? layout_.layers_of(rank, ranks) : std::pair{0, 0};
    for (std::size_t d = 0; d < blocks_.size(); ++d) {
      const int layer = layout_.layer_of(static_cast<int>(d));
      if (!peers_ || (distributed_ ? layer >= layers.first && layer < layers.second : static_cast<int>(d) % ranks == rank)) local_.push_back(d);
    }
  }
  [[nodiscard]] bool distributed() const noexcept { return distributed_; }

  /// One MCS (number `mcs` of the run; it keys the blocks' generators with `seed`).
  sweep_counts sweep(std::uint64_t seed, std::uint64_t mcs) {
    auto& lat = mc_.lattice();
    if (lat.tracks_boundary()) lat.stop_tracking_boundary();  // e.g. turned on by loading a serial sweep's state
    if constexpr (requires { mc_.energy().check_parallel(lat); })
      if (lat.label_version() != checked_labels_) mc_.energy().check_parallel(lat), checked_labels_ = lat.label_version();
    mc_.prepare_blocks();
    held_.resize(lat.label_count());
    owner_.resize(static_cast<std::size_t>(lat.last_cell()) + 1);
    for (auto& b : blocks_) b.counts = {}, b.held = 0;
    lat.separate_environment_positions();

    // The colours in an order drawn for this MCS (Fisher-Yates).
    std::vector<int> order(static_cast<std::size_t>(layout_.colours()));
    std::iota(order.begin(), order.end(), 0);
    rng pick = block_stream(seed, mcs, static_cast<std::uint64_t>(layout_.colours()), 0);
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[uniform_below(pick, i)]);

    if (distributed_) count_halo_if_stale();

    for (const int colour : order) {
      ++stamp_;
      each_block([&](std::size_t d) { scan_zone(static_cast<int>(d), colour); });
      if (distributed_) {
        hold_back_shared_cells_of_halo(mcs, colour);
      } else {
        if (peers_) share_present();
        hold_back_shared_cells(mcs, colour);
      }
      each_block([&](std::size_t d) {
        rng g = block_stream(seed, mcs, static_cast<std::uint64_t>(colour), d);
        auto& b = blocks_[d];
        b.copies.clear();
        const guard gd = guard_for(d, peers_ ? &b.copies : nullptr);
        mc_.sweep_block(layout_.block(static_cast<int>(d), colour), g, b.counts, gd);
      });
      if (distributed_) share_copies_over_halo();
      else if (peers_) replay_others();
      for (auto& b : blocks_) lat.apply(b.env);  // in block order: the same lists on any threads and processes
    }
    mc_.end_blocks();
    sweep_counts c;
    for (const auto& b : blocks_) c += b.counts, held_back_ += b.held;
    return c;
  }

  [[nodiscard]] const decomposition<dimension>& layout() const noexcept { return layout_; }
  [[nodiscard]] int threads() const noexcept { return team_.size(); }
  /// Its threads, for the model's other per-MCS work (the diffusion solvers' rows).
  [[nodiscard]] worker_team& team() noexcept { return team_; }
  /// Distributed: brings the lattices that keep every plane (a process built whole, as tests build one)
  /// up to date beyond their windows — every process sends them the planes of its layers, and
  /// they recount every label's totals (collective: every process calls it in step, between
  /// sweeps). Between two calls such a lattice is current only in its own window. No-op otherwise.
  void gather_whole() {
    if (!distributed_) return;
    auto& lat = mc_.lattice();
    count_halo_if_stale();
    const auto me = static_cast<std::uint32_t>(peers_->rank());
    const auto ranks = peers_->size();
    if (wholes_.empty()) return;  // every process knows the same wholes
    const std::size_t per_plane = lat.sites_per_plane();
    const bool periodic = lat.has_periodic_axis();
    const std::size_t words = periodic ? 2 : 1;  // a site: its label (and its image)
    int rounds = 0;
    for (int r = 0; r < ranks; ++r) {
      const auto [first, last] = layout_.planes_of(r, ranks);
      rounds = std::max(rounds, last - first);
    }
    const auto [lo, hi] = layout_.planes_of(static_cast<int>(me), ranks);
    const bool whole_here = std::binary_search(wholes_.begin(), wholes_.end(), me);
    std::vector<std::vector<std::uint64_t>> to(static_cast<std::size_t>(ranks));
    std::vector<label_type> labels(per_plane);
    std::vector<image_type> images(per_plane);
    for (int k = 0; k < rounds; ++k) {  // a plane per process per round: bounded messages
      for (auto& t : to) t.clear();
      if (lo + k < hi) {
        const auto plane = plane_words(lo + k);
        for (const std::uint32_t w : wholes_)
          if (w != me) to[w] = plane;
      }
      const auto in = peers_->exchange(to);
      if (!whole_here) continue;
      for (std::size_t r = 0; r < in.size(); ++r) {
        const auto theirs = in.of(r);
        if (theirs.empty()) continue;
        if (theirs.size() != 1 + words * per_plane) throw std::logic_error("parallel_sweep: a process sent a plane of the wrong size");
        unpack_plane(theirs, labels, images);
        lat.receive_plane(static_cast<int>(theirs[0]), labels, images);
      }
    }
    if (whole_here) lat.recount_totals();
  }
  /// Distributed: brings the writers (process 0, and any process whose lattice keeps every
  /// plane) every cell's totals (volume and centre sums: what gather_whole's recount gives them)
  /// without the sites — each cell's from the first process whose window holds it, which heard
  /// of every copy of it (collective, as gather_whole). Sites beyond their windows stay as they
  /// were. No-op otherwise.
  void gather_totals() {
    if (!distributed_) return;
    auto& lat = mc_.lattice();
    count_halo_if_stale();
    const auto me = static_cast<std::uint32_t>(peers_->rank());
    const auto env = index_of(environment);
    std::vector<std::uint64_t> mine;
    for (std::size_t c = 0; c < holders_.size(); ++c)
      if (c != env && !holders_.empty(c) && holders_.front(c) == me)
        for (const label_type l : labels_of_cell(c)) put_totals(mine, l, lat.stats(l));
    const auto in = words_at_writers(mine);  // nothing arrives elsewhere
    if (in.words.size() % totals_words != 0) throw std::logic_error("parallel_sweep: a cell's totals come in records of 2 + dimension words");
    for (std::size_t k = 0; k < in.words.size(); k += totals_words) {
      if (in.words[k] >= lat.label_count()) throw std::logic_error("parallel_sweep: a process sent totals of a label that is not");
      lat.receive_totals(static_cast<label_type>(in.words[k]), totals_at(in.words, k));
    }
  }
  /// The planes whose counts this process makes for the outputs: distributed, those of its own
  /// layers (current there and in its ghost planes: a count may read a bond's far site); else all.
  [[nodiscard]] plane_window own_planes() const {
    if (!distributed_) return {};
    const auto [lo, hi] = layout_.planes_of(peers_->rank(), peers_->size());
    return {lo, hi};
  }
  /// Distributed: `mine` to the writers (process 0 and the processes that keep every plane),
  /// which get every other process's words (in rank order), the others nothing (collective, as
  /// gather_whole). Else nothing.
  [[nodiscard]] gathered words_at_writers(const std::vector<std::uint64_t>& mine) {
    if (!distributed_) return {};
    count_halo_if_stale();
    const auto me = static_cast<std::uint32_t>(peers_->rank());
    std::vector<std::vector<std::uint64_t>> to(static_cast<std::size_t>(peers_->size()));
    for (const std::uint32_t w : writers_)
      if (w != me) to[w] = mine;
    return peers_->exchange(to);
  }
  /// A count over the lattice that adds up over disjoint planes (contact_bonds_by_type's):
  /// count(own_planes()), plus, at the writers, every other process's (collective, as
  /// gather_whole): the whole lattice's count there, a share elsewhere.
  template <class Count>
  [[nodiscard]] std::vector<std::int64_t> summed_over_layers(Count&& count) {
    std::vector<std::int64_t> sum = count(own_planes());
    if (!distributed_) return sum;
    const auto in = words_at_writers(std::vector<std::uint64_t>(sum.begin(), sum.end()));
    for (std::size_t r = 0; r < in.size(); ++r) {
      const auto theirs = in.of(r);
      if (theirs.empty()) continue;
      if (theirs.size() != sum.size()) throw std::logic_error("parallel_sweep: a process sent a count of another size");
      for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += static_cast<std::int64_t>(theirs[i]);
    }
    return sum;
  }
  /// Process 0 (the writer) visits the sites of the real planes of `w` (empty: every plane) in
  /// plane order, visit(plane, labels, images) as lattice::visit_planes passes them: its own
  /// layers' planes from its lattice, every other plane sent by the process whose layers hold
  /// it, one plane per round — so a writer streams a frame or a checkpoint of a lattice no
  /// process keeps whole. Distributed, every other process serves it at the same point
  /// (serve_writer) until process 0 calls writer_done. Else the lattice's own planes.
  template <class Visit>
  void planes_at_writer(const plane_window& w, Visit&& visit) {
    if (!distributed_) return mc_.lattice().visit_planes(w, visit);
    if (peers_->rank() != 0) throw std::logic_error("parallel_sweep::planes_at_writer: process 0 writes; the others serve_writer()");
    (void)peers_->gather({1, static_cast<std::uint64_t>(static_cast<std::int64_t>(w.lo)), static_cast<std::uint64_t>(static_cast<std::int64_t>(w.hi))});
    stream_planes(w, visit);
  }
  /// Distributed, a process other than 0: sends process 0 the planes its planes_at_writer calls
  /// ask for, until its writer_done (collective: at the same point of the run). Else nothing.
  void serve_writer() {
    if (!distributed_) return;
    for (;;) {
      const auto asked = peers_->gather({});
      const auto r0 = asked.of(0);
      if (r0.empty() || r0[0] == 0) return;
      if (r0.size() != 3) throw std::logic_error("parallel_sweep: process 0 asked for planes in another form");
      stream_planes({static_cast<int>(static_cast<std::int64_t>(r0[1])), static_cast<int>(static_cast<std::int64_t>(r0[2]))},
                    [](int, std::span<const label_type>, std::span<const image_type>) {});
    }
  }
  /// Process 0: its planes_at_writer calls of this point are over (the others' serve_writer returns).
  void writer_done() {
    if (distributed_) (void)peers_->gather({0});
  }
  /// How the blocks' zones are read for their cells at each phase (scan_zone): automatic (by
  /// labels unless the lattice has more labels than a zone has sites: about where the two cost
  /// the same, `bench_tissue parallel/zone_scan`), or one way always — the same sets either way
  /// (tested), for tests and benchmarks.
  enum class zone_scan { automatic, by_labels, by_sites };
  void set_zone_scan(zone_scan how) noexcept { scan_ = how; }
  /// A distributed sweep's traffic from this process since spread_over.
  [[nodiscard]] const halo_traffic& halo() const noexcept { return halo_; }
  /// Attempts held back so far: their cell had sites in several blocks' zones and another block owned it.
  [[nodiscard]] std::uint64_t held_back() const noexcept { return held_back_; }

 private:
  /// Per label: the phase (stamp) in which its cell is in several zones, and the one block
  /// that may change it then.
  struct hold {
    std::uint64_t stamp = 0;
    std::uint32_t owner = 0;
  };
  /// The copies of one block: a cell in several zones may change in its owner's block only;
  /// the environment's share of each copy goes to the block's environment_changes.
  struct guard {
    const hold* held;
    std::uint64_t stamp;
    std::uint32_t block;
    environment_changes<dimension>* env;
    std::uint64_t* held_count;
    std::vector<std::uint64_t>* copies;  ///< the accepted copies in order, for the other processes (or none)
    bool as_labels = false;              ///< distributed: each copy as its target's labels and images before and after
    [[nodiscard, gnu::always_inline]] bool may_change(label_type src, label_type tgt) const noexcept {
      const hold& a = held[src];
      const hold& b = held[tgt];
      if (((a.stamp == stamp) & (a.owner != block)) | ((b.stamp == stamp) & (b.owner != block))) [[unlikely]] {
        ++*held_count;
        return false;
      }
      return true;
    }
    [[gnu::always_inline]] void copy(lattice_type& lat, site_index source, site_index target) const {
      if (!copies) return lat.copy(source, target, *env);
      if (!as_labels) {
        lat.copy(source, target, *env);
        copies->push_back(std::uint64_t{source} << 32 | target);
        return;
      }
      const label_type was = lat[target];
      const std::uint64_t was_image = packed(lat.image(target));
      lat.copy(source, target, *env);
      copies->insert(copies->end(), {std::uint64_t{target} << 32 | was, std::uint64_t{lat[target]}, was_image, packed(lat.image(target))});
    }
  };
  /// The guard of block d's attempts this phase; `copies` records its accepted copies (or none).
  [[nodiscard]] guard guard_for(std::size_t d, std::vector<std::uint64_t>* copies) {
    auto& b = blocks_[d];
    return {held_.data(), stamp_, static_cast<std::uint32_t>(d), &b.env, &b.held, copies, distributed_};
  }
  using image_type = typename lattice_type::image_type;
  [[nodiscard]] static std::uint64_t packed(const image_type& img) noexcept {
    std::uint64_t w = 0;
    for (std::size_t a = 0; a < dimension; ++a) w |= std::uint64_t{static_cast<std::uint16_t>(img[a])} << (16 * a);
    return w;
  }
  [[nodiscard]] static image_type unpacked(std::uint64_t w) noexcept {
    image_type img{};
    for (std::size_t a = 0; a < dimension; ++a) img[a] = static_cast<std::int16_t>(static_cast<std::uint16_t>(w >> (16 * a)));
    return img;
  }
  struct alignas(64) block_state {  // a cache line of its own: its counters change at every attempt
    environment_changes<dimension> env;
    sweep_counts counts;
    std::uint64_t held = 0;
    std::vector<std::uint64_t> seen;      ///< per label: the stamp of the last phase this block's zone held it
    std::vector<std::uint32_t> present;   ///< the cells in this block's zone this phase (once per label)
    std::vector<label_type> labels;       ///< and their labels, in the same order
    std::vector<std::uint64_t> copies;    ///< this phase's accepted copies (source << 32 | target), with peers
  };

  /// The zones' cells of every process's blocks, so that each decides the same owners.
  void share_present() {
    std::vector<std::uint64_t> mine;
    for (const std::size_t d : local_) {
      mine.push_back(d);
      mine.push_back(blocks_[d].present.size());
      mine.insert(mine.end(), blocks_[d].present.begin(), blocks_[d].present.end());
    }
    const auto all = peers_->gather(mine);
    for (std::size_t r = 0; r < all.size(); ++r) {
      const auto theirs = all.of(r);
      for (std::size_t i = 0; i < theirs.size();) {
        const auto n = static_cast<std::size_t>(word_of(theirs, i + 1));
        auto& b = blocks_.at(word_of(theirs, i));
        (void)word_of(theirs, i + 1 + n);  // the list is whole
        b.present.assign(theirs.begin() + static_cast<std::ptrdiff_t>(i + 2), theirs.begin() + static_cast<std::ptrdiff_t>(i + 2 + n));
        i += 2 + n;
      }
    }
  }
  /// Word i of what a process sent (std::logic_error beyond its end: a message cut short).
  [[nodiscard]] static std::uint64_t word_of(std::span<const std::uint64_t> words, std::size_t i) {
    if (i >= words.size()) throw std::logic_error("parallel_sweep: a process's message is shorter than it says");
    return words[i];
  }
  /// Replicated: the other processes' blocks of this phase made here — their counts taken, their
  /// accepted copies replayed in order (blocks of one phase commute, so in any block order).
  void replay_others() {
    std::vector<std::uint64_t> mine;
    for (const std::size_t d : local_) {
      const auto& b = blocks_[d];
      mine.insert(mine.end(), {d, b.counts.attempts, b.counts.evaluated, b.counts.accepted, b.held, b.copies.size()});
      mine.insert(mine.end(), b.copies.begin(), b.copies.end());
    }
    const auto all = peers_->gather(mine);
    for (std::size_t r = 0; r < all.size(); ++r) {
      if (static_cast<int>(r) == peers_->rank()) continue;
      const auto theirs = all.of(r);
      for (std::size_t i = 0; i < theirs.size();) {
        const std::size_t d = word_of(theirs, i);
        auto& b = blocks_.at(d);
        b.counts = {word_of(theirs, i + 1), word_of(theirs, i + 2), word_of(theirs, i + 3)};
        b.held = word_of(theirs, i + 4);
        const auto n = static_cast<std::size_t>(word_of(theirs, i + 5));
        if (n > 0) (void)word_of(theirs, i + 5 + n);  // the block's copies are whole
        const guard gd = guard_for(d, nullptr);
        for (std::size_t k = i + 6; k < i + 6 + n; ++k)
          mc_.replay_copy(static_cast<site_index>(theirs[k] >> 32), static_cast<site_index>(theirs[k] & 0xffffffffu), gd);
        i += 6 + n;
      }
    }
  }

  /// f(subdomain) for every subdomain of this process, each taken by the next thread free: blocks differ in
  /// work (a blob's middle against its caps), and which thread runs a block changes nothing.
  template <class F>
  void each_block(F&& f) {
    const auto n = local_.size();
    std::atomic<std::size_t> next{0};
    team_.run([&](int) {
      for (std::size_t i = next.fetch_add(1, std::memory_order_relaxed); i < n; i = next.fetch_add(1, std::memory_order_relaxed)) f(local_[i]);
    });
  }

  /// The cells (environment excepted) with a site in block (d, colour)'s zone, read from the
  /// labels row by row (halo rows stand for the periodic image; outside is environment). Two
  /// ways, the same sets (their order matters to no one: owners are drawn per cell over the blocks
  /// in order): by labels, each site stamps its label without a branch (a branch on "same label as
  /// the last site" is mispredicted at every cell border) and the stamped labels are then read —
  /// O(labels) per block and phase; by sites, a site whose label is not stamped yet lists it — for
  /// tissues of more labels than a zone has sites (a large packed tissue on many blocks).
  void scan_zone(int d, int colour) {
    const auto& lat = mc_.lattice();
    auto& b = blocks_[static_cast<std::size_t>(d)];
    b.present.clear();
    b.labels.clear();
    b.seen.resize(lat.label_count());
    const auto zone = layout_.zone(d, colour, mc_.copy_reach());
    const bool by_sites = scan_ == zone_scan::by_sites || (scan_ == zone_scan::automatic && lat.label_count() > zone.site_count());
    const auto& geo = lat.geo();
    const auto* labels = lat.data();
    std::uint64_t* seen = b.seen.data();
    const std::uint64_t stamp = stamp_;
    std::array<int, dimension> c = zone.lo;
    const std::size_t rows = zone.site_count() / static_cast<std::size_t>(zone.extent[0]);
    for (std::size_t r = 0; r < rows; ++r) {
      const label_type* row = labels + geo.index(c);
      if (by_sites) {
        for (int x = 0; x < zone.extent[0]; ++x)
          if (const label_type l = row[x]; seen[l] != stamp) seen[l] = stamp, b.labels.push_back(l);
      } else {
        for (int x = 0; x < zone.extent[0]; ++x) seen[row[x]] = stamp;
      }
      for (std::size_t a = 1; a < dimension && ++c[a] == zone.lo[a] + zone.extent[a]; ++a) c[a] = zone.lo[a];
    }
    if (!by_sites)
      for (std::size_t l = 0; l < lat.label_count(); ++l)
        if (seen[l] == stamp) b.labels.push_back(static_cast<label_type>(l));
    // A cell with several labels in the zone is listed once per label: hold_back_shared_cells
    // compares blocks, not counts.
    std::size_t kept = 0;
    for (const label_type l : b.labels) {
      const std::uint32_t cell = index_of(lat.cell_of(l));
      if (cell != index_of(environment)) b.present.push_back(cell), b.labels[kept++] = l;
    }
    b.labels.resize(kept);
  }

  /// A cell present in several zones this phase gets one owner among their blocks, drawn
  /// uniformly and reproducibly from (MCS, colour, cell) (reservoir sampling over the blocks in
  /// order): only its owner's attempts may change it, so that no two blocks touch its state at
  /// once, and the others' attempts on it are held back without reading it. Its labels are marked.
  void hold_back_shared_cells(std::uint64_t mcs, int colour) {
    bool shared = false;
    for (std::size_t d = 0; d < blocks_.size(); ++d)
      for (const std::uint32_t cell : blocks_[d].present) {
        auto& o = owner_[cell];
        if (o.stamp != stamp_) {
          o = {stamp_, static_cast<std::uint32_t>(d), 1};
        } else if (o.block != d && o.last != d) {
          if (takes_over(mcs, colour, cell, ++o.blocks)) o.block = static_cast<std::uint32_t>(d);
          shared = true;
        }
        o.last = static_cast<std::uint32_t>(d);
      }
    if (!shared) return;
    const auto& lat = mc_.lattice();
    for (std::size_t l = 0; l < lat.label_count(); ++l) {
      const auto& o = owner_[index_of(lat.cell_of(static_cast<label_type>(l)))];
      if (o.stamp == stamp_ && o.blocks > 1) held_[l] = {stamp_, o.block};
    }
  }

  /// Whether the k-th block (k >= 2, in block order) whose zone holds `cell` this phase takes its
  /// ownership from the k - 1 before it: with probability 1/k, so each is the owner with 1/k.
  [[nodiscard]] static bool takes_over(std::uint64_t mcs, int colour, std::uint32_t cell, std::uint32_t k) noexcept {
    std::uint64_t key = (mcs * 0x9e3779b97f4a7c15ULL) ^ (static_cast<std::uint64_t>(colour) << 48) ^ (std::uint64_t{cell} << 8) ^ k;
    return splitmix64(key) % k == 0;
  }

  // ----- a distributed sweep's halo exchange ---------------------------------------------------
  // Each process keeps the planes of its window and, per cell, the totals of its labels while the
  // window holds a site of it. What a process tells the others in a phase goes only to those it
  // concerns: a cell's zones to the cell's other holders, a copy to the processes that keep its
  // site or hold its cells (lattice::receive_copy), the environment's totals and the counts to all
  // (a few words per block), and a cell whose site a copy brought into a window for the first time
  // gets its totals from the lowest process that held it before (which learnt of every copy of it).
  // The holders of each cell are known to every process alike: each announces its comings and goings.

  [[nodiscard]] std::uint32_t cell_index(label_type l) const { return index_of(mc_.lattice().cell_of(l)); }
  /// The storage plane (along the last axis) of storage site s.
  [[nodiscard]] std::size_t plane_of(site_index s) const noexcept {
    return static_cast<std::size_t>(s / static_cast<site_index>(mc_.lattice().geo().stride(dimension - 1)));
  }

  /// The labels of cell `c` (by its index): what travels as its totals.
  [[nodiscard]] std::vector<label_type> labels_of_cell(std::size_t c) const { return mc_.lattice().registry().labels_of(cell_id(static_cast<std::uint32_t>(c))); }
  /// One label's totals as words (label, volume, sums), and back from words[at...].
  static void put_totals(std::vector<std::uint64_t>& words, std::uint64_t label, const compartment_stats<dimension>& st) {
    words.push_back(label);
    words.push_back(static_cast<std::uint64_t>(st.volume));
    for (const auto x : st.sum) words.push_back(static_cast<std::uint64_t>(x));
  }
  static constexpr std::size_t totals_words = 2 + dimension;
  [[nodiscard]] static compartment_stats<dimension> totals_at(std::span<const std::uint64_t> words, std::size_t at) {
    compartment_stats<dimension> st;
    st.volume = static_cast<std::int64_t>(word_of(words, at + 1));
    for (std::size_t a = 0; a < dimension; ++a) st.sum[a] = static_cast<std::int64_t>(word_of(words, at + 2 + a));
    return st;
  }

  /// Plane z of this lattice as it travels between processes: z, then per site its label (and
  /// its packed image where an axis is periodic) — gather_whole's and stream_planes' message.
  [[nodiscard]] std::vector<std::uint64_t> plane_words(int z) const {
    const auto& lat = mc_.lattice();
    std::vector<std::uint64_t> plane;
    plane.reserve(1 + (lat.has_periodic_axis() ? 2 : 1) * lat.sites_per_plane());
    plane.push_back(static_cast<std::uint64_t>(z));
    lat.for_each_site_of({z, z + 1}, [&](site_index s) {
      plane.push_back(lat[s]);
      if (lat.has_periodic_axis()) plane.push_back(packed(lat.image(s)));
    });
    return plane;
  }
  /// plane_words' sites back into `labels` and `images` (their sizes: a plane's; size checked first).
  void unpack_plane(std::span<const std::uint64_t> plane, std::vector<label_type>& labels, std::vector<image_type>& images) const {
    const bool periodic = mc_.lattice().has_periodic_axis();
    const std::size_t words = periodic ? 2 : 1;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      labels[i] = static_cast<label_type>(plane[1 + words * i]);
      images[i] = periodic ? unpacked(plane[2 + words * i]) : image_type{};
    }
  }
  /// planes_at_writer's rounds (every process in step): each plane of `w` in order, from its
  /// owner (the process whose layers hold it) to process 0, which visits it.
  template <class Visit>
  void stream_planes(const plane_window& w, Visit&& visit) {
    const auto& lat = mc_.lattice();
    const int me = peers_->rank(), ranks = peers_->size();
    const std::size_t per_plane = lat.sites_per_plane();
    const bool periodic = lat.has_periodic_axis();
    const std::size_t words = periodic ? 2 : 1;  // a site: its label (and its image)
    std::vector<label_type> labels(per_plane);
    std::vector<image_type> images(per_plane);
    std::vector<std::vector<std::uint64_t>> to(static_cast<std::size_t>(ranks));
    for (const int z : lat.planes_of(w)) {
      int owner = 0;
      while (owner + 1 < ranks && layout_.planes_of(owner, ranks).second <= z) ++owner;
      if (owner == 0) {  // process 0's own: no round
        if (me == 0) lat.visit_planes({z, z + 1}, visit);
        continue;
      }
      for (auto& t : to) t.clear();
      if (me == owner) to[0] = plane_words(z);
      const auto in = peers_->exchange(to);
      if (me != 0) continue;
      const auto theirs = in.of(static_cast<std::size_t>(owner));
      if (theirs.size() != 1 + words * per_plane || theirs[0] != static_cast<std::uint64_t>(z))
        throw std::logic_error("parallel_sweep: a process sent the writer another plane, or one of the wrong size");
      unpack_plane(theirs, labels, images);
      visit(z, std::span<const label_type>(labels), std::span<const image_type>(images));
    }
  }
  /// count_halo() at the first sweep after spread_over and whenever sites were painted or
  /// restored since (collective: every process paints and restores in step); the cells a sweep
  /// may not add (std::logic_error).
  void count_halo_if_stale() {
    const auto& lat = mc_.lattice();
    if (lat.painted_version() != halo_painted_) count_halo();
    else if (static_cast<std::size_t>(lat.last_cell()) + 1 != kept_.size())
      throw std::logic_error("parallel_sweep: cells were added during a distributed sweep (it cannot share new cells)");
  }
  /// Counts the window's sites per cell and learns every process's window and cells (collective).
  void count_halo() {
    auto& lat = mc_.lattice();
    const auto& geo = lat.geo();
    const std::size_t cells = static_cast<std::size_t>(lat.last_cell()) + 1, env = index_of(environment);
    // A lattice that keeps every plane sweeps as its window would (the others do not tell it of
    // copies beyond it); gather_whole() brings it the rest.
    const plane_window window = lat.windowed() ? lat.window() : layout_.window_of(peers_->rank(), peers_->size(), ghost_for(mc_));
    kept_.assign(cells, 0);
    touched_at_.assign(cells, 0);
    lat.for_each_site_of(window, [&](site_index s) {
      if (const auto c = cell_index(lat[s]); c != env) ++kept_[c];
    });
    std::vector<std::uint64_t> mine{static_cast<std::uint64_t>(static_cast<std::int64_t>(window.lo)),
                                    static_cast<std::uint64_t>(static_cast<std::int64_t>(window.hi)), lat.windowed() ? 0u : 1u};
    for (std::size_t c = 0; c < cells; ++c)
      if (kept_[c] > 0) mine.push_back(c);
    const auto all = peers_->gather(mine);
    holders_.assign(cells);
    keepers_.assign(geo.storage_size() / static_cast<std::size_t>(geo.stride(dimension - 1)), {});
    wholes_.clear();
    const std::size_t per_plane = lat.sites_per_plane();
    for (std::size_t r = 0; r < all.size(); ++r) {
      const auto theirs = all.of(r);
      const plane_window w{static_cast<int>(static_cast<std::int64_t>(word_of(theirs, 0))), static_cast<int>(static_cast<std::int64_t>(word_of(theirs, 1)))};
      for (const int z : lat.planes_of(w)) keepers_[plane_of(geo.real_site(static_cast<std::size_t>(z) * per_plane))].push_back(static_cast<std::uint32_t>(r));
      if (word_of(theirs, 2) == 1) wholes_.push_back(static_cast<std::uint32_t>(r));
      for (std::size_t i = 3; i < theirs.size(); ++i) {
        if (theirs[i] >= holders_.size()) throw std::logic_error("parallel_sweep: a process holds a cell that is not");
        holders_.insert(theirs[i], static_cast<std::uint32_t>(r));
      }
    }
    writers_ = wholes_;  // process 0 writes the outputs, windowed or not
    if (writers_.empty() || writers_.front() != 0) writers_.insert(writers_.begin(), 0);
    halo_painted_ = lat.painted_version();
  }
  /// Whether storage plane p is in this process's window (it keeps p among the processes that do).
  [[nodiscard]] bool sweeps_plane(std::size_t p) const {
    const auto& k = keepers_[p];
    return std::find(k.begin(), k.end(), static_cast<std::uint32_t>(peers_->rank())) != k.end();
  }

  /// hold_back_shared_cells for a distributed sweep: each process sends the cells of its blocks'
  /// zones to the cells' other holders only (every block whose zone holds a cell is a holder's),
  /// and decides the owners of the cells in its own zones as every process would; it marks the
  /// labels its blocks will see.
  void hold_back_shared_cells_of_halo(std::uint64_t mcs, int colour) {
    const auto me = static_cast<std::uint32_t>(peers_->rank());
    std::vector<std::vector<std::uint64_t>> to(static_cast<std::size_t>(peers_->size()));
    std::vector<std::uint64_t> claims;  // cell << 32 | block
    for (const std::size_t d : local_)
      for (const std::uint32_t cell : blocks_[d].present) {
        claims.push_back(std::uint64_t{cell} << 32 | d);
        holders_.for_each(cell, [&](std::uint32_t r) {
          if (r != me) to[r].push_back(std::uint64_t{cell} << 32 | d);
        });
      }
    for (const auto& w : to) halo_.words_sent += w.size();
    const auto in = peers_->exchange(to);
    claims.insert(claims.end(), in.words.begin(), in.words.end());
    std::sort(claims.begin(), claims.end());
    claims.erase(std::unique(claims.begin(), claims.end()), claims.end());
    for (std::size_t i = 0; i < claims.size();) {
      const auto cell = static_cast<std::uint32_t>(claims[i] >> 32);
      if (cell >= owner_.size() || (claims[i] & 0xffffffffu) >= blocks_.size()) throw std::logic_error("parallel_sweep: a process claimed a cell or block that is not");
      auto& o = owner_[cell];
      o = {stamp_, static_cast<std::uint32_t>(claims[i] & 0xffffffffu), 1, 0};
      for (++i; i < claims.size() && (claims[i] >> 32) == cell; ++i)
        if (takes_over(mcs, colour, cell, ++o.blocks)) o.block = static_cast<std::uint32_t>(claims[i] & 0xffffffffu);
    }
    for (const std::size_t d : local_) {
      const auto& b = blocks_[d];
      for (std::size_t k = 0; k < b.labels.size(); ++k)
        if (const auto& o = owner_[b.present[k]]; o.stamp == stamp_ && o.blocks > 1) held_[b.labels[k]] = {stamp_, o.block};
    }
  }

  /// One copy (target, was, now) at a site this process keeps: the per-cell counts of its window.
  void count_kept(label_type was, label_type now) {
    const auto env = index_of(environment);
    const auto cw = cell_index(was), cn = cell_index(now);
    if (cw == cn) return;
    for (const auto& [c, step] : {std::pair{cw, -1}, std::pair{cn, 1}}) {
      if (c == env) continue;
      kept_[c] = static_cast<std::uint32_t>(static_cast<std::int64_t>(kept_[c]) + step);
      if (touched_at_[c] != stamp_) touched_at_[c] = stamp_, touched_.push_back(c);
    }
  }

  /// After a phase's blocks: this process's copies to those they concern, theirs applied here;
  /// every block's counts and environment totals and every process's comings and goings to all;
  /// the totals of a cell to the processes that have just come to hold it.
  void share_copies_over_halo() {
    auto& lat = mc_.lattice();
    const auto me = static_cast<std::uint32_t>(peers_->rank());
    const auto ranks = static_cast<std::size_t>(peers_->size());
    const auto env = index_of(environment);
    touched_.clear();
    std::vector<std::vector<std::uint64_t>> to(ranks);
    std::vector<std::size_t> sent(ranks, ~std::size_t{0});  // the last copy sent to each process
    std::size_t n = 0;
    for (const std::size_t d : local_) {
      const auto& copies = blocks_[d].copies;
      for (std::size_t k = 0; k < copies.size(); k += 4, ++n) {
        const auto target = static_cast<site_index>(copies[k] >> 32);
        const auto was = static_cast<label_type>(copies[k] & 0xffffffffu), now = static_cast<label_type>(copies[k + 1]);
        count_kept(was, now);
        bool concerns_others = false;
        const auto send = [&](std::uint32_t r) {
          if (r == me || sent[r] == n) return;
          sent[r] = n, concerns_others = true;
          to[r].insert(to[r].end(), copies.begin() + static_cast<std::ptrdiff_t>(k), copies.begin() + static_cast<std::ptrdiff_t>(k + 4));
        };
        for (const std::uint32_t r : keepers_[plane_of(target)]) send(r);
        for (const auto c : {cell_index(was), cell_index(now)})
          if (c != env)
            holders_.for_each(c, send);
        halo_.copies_sent += concerns_others;
      }
    }
    halo_.copies += n;
    for (const auto& w : to) halo_.words_sent += w.size();
    const auto in = peers_->exchange(to);
    if (in.words.size() % 4 != 0) throw std::logic_error("parallel_sweep: a distributed process's copies come in fours");
    for (std::size_t k = 0; k < in.words.size(); k += 4) {
      const auto target = static_cast<site_index>(in.words[k] >> 32);
      const auto was = static_cast<label_type>(in.words[k] & 0xffffffffu), now = static_cast<label_type>(in.words[k + 1]);
      if (target >= lat.geo().storage_size() || was >= lat.label_count() || in.words[k + 1] >= lat.label_count())
        throw std::logic_error("parallel_sweep: a process sent a copy of a site or label that is not");
      // Only the totals of the cells held since the phase began: another's would drift from
      // what they were when last held (its copies are not all sent here), and "alive" is read from them.
      lat.receive_copy(target, was, unpacked(in.words[k + 2]), now, unpacked(in.words[k + 3]), holders_.contains(cell_index(was), me),
                       holders_.contains(cell_index(now), me));
      if (sweeps_plane(plane_of(target))) count_kept(was, now);
    }

    // Counts and environment totals of each block here, then the cells this window came to hold or left.
    std::vector<std::uint64_t> mine{local_.size()};
    for (const std::size_t d : local_) {
      const auto& b = blocks_[d];
      mine.insert(mine.end(), {d, b.counts.attempts, b.counts.evaluated, b.counts.accepted, b.held, b.env.stats.size()});
      for (const auto& [l, st] : b.env.stats) put_totals(mine, l, st);
    }
    const std::size_t events_at = mine.size();
    mine.push_back(0);
    for (const std::uint32_t c : touched_) {
      const bool held_before = holders_.contains(c, me), holds = kept_[c] > 0;
      if (held_before != holds) mine.push_back(std::uint64_t{c} << 1 | (holds ? 1u : 0u));
    }
    mine[events_at] = mine.size() - events_at - 1;
    const auto all = peers_->gather(mine);

    std::vector<std::vector<std::uint64_t>> totals(ranks);
    bool anyone_came = false;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> events;  // (event, process), applied once all are read
    for (std::size_t r = 0; r < all.size(); ++r) {
      const auto theirs = all.of(r);
      std::size_t i = 1;
      for (std::size_t j = 0, blocks = word_of(theirs, 0); j < blocks; ++j) {
        auto& b = blocks_.at(word_of(theirs, i));
        const auto envs = static_cast<std::size_t>(word_of(theirs, i + 5));
        if (r != me) {
          b.counts = {word_of(theirs, i + 1), word_of(theirs, i + 2), word_of(theirs, i + 3)};
          b.held = word_of(theirs, i + 4);
          b.env.stats.clear();
          for (std::size_t e = 0; e < envs; ++e) {
            const std::size_t at = i + 6 + e * totals_words;
            b.env.stats.emplace_back(static_cast<std::uint32_t>(word_of(theirs, at)), totals_at(theirs, at));
          }
        }
        i += 6 + envs * totals_words;
      }
      for (std::size_t e = 0, count = word_of(theirs, i); e < count; ++e) {
        const std::uint64_t ev = word_of(theirs, i + 1 + e);
        const auto c = static_cast<std::size_t>(ev >> 1);
        if (c >= holders_.size() || c == env) throw std::logic_error("parallel_sweep: a process came to hold or left a cell that is not");
        events.emplace_back(ev, static_cast<std::uint32_t>(r));
        if ((ev & 1u) == 0) continue;
        anyone_came = true;
        if (holders_.empty(c)) throw std::logic_error("parallel_sweep: a cell came into a window from none");
        if (holders_.front(c) != me) continue;
        for (const label_type l : labels_of_cell(c)) put_totals(totals[r], l, lat.stats(l));
      }
    }
    for (const auto& [ev, r] : events) {
      if (ev & 1u) holders_.insert(ev >> 1, r);
      else holders_.erase(ev >> 1, r);
    }
    // A cell no window holds has no site left: it died (squeezed out), and every process says so
    // (its volume 0 everywhere, so that "alive" — a growth rule's, a stop condition's — is exact).
    for (const auto& [ev, r] : events)
      if (const auto c = ev >> 1; (ev & 1u) == 0 && holders_.empty(c))
        for (const label_type l : labels_of_cell(c)) lat.receive_totals(l, {});
    if (!anyone_came) return;  // every process saw the same events
    for (const auto& w : totals) halo_.words_sent += w.size();
    const auto came = peers_->exchange(totals);
    halo_.arrivals += came.words.size() / totals_words;
    if (came.words.size() % totals_words != 0) throw std::logic_error("parallel_sweep: a cell's totals come in records of 2 + dimension words");
    for (std::size_t k = 0; k < came.words.size(); k += totals_words) {
      if (came.words[k] >= lat.label_count()) throw std::logic_error("parallel_sweep: a process sent totals of a label that is not");
      lat.receive_totals(static_cast<label_type>(came.words[k]), totals_at(came.words, k));
    }
  }

  struct claim {
    std::uint64_t stamp = 0;
    std::uint32_t block = 0;   ///< the owner so far
    std::uint32_t blocks = 0;  ///< the zones holding the cell so far
    std::uint32_t last = 0;    ///< the last block that listed it (a cell's labels are listed one by one)
  };
  Metropolis& mc_;
  decomposition<dimension> layout_;
  worker_team team_;
  std::vector<block_state> blocks_;
  sweep_peers* peers_ = nullptr;
  bool distributed_ = false;
  std::vector<std::size_t> local_;  ///< the subdomains this process sweeps
  std::vector<hold> held_;           ///< per label
  std::vector<claim> owner_;         ///< per cell: the block whose zone holds it this phase
  // A distributed sweep's halo (count_halo):
  std::vector<std::vector<std::uint32_t>> keepers_;  ///< per storage plane of the last axis: the processes that keep it
  holder_table holders_;                             ///< per cell: the processes whose windows hold a site of it
  std::vector<std::uint32_t> kept_;                  ///< per cell: the sites of this process's window it has
  std::vector<std::uint64_t> touched_at_;            ///< per cell: the last phase kept_ changed
  std::vector<std::uint32_t> touched_;               ///< the cells kept_ changed for this phase
  std::vector<std::uint32_t> wholes_;                ///< the processes whose lattices keep every plane
  std::vector<std::uint32_t> writers_;               ///< process 0 and the wholes: where totals and counts go
  static constexpr std::uint64_t unhaloed = ~std::uint64_t{0};
  std::uint64_t halo_painted_ = unhaloed;            ///< the lattice's painted_version when counted (unhaloed: not yet)
  halo_traffic halo_;
  zone_scan scan_ = zone_scan::automatic;
  std::uint64_t stamp_ = 0;  ///< numbers the phases (0: none yet)
  std::uint64_t held_back_ = 0;
  std::uint64_t checked_labels_ = ~std::uint64_t{0};
};

}  // namespace cellpotts
