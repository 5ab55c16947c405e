// A fixed team of threads that run one job at a time: the parallel sweep's blocks
// (mc/parallel_sweep.hpp) and the diffusion solver's rows (pde/diffusion_solver.hpp) share it,
// so that a model on N threads starts N − 1 threads once, not per piece or per MCS.
//
// Threads are std::thread (a C library before glibc 2.34 needs -pthread: link Threads::Threads);
// the core stays standard-library only.
#pragma once

#include <barrier>
#include <cstddef>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "cellpotts/core/checks.hpp"

namespace cellpotts {

/// Runs f(worker) on `threads` threads at once (the caller is worker 0) and returns when all
/// are done; the workers wait between calls on two barriers.
class worker_team {
 public:
  explicit worker_team(int threads) : start_(threads), done_(threads) {
    if (threads < 1) invalid_parameter("worker_team", "threads", std::to_string(threads), "an integer >= 1");
    for (int t = 1; t < threads; ++t)
      workers_.emplace_back([this, t] {
        for (;;) {
          start_.arrive_and_wait();
          if (stop_) return;
          job_(t);
          done_.arrive_and_wait();
        }
      });
  }
  ~worker_team() {
    stop_ = true;
    if (!workers_.empty()) start_.arrive_and_wait();
    for (auto& w : workers_) w.join();
  }
  worker_team(const worker_team&) = delete;
  worker_team& operator=(const worker_team&) = delete;

  [[nodiscard]] int size() const noexcept { return static_cast<int>(workers_.size()) + 1; }
  void run(const std::function<void(int)>& f) {
    if (workers_.empty()) return f(0);
    job_ = f;
    start_.arrive_and_wait();
    f(0);
    done_.arrive_and_wait();
  }

 private:
  std::barrier<> start_, done_;
  std::function<void(int)> job_;
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

/// f(lo, hi) over [0, n) in contiguous ranges, one per worker of `team` (all of it on the
/// caller without a team). For work whose items are independent, so that the result cannot
/// depend on how [0, n) is cut.
template <class F>
void for_each_range(worker_team* team, std::size_t n, F&& f) {
  if (team == nullptr || team->size() == 1 || n < 2) return f(std::size_t{0}, n);
  const auto parts = static_cast<std::size_t>(team->size());
  team->run([&](int worker) {
    const auto w = static_cast<std::size_t>(worker);
    f(n * w / parts, n * (w + 1) / parts);
  });
}

}  // namespace cellpotts
