// SAC: construction, batch-1 action selection and the update, top to bottom
// (docs/algorithm.md, "SAC, both levels"; the equations are in sac.h's file comment).
#include "agent/sac/sac.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "agent/sac/detail_sac.h"
#include "common/error.h"

namespace brhpo {

namespace {
[[noreturn]] void ConfigError(const std::string& field, const std::string& message) {
  throw Error(Location{"", 0, 0, "SacConfig." + field}, message);
}
}  // namespace

void SacConfig::Validate() const {
  if (obs_dim < 1) ConfigError("obs_dim", "must be >= 1, got " + std::to_string(obs_dim));
  if (goal_dim < 0) ConfigError("goal_dim", "must be >= 0, got " + std::to_string(goal_dim));
  if (action_dim < 1) ConfigError("action_dim", "must be >= 1, got " + std::to_string(action_dim));
  for (int h : hidden) {
    if (h < 1) ConfigError("hidden", "every width must be >= 1, got " + std::to_string(h));
  }
  if (batch_size < 1) ConfigError("batch_size", "must be >= 1, got " + std::to_string(batch_size));
  if (!(gamma >= 0 && gamma <= 1)) ConfigError("gamma", "must be in [0, 1]");
  if (!(tau > 0 && tau <= 1)) ConfigError("tau", "must be in (0, 1]");
  if (target_update_interval < 1) ConfigError("target_update_interval", "must be >= 1");
  if (!(critic_lr > 0)) ConfigError("critic_lr", "must be > 0");
  if (!(policy_lr > 0)) ConfigError("policy_lr", "must be > 0");
  if (!(alpha > 0)) ConfigError("alpha", "must be > 0 (it is also log alpha's starting point)");
  if (!(alpha_lr > 0)) ConfigError("alpha_lr", "must be > 0");
  if (!(log_std_min < log_std_max)) ConfigError("log_std_min", "must be < log_std_max");
  if (reward_max && !std::isfinite(*reward_max)) ConfigError("reward_max", "must be finite");
  if (reward_max && !(gamma < 1)) {
    ConfigError("reward_max", "needs gamma < 1 (the value cap divides by 1 - gamma)");
  }
  if (action_low.size() != action_high.size()) {
    ConfigError("action_low", "action_low and action_high must both be empty or both be set");
  }
  if (action_low.size() != 0) {
    if (action_low.size() != action_dim) {
      ConfigError("action_low", "has " + std::to_string(action_low.size()) +
                                    " entries, action_dim is " + std::to_string(action_dim));
    }
    for (int i = 0; i < action_dim; ++i) {
      if (!(action_high[i] > action_low[i])) {
        ConfigError("action_high", "entry " + std::to_string(i) + " must exceed action_low");
      }
    }
  }
  if (threads != 1 && threads != 2) ConfigError("threads", "must be 1 or 2");
}

namespace detail {

SacImpl::SacImpl(const SacConfig& cfg, Rng& init_rng) : config(cfg) {
  config.Validate();
  const int a_dim = config.action_dim;
  in_policy = config.obs_dim + config.goal_dim;
  in_critic = in_policy + a_dim;
  batch = config.batch_size;

  // The action box: tanh output u in (-1, 1) maps to center + half_range * u.
  shape.action_dim = a_dim;
  shape.log_std_min = config.log_std_min;
  shape.log_std_max = config.log_std_max;
  if (config.action_low.size() == 0) {
    shape.center = Eigen::VectorXf::Zero(a_dim);
    shape.half_range = Eigen::VectorXf::Ones(a_dim);
  } else {
    shape.center = 0.5f * (config.action_high + config.action_low);
    shape.half_range = 0.5f * (config.action_high - config.action_low);
  }
  max_entropy = (2.0f * shape.half_range.array()).log().sum();

  // Networks: Xavier-uniform weights, zero biases, in the order policy, critic 1, critic 2;
  // the targets start as copies of the critics.
  policy = Mlp(in_policy, config.hidden, 2 * a_dim);
  policy.InitXavier(init_rng);
  for (int j = 0; j < 2; ++j) {
    critic[j] = Mlp(in_critic, config.hidden, 1);
    critic[j].InitXavier(init_rng);
    target[j] = critic[j];
    critic_adam[j] = Adam(critic[j].num_params(), config.critic_lr, config.adam_beta1,
                          config.adam_beta2, config.adam_eps);
  }
  policy_adam = Adam(policy.num_params(), config.policy_lr, config.adam_beta1, config.adam_beta2,
                     config.adam_eps);
  log_alpha = std::log(config.alpha);
  alpha_adam = Adam(1, config.alpha_lr, config.adam_beta1, config.adam_beta2, config.adam_eps);
  pair = std::make_unique<ParallelPair>(config.threads);

  // Scratch for batched updates.
  sample_next = PolicySample(policy, a_dim, batch);
  sample_cur = PolicySample(policy, a_dim, batch);
  for (int j = 0; j < 2; ++j) {
    target_work[j] = MlpWork(target[j], batch);
    critic_work[j] = MlpWork(critic[j], batch);
    q_pi[j] = Eigen::RowVectorXf::Zero(batch);
    dq_da[j] = Eigen::MatrixXf::Zero(a_dim, batch);
  }
  y = Eigen::RowVectorXf::Zero(batch);
  extra_grad = Eigen::MatrixXf::Zero(a_dim, batch);

  // Scratch for batch-1 calls.
  act_in = Eigen::VectorXf::Zero(in_policy);
  act_out = Eigen::VectorXf::Zero(2 * a_dim);
  act_eps = Eigen::VectorXf::Zero(a_dim);
  act_scratch = MakeScratch(policy);
  q_in = Eigen::VectorXf::Zero(in_critic);
  q_out = Eigen::VectorXf::Zero(1);
  q_scratch = MakeScratch(critic[0]);
}

void SacImpl::DrawNoise(Rng& rng) {
  for (Eigen::MatrixXf* eps : {&sample_next.eps, &sample_cur.eps}) {
    float* e = eps->data();
    for (int64_t i = 0; i < eps->size(); ++i) e[i] = static_cast<float>(rng.Normal());
  }
}

double SacImpl::TotalFlops() const {
  double f = sample_next.work.ws.flops + sample_cur.work.ws.flops;
  for (int j = 0; j < 2; ++j) f += target_work[j].ws.flops + critic_work[j].ws.flops;
  return f;
}

// Critic j's value at the batch's (s, a), before its step: Q_j(s, a) in critic_work[j].
void SacImpl::CriticForward(int j, const Batch& b) {
  const int o = config.obs_dim, g = config.goal_dim, a_dim = config.action_dim;
  Eigen::MatrixXf& in = critic_work[j].input();
  in.topRows(o) = b.obs;
  in.middleRows(o, g) = b.goal;
  in.bottomRows(a_dim) = b.action;
  Forward(critic[j], critic_work[j], batch);
}

// Phase 2, critic j on thread j (after CriticForward(j) in phase 1): its TD loss
//   L_Qj = mean_b (Q_j(s, a) - y)^2,
// gradient and Adam step, then its value Q_j(s, a~) and action gradient dQ_j/da~ at the
// policy's sample, for the actor loss.
void SacImpl::CriticPhase(int j, bool apply) {
  const int a_dim = config.action_dim;
  MlpWork& w = critic_work[j];

  // L_Qj = mean_b (Q_j(s, a) - y)^2, dL/dQ_j = 2 (Q_j - y) / B.
  const auto q = w.output().row(0);
  const auto diff = (q - y).array();
  critic_loss[j] = diff.square().sum() / batch;
  q_sum[j] = q.sum();
  w.output_grad().row(0) = (2.0f / batch) * diff.matrix();
  Backward(critic[j], w, batch, /*param_grads=*/true, /*input_grad=*/false);
  if (apply) critic_adam[j].Step(critic[j].params(), critic[j].grads());

  // Q_j(s, a~) and dQ_j/da~ (the critic's weights get no gradient from the actor loss).
  w.input().bottomRows(a_dim) = sample_cur.action;
  Forward(critic[j], w, batch);
  q_pi[j] = w.output().row(0);
  w.output_grad().row(0).setOnes();
  Backward(critic[j], w, batch, /*param_grads=*/false, /*input_grad=*/true, nullptr, nullptr,
           /*input_grad_from=*/in_policy);
  dq_da[j] = w.input_grad().bottomRows(a_dim);
}

// ---- The update's phases, in the order Step runs them ----------------------------------
// Phase 1 runs as two halves at once (TargetPhase on the calling thread, CurrentPhase on the
// worker), phase 2 as one critic per thread; the rest on the calling thread, with the policy's
// Adam step and the Polyak step split over both.

// Phase 1, calling thread. The critic target, with a' ~ pi(.|s'):
//   y = r + gamma * mask * (min_j Q'_j(s', a') - alpha log pi(a'|s')).
float SacImpl::ValueBound(float reward_max, float alpha) const {
  return (reward_max + config.gamma * alpha * max_entropy) / (1.0f - config.gamma);
}

void SacImpl::TargetPhase(const Batch& b, float alpha) {
  const int o = config.obs_dim, g = config.goal_dim;
  Eigen::MatrixXf& in = sample_next.work.input();
  in.topRows(o) = b.next_obs;
  in.bottomRows(g) = b.next_goal;
  SampleForward(policy, shape, sample_next, batch);
  for (int j = 0; j < 2; ++j) {
    Eigen::MatrixXf& tin = target_work[j].input();
    tin.topRows(o) = b.next_obs;
    tin.middleRows(o, g) = b.next_goal;
    tin.bottomRows(config.action_dim) = sample_next.action;
    Forward(target[j], target_work[j], batch);
  }
  // y holds min_j Q'_j first, capped at Q_max when reward_max is set (SacConfig::reward_max),
  // then the target itself.
  y = target_work[0].output().row(0).cwiseMin(target_work[1].output().row(0));
  value_capped = 0.0f;
  if (config.reward_max) {
    const float q_max = ValueBound(*config.reward_max, alpha);
    value_capped = static_cast<float>((y.array() > q_max).count()) / static_cast<float>(batch);
    y = y.cwiseMin(q_max);
  }
  y = (b.reward.array() +
       config.gamma * b.mask.array() * (y.array() - alpha * sample_next.log_prob.array()))
          .matrix();
}

// Phase 1, worker. What needs no y: the policy sample a~ ~ pi(.|s) for the actor loss (its
// noise must be drawn first: waits for noise_ready) and both critics' Q_j(s, a) for the critic
// loss.
void SacImpl::CurrentPhase(const Batch& b, const std::atomic<bool>& noise_ready) {
  const int o = config.obs_dim, g = config.goal_dim;
  Eigen::MatrixXf& in = sample_cur.work.input();
  in.topRows(o) = b.obs;
  in.bottomRows(g) = b.goal;
  Forward(policy, sample_cur.work, batch);
  noise_ready.wait(false, std::memory_order_acquire);
  SampleFromOutput(shape, sample_cur, batch);
  CriticForward(0, b);
  CriticForward(1, b);
}

// Phase 3. The actor loss and its gradient through the policy (the critics, already stepped,
// get none):
//   L_pi = mean_b (alpha log pi(a~|s) - min_j Q_j(s, a~)) + extra(a~).
void SacImpl::ActorPhase(const Batch& b, float alpha, ActorExtraTerm* extra,
                         SacUpdateStats* stats) {
  const float inv_b = 1.0f / batch;
  float loss = 0;
  float q_grad_sum = 0;
  for (int s = 0; s < batch; ++s) {
    const int j = q_pi[0][s] <= q_pi[1][s] ? 0 : 1;
    loss += alpha * sample_cur.log_prob[s] - q_pi[j][s];
    sample_cur.action_grad.col(s) = -inv_b * dq_da[j].col(s);
    q_grad_sum += dq_da[j].col(s).norm();
  }
  stats->q_grad_norm = q_grad_sum * inv_b;
  loss *= inv_b;
  sample_cur.log_prob_grad.setConstant(alpha * inv_b);
  if (extra != nullptr) {
    stats->extra_term = extra->Evaluate(sample_cur.action, b, &extra_grad);
    sample_cur.action_grad += extra_grad;
    loss += stats->extra_term;
    float extra_sum = 0;
    for (int s = 0; s < batch; ++s) extra_sum += extra_grad.col(s).norm();
    stats->extra_grad_norm = extra_sum;  // = mean_b ||B * grad_b||
  }
  stats->actor_loss = loss;
  stats->entropy = -sample_cur.log_prob.mean();
  SampleBackward(policy, shape, sample_cur, batch, /*input_grad=*/false, pair.get(),
                 &sample_next.work);
}

// Phase 4. Adam step of the policy, the two halves of its parameters on the two threads.
void SacImpl::PolicyStep() {
  policy_adam.BeginStep();
  const int64_t n = policy.num_params(), half = n / 2;
  pair->Run([&] { policy_adam.Apply(policy.params(), policy.grads(), 0, half); },
            [&] { policy_adam.Apply(policy.params(), policy.grads(), half, n); });
}

// Phase 5 (auto_entropy only). The temperature's Adam step on
//   L_alpha = -log_alpha * mean_b (log pi(a~|s) + target_entropy).
void SacImpl::AlphaStep(SacUpdateStats* stats) {
  const float mean_term = sample_cur.log_prob.mean() + config.ResolvedTargetEntropy();
  stats->alpha_loss = -log_alpha * mean_term;
  const float grad = -mean_term;  // dL_alpha / d log_alpha
  alpha_adam.BeginStep();
  alpha_adam.Apply(Eigen::Map<Eigen::VectorXf>(&log_alpha, 1),
                   Eigen::Map<const Eigen::VectorXf>(&grad, 1), 0, 1);
}

// Phase 6 (every target_update_interval updates). theta'_j <- tau theta_j + (1 - tau) theta'_j.
void SacImpl::PolyakStep() {
  const float tau = config.tau;
  auto polyak = [&](int j) {
    target[j].params() = tau * critic[j].params() + (1.0f - tau) * target[j].params();
  };
  pair->Run([&] { polyak(0); }, [&] { polyak(1); });
}

// One update: the schedule of the phases above.
SacUpdateStats SacImpl::Step(const Batch& b, ActorExtraTerm* extra, bool apply, Rng* noise) {
  const float alpha = std::exp(log_alpha);
  SacUpdateStats stats;
  stats.alpha = alpha;

  // Noise: drawn on the calling thread, in the fixed order of DrawNoise, while the worker
  // already runs the policy's forward pass at s (which needs none). Without a worker, drawn
  // before anything runs.
  std::atomic<bool> noise_ready{noise == nullptr};
  if (noise != nullptr && !pair->parallel()) {
    DrawNoise(*noise);
    noise_ready = true;
    noise = nullptr;
  }
  auto draw_then_target = [&] {
    if (noise != nullptr) {
      DrawNoise(*noise);
      noise_ready.store(true, std::memory_order_release);
      noise_ready.notify_one();
    }
    TargetPhase(b, alpha);
  };
  pair->Run(draw_then_target, [&] { CurrentPhase(b, noise_ready); });  // phase 1

  pair->Run([&] { CriticPhase(0, apply); }, [&] { CriticPhase(1, apply); });  // phase 2
  stats.critic_loss = critic_loss[0] + critic_loss[1];
  stats.mean_q = (q_sum[0] + q_sum[1]) / (2.0f * batch);
  stats.value_capped = value_capped;

  ActorPhase(b, alpha, extra, &stats);  // phase 3
  if (!apply) return stats;
  PolicyStep();                                // phase 4
  if (config.auto_entropy) AlphaStep(&stats);  // phase 5
  ++updates;
  if (updates % config.target_update_interval == 0) PolyakStep();  // phase 6
  return stats;
}

}  // namespace detail

// ---- Public face ------------------------------------------------------------------------

Sac::Sac(const SacConfig& config, Rng& init_rng)
    : impl_(std::make_unique<detail::SacImpl>(config, init_rng)) {}
Sac::~Sac() = default;
Sac::Sac(Sac&&) noexcept = default;
Sac& Sac::operator=(Sac&&) noexcept = default;

const SacConfig& Sac::config() const { return impl_->config; }
float Sac::alpha() const { return std::exp(impl_->log_alpha); }
float Sac::ValueBound(float reward_max, float alpha) const {
  return impl_->ValueBound(reward_max, alpha);
}
int64_t Sac::update_count() const { return impl_->updates; }

Sac::HandOffs Sac::hand_offs() const {
  return HandOffs{impl_->pair->offered(), impl_->pair->caller_ran()};
}

namespace {
void CheckSize(const char* what, int64_t got, int64_t want) {
  if (got != want) {
    throw Error(Location{"", 0, 0, what},
                "has " + std::to_string(got) + " entries, expected " + std::to_string(want));
  }
}
}  // namespace

void Sac::Act(const Eigen::Ref<const Eigen::VectorXf>& obs,
              const Eigen::Ref<const Eigen::VectorXf>& goal, bool deterministic, Rng& rng,
              Eigen::Ref<Eigen::VectorXf> action) {
  detail::SacImpl& m = *impl_;
  CheckSize("Sac::Act obs", obs.size(), m.config.obs_dim);
  CheckSize("Sac::Act goal", goal.size(), m.config.goal_dim);
  CheckSize("Sac::Act action", action.size(), m.config.action_dim);
  m.act_in.head(m.config.obs_dim) = obs;
  m.act_in.tail(m.config.goal_dim) = goal;
  detail::ForwardOne(m.policy, m.act_in, m.act_scratch, m.act_out);
  if (!deterministic) {
    for (int i = 0; i < m.config.action_dim; ++i) m.act_eps[i] = static_cast<float>(rng.Normal());
  }
  detail::ActionFromOutput(m.shape, m.act_out, deterministic, m.act_eps, action);
}

float Sac::QValue(const Eigen::Ref<const Eigen::VectorXf>& obs,
                  const Eigen::Ref<const Eigen::VectorXf>& goal,
                  const Eigen::Ref<const Eigen::VectorXf>& action) {
  detail::SacImpl& m = *impl_;
  CheckSize("Sac::QValue obs", obs.size(), m.config.obs_dim);
  CheckSize("Sac::QValue goal", goal.size(), m.config.goal_dim);
  CheckSize("Sac::QValue action", action.size(), m.config.action_dim);
  m.q_in.head(m.config.obs_dim) = obs;
  m.q_in.segment(m.config.obs_dim, m.config.goal_dim) = goal;
  m.q_in.tail(m.config.action_dim) = action;
  float q = 0;
  for (int j = 0; j < 2; ++j) {
    detail::ForwardOne(m.critic[j], m.q_in, m.q_scratch, m.q_out);
    q = j == 0 ? m.q_out[0] : std::min(q, m.q_out[0]);
  }
  return q;
}

SacUpdateStats Sac::Update(const Batch& batch, Rng& rng, ActorExtraTerm* extra) {
  detail::SacImpl& m = *impl_;
  const SacConfig& c = m.config;
  const int n = c.batch_size;
  auto check = [&](const char* what, int64_t rows, int64_t cols, int64_t want_rows) {
    if (rows != want_rows || cols != n) {
      throw Error(Location{"", 0, 0, std::string("Batch.") + what},
                  "is " + std::to_string(rows) + " x " + std::to_string(cols) + ", expected " +
                      std::to_string(want_rows) + " x " + std::to_string(n));
    }
  };
  check("obs", batch.obs.rows(), batch.obs.cols(), c.obs_dim);
  check("goal", batch.goal.rows(), batch.goal.cols(), c.goal_dim);
  check("action", batch.action.rows(), batch.action.cols(), c.action_dim);
  check("reward", 1, batch.reward.size(), 1);
  check("next_obs", batch.next_obs.rows(), batch.next_obs.cols(), c.obs_dim);
  check("next_goal", batch.next_goal.rows(), batch.next_goal.cols(), c.goal_dim);
  check("mask", 1, batch.mask.size(), 1);
  return m.Step(batch, extra, /*apply=*/true, &rng);
}

}  // namespace brhpo
