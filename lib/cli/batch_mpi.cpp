// `cellpotts batch` over MPI ranks (docs/cluster.md). Rank 0 makes the plan, broadcasts it,
// and runs a dispatcher thread that hands the next run to whichever rank asks (dynamic
// scheduling: no rank idles while runs remain); every rank, rank 0 included, runs its runs
// in-process through the same `cellpotts run` code as a local batch, so the folders and their
// bytes are those of a local batch. A stop (SIGTERM from mpirun or the scheduler) reaches
// every rank: its run checkpoints and exits 130, and no rank starts another; the next
// submission skips finished runs and resumes checkpointed ones.
//
// Waiting is done by polling with short sleeps, never in a blocking MPI call: Open MPI's
// blocking calls spin, and a rank waiting for rank 0's last run would burn a core.
#include "batch.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <stdexcept>

#include "cellpotts/io/files.hpp"

#ifdef CELLPOTTS_HAVE_MPI
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#endif

namespace cellpotts::cli {

bool launched_by_mpi() noexcept {
#ifdef CELLPOTTS_HAVE_MPI
  // Open MPI's mpirun, MPICH/Hydra and SLURM's srun (PMI/PMIx) all set one of these.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
#endif
  return false;
}

#ifndef CELLPOTTS_HAVE_MPI

batch_outcome run_jobs_mpi(const std::function<batch_plan()>&) {
  throw io::io_error("batch: this cellpotts was built without MPI (configure with -DCELLPOTTS_WITH_MPI=ON)");
}

#else

namespace {

constexpr int tag_request = 1, tag_job = 2;
constexpr auto poll_interval = std::chrono::milliseconds(20);

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw io::io_error(std::string("batch: MPI ") + what + " failed");
}

// Waits for a non-blocking request without spinning.
void wait_for(MPI_Request& r) {
  for (int done = 0;;) {
    check(MPI_Test(&r, &done, MPI_STATUS_IGNORE), "test");
    if (done) return;
    std::this_thread::sleep_for(poll_interval);
  }
}

// The job list as one string: arguments separated by \x1f, jobs by \x1e (neither occurs in a
// path or an option a batch writes).
std::string serialize(const std::vector<batch_job>& jobs) {
  std::string s;
  for (const auto& j : jobs) {
    s += j.name;
    for (const auto& a : j.args) s += '\x1f' + a;
    s += '\x1e';
  }
  return s;
}
std::vector<batch_job> deserialize(const std::string& s) {
  std::vector<batch_job> jobs;
  std::size_t start = 0;
  while (start < s.size()) {
    const auto end = s.find('\x1e', start);
    batch_job j;
    std::size_t a = start;
    bool first = true;
    while (a <= end) {
      auto b = s.find('\x1f', a);
      if (b == std::string::npos || b > end) b = end;
      (first ? j.name : j.args.emplace_back()) = s.substr(a, b - a);
      first = false;
      a = b + 1;
    }
    jobs.push_back(std::move(j));
    start = end + 1;
  }
  return jobs;
}

// Shared by rank 0's dispatcher thread and its own worker loop.
struct ledger {
  std::mutex m;
  std::size_t next = 0, size = 0;
  batch_outcome outcome;
  bool stop = false;
  // The next run's index, or -1 when none is left or a stop was seen.
  int take() {
    std::lock_guard lock(m);
    if (stop || next >= size) return -1;
    return static_cast<int>(next++);
  }
  void record(int code, const std::string& name) {
    std::lock_guard lock(m);
    if (code == 0) ++outcome.completed;
    else if (code == 3) ++outcome.stopped, spdlog::warn("batch: {} stopped by a detachment", name);
    else if (code == 130) stop = true, outcome.interrupted = true;
    else ++outcome.failed, spdlog::error("batch: {} failed with exit code {}", name, code);
  }
};

// A run in this process; the batch's own log level is restored after it (runs log at warn).
int run_one(const batch_job& j) {
  const auto level = spdlog::get_level();
  const int code = dispatch(j.args);
  spdlog::set_level(level);
  return code;
}

}  // namespace

batch_outcome run_jobs_mpi(const std::function<batch_plan()>& make_plan) {
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided), "init");
  if (provided < MPI_THREAD_SERIALIZED) throw io::io_error("batch: the MPI library offers no MPI_THREAD_SERIALIZED");
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);

  // The plan, made by rank 0 alone (it looks at and cleans the run folders), then broadcast.
  std::string text;
  long long length = 0;
  int plan_failed = 0;
  std::string plan_error;
  if (rank == 0) {
    try {
      const auto plan = make_plan();
      spdlog::info("batch: {} runs to do, {} already complete, over {} MPI ranks", plan.todo.size(), plan.skipped, size);
      text = serialize(plan.todo);
      length = static_cast<long long>(text.size());
    } catch (const std::exception& e) {
      plan_failed = 1, plan_error = e.what();
    }
  }
  MPI_Request r;
  int header[1] = {plan_failed};
  check(MPI_Ibcast(header, 1, MPI_INT, 0, MPI_COMM_WORLD, &r), "broadcast");
  wait_for(r);
  if (header[0]) {
    MPI_Finalize();
    if (rank == 0) throw io::io_error("batch: " + plan_error);
    return {0, 0, 0, false, false};
  }
  check(MPI_Ibcast(&length, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD, &r), "broadcast");
  wait_for(r);
  text.resize(static_cast<std::size_t>(length));
  check(MPI_Ibcast(text.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD, &r), "broadcast");
  wait_for(r);
  const auto jobs = deserialize(text);

  batch_outcome mine;
  int final_code[4] = {0, 0, 0, 0};  // completed, stopped, failed, interrupted (from rank 0)
  if (rank == 0) {
    ledger book;
    book.size = jobs.size();
    // The dispatcher: answers every other rank's requests until each was told there is no more.
    std::thread dispatcher([&] {
      int remaining = size - 1;
      while (remaining > 0) {
        int flag = 0;
        MPI_Status st;
        check(MPI_Iprobe(MPI_ANY_SOURCE, tag_request, MPI_COMM_WORLD, &flag, &st), "probe");
        if (!flag) {
          std::this_thread::sleep_for(poll_interval);
          continue;
        }
        int report[2];  // the run a rank finished (-1: none yet) and its exit code
        check(MPI_Recv(report, 2, MPI_INT, st.MPI_SOURCE, tag_request, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "receive");
        if (report[0] >= 0) book.record(report[1], jobs[static_cast<std::size_t>(report[0])].name);
        int next = book.take();
        check(MPI_Send(&next, 1, MPI_INT, st.MPI_SOURCE, tag_job, MPI_COMM_WORLD), "send");
        if (next < 0) --remaining;
      }
    });
    for (int k; (k = book.take()) >= 0;) book.record(run_one(jobs[static_cast<std::size_t>(k)]), jobs[static_cast<std::size_t>(k)].name);
    dispatcher.join();
    mine = book.outcome;
    final_code[0] = static_cast<int>(mine.completed), final_code[1] = static_cast<int>(mine.stopped);
    final_code[2] = static_cast<int>(mine.failed), final_code[3] = mine.interrupted ? 1 : 0;
  } else {
    int report[2] = {-1, 0};
    for (;;) {
      check(MPI_Send(report, 2, MPI_INT, 0, tag_request, MPI_COMM_WORLD), "send");
      int next = -1;
      MPI_Request rr;
      check(MPI_Irecv(&next, 1, MPI_INT, 0, tag_job, MPI_COMM_WORLD, &rr), "receive");
      wait_for(rr);
      if (next < 0) break;
      report[0] = next;
      report[1] = run_one(jobs[static_cast<std::size_t>(next)]);
    }
  }
  // Every rank learns the outcome, so that every rank exits with the batch's code.
  check(MPI_Ibcast(final_code, 4, MPI_INT, 0, MPI_COMM_WORLD, &r), "broadcast");
  wait_for(r);
  MPI_Finalize();
  batch_outcome o{static_cast<std::size_t>(final_code[0]), static_cast<std::size_t>(final_code[1]),
                  static_cast<std::size_t>(final_code[2]), final_code[3] != 0, rank == 0};
  return o;
}

#endif

}  // namespace cellpotts::cli
