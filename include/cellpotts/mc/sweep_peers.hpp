// The processes a parallel sweep's subdomains are spread over, and how they share the lattice
// (mc/parallel_sweep.hpp; the command line's MPI implementation is lib/cli/sweep_mpi.cpp).
#pragma once

#include <cstdint>
#include <vector>

namespace cellpotts {

/// How the processes of a parallel sweep keep the lattice: each the whole of it, replaying the
/// others' copies through the copy's code (replicated: any model), or each the planes its blocks
/// read, learning of the others' copies as labels (distributed: models whose terms keep no state
/// of their own, without member lists; lattice::receive_copy).
enum class sharing { replicated, distributed };

/// The processes (MPI ranks) a parallel sweep's subdomains are spread over. Each sweeps the blocks
/// of its own subdomains and learns of the others' copies (sharing), so that the output is that of
/// the same subdomains on one process, bit for bit.
class sweep_peers {
 public:
  virtual ~sweep_peers() = default;
  [[nodiscard]] virtual int rank() const = 0;
  [[nodiscard]] virtual int size() const = 0;
  /// Every process's `mine`, in rank order (an all-gather); every process calls it in step.
  [[nodiscard]] virtual std::vector<std::vector<std::uint64_t>> gather(const std::vector<std::uint64_t>& mine) = 0;
};

}  // namespace cellpotts
