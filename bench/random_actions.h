// The comparator loop of the environment benchmarks: an env driven by uniform random actions.
#pragma once

#include <cstdint>

#include "sim/env.h"

namespace brhpo::bench {

// Steps env with actions drawn uniformly from its action box (the episode rng seeded with
// `seed`, the action rng with seed + 1), resetting whenever an episode ends (terminated,
// truncated or a physics failure; resets count in the time), for about `seconds` and at least
// `min_steps` steps after a warm-up of 50 untimed steps. Returns env steps per second.
double RandomActionStepsPerSecond(GoalEnv& env, double seconds, uint64_t seed,
                                  int64_t min_steps = 200);

}  // namespace brhpo::bench
