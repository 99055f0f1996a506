// Internals of Sac (agent/sac/sac.h), exposed for the gradient-check tests and the benchmark.
// Not part of the public API: the layout may change.
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <memory>
#include <vector>

#include "agent/sac/adam.h"
#include "agent/sac/gaussian_policy.h"
#include "agent/sac/mlp.h"
#include "agent/sac/parallel_pair.h"
#include "agent/sac/sac.h"

namespace brhpo::detail {

class SacImpl {
 public:
  SacImpl(const SacConfig& config, Rng& init_rng);

  // Fills sample_next.eps then sample_cur.eps with standard normals from rng (column-major).
  void DrawNoise(Rng& rng);
  // The update. noise: draw the noise from it first (as DrawNoise; Sac::Update does, with the
  // draws overlapping the first forward pass); null: the noise is already in sample_next.eps /
  // sample_cur.eps. apply = false computes every loss and gradient (critic grads of L_Q, policy
  // grads of L_pi with the critics as they are) and changes no parameter, optimizer state or
  // counter: the gradient checks call it that way.
  SacUpdateStats Step(const Batch& batch, ActorExtraTerm* extra, bool apply, Rng* noise = nullptr);

  // Sum of the floating-point operations of every matrix product run so far (both threads).
  double TotalFlops() const;

  SacConfig config;
  PolicyShape shape;
  int in_policy = 0;  // obs_dim + goal_dim
  int in_critic = 0;  // obs_dim + goal_dim + action_dim
  int batch = 0;      // config.batch_size

  Mlp policy;
  std::array<Mlp, 2> critic;
  std::array<Mlp, 2> target;
  Adam policy_adam;
  std::array<Adam, 2> critic_adam;
  float log_alpha = 0;
  Adam alpha_adam;  // size 1
  int64_t updates = 0;

  std::unique_ptr<ParallelPair> pair;

  // Batched scratch (batch columns).
  PolicySample sample_next;            // policy at s' (main thread)
  PolicySample sample_cur;             // policy at s (worker, then main for the backward)
  std::array<MlpWork, 2> target_work;  // target critic j on [s'; g'; a'] (main thread)
  std::array<MlpWork, 2> critic_work;  // critic j on [s; g; a] (worker) then [s; g; a~] (j)
  Eigen::RowVectorXf y;                // TD target (B)
  float max_entropy = 0;  // H_max = sum_i log(2 h_i) of the action box (SacConfig::reward_max)
  float ValueBound(float reward_max, float alpha) const;  // Sac::ValueBound
  float value_capped = 0;                  // fraction of the last target's batch above Q_max
  std::array<Eigen::RowVectorXf, 2> q_pi;  // Q_j(s, a~) (B)
  std::array<Eigen::MatrixXf, 2> dq_da;    // dQ_j(s, a~)/da~ (A x B)
  std::array<float, 2> critic_loss{};      // per-critic mean squared TD error
  std::array<float, 2> q_sum{};            // per-critic sum of Q_j(s, a)
  Eigen::MatrixXf extra_grad;              // d extra / d a~ (A x B)

  // Batch-1 scratch.
  Eigen::VectorXf act_in;   // [obs; goal] (in_policy)
  Eigen::VectorXf act_out;  // network output (2A)
  Eigen::VectorXf act_eps;  // noise (A)
  std::vector<Eigen::VectorXf> act_scratch;
  Eigen::VectorXf q_in;   // [obs; goal; action] (in_critic)
  Eigen::VectorXf q_out;  // (1)
  std::vector<Eigen::VectorXf> q_scratch;

 private:
  // The phases of Step, in order (sac.cc has each one's equation).
  void TargetPhase(const Batch& batch, float alpha);
  void CurrentPhase(const Batch& batch, const std::atomic<bool>& noise_ready);
  void CriticForward(int j, const Batch& batch);
  void CriticPhase(int j, bool apply);
  void ActorPhase(const Batch& batch, float alpha, ActorExtraTerm* extra, SacUpdateStats* stats);
  void PolicyStep();
  void AlphaStep(SacUpdateStats* stats);
  void PolyakStep();
};

}  // namespace brhpo::detail
