// ReachabilityTerm: the high level's regularization of paper Eq. 7 as docs/algorithm.md defines it,
// lambda1 * mean_b R~(g~_b), an extra term of the high SAC's actor loss. g~ is the policy's
// reparameterized relative subgoal for the batch's (s, g-hat) and
// R~ = D(psi(s'), psi(s) + g~) / D(psi(s), psi(s) + g~); the batch's extra rows hold
// [psi(s); psi(s')] of each stored subtask. With a normalized high level the SAC's actions are
// u and g~ = center + half * u, so the gradient with respect to u is half * dR~/dg~ (center and
// half empty: the actions are g~ themselves). Allocates nothing per Evaluate.
#pragma once

#include <Eigen/Core>

#include "agent/brhpo/reachability.h"
#include "agent/sac/sac.h"

namespace brhpo {

class ReachabilityTerm final : public ActorExtraTerm {
 public:
  // floor: ReachabilityTilde's denominator floor (the `reach_floor` key; 0 = the paper's R~).
  ReachabilityTerm(float lambda1, DistanceKind kind, float eps, int goal_dim,
                   Eigen::VectorXf center = {}, Eigen::VectorXf half = {}, float floor = 0.0f);
  float Evaluate(const Eigen::MatrixXf& actions, const Batch& batch,
                 Eigen::MatrixXf* grad) override;

 private:
  float lambda1_;
  DistanceKind kind_;
  float eps_;
  float floor_;
  int goal_dim_;
  Eigen::VectorXf center_, half_;
  Eigen::VectorXf g_;  // scratch
};

}  // namespace brhpo
