// Act and Update allocate nothing: every heap allocation of the test binary is counted
// (tests/support/counting_allocator.h: operator new and malloc & co.).
#include <gtest/gtest.h>

#include "agent/sac/obs_normalizer.h"
#include "agent/sac/replay_buffer.h"
#include "agent/sac/sac.h"
#include "tests/support/counting_allocator.h"

namespace brhpo {
namespace {

using brhpo::testing::CountAllocations;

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

TEST(SacAllocationTest, ObsNormalizerObserveAndApplyAllocateNothing) {
  ObsNormalizer norm(29);
  Eigen::VectorXf obs = Eigen::VectorXf::LinSpaced(29, -3.0f, 40.0f), out(29);
  Eigen::MatrixXf batch = Eigen::MatrixXf::Constant(29, 128, 2.0f);
  norm.Observe(obs);
  long count = 0;
  {
    CountAllocations counter;
    for (int i = 0; i < 100; ++i) {
      obs[0] = static_cast<float>(i);
      norm.Observe(obs);
      norm.Apply(obs, out);
      norm.ApplyInPlace(batch);
    }
    count = counter.count();
  }
  EXPECT_EQ(count, 0);
  EXPECT_TRUE(batch.allFinite());
}

}  // namespace
}  // namespace brhpo
