// The processes a parallel sweep's subdomains are spread over, and how they share the lattice
// (mc/parallel_sweep.hpp; the command line's MPI implementation is lib/cli/sweep_mpi.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

namespace cellpotts {

/// How the processes of a parallel sweep keep the lattice: each the whole of it, replaying the
/// others' copies through the copy's code (replicated: any model), or each the planes its blocks
/// read, learning of the others' copies as labels (distributed: models whose terms keep no state
/// of their own, without member lists; lattice::receive_copy).
enum class sharing { replicated, distributed };

/// What an all-gather or an exchange brought: every process's words (for this process), one
/// buffer in rank order (no second copy of what may be many copies of a phase).
struct gathered {
  std::vector<std::uint64_t> words;
  std::vector<std::size_t> offsets;  ///< process r's words are [offsets[r], offsets[r + 1])
  [[nodiscard]] std::size_t size() const noexcept { return offsets.empty() ? 0 : offsets.size() - 1; }
  [[nodiscard]] std::span<const std::uint64_t> of(std::size_t rank) const {
    if (rank + 1 >= offsets.size() || offsets[rank + 1] > words.size()) throw std::logic_error("gathered: no such process");
    return std::span<const std::uint64_t>(words).subspan(offsets[rank], offsets[rank + 1] - offsets[rank]);
  }
};

/// What one process of a distributed sweep has told the others so far (parallel_sweep::halo;
/// docs/cluster.md's scaling model is built from these).
struct halo_traffic {
  std::uint64_t copies = 0;       ///< accepted copies made here
  std::uint64_t copies_sent = 0;  ///< of them, those that concerned another process (sent to one or more)
  std::uint64_t words_sent = 0;   ///< 64-bit words sent point to point (zones, copies, totals); all-gathers not counted
  std::uint64_t arrivals = 0;     ///< labels of cells that came into this window (their totals sent by a holder)
};

/// The processes (MPI ranks) a parallel sweep's subdomains are spread over. Each sweeps the blocks
/// of its own subdomains and learns of the others' copies (sharing), so that the output is that of
/// the same subdomains on one process, bit for bit.
class sweep_peers {
 public:
  virtual ~sweep_peers() = default;
  [[nodiscard]] virtual int rank() const = 0;
  [[nodiscard]] virtual int size() const = 0;
  /// Every process's `mine`, in rank order (an all-gather); every process calls it in step.
  [[nodiscard]] virtual gathered gather(const std::vector<std::uint64_t>& mine) = 0;
  /// What every process sent this one: `to[r]` goes to process r only (to.size() == size(); an
  /// all-to-all: a distributed sweep's copies go to the processes that keep their site or hold
  /// their cells, not to all). Every process calls it in step.
  [[nodiscard]] virtual gathered exchange(const std::vector<std::vector<std::uint64_t>>& to) = 0;
};

}  // namespace cellpotts
