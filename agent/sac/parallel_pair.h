// Two-way fork-join on one persistent worker thread, for coarse parallelism inside a SAC
// update (the twin critics, the two policy forward passes, the two halves of a backward pass).
//
// The worker is created once in the constructor and joined in the destructor; Run() hands it
// one task and runs the other on the calling thread, then waits for both. Hand-off spins briefly
// and then sleeps on a futex (std::atomic wait), so an idle worker costs no CPU. Run allocates
// nothing. With threads == 1 there is no worker and Run executes both tasks in turn on the
// calling thread: the results are the same, since the two tasks must touch disjoint data.
#pragma once

#include <atomic>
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

  // Runs main_task on this thread and worker_task on the worker (both callables taking no
  // arguments), and returns when both are done. Not re-entrant.
  template <typename MainTask, typename WorkerTask>
  void Run(MainTask&& main_task, WorkerTask&& worker_task) {
    if (!parallel()) {
      worker_task();
      main_task();
      return;
    }
    task_ = &Invoke<std::remove_reference_t<WorkerTask>>;
    task_arg_ = static_cast<void*>(&worker_task);
    Post();
    main_task();
    Wait();
  }

 private:
  template <typename F>
  static void Invoke(void* f) {
    (*static_cast<F*>(f))();
  }
  void Post();
  void Wait();
  void Loop();

  void (*task_)(void*) = nullptr;
  void* task_arg_ = nullptr;
  std::atomic<unsigned> posted_{0};  // tasks handed to the worker
  std::atomic<unsigned> done_{0};    // tasks the worker finished
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

}  // namespace brhpo::detail
