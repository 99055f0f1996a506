// Act and Update allocate nothing: every heap allocation of the test binary is counted, both
// operator new (replaced below) and malloc & co. (the binary is linked with --wrap, which
// catches the mallocs Eigen makes from code inlined into brhpo_sac).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "agent/sac/replay_buffer.h"
#include "agent/sac/sac.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void Count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

extern "C" {
void* __real_malloc(size_t n);
void* __real_calloc(size_t n, size_t size);
void* __real_realloc(void* p, size_t n);
int __real_posix_memalign(void** p, size_t alignment, size_t n);
void* __real_aligned_alloc(size_t alignment, size_t n);
void* __wrap_malloc(size_t n) {
  Count();
  return __real_malloc(n);
}
void* __wrap_calloc(size_t n, size_t size) {
  Count();
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, size_t n) {
  Count();
  return __real_realloc(p, n);
}
int __wrap_posix_memalign(void** p, size_t alignment, size_t n) {
  Count();
  return __real_posix_memalign(p, alignment, n);
}
void* __wrap_aligned_alloc(size_t alignment, size_t n) {
  Count();
  return __real_aligned_alloc(alignment, n);
}
}

void* operator new(size_t n) {
  Count();
  if (void* p = __real_malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) { return operator new(n); }
void* operator new(size_t n, std::align_val_t a) {
  Count();
  void* p = nullptr;
  if (__real_posix_memalign(&p, static_cast<size_t>(a), n == 0 ? 1 : n) != 0) {
    throw std::bad_alloc();
  }
  return p;
}
void* operator new[](size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { std::free(p); }

namespace brhpo {
namespace {

class CountAllocations {
 public:
  CountAllocations() {
    g_allocations = 0;
    g_counting = true;
  }
  ~CountAllocations() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

// The paper's network sizes (their products exceed Eigen's stack-allocation limit).
SacConfig Config(int threads, bool auto_entropy) {
  SacConfig c;
  c.obs_dim = 29;
  c.goal_dim = 2;
  c.action_dim = 8;
  c.hidden = {256, 256};
  c.batch_size = 128;
  c.threads = threads;
  c.auto_entropy = auto_entropy;
  return c;
}

class HalfTerm : public ActorExtraTerm {
 public:
  float Evaluate(const Eigen::MatrixXf& actions, const Batch& batch,
                 Eigen::MatrixXf* grad) override {
    grad->setConstant(0.5f / batch.size());
    return 0.5f * actions.mean();
  }
};

TEST(SacAllocationTest, CounterSeesAllocations) {
  CountAllocations counter;
  Eigen::MatrixXf a = Eigen::MatrixXf::Ones(300, 300), b = a;
  Eigen::MatrixXf c = a * b;  // Eigen's own product mallocs its blocking buffers here
  EXPECT_GE(counter.count(), 2);
  EXPECT_GT(c(0, 0), 0.0f);
}

TEST(SacAllocationTest, UpdateActSampleAndAddAllocateNothing) {
  for (int threads : {1, 2}) {
    for (bool auto_entropy : {false, true}) {
      const SacConfig config = Config(threads, auto_entropy);
      Rng rng(1);
      Sac sac(config, rng);
      ReplayBuffer buffer(1000, 29, 2, 8, 0);
      Batch batch = buffer.MakeBatch(128);
      Eigen::VectorXf obs = Eigen::VectorXf::Constant(29, 0.3f), goal = Eigen::VectorXf::Ones(2);
      Eigen::VectorXf action(8), empty(0);
      HalfTerm extra;
      for (int i = 0; i < 200; ++i) {
        sac.Act(obs, goal, false, rng, action);
        buffer.Add(obs, goal, action, -1.0f, obs, goal, 1.0f, empty);
      }
      sac.Update(batch, rng);  // first touch outside the counted region
      long count = 0;
      {
        CountAllocations counter;
        for (int i = 0; i < 5; ++i) {
          buffer.Sample(rng, &batch);
          sac.Update(batch, rng, i % 2 ? &extra : nullptr);
          sac.Act(obs, goal, false, rng, action);
          sac.Act(obs, goal, true, rng, action);
          buffer.Add(obs, goal, action, -1.0f, obs, goal, 0.0f, empty);
        }
        count = counter.count();
      }
      EXPECT_EQ(count, 0) << "threads " << threads << " auto_entropy " << auto_entropy;
    }
  }
}

}  // namespace
}  // namespace brhpo
