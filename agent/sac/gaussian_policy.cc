#include "agent/sac/gaussian_policy.h"

#include <algorithm>
#include <cmath>

namespace brhpo::detail {

namespace {
constexpr float kHalfLog2Pi = 0.91893853320467274178f;  // log(2 pi) / 2
constexpr float kLog2 = 0.69314718055994530942f;

// tanh(u) and log(1 - tanh(u)^2) from one expm1 and one log, stable for any u: with
// e = exp(-2 |u|) - 1 in (-1, 0], tanh(|u|) = -e / (2 + e) and log(1 - tanh(u)^2) =
// 2 (log 2 - |u| - log(2 + e)), 2 + e in (1, 2].
inline void TanhAndLogOneMinusTanhSq(float u, float* t, float* log_1mt2) {
  const float au = std::abs(u);
  const float e = std::expm1(-2.0f * au);
  *t = std::copysign(-e / (2.0f + e), u);
  *log_1mt2 = 2.0f * (kLog2 - au - std::log(2.0f + e));
}
}  // namespace

PolicySample::PolicySample(const Mlp& net, int action_dim, int max_batch)
    : work(net, max_batch),
      eps(Eigen::MatrixXf::Zero(action_dim, max_batch)),
      log_std(Eigen::MatrixXf::Zero(action_dim, max_batch)),
      u(Eigen::MatrixXf::Zero(action_dim, max_batch)),
      t(Eigen::MatrixXf::Zero(action_dim, max_batch)),
      action(Eigen::MatrixXf::Zero(action_dim, max_batch)),
      log_prob(Eigen::RowVectorXf::Zero(max_batch)),
      action_grad(Eigen::MatrixXf::Zero(action_dim, max_batch)),
      log_prob_grad(Eigen::RowVectorXf::Zero(max_batch)) {}

void SampleForward(const Mlp& net, const PolicyShape& shape, PolicySample& s, int batch) {
  Forward(net, s.work, batch);
  SampleFromOutput(shape, s, batch);
}

void SampleFromOutput(const PolicyShape& shape, PolicySample& s, int batch) {
  const Eigen::MatrixXf& out = s.work.output();
  const int a_dim = shape.action_dim;
  float log_half_sum = 0;
  for (int i = 0; i < a_dim; ++i) log_half_sum += std::log(shape.half_range[i]);
  for (int b = 0; b < batch; ++b) {
    float lp = -log_half_sum - kHalfLog2Pi * a_dim;
    for (int i = 0; i < a_dim; ++i) {
      const float mu = out(i, b);
      const float ls = std::clamp(out(a_dim + i, b), shape.log_std_min, shape.log_std_max);
      const float e = s.eps(i, b);
      const float u = mu + std::exp(ls) * e;
      float t, log_1mt2;
      TanhAndLogOneMinusTanhSq(u, &t, &log_1mt2);
      s.log_std(i, b) = ls;
      s.u(i, b) = u;
      s.t(i, b) = t;
      s.action(i, b) = shape.center[i] + shape.half_range[i] * t;
      lp += -0.5f * e * e - ls - log_1mt2;
    }
    s.log_prob[b] = lp;
  }
}

void SampleBackward(Mlp& net, const PolicyShape& shape, PolicySample& s, int batch, bool input_grad,
                    ParallelPair* pair, MlpWork* helper) {
  const Eigen::MatrixXf& out = s.work.output();
  Eigen::MatrixXf& g = s.work.output_grad();
  const int a_dim = shape.action_dim;
  for (int b = 0; b < batch; ++b) {
    const float w = s.log_prob_grad[b];
    for (int i = 0; i < a_dim; ++i) {
      const float t = s.t(i, b);
      // dL/du: through a = c + h tanh(u), and through -log(1 - tanh(u)^2) (derivative 2 t).
      const float du = s.action_grad(i, b) * shape.half_range[i] * (1.0f - t * t) + w * 2.0f * t;
      g(i, b) = du;
      // dL/dlog_std: u depends on it through std * eps; log pi has an explicit -log_std.
      const float raw = out(a_dim + i, b);
      const bool inside = raw > shape.log_std_min && raw < shape.log_std_max;
      g(a_dim + i, b) = inside ? du * std::exp(s.log_std(i, b)) * s.eps(i, b) - w : 0.0f;
    }
  }
  Backward(net, s.work, batch, /*param_grads=*/true, input_grad, pair, helper);
}

void ActionFromOutput(const PolicyShape& shape, const Eigen::Ref<const Eigen::VectorXf>& out,
                      bool deterministic, const Eigen::Ref<const Eigen::VectorXf>& eps,
                      Eigen::Ref<Eigen::VectorXf> action) {
  const int a_dim = shape.action_dim;
  for (int i = 0; i < a_dim; ++i) {
    float u = out[i];
    if (!deterministic) {
      const float ls = std::clamp(out[a_dim + i], shape.log_std_min, shape.log_std_max);
      u += std::exp(ls) * eps[i];
    }
    action[i] = shape.center[i] + shape.half_range[i] * std::tanh(u);
  }
}

}  // namespace brhpo::detail
