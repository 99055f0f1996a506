// Two-way fork-join on one persistent worker thread, for coarse parallelism inside a SAC
// update (the twin critics, the two policy forward passes, the two halves of a backward pass).
//
// The worker is created once in the constructor and joined in the destructor. Run() offers the
// worker one task and runs the other on the calling thread; whichever thread is free first
// claims the offered task (one atomic compare-exchange), so when the worker is descheduled (the
// cores are shared with other processes) the caller runs both tasks itself instead of waiting.
// Hand-off spins briefly and then sleeps on a Linux futex, so an idle worker costs no CPU. Run
// allocates nothing. With threads == 1 there is no worker and Run executes both tasks in turn on
// the calling thread. The two tasks must touch disjoint data; then the results do not depend on
// which thread ran which task.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <utility>

namespace brhpo::detail {

class ParallelPair {
 public:
  explicit ParallelPair(int threads);
  ~ParallelPair();
  ParallelPair(const ParallelPair&) = delete;
  ParallelPair& operator=(const ParallelPair&) = delete;

  bool parallel() const { return worker_.joinable(); }

  // Tasks offered to the worker so far, and how many of them this (the calling) thread ran
  // itself because the worker had not claimed them in time (it was asleep or descheduled).
  int64_t offered() const { return offered_; }
  int64_t caller_ran() const { return caller_ran_; }

  // Runs main_task on this thread and worker_task on the worker or, if the worker has not
  // claimed it by the time main_task is done, on this thread too (both callables taking no
  // arguments); returns when both are done. Not re-entrant.
  template <typename MainTask, typename WorkerTask>
  void Run(MainTask&& main_task, WorkerTask&& worker_task) {
    if (!parallel()) {
      worker_task();
      main_task();
      return;
    }
    task_ = &Invoke<std::remove_reference_t<WorkerTask>>;
    task_arg_ = static_cast<void*>(&worker_task);
    const unsigned seq = Post();
    ++offered_;
    main_task();
    if (Claim(seq)) {
      ++caller_ran_;
      worker_task();  // the worker did not get to it
    } else {
      Wait(seq);
    }
  }

 private:
  template <typename F>
  static void Invoke(void* f) {
    (*static_cast<F*>(f))();
  }
  unsigned Post();           // publishes task_ as the next sequence number and wakes the worker
  bool Claim(unsigned seq);  // true if this call claimed task seq (nobody had)
  void Wait(unsigned seq);   // until the worker has finished task seq
  void Loop();

  void (*task_)(void*) = nullptr;
  void* task_arg_ = nullptr;
  std::atomic<unsigned> posted_{0};   // sequence number of the latest task offered
  std::atomic<unsigned> claimed_{0};  // sequence number of the latest task claimed (by either)
  std::atomic<unsigned> done_{0};     // sequence number of the latest task the worker finished
  std::atomic<bool> stop_{false};
  int64_t offered_ = 0;  // touched by the calling thread only
  int64_t caller_ran_ = 0;
  std::thread worker_;
};

}  // namespace brhpo::detail
