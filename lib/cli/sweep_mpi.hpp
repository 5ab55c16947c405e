// MPI ranks as the parallel sweep's peers (lib/cli/sweep_mpi.cpp).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cellpotts/mc/parallel_sweep.hpp"

namespace cellpotts::cli {

/// MPI_COMM_WORLD as sweep_peers: MPI initialised by start() — nullptr when this cellpotts was
/// built without MPI, or when MPI is up already (a batch over ranks runs whole runs on each) —
/// and finalised by the destructor. Rank 0 runs the command (outputs, decisions)
/// and begin()s the stepping; the other ranks wait_for_start() and then step in lock-step.
class mpi_sweep final : public sweep_peers {
 public:
  [[nodiscard]] static std::unique_ptr<mpi_sweep> start();
  ~mpi_sweep() override;
  mpi_sweep(const mpi_sweep&) = delete;
  mpi_sweep& operator=(const mpi_sweep&) = delete;

  [[nodiscard]] int rank() const override { return rank_; }
  [[nodiscard]] int size() const override { return size_; }
  [[nodiscard]] gathered gather(const std::vector<std::uint64_t>& mine) override;
  [[nodiscard]] gathered exchange(const std::vector<std::vector<std::uint64_t>>& to) override;

  /// Rank 0: the run goes ahead (or not: the others leave) and whether it resumes from the
  /// folder's checkpoint. Called once; the destructor says "no" if it was not.
  void begin(bool go, bool resumed);
  /// Whether rank 0 has begin()-ed the run (until then the others can still be told to stop).
  [[nodiscard]] bool begun() const noexcept { return begun_; }
  struct start_message {
    bool go = false, resumed = false;
  };
  /// The other ranks: rank 0's begin().
  [[nodiscard]] start_message wait_for_start();
  /// Rank 0: every piece `write(emit)` passes to emit(std::string_view), as one message each, to
  /// rank `to` (a distributed run's share of the state), whose receive_pieces() gives each to
  /// `take` in order — never more than one piece in memory at either end.
  using piece_sink = std::function<void(std::string_view)>;
  void send_pieces(int to, const std::function<void(const piece_sink&)>& write);
  void receive_pieces(const piece_sink& take);
  /// Rank 0's `verdict`, on every rank (a broadcast): decisions only rank 0 can make exactly — a
  /// distributed rank knows the totals of the cells its planes hold, not every cell's.
  [[nodiscard]] bool rank0_says(bool verdict);
  /// Ends every rank (a rank that cannot follow, or rank 0 interrupted mid-run).
  [[noreturn]] void abort(int code);

 private:
  mpi_sweep() = default;
  int rank_ = 0, size_ = 1;
  bool begun_ = false;
  static constexpr int exchange_tag = 16;  ///< exchange()'s two tags: 16 and 17 (send_pieces uses 2)
  std::uint64_t exchanges_ = 0;            ///< exchange() calls so far (every rank makes them in step)
};

}  // namespace cellpotts::cli
