// One tissue's parallel sweep over MPI ranks (`mpirun -np N cellpotts run MODEL --out DIR`,
// docs/cluster.md): each rank sweeps the blocks of its subdomains and learns of the other ranks'
// copies (mc/parallel_sweep.hpp's sweep_peers) — replicated (every rank the whole model) or
// distributed (each rank the planes it sweeps) — so the run is the one-process run of the same
// subdomains, byte for byte. Rank 0 holds the whole lattice and writes the outputs.
#include "sweep_mpi.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cellpotts/io/files.hpp"

#ifdef CELLPOTTS_HAVE_MPI
#include <mpi.h>
#include <sched.h>
#endif

namespace cellpotts::cli {

#ifndef CELLPOTTS_HAVE_MPI

std::unique_ptr<mpi_sweep> mpi_sweep::start() { return nullptr; }
mpi_sweep::~mpi_sweep() = default;
void mpi_sweep::begin(bool, bool) {}
mpi_sweep::start_message mpi_sweep::wait_for_start() { return {}; }
void mpi_sweep::abort(int code) { std::exit(code); }
void mpi_sweep::send_pieces(int, const std::function<void(const piece_sink&)>&) {}
void mpi_sweep::receive_pieces(const piece_sink&) {}
gathered mpi_sweep::gather(const std::vector<std::uint64_t>&) { return {}; }
gathered mpi_sweep::exchange(const std::vector<std::vector<std::uint64_t>>&) { return {}; }
bool mpi_sweep::rank0_says(bool verdict) { return verdict; }

#else

namespace {

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw io::io_error(std::string("run: MPI ") + what + " failed");
}

/// Where each rank's words start when `counts` are laid end to end (MPI's int displacements),
/// and their total; io_error beyond 2^31 words, which MPI's int counts cannot say.
std::pair<std::vector<int>, std::size_t> laid_end_to_end(const std::vector<int>& counts, const char* what) {
  std::vector<int> at(counts.size());
  std::int64_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    at[r] = static_cast<int>(total);
    total += counts[r];
    if (total > std::numeric_limits<int>::max()) throw io::io_error(std::string("run: ") + what + " of more than 2^31 words (MPI counts are ints)");
  }
  return {std::move(at), static_cast<std::size_t>(total)};
}

/// A buffer for `total` words received as `at` says, in gathered's form.
gathered receive_buffer(const std::vector<int>& at, std::size_t total) {
  gathered g;
  g.offsets.assign(at.begin(), at.end());
  g.offsets.push_back(total);
  g.words.resize(total);
  return g;
}

}  // namespace

std::unique_ptr<mpi_sweep> mpi_sweep::start() {
  int ready = 0;
  check(MPI_Initialized(&ready), "initialized");
  if (ready) return nullptr;  // MPI is another command's (a batch's run on its rank): the run is whole here
  check(MPI_Init(nullptr, nullptr), "init");
  auto s = std::unique_ptr<mpi_sweep>(new mpi_sweep());
  MPI_Comm_rank(MPI_COMM_WORLD, &s->rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &s->size_);
  return s;
}

mpi_sweep::~mpi_sweep() {
  // Rank 0 leaving before it began the run (an error, a finished run): the others stop too.
  if (rank_ == 0 && !begun_ && size_ > 1) {
    try {
      begin(false, false);
    } catch (...) {
    }
  }
  MPI_Finalize();
}

void mpi_sweep::begin(bool go, bool resumed) {
  begun_ = true;
  std::uint64_t msg[2] = {go ? 1u : 0u, resumed ? 1u : 0u};
  check(MPI_Bcast(msg, 2, MPI_UINT64_T, 0, MPI_COMM_WORLD), "broadcast");
}

mpi_sweep::start_message mpi_sweep::wait_for_start() {
  std::uint64_t msg[2] = {0, 0};
  check(MPI_Bcast(msg, 2, MPI_UINT64_T, 0, MPI_COMM_WORLD), "broadcast");
  return {msg[0] == 1, msg[1] == 1};
}

void mpi_sweep::send_pieces(int to, const std::function<void(const piece_sink&)>& write) {
  write([&](std::string_view piece) {
    if (piece.empty()) return;  // the empty message ends the list
    if (piece.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) throw std::logic_error("mpi_sweep::send_pieces: a piece of 2 GB or more");
    check(MPI_Send(piece.data(), static_cast<int>(piece.size()), MPI_BYTE, to, 2, MPI_COMM_WORLD), "send");
  });
  check(MPI_Send(nullptr, 0, MPI_BYTE, to, 2, MPI_COMM_WORLD), "send");
}

void mpi_sweep::receive_pieces(const piece_sink& take) {
  std::string piece;
  for (;;) {
    MPI_Status status;
    check(MPI_Probe(0, 2, MPI_COMM_WORLD, &status), "probe");
    int n = 0;
    check(MPI_Get_count(&status, MPI_BYTE, &n), "get count");
    if (n == 0) {
      check(MPI_Recv(nullptr, 0, MPI_BYTE, 0, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "receive");
      return;
    }
    piece.resize(static_cast<std::size_t>(n));
    check(MPI_Recv(piece.data(), n, MPI_BYTE, 0, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "receive");
    take(piece);
  }
}

bool mpi_sweep::rank0_says(bool verdict) {
  std::uint64_t word = verdict ? 1 : 0;
  check(MPI_Bcast(&word, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "broadcast");
  return word == 1;
}

void mpi_sweep::abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);  // MPI_Abort does not return; its declaration does not say so
}

gathered mpi_sweep::gather(const std::vector<std::uint64_t>& mine) {
  if (mine.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) throw io::io_error("run: an all-gather of more than 2^31 words (MPI counts are ints)");
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD), "allgather");
  const auto [offsets, total] = laid_end_to_end(counts, "an all-gather");
  gathered out = receive_buffer(offsets, total);
  check(MPI_Allgatherv(mine.data(), n, MPI_UINT64_T, out.words.data(), counts.data(), offsets.data(), MPI_UINT64_T, MPI_COMM_WORLD),
        "allgatherv");
  return out;
}

// Sparse: the words go only where there are some, and no rank learns the others' counts first
// (an MPI_Alltoall costs about R latencies per call). The "NBX" exchange of Hoefler, Siebert and
// Lumsdaine (PPoPP 2010): synchronous sends, which complete once received; each rank receives
// whatever arrives until, its own sends all received, it has entered a non-blocking barrier that
// every rank has entered — then every message of the exchange has been received. O(log R)
// latencies beside the messages themselves. Two tags alternate between consecutive exchanges:
// a rank that has left the barrier may already send the next exchange's words to one that is
// still receiving this one's (it cannot be two exchanges ahead). Words arrive in any order;
// they are laid out by source rank, so the result is the same bytes whatever the timing.
gathered mpi_sweep::exchange(const std::vector<std::vector<std::uint64_t>>& to) {
  if (to.size() != static_cast<std::size_t>(size_)) throw std::logic_error("mpi_sweep::exchange: one list per rank");
  const int tag = exchange_tag + static_cast<int>(exchanges_++ & 1u);
  std::vector<MPI_Request> sends;
  for (int r = 0; r < size_; ++r) {
    const auto& w = to[static_cast<std::size_t>(r)];
    if (r == rank_ || w.empty()) continue;
    if (w.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) throw io::io_error("run: an exchange of more than 2^31 words (MPI counts are ints)");
    sends.emplace_back();
    check(MPI_Issend(w.data(), static_cast<int>(w.size()), MPI_UINT64_T, r, tag, MPI_COMM_WORLD, &sends.back()), "issend");
  }
  std::vector<std::vector<std::uint64_t>> from(static_cast<std::size_t>(size_));
  from[static_cast<std::size_t>(rank_)] = to[static_cast<std::size_t>(rank_)];
  MPI_Request barrier = MPI_REQUEST_NULL;
  for (bool done = false; !done;) {
    int arrived = 0;
    MPI_Status status;
    check(MPI_Iprobe(MPI_ANY_SOURCE, tag, MPI_COMM_WORLD, &arrived, &status), "iprobe");
    if (arrived) {
      int n = 0;
      check(MPI_Get_count(&status, MPI_UINT64_T, &n), "get count");
      auto& w = from.at(static_cast<std::size_t>(status.MPI_SOURCE));
      if (!w.empty()) throw std::logic_error("mpi_sweep::exchange: two messages from one rank in one exchange");
      w.resize(static_cast<std::size_t>(n));
      check(MPI_Recv(w.data(), n, MPI_UINT64_T, status.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "receive");
    } else {
      sched_yield();  // nothing yet: a rank sharing this core (mpirun --oversubscribe) may run
    }
    if (barrier == MPI_REQUEST_NULL) {
      int sent = 0;
      check(MPI_Testall(static_cast<int>(sends.size()), sends.data(), &sent, MPI_STATUSES_IGNORE), "testall");
      if (sent) check(MPI_Ibarrier(MPI_COMM_WORLD, &barrier), "ibarrier");
    } else {
      int passed = 0;
      check(MPI_Test(&barrier, &passed, MPI_STATUS_IGNORE), "test");
      done = passed != 0;
    }
  }
  std::vector<int> counts(static_cast<std::size_t>(size_));
  for (std::size_t r = 0; r < from.size(); ++r) counts[r] = static_cast<int>(from[r].size());
  const auto [offsets, total] = laid_end_to_end(counts, "an exchange");
  gathered in = receive_buffer(offsets, total);
  for (std::size_t r = 0; r < from.size(); ++r) std::copy(from[r].begin(), from[r].end(), in.words.begin() + offsets[r]);
  return in;
}

#endif

}  // namespace cellpotts::cli
