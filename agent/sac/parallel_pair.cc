#include "agent/sac/parallel_pair.h"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <ctime>

namespace brhpo::detail {

namespace {
constexpr int kSpins = 2000;  // busy-wait iterations before sleeping (~50 microseconds)

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// The hand-off sleeps on Linux futexes directly, not on std::atomic::wait (GCC 12's libstdc++
// waiter pool): once a `brhpo bench train` run was seen with all three threads asleep in
// std::atomic::wait and crawling at 12 env steps/s instead of about 600 (not reproduced since;
// the cause was not found). FUTEX_WAIT re-checks the word in the kernel, so a store followed by
// FUTEX_WAKE cannot be missed, and the timeout bounds any sleep whatever happens (an idle worker
// then wakes 500 times a second, which costs nothing measurable).
static_assert(sizeof(std::atomic<unsigned>) == sizeof(unsigned));

void FutexWait(const std::atomic<unsigned>& value, unsigned old) {
  timespec timeout{0, 2'000'000};  // 2 ms
  syscall(SYS_futex, reinterpret_cast<const unsigned*>(&value), FUTEX_WAIT_PRIVATE, old, &timeout,
          nullptr, 0);
}

void FutexWake(std::atomic<unsigned>& value) {
  syscall(SYS_futex, reinterpret_cast<unsigned*>(&value), FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr,
          0);
}

// Waits until `value` differs from `old`: spin first, then sleep on the futex.
void AwaitChange(const std::atomic<unsigned>& value, unsigned old) {
  for (int i = 0; i < kSpins; ++i) {
    if (value.load(std::memory_order_acquire) != old) return;
    CpuRelax();
  }
  while (value.load(std::memory_order_acquire) == old) FutexWait(value, old);
}
}  // namespace

ParallelPair::ParallelPair(int threads) {
  if (threads >= 2) worker_ = std::thread([this] { Loop(); });
}

ParallelPair::~ParallelPair() {
  if (!worker_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  posted_.fetch_add(1, std::memory_order_acq_rel);
  FutexWake(posted_);
  worker_.join();
}

unsigned ParallelPair::Post() {
  // The previous task is claimed and done, so posted_ == claimed_ here.
  const unsigned seq = posted_.load(std::memory_order_relaxed) + 1;
  posted_.store(seq, std::memory_order_release);
  FutexWake(posted_);
  return seq;
}

bool ParallelPair::Claim(unsigned seq) {
  unsigned expected = seq - 1;
  return claimed_.compare_exchange_strong(expected, seq, std::memory_order_acq_rel);
}

void ParallelPair::Wait(unsigned seq) {
  unsigned d = done_.load(std::memory_order_acquire);
  while (d != seq) {
    AwaitChange(done_, d);
    d = done_.load(std::memory_order_acquire);
  }
}

void ParallelPair::Loop() {
  unsigned seen = 0;
  for (;;) {
    AwaitChange(posted_, seen);
    seen = posted_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    // Only the latest task can still be unclaimed; the caller publishes no new one before this
    // one is claimed and finished, so task_ stays valid while we run it.
    if (!Claim(seen)) continue;
    task_(task_arg_);
    done_.store(seen, std::memory_order_release);
    FutexWake(done_);
  }
}

}  // namespace brhpo::detail
