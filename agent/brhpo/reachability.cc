#include "agent/brhpo/reachability.h"

#include <algorithm>
#include <cmath>

namespace brhpo {
namespace {

// ||v|| in the chosen norm, and its (sub)gradient d||v||/dv written into *grad.
float NormAndGradient(const Eigen::Ref<const Eigen::VectorXf>& v, DistanceKind kind,
                      Eigen::Ref<Eigen::VectorXf> grad) {
  grad.setZero();
  switch (kind) {
    case DistanceKind::kL2: {
      const float n = v.norm();
      if (n > 0.0f) grad = v / n;
      return n;
    }
    case DistanceKind::kL1: {
      for (int i = 0; i < v.size(); ++i)
        grad[i] = v[i] > 0.0f ? 1.0f : (v[i] < 0.0f ? -1.0f : 0.0f);
      return v.cwiseAbs().sum();
    }
    case DistanceKind::kLinf: {
      if (v.size() == 0) return 0.0f;
      int best = 0;
      for (int i = 1; i < v.size(); ++i) {
        if (std::abs(v[i]) > std::abs(v[best])) best = i;
      }
      const float n = std::abs(v[best]);
      if (n > 0.0f) grad[best] = v[best] > 0.0f ? 1.0f : -1.0f;
      return n;
    }
  }
  return 0.0f;
}

}  // namespace

std::string DistanceName(DistanceKind kind) {
  switch (kind) {
    case DistanceKind::kL2:
      return "l2";
    case DistanceKind::kL1:
      return "l1";
    case DistanceKind::kLinf:
      return "linf";
  }
  return "l2";
}

DistanceKind ParseDistance(const std::string& name) {
  if (name == "l2" || name == "L2") return DistanceKind::kL2;
  if (name == "l1" || name == "L1") return DistanceKind::kL1;
  if (name == "linf" || name == "Linf" || name == "LINF") return DistanceKind::kLinf;
  throw Error("unknown distance '" + name + "' (expected l2, l1 or linf)");
}

float GoalDistance(const Eigen::Ref<const Eigen::VectorXf>& a,
                   const Eigen::Ref<const Eigen::VectorXf>& b, DistanceKind kind) {
  switch (kind) {
    case DistanceKind::kL2:
      return (a - b).norm();
    case DistanceKind::kL1:
      return (a - b).cwiseAbs().sum();
    case DistanceKind::kLinf:
      return a.size() == 0 ? 0.0f : (a - b).cwiseAbs().maxCoeff();
  }
  return 0.0f;
}

float Reachability(const Eigen::Ref<const Eigen::VectorXf>& start,
                   const Eigen::Ref<const Eigen::VectorXf>& end,
                   const Eigen::Ref<const Eigen::VectorXf>& subgoal, DistanceKind kind, float eps,
                   float floor) {
  const float initial = std::max(GoalDistance(start, subgoal, kind), floor);
  if (!(initial >= eps)) return 0.0f;  // also catches a zero initial distance
  return GoalDistance(end, subgoal, kind) / initial;
}

float ReachabilityTilde(const Eigen::Ref<const Eigen::VectorXf>& start,
                        const Eigen::Ref<const Eigen::VectorXf>& end,
                        const Eigen::Ref<const Eigen::VectorXf>& relative_subgoal,
                        DistanceKind kind, float eps, Eigen::Ref<Eigen::VectorXf> grad,
                        float floor) {
  const int d = static_cast<int>(relative_subgoal.size());
  // Fixed-capacity scratch on the stack: goal spaces are at most a few dimensions.
  constexpr int kMaxDim = 16;
  if (d > kMaxDim) throw Error("ReachabilityTilde: goal_dim above 16 is not supported");
  Eigen::Matrix<float, Eigen::Dynamic, 1, 0, kMaxDim, 1> diff(d), gn(d), gd(d);

  // Denominator ||g|| and numerator D(p', p + g) = ||p' - p - g||.
  float den = NormAndGradient(relative_subgoal, kind, gd);
  if (den < floor) {  // the floored denominator is a constant there
    den = floor;
    gd.setZero();
  }
  if (!(den >= eps)) {
    grad.setZero();
    return 0.0f;
  }
  diff = end - start - relative_subgoal;
  const float num = NormAndGradient(diff, kind, gn);
  // d(num)/dg = -gn; quotient rule.
  grad = (-gn * den - num * gd) / (den * den);
  return num / den;
}

}  // namespace brhpo
