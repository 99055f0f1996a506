// The low-level probe (`brhpo probe RUN`): how far a trained low level follows subgoals it is
// given, from the states its own evaluation visits.
//
// The agent runs its deterministic evaluation (evaluate.h's protocol: the evaluation goals, both
// levels' means). At every subtask start the environment's episode is saved
// (GoalEnv::SaveEpisode) and, for each probe distance d and direction u, the low level alone is
// driven for the subtask's steps towards the fixed absolute subgoal psi(s) + d u
// (BrhpoAgent::ActLow); then the episode is restored and goes on under the high level's own
// subgoal, exactly as it would have without the probe. The subtasks are grouped by where they
// start (the episode's first, from rest at the start, "at the start"; where the task's success
// holds, "at the goal"; the others, "on the way") and by what was asked (the high level's own
// subgoals, or a fixed distance).
//
// What it tells apart (agent/brhpo/README.md, "Fifteenth sitting"): at AntMazeSmall's goal the
// ant walks a quarter of what its own subgoals ask. If it walks as little towards fixed
// subgoals from the same states, the low level has learnt to hold still there whatever it is
// asked; if it follows them, its own high level's subgoals are what it does not follow. Against
// the episode's start (also from rest) it tells a low level that holds still at one place from
// one that is slow to set off.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "agent/brhpo/brhpo.h"
#include "common/rng.h"
#include "sim/env.h"

namespace brhpo {

struct LowProbeOptions {
  // How far the fixed subgoals lie from psi(s) at the subtask start, goal units (each > 0).
  std::vector<double> distances;
  // Directions per distance: evenly spaced on the circle (2-D goals) or spread over the sphere
  // (3-D goals, a Fibonacci lattice); 1-D goals take + and - whatever this says.
  int directions = 8;
  int episodes = 10;
};

// 0.1, 0.25, 0.5 and 1 times the largest half-width of the subgoal box: the default distances.
std::vector<double> DefaultProbeDistances(const BoxSpace& subgoal_space);

// Unit directions for goal_dim dimensions (LowProbeOptions::directions); throws brhpo::Error for
// more than three dimensions or fewer than one direction.
std::vector<Eigen::VectorXf> ProbeDirections(int goal_dim, int directions);

// One group of subtasks. Distances in goal units (L2).
struct LowProbeRow {
  std::string region;         // "at the start", "on the way" or "at the goal"
  bool own = false;           // the high level's own subgoals (else a fixed distance)
  double asked = 0;           // the fixed distance (own: the mean |g - psi(s_start)|)
  int count = 0;              // subtasks driven
  int skipped = 0;            // fixed subgoals outside free space (GoalEnv::IsFreeGoal), not driven
  double toward = 0;          // mean (psi(s_end) - psi(s_start)) . u, u the unit vector to g
  double share = 0;           // mean toward / |g - psi(s_start)|: the share of the way walked
  double end_to_subgoal = 0;  // mean |psi(s_end) - g|
  double reachability = 0;    // mean |psi(s_end) - g| / |psi(s_start) - g| (Eq. 4, no floor)
  double reachability_p50 = 0;
};

struct LowProbeResult {
  std::vector<LowProbeRow> rows;  // per region: its own subgoals, then each distance in order
  // The evaluation the probe rode on, as Evaluate measures it (the probe leaves it unchanged).
  int episodes = 0;
  float success_final = 0;
  float final_distance = 0;  // mean over episodes
  double reachability = 0;   // Evaluate's reachability: the agent's own R (its config's R)
  int subtasks = 0;
  int64_t probe_steps = 0;  // environment steps the probe's branches took
};

// Runs the probe. The environment must be able to save its episode (GoalEnv::can_save_episode)
// and, where it takes its evaluation goals in turn, be at the first one. Throws brhpo::Error for
// the flat agent, an environment that cannot save its episode, bad options (a distance <= 0 or
// not finite, episodes < 1), and whatever env and agent throw.
LowProbeResult ProbeLowLevel(GoalEnv& env, BrhpoAgent& agent, const LowProbeOptions& options,
                             Rng& rng);

// The rows as a fixed-width text table, with a line on the evaluation beneath.
std::string FormatLowProbe(const LowProbeResult& result);

}  // namespace brhpo
