#include "agent/brhpo/high_qmap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/error.h"

namespace brhpo {

Eigen::Vector2f HighQMap::At(int i, int j) const {
  const Eigen::Vector2f step = Step();
  return {low.x() + j * step.x(), low.y() + i * step.y()};
}

HighQMap MapHighQ(BrhpoAgent& agent, const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                  const Eigen::VectorXf& desired, const HighQMapOptions& options) {
  const int dim = agent.spec().goal_dim;
  if (dim < 2) {
    throw Error("qmap: the goals have " + std::to_string(dim) + " dimension(s); it maps two");
  }
  if (options.cells < 2) {
    throw Error(Location{"", 0, 0, "cells"},
                "at least 2 per axis, got " + std::to_string(options.cells));
  }
  HighQMap map;
  map.achieved = achieved;
  map.desired = desired;
  const BoxSpace& box = agent.spec().subgoal_space;
  map.low = box.low.head<2>();
  map.high = box.high.head<2>();
  map.cells = options.cells;
  map.policy = agent.HighSubgoal(obs, achieved, desired);
  map.policy_q = agent.HighQ(obs, achieved, desired, map.policy);
  map.q.resize(map.cells, map.cells);
  Eigen::VectorXf g = map.policy;  // dims past the first two stay at the policy's
  map.best_q = -INFINITY;
  for (int i = 0; i < map.cells; ++i) {
    for (int j = 0; j < map.cells; ++j) {
      g.head<2>() = map.At(i, j);
      const float q = agent.HighQ(obs, achieved, desired, g);
      map.q(i, j) = q;
      if (q > map.policy_q) ++map.policy_rank;
      if (q > map.best_q) {
        map.best_q = q;
        map.best = g.head<2>();
      }
    }
  }
  return map;
}

namespace {

// The grid cell nearest a relative subgoal (clamped into the grid).
std::pair<int, int> NearestCell(const HighQMap& map, const Eigen::Vector2f& rel) {
  const Eigen::Vector2f step = map.Step();
  const auto index = [&](float v, float lo, float s) {
    return std::clamp(static_cast<int>(std::lround((v - lo) / s)), 0, map.cells - 1);
  };
  return {index(rel.y(), map.low.y(), step.y()), index(rel.x(), map.low.x(), step.x())};
}

}  // namespace

std::string FormatHighQMap(const HighQMap& map, const std::function<bool(double, double)>& free) {
  const int n = map.cells;
  const Eigen::Vector2f step = map.Step();
  const Eigen::Vector2f at = map.achieved.head<2>();
  char line[512];
  std::string out;
  std::snprintf(line, sizeof line,
                "high level at (%.1f, %.1f) for the goal (%g, %g): its critic's min Q over %d x %d "
                "relative subgoals, (%g, %g) to (%g, %g), %g x %g apart\n",
                at.x(), at.y(), map.desired[0], map.desired[1], n, n, map.low.x(), map.low.y(),
                map.high.x(), map.high.y(), step.x(), step.y());
  out += line;
  std::snprintf(line, sizeof line,
                "the policy asks for (%+.1f, %+.1f), the absolute subgoal (%.1f, %.1f): Q %.6g; "
                "%d of the %d grid subgoals are valued above it\n",
                map.policy[0], map.policy[1], at.x() + map.policy[0], at.y() + map.policy[1],
                map.policy_q, map.policy_rank, n * n);
  out += line;
  std::snprintf(line, sizeof line,
                "the grid's best is (%+.1f, %+.1f), the absolute subgoal (%.1f, %.1f): Q %.6g; "
                "the grid's values span %.6g to %.6g\n",
                map.best.x(), map.best.y(), at.x() + map.best.x(), at.y() + map.best.y(),
                map.best_q, map.q.minCoeff(), map.q.maxCoeff());
  out += line;
  out +=
      "each cell: its value's decile by rank (0 lowest, 9 highest); R the robot (relative 0), P "
      "the policy's subgoal, B the best";
  out += free ? ", # a subgoal in a wall or off the floor\n" : "\n";
  // Deciles by rank: the cell's position among all values, sorted.
  std::vector<float> sorted(map.q.data(), map.q.data() + map.q.size());
  std::sort(sorted.begin(), sorted.end());
  const auto decile = [&](float q) {
    const auto below = std::lower_bound(sorted.begin(), sorted.end(), q) - sorted.begin();
    return std::min(9, static_cast<int>(10 * below / static_cast<long>(sorted.size())));
  };
  const std::pair<int, int> p = NearestCell(map, map.policy.head<2>());
  const std::pair<int, int> b = NearestCell(map, map.best);
  const std::pair<int, int> r = NearestCell(map, Eigen::Vector2f::Zero());
  std::snprintf(line, sizeof line, "%8s  x from %+g (left) to %+g (right)\n", "y", map.low.x(),
                map.high.x());
  out += line;
  for (int i = 0; i < n; ++i) {
    std::snprintf(line, sizeof line, "%+8.1f ", map.At(i, 0).y());
    out += line;
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2f g = map.At(i, j);
      char c = static_cast<char>('0' + decile(map.q(i, j)));
      if (free && !free(at.x() + g.x(), at.y() + g.y())) c = '#';
      if (std::make_pair(i, j) == r) c = 'R';
      if (std::make_pair(i, j) == b) c = 'B';
      if (std::make_pair(i, j) == p) c = 'P';
      out += ' ';
      out += c;
    }
    out += '\n';
  }
  return out;
}

}  // namespace brhpo
