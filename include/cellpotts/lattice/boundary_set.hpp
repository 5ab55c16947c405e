// The sites that can change, each with its weight: the number of its copy directions that
// lead to an inside, unfrozen, differently labelled neighbour (the non-null attempts it can
// source). Sites are kept in buckets by weight, so that O(1) insert/erase, uniform sampling
// over the sites and sampling proportional to the weight are all available.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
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

  /// Sets the weight of s (0 removes it).
  void assign(site_index s, int w) {
    const int old = weight_[s];
    if (old == w) return;
    if (old) {
      auto& b = buckets_[old];
      const std::uint32_t p = position_[s];
      b[p] = b.back();
      position_[b[p]] = p;
      b.pop_back();
      --size_;
      total_ -= static_cast<std::uint64_t>(old);
    }
    weight_[s] = static_cast<std::uint8_t>(w);
    if (w) {
      if (w > max_weight) throw std::invalid_argument("boundary_set: weight too large");
      position_[s] = static_cast<std::uint32_t>(buckets_[w].size());
      buckets_[w].push_back(s);
      ++size_;
      total_ += static_cast<std::uint64_t>(w);
    }
  }

  /// A site, uniformly among the members.
  template <class Generator>
  [[nodiscard]] site_index sample(Generator& g) const noexcept {
    std::uint64_t r = uniform_below(g, size_);
    for (int w = 1;; ++w) {
      if (r < buckets_[w].size()) return buckets_[w][r];
      r -= buckets_[w].size();
    }
  }

  /// A site with probability weight/total_weight(), and which of its non-null directions
  /// (0 ≤ rank < weight) to take: a uniform draw over the non-null pairs.
  template <class Generator>
  [[nodiscard]] std::pair<site_index, int> sample_pair(Generator& g) const noexcept {
    std::uint64_t r = uniform_below(g, total_);
    for (int w = 1;; ++w) {
      const std::uint64_t span = static_cast<std::uint64_t>(w) * buckets_[w].size();
      if (r < span) return {buckets_[w][r / static_cast<std::uint64_t>(w)], static_cast<int>(r % static_cast<std::uint64_t>(w))};
      r -= span;
    }
  }

  /// Members in internal order (sampling depends on it); assigning them in this order to
  /// an empty set with the same weights reproduces it exactly.
  [[nodiscard]] std::vector<site_index> items() const {
    std::vector<site_index> out;
    out.reserve(size_);
    for (const auto& b : buckets_) out.insert(out.end(), b.begin(), b.end());
    return out;
  }

  void clear() noexcept {
    for (auto& b : buckets_) {
      for (site_index s : b) weight_[s] = 0;
      b.clear();
    }
    size_ = 0;
    total_ = 0;
  }

 private:
  std::vector<std::uint8_t> weight_;
  std::vector<std::uint32_t> position_;
  std::array<std::vector<site_index>, max_weight + 1> buckets_;
  std::size_t size_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace cellpotts
