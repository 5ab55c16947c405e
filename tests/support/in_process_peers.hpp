// Processes of a parallel sweep played by threads of one test (mc/parallel_sweep.hpp's sweep_peers).
#pragma once

#include <barrier>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellpotts/mc/parallel_sweep.hpp"

namespace cellpotts::testing {

/// `size` processes played by threads of this one: an all-gather and an all-to-all through shared slots.
class shared_exchange {
 public:
  explicit shared_exchange(int size)
      : slots_(static_cast<std::size_t>(size)),
        posts_(static_cast<std::size_t>(size)),
        sent_(static_cast<std::size_t>(size), std::vector<std::uint64_t>(static_cast<std::size_t>(size))),
        barrier_(size) {}
  /// The words each process has sent each one in exchanges: [from][to].
  [[nodiscard]] const std::vector<std::vector<std::uint64_t>>& sent_words() const noexcept { return sent_; }
  gathered gather(int rank, const std::vector<std::uint64_t>& mine) {
    slots_[static_cast<std::size_t>(rank)] = mine;
    barrier_.arrive_and_wait();
    gathered all;
    for (const auto& s : slots_) all.offsets.push_back(all.words.size()), all.words.insert(all.words.end(), s.begin(), s.end());
    all.offsets.push_back(all.words.size());
    barrier_.arrive_and_wait();  // every process has its copy before any slot is written again
    return all;
  }
  gathered exchange(int rank, const std::vector<std::vector<std::uint64_t>>& to) {
    if (to.size() != posts_.size()) throw std::logic_error("shared_exchange: one list per process");
    posts_[static_cast<std::size_t>(rank)] = to;
    for (std::size_t r = 0; r < to.size(); ++r) sent_[static_cast<std::size_t>(rank)][r] += to[r].size();
    barrier_.arrive_and_wait();
    gathered mine;
    for (const auto& from : posts_) {
      const auto& s = from[static_cast<std::size_t>(rank)];
      mine.offsets.push_back(mine.words.size()), mine.words.insert(mine.words.end(), s.begin(), s.end());
    }
    mine.offsets.push_back(mine.words.size());
    barrier_.arrive_and_wait();
    return mine;
  }

 private:
  std::vector<std::vector<std::uint64_t>> slots_;
  std::vector<std::vector<std::vector<std::uint64_t>>> posts_;  ///< [from][to]
  std::vector<std::vector<std::uint64_t>> sent_;                 ///< [from][to], words so far
  std::barrier<> barrier_;
};

/// One of those processes.
class in_process_peers final : public sweep_peers {
 public:
  in_process_peers(shared_exchange& x, int rank, int size) : x_(x), rank_(rank), size_(size) {}
  [[nodiscard]] int rank() const override { return rank_; }
  [[nodiscard]] int size() const override { return size_; }
  [[nodiscard]] gathered gather(const std::vector<std::uint64_t>& mine) override { return x_.gather(rank_, mine); }
  [[nodiscard]] gathered exchange(const std::vector<std::vector<std::uint64_t>>& to) override { return x_.exchange(rank_, to); }

 private:
  shared_exchange& x_;
  int rank_, size_;
};

}  // namespace cellpotts::testing
