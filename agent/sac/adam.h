// Adam with bias correction (Kingma & Ba), in PyTorch's arithmetic:
//   t += 1;  m = b1 m + (1 - b1) g;  v = b2 v + (1 - b2) g^2
//   p -= (lr / (1 - b1^t)) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
// over one flat parameter array. BeginStep() advances t once; Apply() may then be called on
// disjoint index ranges (e.g. two halves on two threads) with identical results.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace brhpo::detail {

class Adam {
 public:
  Adam() = default;
  Adam(int64_t size, float lr, float beta1, float beta2, float eps);

  // One whole step on params with grads (both of size()).
  void Step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grads) {
    BeginStep();
    Apply(params, grads, 0, size());
  }
  void BeginStep();
  void Apply(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grads,
             int64_t begin, int64_t end);

  int64_t size() const { return m_.size(); }
  int64_t step() const { return step_; }
  float lr() const { return lr_; }
  Eigen::VectorXf& m() { return m_; }  // first moments (size)
  Eigen::VectorXf& v() { return v_; }  // second moments (size)
  const Eigen::VectorXf& m() const { return m_; }
  const Eigen::VectorXf& v() const { return v_; }
  void set_step(int64_t step) { step_ = step; }

 private:
  float lr_ = 0, beta1_ = 0.9f, beta2_ = 0.999f, eps_ = 1e-8f;
  int64_t step_ = 0;        // steps taken (t)
  float step_size_ = 0;     // lr / (1 - b1^t) of the current step
  float inv_sqrt_bc2_ = 0;  // 1 / sqrt(1 - b2^t) of the current step
  Eigen::VectorXf m_;       // (size)
  Eigen::VectorXf v_;       // (size)
};

}  // namespace brhpo::detail
