// Step allocates nothing once the caller's StepResult has its sizes: every heap allocation of
// the test binary is counted while stepping (tests/support/counting_allocator.h: operator new
// and malloc & co., Eigen's allocations in our static libraries included).
#include <gtest/gtest.h>

#include "sim/tasks/make_env.h"
#include "tests/support/counting_allocator.h"

namespace brhpo {
namespace {

// The counter sees both kinds of allocation (so the test below can fail).
TEST(TasksAllocCounterTest, CountsNewAndEigenAllocations) {
  long allocations = 0;
  std::vector<int>* v = nullptr;
  Eigen::VectorXf x;
  {
    testing::CountAllocations counter;
    v = new std::vector<int>(10);
    x = Eigen::VectorXf::Zero(100);
    allocations = counter.count();
  }
  EXPECT_GE(allocations, 3);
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
  long allocations = 0;
  {
    testing::CountAllocations counter;
    for (size_t t = 1; t < actions.size() && !s.terminated && !s.truncated; ++t) {
      env->Step(actions[t], &s);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Tasks, TasksAllocTest,
                         ::testing::Values("PointMaze", "AntMaze", "AntFall", "HumanoidMaze",
                                           "Reacher3D", "Pusher"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param);
                         });

}  // namespace
}  // namespace brhpo
