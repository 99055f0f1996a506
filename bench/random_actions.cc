#include "bench/random_actions.h"

#include <Eigen/Core>

#include "bench/bench.h"
#include "common/rng.h"

namespace brhpo::bench {

double RandomActionStepsPerSecond(GoalEnv& env, double seconds, uint64_t seed, int64_t min_steps) {
  Rng rng(seed), action_rng(seed + 1);
  ResetResult reset;
  StepResult step;
  const BoxSpace& box = env.action_space();
  Eigen::VectorXf action(box.dim());
  env.Reset(rng, GoalMode::kTrain, &reset);
  const auto one_step = [&] {
    for (int i = 0; i < box.dim(); ++i) {
      action[i] = static_cast<float>(action_rng.Uniform(box.low[i], box.high[i]));
    }
    env.Step(action, &step);
    if (step.terminated || step.truncated || step.physics_failed) {
      env.Reset(rng, GoalMode::kTrain, &reset);
    }
  };
  for (int i = 0; i < 50; ++i) one_step();  // warm-up, not timed

  // Timed, in batches of 50 steps between clock reads.
  int64_t steps = 0;
  const double start = NowSeconds();
  double now = start;
  while (now - start < seconds || steps < min_steps) {
    for (int i = 0; i < 50; ++i) one_step();
    steps += 50;
    now = NowSeconds();
  }
  return static_cast<double>(steps) / (now - start);
}

}  // namespace brhpo::bench
