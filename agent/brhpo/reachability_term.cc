#include "agent/brhpo/reachability_term.h"

#include <utility>

namespace brhpo {

ReachabilityTerm::ReachabilityTerm(float lambda1, DistanceKind kind, float eps, int goal_dim,
                                   Eigen::VectorXf center, Eigen::VectorXf half, float floor)
    : lambda1_(lambda1),
      kind_(kind),
      eps_(eps),
      floor_(floor),
      goal_dim_(goal_dim),
      center_(std::move(center)),
      half_(std::move(half)),
      g_(goal_dim) {}

float ReachabilityTerm::Evaluate(const Eigen::MatrixXf& actions, const Batch& batch,
                                 Eigen::MatrixXf* grad) {
  const int n = static_cast<int>(actions.cols());
  const float w = lambda1_ / static_cast<float>(n);
  const bool normalized = half_.size() == goal_dim_;
  float sum = 0.0f;
  for (int b = 0; b < n; ++b) {
    if (normalized) {
      g_ = center_ + half_.cwiseProduct(actions.col(b));
    } else {
      g_ = actions.col(b);
    }
    sum += ReachabilityTilde(batch.extra.col(b).head(goal_dim_),
                             batch.extra.col(b).segment(goal_dim_, goal_dim_), g_, kind_, eps_,
                             grad->col(b), floor_);
    if (normalized) grad->col(b) = grad->col(b).cwiseProduct(half_);
  }
  *grad *= w;
  return w * sum;
}

}  // namespace brhpo
