// The sites that can change, each with the set of its live copy directions — those that lead
// to an inside, unfrozen, differently labelled neighbour (the non-null attempts it can
// source) — as a bit mask in stencil order; its weight is their number. Sites are kept in
// buckets by weight, so that O(1) insert/erase, uniform sampling over the sites and sampling
// proportional to the weight are all available; a sampled pair's direction is a bit of the
// mask its bucket entry carries, found without looking at the neighbours.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/lattice/geometry.hpp"

namespace cellpotts {

class boundary_set {
 public:
  static constexpr int max_weight = 32;  ///< the largest copy stencil (order 4 in 3D)

  boundary_set() = default;
  explicit boundary_set(std::size_t universe) : weight_(universe, 0), position_(universe, 0) {}

  [[nodiscard]] int weight(site_index s) const noexcept { return weight_[s]; }
  [[nodiscard]] bool contains(site_index s) const noexcept { return weight_[s] != 0; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// Σ weights: the number of non-null (site, direction) pairs.
  [[nodiscard]] std::uint64_t total_weight() const noexcept { return total_; }

  /// Sets the live directions of s (0 removes it); `w` is their number.
  void assign(site_index s, std::uint32_t mask, int w) {
    const int old = weight_[s];
    if (old == w) {
      if (w) buckets_[w][position_[s]].mask = mask;
      return;
    }
    move(s, old, w, mask);
  }
  /// Direction k of s turns live (`live`) or null; it must currently be the other way (the
  /// caller knows from the labels). No test of the mask: the lattice's update path.
  void flip_direction(site_index s, int k, bool live) {
    const int old = weight_[s];
    const std::uint32_t mask = old ? buckets_[old][position_[s]].mask : 0;
    move(s, old, live ? old + 1 : old - 1, mask ^ (std::uint32_t{1} << k));
  }
  /// Hints that s's record is about to be updated.
  void prefetch(site_index s) const noexcept {
    __builtin_prefetch(&weight_[s]);
    __builtin_prefetch(&position_[s]);
  }

  /// A site, uniformly among the members.
  template <class Generator>
  [[nodiscard]] site_index sample(Generator& g) const noexcept {
    std::uint64_t r = uniform_below(g, size_);
    for (int w = 1;; ++w) {
      if (r < buckets_[w].size()) return buckets_[w][r].site;
      r -= buckets_[w].size();
    }
  }

  /// A site with probability weight/total_weight(), and which of its non-null directions
  /// (the rank-th, 0 ≤ rank < weight, in stencil order) to take: a uniform draw over the
  /// non-null pairs. The direction is returned as its stencil index.
  template <class Generator>
  [[nodiscard]] std::pair<site_index, int> sample_pair(Generator& g) const noexcept {
    std::uint64_t r = uniform_below(g, total_);
    for (int w = 1;; ++w) {
      const std::uint64_t span = static_cast<std::uint64_t>(w) * buckets_[w].size();
      if (r < span) {
        const entry& e = buckets_[w][r / static_cast<std::uint64_t>(w)];
        std::uint32_t m = e.mask;
        for (auto rank = r % static_cast<std::uint64_t>(w); rank; --rank) m &= m - 1;
        return {e.site, std::countr_zero(m)};
      }
      r -= span;
    }
  }

  /// Members in internal order (sampling depends on it); assigning them in this order to
  /// an empty set with the same weights reproduces it exactly.
  [[nodiscard]] std::vector<site_index> items() const {
    std::vector<site_index> out;
    out.reserve(size_);
    for (const auto& b : buckets_)
      for (const entry& e : b) out.push_back(e.site);
    return out;
  }

  void clear() noexcept {
    for (auto& b : buckets_) {
      for (const entry& e : b) weight_[e.site] = 0;
      b.clear();
    }
    size_ = 0;
    total_ = 0;
  }

 private:
  /// A member as its bucket holds it: the site and its live directions, so that drawing a
  /// pair reads one compact record (the buckets stay in cache; the per-site arrays need not).
  struct entry {
    site_index site;
    std::uint32_t mask;
  };
  /// Moves s from the bucket of weight `old` to that of weight `w` (0: none) with `mask`.
  void move(site_index s, int old, int w, std::uint32_t mask) {
    if (old) {
      auto& b = buckets_[old];
      const std::uint32_t p = position_[s];
      b[p] = b.back();
      position_[b[p].site] = p;
      b.pop_back();
      --size_;
      total_ -= static_cast<std::uint64_t>(old);
    }
    weight_[s] = static_cast<std::uint8_t>(w);
    if (w) {
      position_[s] = static_cast<std::uint32_t>(buckets_[w].size());
      buckets_[w].push_back({s, mask});
      ++size_;
      total_ += static_cast<std::uint64_t>(w);
    }
  }

  std::vector<std::uint8_t> weight_;
  std::vector<std::uint32_t> position_;
  std::array<std::vector<entry>, max_weight + 1> buckets_;
  std::size_t size_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace cellpotts
