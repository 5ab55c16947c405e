// The two executors of `cellpotts batch` (lib/cli/batch_command.cpp plans the runs): child
// processes on this machine, or the ranks of an MPI job (lib/cli/batch_mpi.cpp).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace cellpotts::cli {

struct batch_job {
  std::string name;               ///< "<preset> seed <n>", for messages
  std::vector<std::string> args;  ///< the arguments of `cellpotts`, starting with --log-level
};

/// What the batch found before starting, and what its runs did.
struct batch_plan {
  std::vector<batch_job> todo;
  std::size_t skipped = 0;  ///< already complete
  std::size_t busy = 0;     ///< held by a live run of another batch
};
struct batch_outcome {
  std::size_t completed = 0, stopped = 0, failed = 0;
  bool interrupted = false;
  bool reporter = true;  ///< false on MPI ranks other than 0: they print no summary
};

/// Every run as a child process, `jobs` at a time.
batch_outcome run_jobs_locally(const batch_plan& plan, unsigned jobs);

/// True when this process was started by mpirun/mpiexec or srun and cellpotts has MPI.
[[nodiscard]] bool launched_by_mpi() noexcept;
/// The runs over the ranks of the MPI job: rank 0 makes the plan (`make_plan`, so that one
/// process looks at the folders) and hands out runs one at a time to any rank that asks,
/// itself included; each rank runs its runs in-process, one after another.
batch_outcome run_jobs_mpi(const std::function<batch_plan()>& make_plan);

/// A `cellpotts …` command line in this process: the exit code `main` would return.
int dispatch(std::vector<std::string> args);

}  // namespace cellpotts::cli
