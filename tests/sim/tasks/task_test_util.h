// Helpers shared by the sim/tasks tests: random actions, episode recording, world edits.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/rng.h"
#include "sim/env.h"
#include "sim/tasks/make_env.h"

namespace brhpo::tasks_test {

// A uniform random action in the env's box.
inline Eigen::VectorXf RandomAction(const GoalEnv& env, Rng& rng) {
  const BoxSpace& box = env.action_space();
  Eigen::VectorXf a(box.dim());
  for (int i = 0; i < box.dim(); ++i) {
    a[i] = static_cast<float>(rng.Uniform(box.low[i], box.high[i]));
  }
  return a;
}

// Everything an episode returned, for bit-for-bit comparisons.
struct Episode {
  std::vector<float> numbers;  // observation, goals, reward, distance and flags, flattened
  void Add(const Eigen::VectorXf& v) {
    numbers.insert(numbers.end(), v.data(), v.data() + v.size());
  }
  void Add(float x) { numbers.push_back(x); }
};

// Resets with Rng(seed) and steps `steps` times with random actions drawn from Rng(seed + 1).
inline Episode RunEpisode(GoalEnv& env, uint64_t seed, int steps,
                          GoalMode mode = GoalMode::kTrain) {
  Rng rng(seed), action_rng(seed + 1);
  ResetResult r;
  env.Reset(rng, mode, &r);
  Episode e;
  e.Add(r.observation);
  e.Add(r.achieved_goal);
  e.Add(r.desired_goal);
  StepResult s;
  for (int t = 0; t < steps; ++t) {
    env.Step(RandomAction(env, action_rng), &s);
    e.Add(s.observation);
    e.Add(s.achieved_goal);
    e.Add(s.reward);
    e.Add(s.distance);
    e.Add(s.success ? 1.0f : 0.0f);
    e.Add(s.terminated ? 1.0f : 0.0f);
    e.Add(s.truncated ? 1.0f : 0.0f);
    if (s.terminated || s.truncated) break;
  }
  return e;
}

// The text of a shipped world file.
std::string ReadShippedWorld(const std::string& name);

// Replaces the first line starting with `key:` by `key: value`.
std::string ReplaceKey(const std::string& text, const std::string& key, const std::string& value);

}  // namespace brhpo::tasks_test
