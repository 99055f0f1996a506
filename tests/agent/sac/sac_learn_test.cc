// Smoke: SAC learns a small goal-conditioned continuous-control task within a fixed budget.
//
// Point reach: position p in [-1, 1]^2, goal g in [-1, 1]^2, action a in [-1, 1]^2,
// p' = clip(p + 0.2 a), reward -|p' - g|; the episode terminates (mask 0) when |p' - g| < 0.1
// and is truncated after 20 steps (mask 1: the time limit bootstraps). A random policy reaches
// the goal in a few percent of episodes; the trained deterministic policy must in most.
#include <gtest/gtest.h>

#include <cmath>

#include "agent/sac/replay_buffer.h"
#include "agent/sac/sac.h"

namespace brhpo {
namespace {

struct PointReach {
  Eigen::Vector2f p, g;
  int t = 0;
  void Reset(Rng& rng) {
    p = Eigen::Vector2f(rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    g = Eigen::Vector2f(rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    t = 0;
  }
  // Returns reward; sets terminated / truncated.
  float Step(const Eigen::VectorXf& a, bool* terminated, bool* truncated) {
    p = (p + 0.2f * a.cwiseMax(-1.0f).cwiseMin(1.0f)).cwiseMax(-1.0f).cwiseMin(1.0f);
    ++t;
    const float d = (p - g).norm();
    *terminated = d < 0.1f;
    *truncated = !*terminated && t >= 20;
    return -d;
  }
};

// Fraction of `episodes` evaluation episodes that reach the goal.
double SuccessRate(Sac* sac, bool random, uint64_t seed, int episodes) {
  Rng rng(seed);
  PointReach env;
  Eigen::VectorXf obs(2), goal(2), a(2);
  int successes = 0;
  for (int e = 0; e < episodes; ++e) {
    env.Reset(rng);
    bool term = false, trunc = false;
    while (!term && !trunc) {
      obs = env.p;
      goal = env.g;
      if (random) {
        a << rng.Uniform(-1, 1), rng.Uniform(-1, 1);
      } else {
        sac->Act(obs, goal, true, rng, a);
      }
      env.Step(a, &term, &trunc);
    }
    successes += term ? 1 : 0;
  }
  return static_cast<double>(successes) / episodes;
}

TEST(SacLearnTest, ReachesGoalsOfA2dPointWithinBudget) {
  SacConfig c;
  c.obs_dim = 2;
  c.goal_dim = 2;
  c.action_dim = 2;
  c.hidden = {64, 64};
  c.batch_size = 64;
  c.gamma = 0.95f;
  c.policy_lr = 1e-3f;
  c.auto_entropy = true;
  c.threads = 1;
  Rng rng(123);
  Sac sac(c, rng);
  ReplayBuffer buffer(20000, 2, 2, 2);
  Batch batch = buffer.MakeBatch(c.batch_size);
  PointReach env;
  env.Reset(rng);
  Eigen::VectorXf obs(2), goal(2), a(2), next(2);
  const int kSteps = 6000, kRandomSteps = 500;
  for (int step = 0; step < kSteps; ++step) {
    obs = env.p;
    goal = env.g;
    if (step < kRandomSteps) {
      a << rng.Uniform(-1, 1), rng.Uniform(-1, 1);
    } else {
      sac.Act(obs, goal, false, rng, a);
    }
    bool term = false, trunc = false;
    const float r = env.Step(a, &term, &trunc);
    next = env.p;
    buffer.Add(obs, goal, a, r, next, goal, term ? 0.0f : 1.0f);
    if (term || trunc) env.Reset(rng);
    if (buffer.size() >= c.batch_size) {
      buffer.Sample(rng, &batch);
      sac.Update(batch, rng);
    }
  }
  const double random_rate = SuccessRate(&sac, true, 7, 200);
  const double trained_rate = SuccessRate(&sac, false, 7, 200);
  std::printf("success: random %.2f, trained %.2f\n", random_rate, trained_rate);
  EXPECT_LT(random_rate, 0.2);
  EXPECT_GT(trained_rate, 0.8);
}

}  // namespace
}  // namespace brhpo
