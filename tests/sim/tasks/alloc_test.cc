// Step allocates nothing once the caller's StepResult has its sizes: every heap allocation of
// the test binary is counted while stepping (operator new, replaced below, and malloc & co.
// through the linker's --wrap, which also catches Eigen's allocations in our static libraries).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sim/tasks/make_env.h"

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

// The counter sees both kinds of allocation (so the test below can fail).
TEST(TasksAllocCounterTest, CountsNewAndEigenAllocations) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(10);
  Eigen::VectorXf x = Eigen::VectorXf::Zero(100);
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 3);
  EXPECT_EQ(x.size(), 100);
  delete v;
}

class TasksAllocTest : public ::testing::TestWithParam<const char*> {};

TEST_P(TasksAllocTest, StepAllocatesNothing) {
  EnvOptions options;
  options.noise_sigma = 0.05;  // the noise path too
  auto env = MakeEnv(GetParam(), options);
  Rng rng(1), action_rng(2);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  StepResult s;
  const BoxSpace& box = env->action_space();
  std::vector<Eigen::VectorXf> actions(40, Eigen::VectorXf(box.dim()));
  for (Eigen::VectorXf& a : actions) {
    for (int i = 0; i < box.dim(); ++i) {
      a[i] = static_cast<float>(action_rng.Uniform(box.low[i], box.high[i]));
    }
  }
  env->Step(actions[0], &s);  // sizes the caller's StepResult
  g_allocations = 0;
  g_counting = true;
  for (size_t t = 1; t < actions.size() && !s.terminated && !s.truncated; ++t) {
    env->Step(actions[t], &s);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Tasks, TasksAllocTest,
                         ::testing::Values("PointMaze", "AntMaze", "AntFall", "HumanoidMaze",
                                           "Reacher3D", "Pusher"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param);
                         });

}  // namespace
}  // namespace brhpo
