#include "agent/sac/adam.h"

#include <cmath>

namespace brhpo::detail {

Adam::Adam(int64_t size, float lr, float beta1, float beta2, float eps)
    : lr_(lr),
      beta1_(beta1),
      beta2_(beta2),
      eps_(eps),
      m_(Eigen::VectorXf::Zero(size)),
      v_(Eigen::VectorXf::Zero(size)) {}

void Adam::BeginStep() {
  ++step_;
  const double bc1 = 1.0 - std::pow(static_cast<double>(beta1_), static_cast<double>(step_));
  const double bc2 = 1.0 - std::pow(static_cast<double>(beta2_), static_cast<double>(step_));
  step_size_ = static_cast<float>(lr_ / bc1);
  inv_sqrt_bc2_ = static_cast<float>(1.0 / std::sqrt(bc2));
}

void Adam::Apply(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grads,
                 int64_t begin, int64_t end) {
  const int64_t n = end - begin;
  auto p = params.segment(begin, n).array();
  auto g = grads.segment(begin, n).array();
  auto m = m_.segment(begin, n).array();
  auto v = v_.segment(begin, n).array();
  m = beta1_ * m + (1.0f - beta1_) * g;
  v = beta2_ * v + (1.0f - beta2_) * g.square();
  p -= step_size_ * m / (v.sqrt() * inv_sqrt_bc2_ + eps_);
}

}  // namespace brhpo::detail
