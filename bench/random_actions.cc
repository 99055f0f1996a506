#include "bench/random_actions.h"

#include "bench/bench.h"

namespace brhpo::bench {

RandomActionStepper::RandomActionStepper(GoalEnv& env, uint64_t seed)
    : env_(env), rng_(seed), action_rng_(seed + 1), action_(env.action_space().dim()) {
  env_.Reset(rng_, GoalMode::kTrain, &reset_);
}

void RandomActionStepper::Steps(int64_t n) {
  const BoxSpace& box = env_.action_space();
  for (int64_t k = 0; k < n; ++k) {
    for (int i = 0; i < box.dim(); ++i) {
      action_[i] = static_cast<float>(action_rng_.Uniform(box.low[i], box.high[i]));
    }
    env_.Step(action_, &step_);
    if (step_.terminated || step_.truncated || step_.physics_failed) {
      env_.Reset(rng_, GoalMode::kTrain, &reset_);
    }
  }
}

double RandomActionStepsPerSecond(GoalEnv& env, double seconds, uint64_t seed, int64_t min_steps) {
  RandomActionStepper stepper(env, seed);
  stepper.Steps(50);  // warm-up, not timed

  // Timed, in batches of 50 steps between clock reads.
  int64_t steps = 0;
  const double start = NowSeconds();
  double now = start;
  while (now - start < seconds || steps < min_steps) {
    stepper.Steps(50);
    steps += 50;
    now = NowSeconds();
  }
  return static_cast<double>(steps) / (now - start);
}

}  // namespace brhpo::bench
