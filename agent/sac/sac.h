// Soft actor-critic (SAC) on Eigen, float32, exactly as docs/algorithm.md ("SAC, both levels")
// has it: twin Q critics with Polyak-averaged target copies, a tanh-squashed Gaussian policy,
// Adam, and optional automatic entropy tuning. Used for both BrHPO levels and the flat baseline.
//
// Networks see the concatenation [obs; goal] (policy) and [obs; goal; action] (critics), with
// actions in env units: the policy's tanh output u in (-1, 1) is mapped to the env's box as
// a = center + half_range * u (center = (high + low) / 2, half_range = (high - low) / 2).
//
// One Update (column-per-sample batch of B transitions, noise drawn from the caller's Rng):
//   critic  (Eq. SAC-Q):  a' ~ pi(.|s'),
//           y = r + gamma * mask * (min_j Q'_j(s', a') - alpha log pi(a'|s'))
//           L_Q = sum_j mean_b (Q_j(s, a) - y)^2           -> one Adam step on both critics
//   actor   (Eq. SAC-pi): a~ ~ pi(.|s) reparameterized,
//           L_pi = mean_b (alpha log pi(a~|s) - min_j Q_j(s, a~)) + extra(a~)   -> Adam step
//           (critics already updated in this step; their weights get no gradient from L_pi)
//   alpha   (auto only):  L_alpha = -log_alpha * mean_b (log pi(a~|s) + target_entropy)
//   target  every target_update_interval updates: theta' <- tau theta + (1 - tau) theta'
//
// Allocation: every buffer is sized in the constructor; Act and Update allocate nothing (tested
// with a counting allocator). Threads: with config.threads == 2 a persistent worker thread (made
// once, in the constructor) runs the second critic's forward/backward and half of the policy work
// while the calling thread does the rest; results are bit-identical to threads == 1.
// Not thread-safe: one Sac is used from one thread at a time (Act and Update share scratch).
// Determinism: the same config, init Rng state, batches and update Rng states give bit-identical
// weights and outputs.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agent/sac/batch.h"
#include "agent/sac/checkpoint.h"
#include "common/rng.h"

namespace brhpo {

struct SacConfig {
  int obs_dim = 0;                       // observation size (>= 1)
  int goal_dim = 0;                      // goal size (>= 0; 0 = not goal-conditioned)
  int action_dim = 0;                    // action size (>= 1)
  std::vector<int> hidden = {256, 256};  // ReLU hidden layer widths, policy and critics (paper)
  int batch_size = 128;                  // samples per Update (paper)
  float gamma = 0.99f;                   // discount per transition (paper, both levels)
  float tau = 0.005f;                    // Polyak factor of the target update (paper)
  int target_update_interval = 2;        // updates between target updates (paper: every second)
  float critic_lr = 1e-3f;               // Adam learning rate of both critics (paper)
  float policy_lr = 1e-4f;               // Adam learning rate of the policy (paper)
  float alpha = 0.2f;                    // entropy temperature; initial value when auto_entropy
  bool auto_entropy = false;             // tune alpha towards target_entropy (paper: per task)
  float alpha_lr = 3e-4f;                // Adam learning rate of log alpha (paper)
  std::optional<float> target_entropy;   // unset = -action_dim (paper)
  // When set, no reward exceeds it, and the bootstrapped value min_j Q'_j(s', a') in the critic
  // target is capped at the most any policy in the action box could earn from there:
  //   Q_max = (reward_max + gamma * alpha * H_max) / (1 - gamma),
  // H_max = sum_i log(2 h_i), the entropy of the uniform policy on the box (h_i its half-widths,
  // the units log pi is in). Like HER's target clipping to [-1/(1 - gamma), 0]: an overestimated
  // critic cannot lift itself above what the rewards allow. Unset: no cap (the paper).
  std::optional<float> reward_max;
  float log_std_min = -20.0f;  // log-std clamp (paper)
  float log_std_max = 2.0f;
  // Env action box (action_dim each); both empty means [-1, 1]^action_dim. high > low.
  Eigen::VectorXf action_low;
  Eigen::VectorXf action_high;
  float adam_beta1 = 0.9f;  // Adam defaults (PyTorch's)
  float adam_beta2 = 0.999f;
  float adam_eps = 1e-8f;
  int threads = 2;  // 1, or 2 to run half the update on a persistent worker

  // Throws brhpo::Error naming the first bad field.
  void Validate() const;
  float ResolvedTargetEntropy() const {
    return target_entropy ? *target_entropy : -static_cast<float>(action_dim);
  }
};

// What one Update did (losses of the batch before the step).
struct SacUpdateStats {
  float critic_loss = 0;   // L_Q: sum over the two critics of the mean squared TD error
  float actor_loss = 0;    // L_pi including the extra term
  float extra_term = 0;    // the extra term's value alone (0 without one)
  float alpha = 0;         // temperature used in this update
  float alpha_loss = 0;    // L_alpha (0 unless auto_entropy)
  float entropy = 0;       // -mean log pi(a~|s) of the policy sample
  float mean_q = 0;        // mean over the batch and both critics of Q_j(s, a)
  float value_capped = 0;  // fraction of the batch whose min_j Q'_j was above Q_max (reward_max)
  // Mean over the batch of the per-sample norms ||d min_j Q_j / da~|| and ||d extra / da~|| * B
  // (the extra term's pull on one sample, undoing its 1/B), in the SAC's action units.
  float q_grad_norm = 0;
  float extra_grad_norm = 0;
};

// An extra differentiable term of the actor loss, evaluated on the policy's reparameterized
// sample of the current batch (BrHPO's lambda1 * R-tilde). The gradient it writes flows back
// through the tanh squashing and the policy network.
class ActorExtraTerm {
 public:
  virtual ~ActorExtraTerm() = default;
  // actions: the sampled actions a~ (action_dim x B, env units), batch: the batch being trained
  // (its `extra` rows carry whatever per-sample data the term needs). Returns the term's value
  // (a scalar added to L_pi as is: include any weight and the 1/B of a mean yourself) and writes
  // d(value)/d(actions) into *grad (already sized action_dim x B; overwrite every entry).
  // Must not allocate (it runs every update).
  virtual float Evaluate(const Eigen::MatrixXf& actions, const Batch& batch,
                         Eigen::MatrixXf* grad) = 0;
};

namespace detail {
class SacImpl;  // agent/sac/detail_sac.h
}

class Sac {
 public:
  // Validates the config (brhpo::Error on a bad field) and builds the networks: Xavier-uniform
  // weights and zero biases drawn from init_rng; targets start as copies of the critics.
  Sac(const SacConfig& config, Rng& init_rng);
  ~Sac();
  Sac(Sac&&) noexcept;
  Sac& operator=(Sac&&) noexcept;

  // One action for one observation (batch 1), env units, written into action (action_dim).
  // deterministic: center + half_range * tanh(mean); otherwise a reparameterized sample with a
  // standard-normal draw from rng. Allocates nothing. Sizes are checked (brhpo::Error).
  void Act(const Eigen::Ref<const Eigen::VectorXf>& obs,
           const Eigen::Ref<const Eigen::VectorXf>& goal, bool deterministic, Rng& rng,
           Eigen::Ref<Eigen::VectorXf> action);

  // One SAC update on a batch of exactly config().batch_size samples (see the file comment).
  // extra, when given, adds its term to the actor loss. Noise comes from rng. Allocates nothing.
  SacUpdateStats Update(const Batch& batch, Rng& rng, ActorExtraTerm* extra = nullptr);

  // min_j Q_j(obs, goal, action) for one sample (for evaluation and logging; not a hot path).
  float QValue(const Eigen::Ref<const Eigen::VectorXf>& obs,
               const Eigen::Ref<const Eigen::VectorXf>& goal,
               const Eigen::Ref<const Eigen::VectorXf>& action);

  const SacConfig& config() const;
  float alpha() const;  // current temperature
  // The most any policy in the action box can be worth, from any state, when no reward exceeds
  // reward_max and the temperature is alpha: (reward_max + gamma * alpha * H_max) / (1 - gamma),
  // SacConfig::reward_max's Q_max. A mean Q above it means the critic has diverged.
  float ValueBound(float reward_max, float alpha) const;
  int64_t update_count() const;  // Updates done so far
  // With threads == 2: the update's tasks offered to the worker thread so far, and those the
  // calling thread ran itself because the worker had not claimed them in time (both 0 with one
  // thread). `brhpo bench train` reports the share.
  struct HandOffs {
    int64_t offered = 0;
    int64_t run_by_caller = 0;
  };
  HandOffs hand_offs() const;

  // Stores everything a resumed run needs in sections "<prefix>/config", "<prefix>/policy",
  // "<prefix>/critic1", "<prefix>/critic2", "<prefix>/target1", "<prefix>/target2" (weights and
  // Adam moments and step counts) and "<prefix>/state" (log alpha, its Adam state, counters).
  void Save(Checkpoint* checkpoint, const std::string& prefix = "sac") const;
  // Restores from Save's sections. Checks the stored config sizes against this agent and every
  // section's length before changing anything; throws brhpo::Error naming the file, the section
  // and the mismatch (e.g. "sac/config: obs_dim is 29 in the file, 30 in this agent").
  void Load(const Checkpoint& checkpoint, const std::string& prefix = "sac");

  // Internals, for the gradient-check tests and the benchmark.
  detail::SacImpl& impl() { return *impl_; }
  const detail::SacImpl& impl() const { return *impl_; }

 private:
  std::unique_ptr<detail::SacImpl> impl_;
};

}  // namespace brhpo
