// Distances in goal space and the subgoal reachability R of BrHPO (docs/algorithm.md).
//
// All functions are O(goal_dim), allocate nothing and take goal vectors of equal length
// (psi(s) units: metres for the mazes and arms).
#pragma once

#include <Eigen/Core>
#include <string>

#include "common/error.h"

namespace brhpo {

// D of the paper (Eqs. 3-4): the norm of a difference of goals.
enum class DistanceKind { kL2, kL1, kLinf };

std::string DistanceName(DistanceKind kind);  // "l2", "l1", "linf"
// Throws brhpo::Error for a name other than l2, l1 or linf.
DistanceKind ParseDistance(const std::string& name);

// D(a, b) = || a - b || in the chosen norm.
float GoalDistance(const Eigen::Ref<const Eigen::VectorXf>& a,
                   const Eigen::Ref<const Eigen::VectorXf>& b, DistanceKind kind);

// Paper Eq. 4: R = D(psi(s_end), g) / D(psi(s_start), g) for the subtask with absolute subgoal
// g that began at psi(s_start) and ended at psi(s_end) (the state it actually ended in, also when
// the episode cut it short). A denominator below eps (in particular 0) gives R = 0.
// floor > 0 (the `reach_floor` key, not the paper's) takes max(D(psi(s_start), g), floor) as the
// denominator: a subgoal that starts within floor of psi(s) ("stay here") then scores the drift
// in units of floor instead of an unbounded ratio.
float Reachability(const Eigen::Ref<const Eigen::VectorXf>& start,
                   const Eigen::Ref<const Eigen::VectorXf>& end,
                   const Eigen::Ref<const Eigen::VectorXf>& subgoal, DistanceKind kind, float eps,
                   float floor = 0.0f);

// The differentiable reachability of the high-level regularization (docs/algorithm.md,
// "The mutual response mechanism"): with p = psi(s), p' = psi(s') and a relative subgoal g_rel,
//   R~(g_rel) = D(p', p + g_rel) / D(p, p + g_rel) = D(p', p + g_rel) / ||g_rel||.
// Returns R~ and writes dR~/d(g_rel) into *grad (size goal_dim). A denominator below eps gives
// R~ = 0 and a zero gradient. Where a norm is not differentiable (a zero difference, an L1 zero
// coordinate, an Linf tie) the subgradient 0 (resp. the first maximal coordinate) is used.
// floor > 0: the denominator is max(||g_rel||, floor), constant (no gradient) below floor, so
// the term no longer pushes small subgoals outwards (R~ ~ drift / ||g_rel|| grows without bound
// as g_rel -> 0).
float ReachabilityTilde(const Eigen::Ref<const Eigen::VectorXf>& start,
                        const Eigen::Ref<const Eigen::VectorXf>& end,
                        const Eigen::Ref<const Eigen::VectorXf>& relative_subgoal,
                        DistanceKind kind, float eps, Eigen::Ref<Eigen::VectorXf> grad,
                        float floor = 0.0f);

}  // namespace brhpo
