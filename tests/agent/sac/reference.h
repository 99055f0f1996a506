// Double-precision reference implementations of the networks and the SAC losses, written
// independently of agent/sac (plain loops over the documented parameter layout), for the
// finite-difference gradient checks and the golden loss values.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <vector>

#include "agent/sac/detail_sac.h"

namespace brhpo::testing {

// Forward of an MLP with the layout of detail::Mlp (per layer: W column-major, then b).
inline Eigen::MatrixXd RefForward(const std::vector<int>& dims, const Eigen::VectorXd& p,
                                  const Eigen::MatrixXd& x) {
  Eigen::MatrixXd h = x;
  int64_t off = 0;
  const int layers = static_cast<int>(dims.size()) - 1;
  for (int l = 0; l < layers; ++l) {
    const int in = dims[l], out = dims[l + 1];
    Eigen::MatrixXd z(out, h.cols());
    for (int c = 0; c < h.cols(); ++c) {
      for (int r = 0; r < out; ++r) {
        double s = p[off + static_cast<int64_t>(in) * out + r];  // bias
        for (int k = 0; k < in; ++k) s += p[off + static_cast<int64_t>(k) * out + r] * h(k, c);
        z(r, c) = (l + 1 < layers) ? std::max(s, 0.0) : s;
      }
    }
    off += static_cast<int64_t>(in) * out + out;
    h = z;
  }
  return h;
}

struct RefSample {
  Eigen::MatrixXd action;       // (A x B) env units
  Eigen::RowVectorXd log_prob;  // (B)
};

// The tanh-Gaussian sample, straight from the density formula with the change of variables.
inline RefSample RefPolicy(const detail::Mlp& net, const Eigen::VectorXd& p,
                           const detail::PolicyShape& shape, const Eigen::MatrixXd& x,
                           const Eigen::MatrixXd& eps) {
  const Eigen::MatrixXd out = RefForward(net.dims(), p, x);
  const int a = shape.action_dim;
  RefSample s{Eigen::MatrixXd(a, x.cols()), Eigen::RowVectorXd(x.cols())};
  for (int b = 0; b < x.cols(); ++b) {
    double lp = 0;
    for (int i = 0; i < a; ++i) {
      const double mu = out(i, b);
      const double ls =
          std::min(std::max(out(a + i, b), double(shape.log_std_min)), double(shape.log_std_max));
      const double sd = std::exp(ls);
      const double u = mu + sd * eps(i, b);
      const double t = std::tanh(u);
      const double h = shape.half_range[i];
      s.action(i, b) = shape.center[i] + h * t;
      // log N(u; mu, sd) - log |da/du|
      const double z = (u - mu) / sd;
      lp += -0.5 * z * z - std::log(sd) - 0.5 * std::log(2 * M_PI) - std::log(h * (1 - t * t));
    }
    s.log_prob[b] = lp;
  }
  return s;
}

// All parameters of the SAC networks in double, so a test can perturb one of them.
struct RefParams {
  Eigen::VectorXd policy, critic[2], target[2];
  double alpha = 0.2;

  explicit RefParams(const detail::SacImpl& m)
      : policy(m.policy.params().cast<double>()),
        critic{m.critic[0].params().cast<double>(), m.critic[1].params().cast<double>()},
        target{m.target[0].params().cast<double>(), m.target[1].params().cast<double>()},
        alpha(std::exp(double(m.log_alpha))) {}
};

inline Eigen::MatrixXd Stack(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b,
                             const Eigen::MatrixXd& c) {
  Eigen::MatrixXd s(a.rows() + b.rows() + c.rows(), a.cols());
  s << a.cast<double>(), b.cast<double>(), c;
  return s;
}

// L_Q = sum_j mean_b (Q_j(s, a) - y)^2 with y from the targets and the policy at s'.
inline double RefCriticLoss(const detail::SacImpl& m, const RefParams& p, const Batch& batch) {
  Eigen::MatrixXd xn(m.in_policy, batch.size());
  xn << batch.next_obs.cast<double>(), batch.next_goal.cast<double>();
  const RefSample next =
      RefPolicy(m.policy, p.policy, m.shape, xn, m.sample_next.eps.cast<double>());
  const Eigen::MatrixXd in_next = Stack(batch.next_obs, batch.next_goal, next.action);
  const Eigen::MatrixXd q1n = RefForward(m.target[0].dims(), p.target[0], in_next);
  const Eigen::MatrixXd q2n = RefForward(m.target[1].dims(), p.target[1], in_next);
  const Eigen::MatrixXd in = Stack(batch.obs, batch.goal, batch.action.cast<double>());
  double loss = 0;
  for (int j = 0; j < 2; ++j) {
    const Eigen::MatrixXd q = RefForward(m.critic[j].dims(), p.critic[j], in);
    for (int b = 0; b < batch.size(); ++b) {
      const double y =
          batch.reward[b] + m.config.gamma * batch.mask[b] *
                                (std::min(q1n(0, b), q2n(0, b)) - p.alpha * next.log_prob[b]);
      loss += (q(0, b) - y) * (q(0, b) - y) / batch.size();
    }
  }
  return loss;
}

// L_pi = mean_b (alpha log pi(a~|s) - min_j Q_j(s, a~)) + extra(a~).
inline double RefActorLoss(const detail::SacImpl& m, const RefParams& p, const Batch& batch,
                           const std::function<double(const Eigen::MatrixXd&)>& extra) {
  Eigen::MatrixXd x(m.in_policy, batch.size());
  x << batch.obs.cast<double>(), batch.goal.cast<double>();
  const RefSample s = RefPolicy(m.policy, p.policy, m.shape, x, m.sample_cur.eps.cast<double>());
  const Eigen::MatrixXd in = Stack(batch.obs, batch.goal, s.action);
  const Eigen::MatrixXd q1 = RefForward(m.critic[0].dims(), p.critic[0], in);
  const Eigen::MatrixXd q2 = RefForward(m.critic[1].dims(), p.critic[1], in);
  double loss = 0;
  for (int b = 0; b < batch.size(); ++b) {
    loss += (p.alpha * s.log_prob[b] - std::min(q1(0, b), q2(0, b))) / batch.size();
  }
  if (extra) loss += extra(s.action);
  return loss;
}

}  // namespace brhpo::testing
