// The comparator loop of the environment benchmarks: an env driven by uniform random actions.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "common/rng.h"
#include "sim/env.h"

namespace brhpo::bench {

// Steps env with actions drawn uniformly from its action box (the episode rng seeded with
// `seed`, the action rng with seed + 1), resetting whenever an episode ends (terminated,
// truncated or a physics failure; resets count in the time), for about `seconds` and at least
// `min_steps` steps after a warm-up of 50 untimed steps. Returns env steps per second.
double RandomActionStepsPerSecond(GoalEnv& env, double seconds, uint64_t seed,
                                  int64_t min_steps = 200);

// The same loop in pieces: each Steps(n) takes n more random-action steps (the first episode
// starts at construction, from rng `seed`; actions from seed + 1).
class RandomActionStepper {
 public:
  RandomActionStepper(GoalEnv& env, uint64_t seed);
  void Steps(int64_t n);

 private:
  GoalEnv& env_;
  Rng rng_, action_rng_;
  ResetResult reset_;
  StepResult step_;
  Eigen::VectorXf action_;
};

}  // namespace brhpo::bench
