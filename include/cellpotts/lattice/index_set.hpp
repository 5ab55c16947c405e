// A set of site indices with O(1) insert, erase, membership and uniform sampling
// (a dense vector plus a position table; erase swaps the last element into the hole).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/lattice/geometry.hpp"

namespace cellpotts {

class index_set {
 public:
  static constexpr std::uint32_t absent = 0xffffffffu;

  index_set() = default;
  explicit index_set(std::size_t universe) : position_(universe, absent) {}

  [[nodiscard]] bool contains(site_index s) const noexcept { return position_[s] != absent; }
  [[nodiscard]] std::size_t size() const noexcept { return items_.size(); }
  [[nodiscard]] bool empty() const noexcept { return items_.empty(); }
  [[nodiscard]] const std::vector<site_index>& items() const noexcept { return items_; }

  void insert(site_index s) {
    if (contains(s)) return;
    position_[s] = static_cast<std::uint32_t>(items_.size());
    items_.push_back(s);
  }

  void erase(site_index s) noexcept {
    const std::uint32_t p = position_[s];
    if (p == absent) return;
    const site_index last = items_.back();
    items_[p] = last;
    position_[last] = p;
    items_.pop_back();
    position_[s] = absent;
  }

  void assign(site_index s, bool member) {
    if (member) insert(s);
    else erase(s);
  }

  template <class Generator>
  [[nodiscard]] site_index sample(Generator& g) const noexcept {
    return items_[uniform_below(g, items_.size())];
  }

  void clear() noexcept {
    for (site_index s : items_) position_[s] = absent;
    items_.clear();
  }

 private:
  std::vector<site_index> items_;
  std::vector<std::uint32_t> position_;
};

}  // namespace cellpotts
