// The high level's map (`brhpo qmap RUN`): at one state and task goal, its critic's value of
// every relative subgoal on a grid over the subgoal box, beside the subgoal its policy asks for.
//
// It tells apart two ways a high level can fail at a place where the straight line to the goal
// runs into a wall (AntBigMaze's last turn, bench/README.md): a critic that values the way
// round above the wall while the policy still asks for the wall (the actor has not followed its
// critic), and a critic that values the wall's direction best itself (what it learnt is wrong,
// or too imprecise to tell). The map's first two goal dimensions are mapped; any others are held
// at the policy's own subgoal's values.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

#include "agent/brhpo/brhpo.h"

namespace brhpo {

struct HighQMapOptions {
  int cells = 21;  // grid points per axis over the subgoal box (>= 2; odd puts one at 0)
};

struct HighQMap {
  Eigen::VectorXf achieved;   // psi(s) at the state, (goal_dim)
  Eigen::VectorXf desired;    // the task goal, (goal_dim)
  Eigen::Vector2f low, high;  // the mapped box of relative subgoals, dims 0 and 1
  int cells = 0;
  // q(i, j): min_j Q for the relative subgoal x = low.x + j * step.x, y = low.y + i * step.y
  // (row i, column j; y grows down the rows, as the maze's layout and `brhpo world show` do).
  Eigen::MatrixXf q;
  Eigen::VectorXf policy;  // the relative subgoal the deterministic policy asks for (goal_dim)
  float policy_q = 0;      // the critic's value of it
  int policy_rank = 0;     // grid cells whose value is above policy_q (0: none, the policy's best)
  Eigen::Vector2f best = Eigen::Vector2f::Zero();  // the grid's best relative subgoal
  float best_q = 0;

  // The grid's spacing in x and y, and the relative subgoal of grid cell (i, j), dims 0 and 1.
  Eigen::Vector2f Step() const { return (high - low) / static_cast<float>(cells - 1); }
  Eigen::Vector2f At(int i, int j) const;
};

// Maps the high level at (obs, achieved) for `desired`. Throws brhpo::Error for the flat agent,
// goals of fewer than two dimensions, or fewer than two cells.
HighQMap MapHighQ(BrhpoAgent& agent, const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                  const Eigen::VectorXf& desired, const HighQMapOptions& options = {});

// The map as text: a header (state, goal, the policy's subgoal and value and rank, the best
// cell), then the grid with each cell's value as its decile by rank (0 lowest, 9 highest), R at
// the robot (relative 0), P at the policy's subgoal, B at the best cell, and # where the
// absolute subgoal psi(s) + g_rel is not free space (`free(x, y)` false; pass nullptr to mark
// none).
std::string FormatHighQMap(const HighQMap& map, const std::function<bool(double, double)>& free);

}  // namespace brhpo
