#include "agent/sac/parallel_pair.h"

namespace brhpo::detail {

namespace {
constexpr int kSpins = 2000;  // busy-wait iterations before sleeping (~50 microseconds)

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Waits until `value` differs from `old`: spin first, then sleep on the futex.
void AwaitChange(const std::atomic<unsigned>& value, unsigned old) {
  for (int i = 0; i < kSpins; ++i) {
    if (value.load(std::memory_order_acquire) != old) return;
    CpuRelax();
  }
  while (value.load(std::memory_order_acquire) == old) value.wait(old, std::memory_order_acquire);
}
}  // namespace

ParallelPair::ParallelPair(int threads) {
  if (threads >= 2) worker_ = std::thread([this] { Loop(); });
}

ParallelPair::~ParallelPair() {
  if (!worker_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  posted_.fetch_add(1, std::memory_order_acq_rel);
  posted_.notify_one();
  worker_.join();
}

unsigned ParallelPair::Post() {
  // The previous task is claimed and done, so posted_ == claimed_ here.
  const unsigned seq = posted_.load(std::memory_order_relaxed) + 1;
  posted_.store(seq, std::memory_order_release);
  posted_.notify_one();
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
    done_.notify_one();
  }
}

}  // namespace brhpo::detail
