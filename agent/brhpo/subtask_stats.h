// SubtaskStats: the high level's diagnostics over a set of subtasks (one training episode, or
// all subtasks of an evaluation): how often subgoals sit at the box faces, how far they ask
// the low level to go and how far it went, whether they land in free space, and the spread of
// the reachability R (docs/algorithm.md, "Scales the paper leaves open"; agent/brhpo/README.md
// reads them). Capacity is reserved once; Add allocates nothing below it.
#pragma once

#include <vector>

#include "agent/brhpo/brhpo.h"

namespace brhpo {

class SubtaskStats {
 public:
  explicit SubtaskStats(int reserve = 64) { r_.reserve(reserve); }

  void Clear();
  // One finished subtask; free: its absolute subgoal lies in free space (GoalEnv::IsFreeGoal).
  void Add(const SubtaskSummary& s, bool free);

  int count() const { return count_; }
  // Means over the subtasks added (NaN when there are none).
  float MeanR() const;
  float Saturation() const;    // share of subgoal dimensions with |u| > 0.99
  float SubgoalNorm() const;   // mean |g_rel| (L2), goal units
  float Reach() const;         // mean |psi(s_end) - psi(s_start)| (L2): what the subtask covered
  float FreeShare() const;     // share of subgoals in free space
  float ClippedShare() const;  // share of subgoals clipped to the world's extent
  // The p-quantile (0..1) of R, nearest rank on the sorted values (NaN when empty). Sorts a
  // copy: not for a hot path.
  float RQuantile(double p) const;

 private:
  int count_ = 0;
  double saturation_ = 0, norm_ = 0, reach_ = 0, free_ = 0, clipped_ = 0, r_sum_ = 0;
  std::vector<float> r_;
};

}  // namespace brhpo
