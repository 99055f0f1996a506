// The tanh-squashed Gaussian policy of SAC, on top of an Mlp with 2 * action_dim outputs
// (rows 0..A-1: mean mu, rows A..2A-1: raw log-std).
//
// For a sample with standard-normal noise eps (reparameterization):
//   log_std = clamp(raw, log_std_min, log_std_max),  std = exp(log_std)
//   u = mu + std * eps,  t = tanh(u),  a = center + half_range * t      (env units)
//   log pi(a) = sum_i [ -eps_i^2 / 2 - log_std_i - log(2 pi) / 2 - log(half_range_i)
//                       - log(1 - t_i^2) ]
// with log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2 u)) evaluated stably. The log-std clamp
// passes no gradient outside [log_std_min, log_std_max]. The deterministic action is
// center + half_range * tanh(mu).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "agent/sac/mlp.h"

namespace brhpo::detail {

class ParallelPair;

struct PolicyShape {
  int action_dim = 0;
  Eigen::VectorXf center;      // (high + low) / 2 (action_dim)
  Eigen::VectorXf half_range;  // (high - low) / 2 (action_dim), > 0
  float log_std_min = -20.0f;
  float log_std_max = 2.0f;
};

// One batched sample of the policy: activations, noise, intermediate values and gradients.
struct PolicySample {
  PolicySample() = default;
  PolicySample(const Mlp& net, int action_dim, int max_batch);

  MlpWork work;                      // the network's activations; fill work.input() = [obs; goal]
  Eigen::MatrixXf eps;               // standard-normal noise (A x B), filled by the caller
  Eigen::MatrixXf log_std;           // clamped log-std (A x B)
  Eigen::MatrixXf u;                 // pre-tanh sample (A x B)
  Eigen::MatrixXf t;                 // tanh(u) (A x B)
  Eigen::MatrixXf action;            // env units (A x B)
  Eigen::RowVectorXf log_prob;       // log pi(a | s) (B)
  Eigen::MatrixXf action_grad;       // dLoss/d action (A x B), set before SampleBackward
  Eigen::RowVectorXf log_prob_grad;  // dLoss/d log_prob (B), set before SampleBackward
};

// Forward pass and sample for the first `batch` columns of s->work.input() and s->eps.
void SampleForward(const Mlp& net, const PolicyShape& shape, PolicySample& s, int batch);
// The sample part alone, after Forward(net, s.work, batch) (SampleForward = both).
void SampleFromOutput(const PolicyShape& shape, PolicySample& s, int batch);

// Gradient of Loss(action, log_prob) with respect to the network's parameters (overwrites
// net.grads()), from s.action_grad and s.log_prob_grad. pair/helper: see Backward in mlp.h.
void SampleBackward(Mlp& net, const PolicyShape& shape, PolicySample& s, int batch,
                    bool input_grad = false, ParallelPair* pair = nullptr,
                    MlpWork* helper = nullptr);

// Batch-1 action: out (2A) is the network output for one input; writes the env-unit action.
// deterministic uses the mean; otherwise eps (A) is the standard-normal noise.
void ActionFromOutput(const PolicyShape& shape, const Eigen::Ref<const Eigen::VectorXf>& out,
                      bool deterministic, const Eigen::Ref<const Eigen::VectorXf>& eps,
                      Eigen::Ref<Eigen::VectorXf> action);

}  // namespace brhpo::detail
