// BrHPO (docs/algorithm.md), read top to bottom: the levels, acting, the subtask's rewards
// and reachability, the mutual response mechanism (Eqs. 7-8), the update schedule, checkpoints.
#include "agent/brhpo/brhpo.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "agent/brhpo/reachability_term.h"
#include "common/clock.h"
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
  if (c.value_cap) s.reward_max = 0.0f;  // task rewards and r_l - lambda2 R are all <= 0
  return s;
}

void UniformInBox(const BoxSpace& box, Rng& rng, Eigen::VectorXf* out) {
  for (int i = 0; i < box.dim(); ++i) {
    (*out)[i] = static_cast<float>(rng.Uniform(box.low[i], box.high[i]));
  }
}

}  // namespace

EnvSpec EnvSpec::Of(const GoalEnv& env) {
  EnvSpec s;
  s.obs_dim = env.observation_dim();
  s.action_dim = env.action_dim();
  s.goal_dim = env.goal_dim();
  s.action_space = env.action_space();
  s.subgoal_space = env.subgoal_space();
  s.achieved_in_observation = env.achieved_in_observation();
  s.goal_bounds = env.goal_bounds();
  s.goal_reach = env.goal_reach();
  s.max_episode_steps = env.max_episode_steps();
  s.counts_falls = env.counts_falls();
  s.env = &env;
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
  if (spec_.goal_bounds.dim() != d) {  // an environment that declares no extent: unbounded
    spec_.goal_bounds.low = Eigen::VectorXf::Constant(d, -std::numeric_limits<float>::infinity());
    spec_.goal_bounds.high = Eigen::VectorXf::Constant(d, std::numeric_limits<float>::infinity());
  }
  if (spec_.goal_reach.center.size() != d) spec_.goal_reach.center.setZero(d);
  if (!(spec_.goal_reach.radius >= 0.0f)) {
    throw Error("environment's reach ball has radius " + std::to_string(spec_.goal_reach.radius));
  }
  if (config_.upright_bonus > 0.0f && !spec_.counts_falls) {
    throw Error(Location{"", 0, 0, "upright_bonus"},
                "needs a world that counts falls (a floating-base robot and the world's "
                "fall_height, as HumanoidMaze): here no step is ever down, so the bonus would "
                "be a constant");
  }
  if (config_.high_relabel > 0 && config_.hierarchical()) {
    if (spec_.env == nullptr) throw Error("high_relabel needs the environment's task reward");
    if (spec_.max_episode_steps < 1) throw Error("high_relabel needs the episode length");
  }
  net_obs_dim_ = spec.obs_dim + (config_.observe_achieved ? d : 0);
  if (config_.normalize_obs) {
    obs_norm_ = std::make_unique<ObsNormalizer>(net_obs_dim_);
    net_input_.setZero(net_obs_dim_);
  }
  SacConfig low_config = LevelConfig(config_, net_obs_dim_, d, spec.action_space, config_.low_alpha,
                                     config_.low_auto_entropy);
  if (low_config.reward_max) *low_config.reward_max = config_.LowRewardMax();
  // low_target_entropy per dimension of the [-1, 1]-scaled box, in the env units of log pi.
  low_config.target_entropy =
      config_.low_target_entropy * static_cast<float>(spec.action_dim) +
      (0.5f * (spec.action_space.high - spec.action_space.low)).array().log().sum();
  low_ = std::make_unique<Sac>(low_config, init_rng);
  low_replay_ =
      std::make_unique<ReplayBuffer>(config_.low_replay, net_obs_dim_, d, spec.action_dim);
  low_batch_ = low_replay_->MakeBatch(config_.batch_size);
  if (config_.hierarchical()) {
    sub_center_ = 0.5f * (spec_.subgoal_space.high + spec_.subgoal_space.low);
    sub_half_ = 0.5f * (spec_.subgoal_space.high - spec_.subgoal_space.low);
    BoxSpace high_box = spec_.subgoal_space;
    if (config_.high_normalized) {
      high_box.low = Eigen::VectorXf::Constant(d, -1.0f);
      high_box.high = Eigen::VectorXf::Constant(d, 1.0f);
    }
    SacConfig high_config = LevelConfig(config_, net_obs_dim_, d, high_box, config_.high_alpha,
                                        config_.high_auto_entropy);
    high_config.target_entropy = config_.high_target_entropy * static_cast<float>(d);
    if (config_.high_gamma > 0.0f) high_config.gamma = config_.high_gamma;
    high_ = std::make_unique<Sac>(high_config, init_rng);
    high_replay_ = std::make_unique<ReplayBuffer>(config_.high_replay, net_obs_dim_, d, d, 2 * d);
    high_batch_ = high_replay_->MakeBatch(config_.batch_size);
    if (config_.EffectiveLambda1() > 0.0f) {
      // The term is weighed against the (scaled) critic, so it takes the reward scale too:
      // the scale then changes only the balance with the entropy term.
      reachability_term_ = std::make_unique<ReachabilityTerm>(
          config_.high_reward_scale * config_.EffectiveLambda1(), config_.distance,
          config_.reachability_eps, d, config_.high_normalized ? sub_center_ : Eigen::VectorXf(),
          config_.high_normalized ? sub_half_ : Eigen::VectorXf(), config_.reach_floor);
    }
  }
  // Episode and subtask storage, sized once.
  const int k = config_.k;
  desired_.setZero(d);
  obs_.setZero(net_obs_dim_);
  next_obs_.setZero(net_obs_dim_);
  high_action_.setZero(d);
  achieved_.setZero(d);
  action_.setZero(spec.action_dim);
  subgoal_.setZero(d);
  relative_.setZero(d);
  subtask_obs_.setZero(net_obs_dim_);
  subtask_start_.setZero(d);
  subtask_end_.setZero(d);
  end_obs_.setZero(net_obs_dim_);
  held_obs_.setZero(net_obs_dim_, k);
  held_action_.setZero(spec.action_dim, k);
  held_reward_.setZero(k);
  held_upright_.setZero(k);
  held_next_obs_.setZero(net_obs_dim_, k);
  held_mask_.setZero(k);
  held_achieved_.setZero(d, k + 1);
  relabel_reward_.setZero(k);
  extra_.setZero(2 * d);
  last_.start.setZero(d);
  last_.end.setZero(d);
  last_.subgoal.setZero(d);
  last_.relative.setZero(d);
  if (config_.high_relabel > 0 && config_.hierarchical()) {
    const int t_max = spec_.max_episode_steps;
    const int m = (t_max + k - 1) / k + 1;
    ep_achieved_.setZero(d, t_max + 1);
    ep_obs_.setZero(net_obs_dim_, m);
    ep_action_.setZero(d, m);
    ep_next_obs_.setZero(net_obs_dim_, m);
    ep_extra_.setZero(2 * d, m);
    ep_mask_.setZero(m);
    ep_start_.setZero(m);
    ep_end_.setZero(m);
  }
  relabel_goal_.setZero(d);
  low_goal_.setZero(d);
  low_next_goal_.setZero(d);
  probe_obs_.setZero(net_obs_dim_);
  if (hierarchical() && config_.low_egocentric) {
    const std::vector<int>& at = spec_.achieved_in_observation;
    const bool declared =
        static_cast<int>(at.size()) == d &&
        std::all_of(at.begin(), at.end(), [&](int i) { return i >= 0 && i < spec_.obs_dim; });
    if (!declared) {
      throw Error(Location{"", 0, 0, "low_egocentric"},
                  "the environment's observation does not hold psi(s) (an arm's tip is not an "
                  "observation entry), so there is no position to hide from the low level");
    }
    low_hidden_ = at;
    if (config_.observe_achieved) {
      for (int i = 0; i < d; ++i) low_hidden_.push_back(spec_.obs_dim + i);
    }
    low_input_.setZero(net_obs_dim_);
  }
  probe_goal_.setZero(d);
  probe_action_.setZero(spec.action_dim);
}

void BrhpoAgent::NetObservation(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                                Eigen::VectorXf* out) const {
  if (config_.observe_achieved) {
    out->head(obs.size()) = obs;
    out->tail(achieved.size()) = achieved;
  } else {
    *out = obs;
  }
}

const Eigen::VectorXf& BrhpoAgent::NetInput(const Eigen::VectorXf& obs) {
  if (!obs_norm_) return obs;
  obs_norm_->Apply(obs, net_input_);
  return net_input_;
}

const Eigen::VectorXf& BrhpoAgent::LowInput(const Eigen::VectorXf& obs) {
  const Eigen::VectorXf& in = NetInput(obs);
  if (low_hidden_.empty()) return in;
  low_input_ = in;
  for (int i : low_hidden_) low_input_[i] = 0.0f;
  return low_input_;
}

BrhpoAgent::~BrhpoAgent() = default;

// ---- Acting ----

void BrhpoAgent::BeginEpisode(const ResetResult& reset) {
  desired_ = reset.desired_goal;
  achieved_ = reset.achieved_goal;
  NetObservation(reset.observation, reset.achieved_goal, &obs_);
  subtask_started_ = false;
  subtask_steps_ = 0;
  ep_steps_ = 0;
  ep_subtasks_ = 0;
  if (ep_achieved_.cols() > 0) ep_achieved_.col(0) = reset.achieved_goal;
  if (!hierarchical()) subgoal_ = desired_;
}

// Subtask start (env step ik): g_rel ~ pi_h(. | s_ik, g-hat) (uniform in the start phase) and
// the absolute subgoal g = psi(s_ik) + g_rel, held fixed for the subtask.
void BrhpoAgent::BeginSubtask(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                              ActMode mode, Rng& rng) {
  // The high SAC acts in normalized units u (high_normalized) or in the box itself.
  if (mode == ActMode::kRandom) {
    UniformInBox(spec_.subgoal_space, rng, &relative_);
    RelativeToHighAction(relative_, &high_action_);
  } else {
    high_->Act(NetInput(obs), desired_, mode == ActMode::kDeterministic, rng, high_action_);
    HighActionToRelative(high_action_, &relative_);
  }
  subgoal_ = achieved + relative_;
  last_.clipped = false;
  if (config_.clip_subgoals) {
    const Eigen::VectorXf& lo = spec_.goal_bounds.low;
    const Eigen::VectorXf& hi = spec_.goal_bounds.high;
    last_.clipped = (subgoal_.array() < lo.array()).any() || (subgoal_.array() > hi.array()).any();
    subgoal_ = subgoal_.cwiseMax(lo).cwiseMin(hi);
  }
  if (config_.clip_reach) {
    // Onto the reach ball (the arms): the nearest point psi(s) can get to.
    const Eigen::VectorXf& c = spec_.goal_reach.center;
    const float r = spec_.goal_reach.radius;
    const float dist = (subgoal_ - c).norm();
    if (dist > r) {
      subgoal_ = c + (r / dist) * (subgoal_ - c);
      last_.clipped = true;
    }
  }
  subtask_obs_ = obs;
  subtask_start_ = achieved;
  subtask_end_ = achieved;
  held_achieved_.col(0) = achieved;
  end_obs_ = obs;
  high_reward_ = 0.0f;
  subtask_terminated_ = false;
  subtask_steps_ = 0;
  subtask_started_ = true;
}

// Every step: a_t ~ pi_l(. | s_t, g) (uniform in the start phase).
const Eigen::VectorXf& BrhpoAgent::Act(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                                       ActMode mode, Rng& rng) {
  NetObservation(obs, achieved, &obs_);
  achieved_ = achieved;
  if (hierarchical() && !subtask_started_) BeginSubtask(obs_, achieved, mode, rng);
  if (mode == ActMode::kRandom) {
    UniformInBox(spec_.action_space, rng, &action_);
  } else {
    LowAct(obs_, achieved, subgoal_, mode == ActMode::kDeterministic, rng, &low_goal_, &action_);
  }
  return action_;
}

void BrhpoAgent::LowAct(const Eigen::VectorXf& net_obs, const Eigen::VectorXf& achieved,
                        const Eigen::VectorXf& subgoal, bool deterministic, Rng& rng,
                        Eigen::VectorXf* goal, Eigen::VectorXf* action) {
  const bool relative = hierarchical() && config_.low_goal_relative;
  if (relative) *goal = subgoal - achieved;
  low_->Act(LowInput(net_obs), relative ? *goal : subgoal, deterministic, rng, *action);
}

const Eigen::VectorXf& BrhpoAgent::ActLow(const Eigen::VectorXf& obs,
                                          const Eigen::VectorXf& achieved,
                                          const Eigen::VectorXf& subgoal) {
  if (!hierarchical()) throw Error("ActLow: the flat agent (sac) has no low level");
  NetObservation(obs, achieved, &probe_obs_);
  LowAct(probe_obs_, achieved, subgoal, /*deterministic=*/true, probe_rng_, &probe_goal_,
         &probe_action_);
  return probe_action_;
}

Eigen::VectorXf BrhpoAgent::HighSubgoal(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                                        const Eigen::VectorXf& desired) {
  if (!hierarchical()) throw Error("HighSubgoal: the flat agent (sac) has no high level");
  NetObservation(obs, achieved, &probe_obs_);
  Eigen::VectorXf u(spec_.goal_dim), relative(spec_.goal_dim);
  high_->Act(NetInput(probe_obs_), desired, /*deterministic=*/true, probe_rng_, u);
  HighActionToRelative(u, &relative);
  return relative;
}

float BrhpoAgent::HighQ(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                        const Eigen::VectorXf& desired, const Eigen::VectorXf& relative) {
  if (!hierarchical()) throw Error("HighQ: the flat agent (sac) has no high level");
  NetObservation(obs, achieved, &probe_obs_);
  Eigen::VectorXf u(spec_.goal_dim);
  RelativeToHighAction(relative, &u);
  return high_->QValue(NetInput(probe_obs_), desired, u);
}

void BrhpoAgent::HighActionToRelative(const Eigen::VectorXf& u, Eigen::VectorXf* relative) const {
  if (config_.high_normalized) {
    *relative = sub_center_ + sub_half_.cwiseProduct(u);
  } else {
    *relative = u;
  }
}

void BrhpoAgent::RelativeToHighAction(const Eigen::VectorXf& relative, Eigen::VectorXf* u) const {
  if (config_.high_normalized) {
    *u = (relative - sub_center_).cwiseQuotient(sub_half_);
  } else {
    *u = relative;
  }
}

// ---- Rewards of one step ----
// Low level (Eq. 3): r_l = -D(psi(s_{t+1}), g). High level (Eq. 2): the task rewards, summed
// over the subtask. Only a real termination (or failed physics) stops the bootstrap; a time
// limit bootstraps.
// A physics failure stops the bootstrap only with failure_terminal (the paper preset); by
// default it bootstraps from the last good state like a time limit, so that a failed episode
// is never worth more (0) than one that goes on.
bool BrhpoAgent::Observe(const StepResult& result, bool learn, Rng* rng) {
  // fall_terminal: a fall in training ends the episode, a termination for the joint-moving
  // policy only (the high level bootstraps through it, as through a time limit).
  const bool fall_ends = learn && FallEndsEpisode(result);
  const bool stops =
      fall_ends || (result.physics_failed ? config_.failure_terminal : result.terminated);
  const float mask = stops ? 0.0f : 1.0f;
  const bool episode_over =
      result.terminated || result.truncated || result.physics_failed || fall_ends;
  NetObservation(result.observation, result.achieved_goal, &next_obs_);
  if (learn && obs_norm_) obs_norm_->Observe(next_obs_);

  if (!hierarchical()) return ObserveFlat(result, mask, learn);

  const int j = subtask_steps_;
  held_obs_.col(j) = obs_;
  held_action_.col(j) = action_;
  held_reward_[j] = -GoalDistance(result.achieved_goal, subgoal_, config_.distance);
  held_upright_[j] = UprightBonus(result);
  held_next_obs_.col(j) = next_obs_;
  held_mask_[j] = mask;
  held_achieved_.col(j + 1) = result.achieved_goal;
  subtask_steps_ = j + 1;
  subtask_end_ = result.achieved_goal;
  end_obs_ = next_obs_;
  high_reward_ += result.reward;
  subtask_terminated_ = subtask_terminated_ || (mask == 0.0f && !fall_ends);
  if (ep_achieved_.cols() > 0 && ep_steps_ + 1 < ep_achieved_.cols()) {
    ep_achieved_.col(++ep_steps_) = result.achieved_goal;
  }

  if (subtask_steps_ < config_.k && !episode_over) return false;
  EndSubtask(learn, rng);
  if (episode_over && learn && config_.high_relabel > 0) {
    if (rng == nullptr) throw Error("BrhpoAgent::Observe: high_relabel needs an Rng");
    RelabelEpisode(*rng);
  }
  return true;
}

// Flat SAC (--algo sac): one transition per step on the task reward, conditioned on the task
// goal; no subtasks.
bool BrhpoAgent::ObserveFlat(const StepResult& result, float mask, bool learn) {
  if (learn) {
    low_replay_->Add(obs_, desired_, action_,
                     config_.low_reward_scale * (result.reward + UprightBonus(result)), next_obs_,
                     desired_, mask);
  }
  return false;
}

// ---- Subtask end: reachability (Eq. 4) and the mutual response mechanism ----

namespace {

// Eq. 8, the low-level bonus, for transition j of a subtask of n with base rewards r_l (held)
// and reachability R:
//   r^_l = r_l - lambda2 * R                  (brhpo, noreg; lambda2 = 0 for nobonus, vanilla)
// with R clipped to [0, bonus_r_max] when that is set (R is unbounded above: a subtask that
// starts next to its subgoal and drifts away would swamp r_l). The released code (--algo
// released) stores instead
//   r^_l = 2 r_l + lambda2 * R',   R' = r_l(last) / r_l(first),
// i.e. a bonus of the other sign whose denominator is taken after the first step.
float ShapedLowReward(const BrhpoConfig& c, const Eigen::VectorXf& held, int n, int j,
                      float reachability) {
  const float lambda2 = c.EffectiveLambda2();
  if (c.algo == Algo::kReleased) {
    const float first = -held[0];
    const float released_r = first >= c.reachability_eps ? -held[n - 1] / first : 0.0f;
    return 2.0f * held[j] + lambda2 * released_r;
  }
  const float r = c.bonus_r_max > 0.0f ? std::min(reachability, c.bonus_r_max) : reachability;
  return held[j] - lambda2 * r;
}

// What the low level learns from for transition j: Eq. 8's reward plus upright_bonus where
// the robot was up after that step.
float LowReward(const BrhpoConfig& c, const Eigen::VectorXf& held, const Eigen::VectorXf& upright,
                int n, int j, float reachability) {
  return ShapedLowReward(c, held, n, j, reachability) + upright[j];
}

}  // namespace

void BrhpoAgent::EndSubtask(bool learn, Rng* rng) {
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
  int saturated = 0;
  for (int i = 0; i < relative_.size(); ++i) {
    const float u = (relative_[i] - sub_center_[i]) / sub_half_[i];
    saturated += std::abs(u) > 0.99f ? 1 : 0;
  }
  last_.saturation = static_cast<float>(saturated) / static_cast<float>(relative_.size());
  subtask_started_ = false;
  subtask_steps_ = 0;
  if (!learn) return;

  // Eq. 8: every transition of the subtask goes to D_l with its shaped reward (R with the
  // denominator floor, when reach_floor is set; the reported R above is the paper's).
  const float learnt_r =
      config_.reach_floor > 0.0f
          ? Reachability(subtask_start_, subtask_end_, subgoal_, kind, eps, config_.reach_floor)
          : reachability;
  for (int j = 0; j < n; ++j) {
    AddLowTransition(j, subgoal_, LowReward(config_, held_reward_, held_upright_, n, j, learnt_r));
  }
  if (config_.low_relabel > 0) {
    if (rng == nullptr) throw Error("BrhpoAgent::Observe: low_relabel needs an Rng");
    RelabelSubtask(n, *rng);
  }

  // D_h: (s_ik, g-hat, g_rel, r_h, s_end), with [psi(s_ik); psi(s_end)] for Eq. 7's R~.
  const int d = spec_.goal_dim;
  extra_.head(d) = subtask_start_;
  extra_.tail(d) = subtask_end_;
  const float high_mask = subtask_terminated_ ? 0.0f : 1.0f;
  high_replay_->Add(subtask_obs_, desired_, high_action_, config_.high_reward_scale * high_reward_,
                    end_obs_, desired_, high_mask, extra_);

  // Kept for the episode's hindsight copies.
  if (config_.high_relabel > 0 && ep_subtasks_ < ep_obs_.cols()) {
    const int i = ep_subtasks_++;
    ep_obs_.col(i) = subtask_obs_;
    ep_action_.col(i) = high_action_;
    ep_next_obs_.col(i) = end_obs_;
    ep_extra_.col(i) = extra_;
    ep_mask_[i] = high_mask;
    ep_end_[i] = ep_steps_;
    ep_start_[i] = std::max(0, ep_steps_ - n);
  }
}

void BrhpoAgent::AddLowTransition(int j, const Eigen::VectorXf& g, float reward) {
  if (config_.low_goal_relative) {
    low_goal_ = g - held_achieved_.col(j);
    low_next_goal_ = g - held_achieved_.col(j + 1);
  } else {
    low_goal_ = g;
    low_next_goal_ = g;
  }
  low_replay_->Add(held_obs_.col(j), low_goal_, held_action_.col(j),
                   config_.low_reward_scale * reward, held_next_obs_.col(j), low_next_goal_,
                   held_mask_[j]);
}

// Hindsight relabelling at the low level (HER's "future" goals within the subtask): transition j
// of the subtask is stored low_relabel more times with the subgoal g' = psi(s_t') of a step t'
// drawn uniformly from j + 1 to the subtask's last, its reward Eq. 8's for g': the base rewards
// -D(psi(s_i+1), g') of the subtask's steps and R' = D(psi(end), g') / D(psi(start), g').
void BrhpoAgent::RelabelSubtask(int n, Rng& rng) {
  const DistanceKind kind = config_.distance;
  const auto start = held_achieved_.col(0);
  const auto end = held_achieved_.col(n);
  for (int j = 0; j < n; ++j) {
    for (int c = 0; c < config_.low_relabel; ++c) {
      const int t = j + 1 + static_cast<int>(rng.UniformInt(static_cast<uint64_t>(n - j)));
      relabel_goal_ = held_achieved_.col(t);
      for (int i = 0; i < n; ++i) {
        relabel_reward_[i] = -GoalDistance(held_achieved_.col(i + 1), relabel_goal_, kind);
      }
      const float r = Reachability(start, end, relabel_goal_, kind, config_.reachability_eps,
                                   config_.reach_floor);
      AddLowTransition(j, relabel_goal_,
                       LowReward(config_, relabel_reward_, held_upright_, n, j, r));
    }
  }
}

// Hindsight relabelling (HER's "future" goals, at the high level): each subtask i of the episode
// is stored high_relabel more times with the goal g' = psi(s_t') of a step t' drawn uniformly from
// its end to the episode's end, and r_h' = sum over its steps of TaskReward(psi(s_t), g').
void BrhpoAgent::RelabelEpisode(Rng& rng) {
  const int last = ep_steps_;
  for (int i = 0; i < ep_subtasks_; ++i) {
    for (int c = 0; c < config_.high_relabel; ++c) {
      const int end = ep_end_[i];
      const int t = end + static_cast<int>(rng.UniformInt(static_cast<uint64_t>(last - end + 1)));
      relabel_goal_ = ep_achieved_.col(t);
      float reward = 0.0f;
      for (int step = ep_start_[i] + 1; step <= end; ++step) {
        reward += spec_.env->TaskReward(ep_achieved_.col(step), relabel_goal_);
      }
      high_replay_->Add(ep_obs_.col(i), relabel_goal_, ep_action_.col(i),
                        config_.high_reward_scale * reward, ep_next_obs_.col(i), relabel_goal_,
                        ep_mask_[i], ep_extra_.col(i));
    }
  }
  ep_subtasks_ = 0;
}

// A loss that is not finite means the networks have diverged (an absurd action box or reward
// scale): the run stops with an error, so that no NaN reaches a CSV, and its last checkpoint
// stays as it was.
namespace {
void RequireFiniteUpdate(const SacUpdateStats& s, const char* level, int64_t env_step) {
  if (std::isfinite(s.critic_loss) && std::isfinite(s.actor_loss)) return;
  throw Error(Location{"", 0, 0, std::string(level) + " level"},
              "the update at env step " + std::to_string(env_step) +
                  " gave a non-finite loss (critic " + std::to_string(s.critic_loss) + ", actor " +
                  std::to_string(s.actor_loss) +
                  "): the networks diverged; check the world's action box and reward scale. The "
                  "run's last checkpoint is intact");
}
}  // namespace

void BrhpoAgent::SampleBatch(const ReplayBuffer& replay, Rng& rng, Batch* batch) const {
  replay.Sample(rng, batch);
  if (obs_norm_) {
    obs_norm_->ApplyInPlace(batch->obs);
    obs_norm_->ApplyInPlace(batch->next_obs);
  }
  if (&replay == low_replay_.get()) {
    for (int i : low_hidden_) {
      batch->obs.row(i).setZero();
      batch->next_obs.row(i).setZero();
    }
  }
}

// ---- Update schedule ----
// Low level: one SAC update per low_update_every env steps once D_l holds a batch.
// High level: one per high_update_every env steps (default k) once D_h holds a batch, with the
// actor loss + lambda1 * R~ (Eq. 7); its critic learns from the task reward only.
void BrhpoAgent::UpdateAfterStep(int64_t env_step, Rng& rng) {
  if (env_step % config_.low_update_every == 0 && low_replay_->size() >= config_.batch_size) {
    const SacUpdateStats s = SampleAndStep(*low_replay_, *low_, &low_batch_, rng, nullptr,
                                           profile_ != nullptr ? &profile_->low : nullptr);
    RequireFiniteUpdate(s, "low", env_step);
    ++totals_.low_updates;
    totals_.low_critic_loss += s.critic_loss;
    totals_.low_actor_loss += s.actor_loss;
    totals_.low_alpha += s.alpha;
    totals_.low_entropy += s.entropy;
    totals_.low_mean_q += s.mean_q;
    totals_.low_value_capped += s.value_capped;
    totals_.low_value_bound += low_->ValueBound(config_.LowRewardMax(), s.alpha);
  }
  if (!hierarchical()) return;
  if (env_step % config_.HighUpdateEvery() == 0 && high_replay_->size() >= config_.batch_size) {
    const SacUpdateStats s =
        SampleAndStep(*high_replay_, *high_, &high_batch_, rng, reachability_term_.get(),
                      profile_ != nullptr ? &profile_->high : nullptr);
    RequireFiniteUpdate(s, "high", env_step);
    ++totals_.high_updates;
    totals_.high_critic_loss += s.critic_loss;
    totals_.high_actor_loss += s.actor_loss;
    totals_.high_alpha += s.alpha;
    totals_.high_reg_term += s.extra_term;
    totals_.high_entropy += s.entropy;
    totals_.high_mean_q += s.mean_q;
    totals_.high_q_grad += s.q_grad_norm;
    totals_.high_reg_grad += s.extra_grad_norm;
    totals_.high_value_capped += s.value_capped;
    totals_.high_value_bound += high_->ValueBound(0.0f, s.alpha);
  }
}

SacUpdateStats BrhpoAgent::SampleAndStep(const ReplayBuffer& replay, Sac& sac, Batch* batch,
                                         Rng& rng, ActorExtraTerm* extra,
                                         StepProfile::Updates* timing) {
  if (timing == nullptr) {
    SampleBatch(replay, rng, batch);
    return sac.Update(*batch, rng, extra);
  }
  const double t0 = SteadySeconds();
  SampleBatch(replay, rng, batch);
  const double t1 = SteadySeconds();
  const SacUpdateStats s = sac.Update(*batch, rng, extra);
  timing->sample += t1 - t0;
  timing->step += SteadySeconds() - t1;
  ++timing->count;
  return s;
}

void BrhpoAgent::ExtraLowUpdate(Rng& rng) {
  if (low_replay_->size() < config_.batch_size) {
    throw Error("BrhpoAgent::ExtraLowUpdate: D_l holds fewer transitions than a batch");
  }
  const SacUpdateStats s = SampleAndStep(*low_replay_, *low_, &low_batch_, rng, nullptr, nullptr);
  if (!std::isfinite(s.critic_loss) || !std::isfinite(s.actor_loss)) {
    throw Error("BrhpoAgent::ExtraLowUpdate: the update gave a non-finite loss");
  }
}

UpdateTotals BrhpoAgent::TakeUpdateTotals() {
  const UpdateTotals t = totals_;
  totals_ = UpdateTotals{};
  return t;
}

// ---- Checkpoints (between episodes) ----
bool BrhpoAgent::HasReplays(const Checkpoint& checkpoint) {
  return checkpoint.Has("replay_low");  // written with replay_high (a hierarchical agent's)
}

void BrhpoAgent::Save(Checkpoint* checkpoint, bool with_replay) const {
  if (subtask_started_) throw Error("BrhpoAgent::Save: a subtask is still open");
  low_->Save(checkpoint, "low");
  if (with_replay) low_replay_->Save(checkpoint, "replay_low");
  if (obs_norm_) obs_norm_->Save(checkpoint, "obs_norm");
  if (high_) {
    high_->Save(checkpoint, "high");
    if (with_replay) high_replay_->Save(checkpoint, "replay_high");
  }
}

void BrhpoAgent::Load(const Checkpoint& checkpoint, bool need_replay) {
  const bool has_replay = HasReplays(checkpoint);
  if (need_replay && !has_replay) {
    throw Error(Location{checkpoint.path(), 0, 0, "replay_low"},
                "holds the policy only (a numbered snapshot), not the replays a run needs to "
                "go on; resume from checkpoints/latest.ckpt or previous.ckpt");
  }
  // Presence first, so that a flat checkpoint never half-loads into a hierarchical agent.
  if (high_ && !checkpoint.Has("high/config")) {
    throw Error(Location{checkpoint.path(), 0, 0, "high"},
                "checkpoint has no high level (was it trained with --algo sac?)");
  }
  if (!high_ && checkpoint.Has("high/config")) {
    throw Error(Location{checkpoint.path(), 0, 0, "high"},
                "checkpoint has a high level but this agent is flat (--algo sac)");
  }
  if (obs_norm_ && !checkpoint.Has("obs_norm")) {
    throw Error(Location{checkpoint.path(), 0, 0, "obs_norm"},
                "checkpoint has no observation statistics (was it trained without "
                "normalize_obs?)");
  }
  if (!obs_norm_ && checkpoint.Has("obs_norm")) {
    throw Error(Location{checkpoint.path(), 0, 0, "obs_norm"},
                "checkpoint has observation statistics but this agent does not normalize "
                "(normalize_obs=false)");
  }
  low_->Load(checkpoint, "low");
  if (has_replay) low_replay_->Load(checkpoint, "replay_low");
  if (obs_norm_) obs_norm_->Load(checkpoint, "obs_norm");
  if (high_) {
    high_->Load(checkpoint, "high");
    if (has_replay) high_replay_->Load(checkpoint, "replay_high");
  }
  subtask_started_ = false;
  subtask_steps_ = 0;
}

}  // namespace brhpo
