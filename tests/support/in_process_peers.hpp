// Processes of a parallel sweep played by threads of one test (mc/parallel_sweep.hpp's sweep_peers).
#pragma once

#include <barrier>
#include <cstdint>
#include <vector>

#include "cellpotts/mc/parallel_sweep.hpp"

namespace cellpotts::testing {

/// `size` processes played by threads of this one: an all-gather through shared slots.
class shared_exchange {
 public:
  explicit shared_exchange(int size) : slots_(static_cast<std::size_t>(size)), barrier_(size) {}
  gathered gather(int rank, const std::vector<std::uint64_t>& mine) {
    slots_[static_cast<std::size_t>(rank)] = mine;
    barrier_.arrive_and_wait();
    gathered all;
    for (const auto& s : slots_) all.offsets.push_back(all.words.size()), all.words.insert(all.words.end(), s.begin(), s.end());
    all.offsets.push_back(all.words.size());
    barrier_.arrive_and_wait();  // every process has its copy before any slot is written again
    return all;
  }

 private:
  std::vector<std::vector<std::uint64_t>> slots_;
  std::barrier<> barrier_;
};

/// One of those processes.
class in_process_peers final : public sweep_peers {
 public:
  in_process_peers(shared_exchange& x, int rank, int size) : x_(x), rank_(rank), size_(size) {}
  [[nodiscard]] int rank() const override { return rank_; }
  [[nodiscard]] int size() const override { return size_; }
  [[nodiscard]] gathered gather(const std::vector<std::uint64_t>& mine) override { return x_.gather(rank_, mine); }

 private:
  shared_exchange& x_;
  int rank_, size_;
};

}  // namespace cellpotts::testing
