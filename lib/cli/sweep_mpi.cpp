// One tissue's parallel sweep over MPI ranks (`mpirun -np N cellpotts run MODEL --out DIR`,
// docs/cluster.md): each rank sweeps the blocks of its subdomains and learns of the other ranks'
// copies (mc/parallel_sweep.hpp's sweep_peers) — replicated (every rank the whole model) or
// distributed (each rank the planes it sweeps) — so the run is the one-process run of the same
// subdomains, byte for byte. Rank 0 holds the whole lattice and writes the outputs.
#include "sweep_mpi.hpp"

#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cellpotts/io/files.hpp"

#ifdef CELLPOTTS_HAVE_MPI
#include <mpi.h>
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

// The counts first (MPI_Alltoall: one int per pair of ranks), then the words (MPI_Alltoallv).
gathered mpi_sweep::exchange(const std::vector<std::vector<std::uint64_t>>& to) {
  if (to.size() != static_cast<std::size_t>(size_)) throw std::logic_error("mpi_sweep::exchange: one list per rank");
  const auto n = static_cast<std::size_t>(size_);
  std::vector<int> send_counts(n), counts(n);
  for (std::size_t r = 0; r < n; ++r) {
    if (to[r].size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) throw io::io_error("run: an exchange of more than 2^31 words (MPI counts are ints)");
    send_counts[r] = static_cast<int>(to[r].size());
  }
  const auto [send_offsets, send_total] = laid_end_to_end(send_counts, "an exchange");
  std::vector<std::uint64_t> out_words;
  out_words.reserve(send_total);
  for (const auto& w : to) out_words.insert(out_words.end(), w.begin(), w.end());
  check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD), "alltoall");
  const auto [offsets, total] = laid_end_to_end(counts, "an exchange");
  gathered in = receive_buffer(offsets, total);
  check(MPI_Alltoallv(out_words.data(), send_counts.data(), send_offsets.data(), MPI_UINT64_T, in.words.data(), counts.data(), offsets.data(),
                      MPI_UINT64_T, MPI_COMM_WORLD),
        "alltoallv");
  return in;
}

#endif

}  // namespace cellpotts::cli
