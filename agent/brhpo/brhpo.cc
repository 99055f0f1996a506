// BrHPO (shared/spec/brhpo.md), read top to bottom: the levels, acting, the subtask's rewards
// and reachability, the mutual response mechanism (Eqs. 7-8), the update schedule, checkpoints.
#include "agent/brhpo/brhpo.h"

#include "common/error.h"

namespace brhpo {
namespace {

SacConfig LevelConfig(const BrhpoConfig& c, int obs_dim, int goal_dim, const BoxSpace& box,
                      float alpha, bool auto_entropy) {
  SacConfig s;
  s.obs_dim = obs_dim;
  s.goal_dim = goal_dim;
  s.action_dim = box.dim();
  s.hidden.assign(c.hidden_layers, c.hidden_width);
  s.batch_size = c.batch_size;
  s.gamma = c.gamma;
  s.tau = c.tau;
  s.target_update_interval = c.target_update_interval;
  s.critic_lr = c.critic_lr;
  s.policy_lr = c.policy_lr;
  s.alpha = alpha;
  s.auto_entropy = auto_entropy;
  s.alpha_lr = c.alpha_lr;
  s.action_low = box.low;
  s.action_high = box.high;
  s.threads = c.threads;
  return s;
}

void UniformInBox(const BoxSpace& box, Rng& rng, Eigen::VectorXf* out) {
  for (int i = 0; i < box.dim(); ++i) {
    (*out)[i] = static_cast<float>(rng.Uniform(box.low[i], box.high[i]));
  }
}

// ---- High-level regularization (paper Eq. 7, as brhpo.md defines it) ----
// lambda1 * mean_b R~(g~_b), with g~ the policy's reparameterized relative subgoal for the
// batch's (s, g-hat) and R~ = D(psi(s'), psi(s) + g~) / D(psi(s), psi(s) + g~). The batch's
// extra rows hold [psi(s); psi(s')] of each stored subtask.
class ReachabilityTerm final : public ActorExtraTerm {
 public:
  ReachabilityTerm(float lambda1, DistanceKind kind, float eps, int goal_dim)
      : lambda1_(lambda1), kind_(kind), eps_(eps), goal_dim_(goal_dim) {}

  float Evaluate(const Eigen::MatrixXf& actions, const Batch& batch,
                 Eigen::MatrixXf* grad) override {
    const int n = static_cast<int>(actions.cols());
    const float w = lambda1_ / static_cast<float>(n);
    float sum = 0.0f;
    for (int b = 0; b < n; ++b) {
      sum +=
          ReachabilityTilde(batch.extra.col(b).head(goal_dim_), batch.extra.col(b).tail(goal_dim_),
                            actions.col(b), kind_, eps_, grad->col(b));
    }
    *grad *= w;
    return w * sum;
  }

 private:
  float lambda1_;
  DistanceKind kind_;
  float eps_;
  int goal_dim_;
};

}  // namespace

EnvSpec EnvSpec::Of(const GoalEnv& env) {
  EnvSpec s;
  s.obs_dim = env.observation_dim();
  s.action_dim = env.action_dim();
  s.goal_dim = env.goal_dim();
  s.action_space = env.action_space();
  s.subgoal_space = env.subgoal_space();
  return s;
}

// ---- The two levels ----
// High: pi_h(g_rel | s, g-hat), actions in the subgoal box; low: pi_l(a | s, g), g absolute.
// The flat baseline has only the "low" SAC, conditioned on the task goal.
BrhpoAgent::BrhpoAgent(const BrhpoConfig& config, const EnvSpec& spec, Rng& init_rng)
    : config_(config), spec_(spec) {
  config_.Validate();
  const int d = spec.goal_dim;
  if (config_.subgoal_range > 0.0f) {  // the config's box replaces the world's
    spec_.subgoal_space.low = Eigen::VectorXf::Constant(d, -config_.subgoal_range);
    spec_.subgoal_space.high = Eigen::VectorXf::Constant(d, config_.subgoal_range);
  }
  if (spec_.subgoal_space.dim() != d && config_.hierarchical()) {
    throw Error("environment's subgoal box has " + std::to_string(spec_.subgoal_space.dim()) +
                " dimensions, its goal " + std::to_string(d));
  }
  low_ = std::make_unique<Sac>(LevelConfig(config_, spec.obs_dim, d, spec.action_space,
                                           config_.low_alpha, config_.low_auto_entropy),
                               init_rng);
  low_replay_ =
      std::make_unique<ReplayBuffer>(config_.low_replay, spec.obs_dim, d, spec.action_dim);
  low_batch_ = low_replay_->MakeBatch(config_.batch_size);
  if (config_.hierarchical()) {
    high_ = std::make_unique<Sac>(LevelConfig(config_, spec.obs_dim, d, spec_.subgoal_space,
                                              config_.high_alpha, config_.high_auto_entropy),
                                  init_rng);
    high_replay_ = std::make_unique<ReplayBuffer>(config_.high_replay, spec.obs_dim, d, d, 2 * d);
    high_batch_ = high_replay_->MakeBatch(config_.batch_size);
    if (config_.EffectiveLambda1() > 0.0f) {
      // The term is weighed against the (scaled) critic, so it takes the reward scale too:
      // the scale then changes only the balance with the entropy term.
      reachability_term_ =
          std::make_unique<ReachabilityTerm>(config_.high_reward_scale * config_.EffectiveLambda1(),
                                             config_.distance, config_.reachability_eps, d);
    }
  }
  // Episode and subtask storage, sized once.
  const int k = config_.k;
  desired_.setZero(d);
  obs_.setZero(spec.obs_dim);
  achieved_.setZero(d);
  action_.setZero(spec.action_dim);
  subgoal_.setZero(d);
  relative_.setZero(d);
  subtask_obs_.setZero(spec.obs_dim);
  subtask_start_.setZero(d);
  subtask_end_.setZero(d);
  end_obs_.setZero(spec.obs_dim);
  held_obs_.setZero(spec.obs_dim, k);
  held_action_.setZero(spec.action_dim, k);
  held_reward_.setZero(k);
  held_next_obs_.setZero(spec.obs_dim, k);
  held_mask_.setZero(k);
  extra_.setZero(2 * d);
  last_.start.setZero(d);
  last_.end.setZero(d);
  last_.subgoal.setZero(d);
  last_.relative.setZero(d);
}

BrhpoAgent::~BrhpoAgent() = default;

// ---- Acting ----

void BrhpoAgent::BeginEpisode(const ResetResult& reset) {
  desired_ = reset.desired_goal;
  achieved_ = reset.achieved_goal;
  obs_ = reset.observation;
  subtask_started_ = false;
  subtask_steps_ = 0;
  if (!hierarchical()) subgoal_ = desired_;
}

// Subtask start (env step ik): g_rel ~ pi_h(. | s_ik, g-hat) (uniform in the start phase) and
// the absolute subgoal g = psi(s_ik) + g_rel, held fixed for the subtask.
void BrhpoAgent::BeginSubtask(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                              ActMode mode, Rng& rng) {
  if (mode == ActMode::kRandom) {
    UniformInBox(spec_.subgoal_space, rng, &relative_);
  } else {
    high_->Act(obs, desired_, mode == ActMode::kDeterministic, rng, relative_);
  }
  subgoal_ = achieved + relative_;
  subtask_obs_ = obs;
  subtask_start_ = achieved;
  subtask_end_ = achieved;
  end_obs_ = obs;
  high_reward_ = 0.0f;
  subtask_terminated_ = false;
  subtask_steps_ = 0;
  subtask_started_ = true;
}

// Every step: a_t ~ pi_l(. | s_t, g) (uniform in the start phase).
const Eigen::VectorXf& BrhpoAgent::Act(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                                       ActMode mode, Rng& rng) {
  obs_ = obs;
  achieved_ = achieved;
  if (hierarchical() && !subtask_started_) BeginSubtask(obs, achieved, mode, rng);
  if (mode == ActMode::kRandom) {
    UniformInBox(spec_.action_space, rng, &action_);
  } else {
    low_->Act(obs, subgoal_, mode == ActMode::kDeterministic, rng, action_);
  }
  return action_;
}

// ---- Rewards of one step ----
// Low level (Eq. 3): r_l = -D(psi(s_{t+1}), g). High level (Eq. 2): the task rewards, summed
// over the subtask. Only a real termination (or failed physics) stops the bootstrap; a time
// limit bootstraps.
bool BrhpoAgent::Observe(const StepResult& result, bool learn) {
  const float mask = result.terminated || result.physics_failed ? 0.0f : 1.0f;
  const bool episode_over = result.terminated || result.truncated || result.physics_failed;

  // Flat SAC: one transition per step on the task reward, conditioned on the task goal.
  if (!hierarchical()) {
    if (learn) {
      low_replay_->Add(obs_, desired_, action_, config_.low_reward_scale * result.reward,
                       result.observation, desired_, mask);
    }
    return false;
  }

  const int j = subtask_steps_;
  held_obs_.col(j) = obs_;
  held_action_.col(j) = action_;
  held_reward_[j] = -GoalDistance(result.achieved_goal, subgoal_, config_.distance);
  held_next_obs_.col(j) = result.observation;
  held_mask_[j] = mask;
  subtask_steps_ = j + 1;
  subtask_end_ = result.achieved_goal;
  end_obs_ = result.observation;
  high_reward_ += result.reward;
  subtask_terminated_ = subtask_terminated_ || mask == 0.0f;

  if (subtask_steps_ < config_.k && !episode_over) return false;
  EndSubtask(learn);
  return true;
}

// ---- Subtask end: reachability (Eq. 4) and the mutual response mechanism ----
void BrhpoAgent::EndSubtask(bool learn) {
  const int n = subtask_steps_;
  const DistanceKind kind = config_.distance;
  const float eps = config_.reachability_eps;

  // Eq. 4: R_i = D(psi(s_(i+1)k), g) / D(psi(s_ik), g), from the subtask's first state and the
  // state it ended in (also when the episode cut it short); R = 0 for a zero initial distance.
  const float reachability = Reachability(subtask_start_, subtask_end_, subgoal_, kind, eps);

  last_.steps = n;
  last_.start = subtask_start_;
  last_.end = subtask_end_;
  last_.subgoal = subgoal_;
  last_.relative = relative_;
  last_.reachability = reachability;
  last_.high_reward = high_reward_;
  subtask_started_ = false;
  subtask_steps_ = 0;
  if (!learn) return;

  // Eq. 8, low-level bonus: every transition of the subtask is stored with
  // r^_l = r_l - lambda2 * R_i (times low_reward_scale, 1 in the paper). The released code instead
  // stores 2 r_l + lambda2 * R' with R' = r_l(last) / r_l(first), i.e. its denominator is taken
  // after the first step.
  const float lambda2 = config_.EffectiveLambda2();
  for (int j = 0; j < n; ++j) {
    float reward;
    if (config_.algo == Algo::kReleased) {
      const float first = -held_reward_[0];
      const float released_r = first >= eps ? -held_reward_[n - 1] / first : 0.0f;
      reward = 2.0f * held_reward_[j] + lambda2 * released_r;
    } else {
      reward = held_reward_[j] - lambda2 * reachability;
    }
    low_replay_->Add(held_obs_.col(j), subgoal_, held_action_.col(j),
                     config_.low_reward_scale * reward, held_next_obs_.col(j), subgoal_,
                     held_mask_[j]);
  }

  // D_h: (s_ik, g-hat, g_rel, r_h, s_end), with [psi(s_ik); psi(s_end)] for Eq. 7's R~.
  const int d = spec_.goal_dim;
  extra_.head(d) = subtask_start_;
  extra_.tail(d) = subtask_end_;
  high_replay_->Add(subtask_obs_, desired_, relative_, config_.high_reward_scale * high_reward_,
                    end_obs_, desired_, subtask_terminated_ ? 0.0f : 1.0f, extra_);
}

// ---- Update schedule ----
// Low level: one SAC update per low_update_every env steps once D_l holds a batch.
// High level: one per high_update_every env steps (default k) once D_h holds a batch, with the
// actor loss + lambda1 * R~ (Eq. 7); its critic learns from the task reward only.
void BrhpoAgent::UpdateAfterStep(int64_t env_step, Rng& rng) {
  if (env_step % config_.low_update_every == 0 && low_replay_->size() >= config_.batch_size) {
    low_replay_->Sample(rng, &low_batch_);
    const SacUpdateStats s = low_->Update(low_batch_, rng);
    ++totals_.low_updates;
    totals_.low_critic_loss += s.critic_loss;
    totals_.low_actor_loss += s.actor_loss;
    totals_.low_alpha += s.alpha;
    totals_.low_entropy += s.entropy;
    totals_.low_mean_q += s.mean_q;
  }
  if (!hierarchical()) return;
  if (env_step % config_.HighUpdateEvery() == 0 && high_replay_->size() >= config_.batch_size) {
    high_replay_->Sample(rng, &high_batch_);
    const SacUpdateStats s = high_->Update(high_batch_, rng, reachability_term_.get());
    ++totals_.high_updates;
    totals_.high_critic_loss += s.critic_loss;
    totals_.high_actor_loss += s.actor_loss;
    totals_.high_alpha += s.alpha;
    totals_.high_reg_term += s.extra_term;
    totals_.high_entropy += s.entropy;
    totals_.high_mean_q += s.mean_q;
  }
}

UpdateTotals BrhpoAgent::TakeUpdateTotals() {
  const UpdateTotals t = totals_;
  totals_ = UpdateTotals{};
  return t;
}

// ---- Checkpoints (between episodes) ----
void BrhpoAgent::Save(Checkpoint* checkpoint) const {
  if (subtask_started_) throw Error("BrhpoAgent::Save: a subtask is still open");
  low_->Save(checkpoint, "low");
  low_replay_->Save(checkpoint, "replay_low");
  if (high_) {
    high_->Save(checkpoint, "high");
    high_replay_->Save(checkpoint, "replay_high");
  }
}

void BrhpoAgent::Load(const Checkpoint& checkpoint) {
  // Presence first, so that a flat checkpoint never half-loads into a hierarchical agent.
  if (high_ && !checkpoint.Has("high/config")) {
    throw Error(Location{checkpoint.path(), 0, 0, "high"},
                "checkpoint has no high level (was it trained with --algo sac?)");
  }
  if (!high_ && checkpoint.Has("high/config")) {
    throw Error(Location{checkpoint.path(), 0, 0, "high"},
                "checkpoint has a high level but this agent is flat (--algo sac)");
  }
  low_->Load(checkpoint, "low");
  low_replay_->Load(checkpoint, "replay_low");
  if (high_) {
    high_->Load(checkpoint, "high");
    high_replay_->Load(checkpoint, "replay_high");
  }
  subtask_started_ = false;
  subtask_steps_ = 0;
}

}  // namespace brhpo
