// BrhpoAgent: the two-level agent of BrHPO (docs/algorithm.md), and the flat SAC baseline.
//
// The agent owns both SAC levels, both replay buffers (D_h, D_l) and the per-subtask buffer.
// A training or evaluation loop drives it one env step at a time:
//
//   agent.BeginEpisode(reset);
//   loop: a = agent.Act(obs, achieved, mode, rng); env.Step(a, &step);
//         agent.Observe(step, learn); agent.UpdateAfterStep(env_steps, rng);
//
// Act picks a new relative subgoal g_rel at every subtask start (every k steps) and holds the
// absolute subgoal g = psi(s_ik) + g_rel for the subtask. Observe computes the low-level reward,
// and when the subtask ends (k steps, or the episode ended) its reachability R, the bonus, and
// pushes the subtask's transitions to D_l and D_h (only when learn is true). UpdateAfterStep runs
// the updates the schedule asks for. Variant `sac` has no high level: the policy is conditioned
// on the task goal and learns from the task reward.
//
// Sizes are fixed at construction; Act, Observe and UpdateAfterStep allocate nothing.
// Not thread-safe (one loop drives one agent).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/reachability.h"
#include "agent/sac/checkpoint.h"
#include "agent/sac/obs_normalizer.h"
#include "agent/sac/replay_buffer.h"
#include "agent/sac/sac.h"
#include "common/rng.h"
#include "sim/env.h"

namespace brhpo {

// The environment's sizes and boxes, as the agent needs them.
struct EnvSpec {
  int obs_dim = 0;
  int action_dim = 0;
  int goal_dim = 0;
  BoxSpace action_space;   // (action_dim)
  BoxSpace subgoal_space;  // relative subgoal box (goal_dim)
  // GoalEnv::achieved_in_observation (for low_egocentric).
  std::vector<int> achieved_in_observation;
  BoxSpace goal_bounds;          // where psi(s) can lie (goal_dim; +-inf when unbounded)
  GoalEnv::GoalBall goal_reach;  // the ball psi(s) cannot leave (radius +inf when none)
  int max_episode_steps = 0;
  bool counts_falls = false;  // GoalEnv::counts_falls (for upright_bonus)
  // For the task reward of relabelled goals (GoalEnv::TaskReward); may be null when
  // high_relabel is 0. Not owned; must outlive the agent.
  const GoalEnv* env = nullptr;
  static EnvSpec Of(const GoalEnv& env);
};

// How the agent chooses: uniformly in the boxes (the start phase), by sampling the policies
// (training), or by the policies' means (evaluation).
enum class ActMode { kRandom, kExplore, kDeterministic };

// The last finished subtask (for metrics and trajectories).
struct SubtaskSummary {
  int steps = 0;              // env steps it lasted (k, or fewer at an episode end)
  Eigen::VectorXf start;      // psi(s_ik), (goal_dim)
  Eigen::VectorXf end;        // psi(s) where it ended, (goal_dim)
  Eigen::VectorXf subgoal;    // absolute subgoal g, (goal_dim)
  Eigen::VectorXf relative;   // g_rel, (goal_dim)
  float reachability = 0.0f;  // R_i (Eq. 4)
  float high_reward = 0.0f;   // r_h: sum of the task rewards over the subtask (Eq. 2)
  // Share of the subgoal's dimensions at the box face: |u| > 0.99 with u the relative subgoal
  // in normalized [-1, 1] units (the high level's tanh output).
  float saturation = 0.0f;
  bool clipped = false;  // the absolute subgoal was clipped to the world's extent
};

// Running sums of the update statistics since the last TakeUpdateStats.
struct UpdateTotals {
  int64_t low_updates = 0, high_updates = 0;
  double low_critic_loss = 0, low_actor_loss = 0, low_alpha = 0;
  double high_critic_loss = 0, high_actor_loss = 0, high_alpha = 0, high_reg_term = 0;
  // Policy entropy (-log pi of the update's sample) and mean Q per level: a high level whose
  // entropy collapses while |Q| grows has stopped exploring.
  double low_entropy = 0, high_entropy = 0, low_mean_q = 0, high_mean_q = 0;
  // High level: mean per-sample norms of dQ/da and of the lambda1 term's d/da at the policy
  // sample (in the high SAC's action units), to compare the two pulls on the subgoal.
  double high_q_grad = 0, high_reg_grad = 0;
  // Fraction of the critic targets' bootstrapped values above Q_max (value_cap; 0 when off).
  double low_value_capped = 0, high_value_capped = 0;
  // Sac::ValueBound at each update's temperature, whether value_cap is on or not: the most any
  // policy can be worth. A mean Q above it is a diverged critic (CriticDivergenceWarning).
  double low_value_bound = 0, high_value_bound = 0;
};

// Wall-clock seconds that training steps spend in each of their parts, filled while a
// profile is set (Trainer::set_profile; `brhpo bench train` prints it). The agent fills the
// updates' parts, the trainer the rest; `total` is the whole Step, so total minus the parts is
// the bookkeeping.
struct StepProfile {
  // One level's updates: seconds drawing batches, seconds in SAC steps, and their number.
  struct Updates {
    double sample = 0, step = 0;
    int64_t count = 0;
  };
  double total = 0, act = 0, env = 0, observe = 0;
  Updates low, high;
  int64_t steps = 0;
};

class BrhpoAgent {
 public:
  // Validates config (brhpo::Error naming a bad field) and builds the levels; all weights
  // are drawn from init_rng. Replay buffers are allocated here, at full capacity.
  BrhpoAgent(const BrhpoConfig& config, const EnvSpec& spec, Rng& init_rng);
  ~BrhpoAgent();

  // ---- Acting ----
  // Starts an episode at the reset state (no subtask open).
  void BeginEpisode(const ResetResult& reset);
  // The action for the current state (obs, psi(s)); picks a new subgoal first when a subtask
  // starts. The returned reference stays valid until the next Act.
  const Eigen::VectorXf& Act(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                             ActMode mode, Rng& rng);
  // Records the result of the last Act's action. Returns true when this step ended a subtask
  // (then last_subtask() describes it). With learn, finished transitions go to the replays;
  // with high_relabel > 0 (low_relabel > 0) the relabelled copies are drawn from *rng at the
  // episode's (subtask's) end; rng must then be given.
  bool Observe(const StepResult& result, bool learn, Rng* rng = nullptr);
  // Whether a training step ends its episode beyond the environment's own ends: a fall, with
  // fall_terminal (Observe, with learn, closes the subtask there; the trainer ends the episode).
  bool FallEndsEpisode(const StepResult& result) const {
    return config_.fall_terminal && result.fallen;
  }
  // The low level's deterministic action (its policy's mean) for the state (obs, psi(s))
  // towards an absolute subgoal of the caller's, as Act would give it under that subgoal.
  // Touches nothing of the episode (no subtask is opened or held): the low-level probe
  // (low_probe.h) drives the low level with it. Throws brhpo::Error for the flat agent.
  // The returned reference stays valid until the next ActLow.
  const Eigen::VectorXf& ActLow(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                                const Eigen::VectorXf& subgoal);
  // The high level at the state (obs, psi(s)) for the task goal `desired`, touching nothing of
  // the episode (high_qmap.h maps them): the relative subgoal g_rel its deterministic policy
  // asks for (before clip_subgoals), and its critic's min_j Q for a relative subgoal in the
  // subgoal box. Throw brhpo::Error for the flat agent.
  Eigen::VectorXf HighSubgoal(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                              const Eigen::VectorXf& desired);
  float HighQ(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
              const Eigen::VectorXf& desired, const Eigen::VectorXf& relative);

  // ---- Learning ----
  // Runs the updates due after env step number env_step (1-based count of training steps):
  // one low-level update per low_update_every steps once D_l holds a batch, one high-level
  // update per high_update_every steps once D_h holds a batch.
  void UpdateAfterStep(int64_t env_step, Rng& rng);
  // One low-level update outside the schedule (a batch from D_l and a SAC step), for
  // benchmarks that time updates back to back. Requires D_l to hold a batch.
  void ExtraLowUpdate(Rng& rng);
  // While profile is not null, UpdateAfterStep adds the seconds of its batch draws and SAC
  // steps to it (not owned; null turns profiling off).
  void set_profile(StepProfile* profile) { profile_ = profile; }

  // ---- State ----
  const BrhpoConfig& config() const { return config_; }
  const EnvSpec& spec() const { return spec_; }
  bool hierarchical() const { return config_.hierarchical(); }
  // The absolute subgoal of the open subtask (the task goal for the flat agent).
  const Eigen::VectorXf& subgoal() const { return subgoal_; }
  bool subtask_open() const { return subtask_started_; }
  const SubtaskSummary& last_subtask() const { return last_; }
  const ReplayBuffer& low_replay() const { return *low_replay_; }
  const ReplayBuffer* high_replay() const { return high_replay_.get(); }
  Sac& low() { return *low_; }
  Sac* high() { return high_.get(); }
  const UpdateTotals& update_totals() const { return totals_; }
  // Returns the sums since the last call and clears them.
  UpdateTotals TakeUpdateTotals();

  // Saves and restores both levels, both replays and the counters. Only between episodes
  // (no subtask open); Load validates every size before changing anything. Without
  // with_replay the file holds the policy only (a run's numbered snapshots): Load then leaves
  // the replays empty when need_replay is false and refuses the file when it is true.
  void Save(Checkpoint* checkpoint, bool with_replay = true) const;
  void Load(const Checkpoint& checkpoint, bool need_replay = true);
  // Whether a file BrhpoAgent::Save wrote holds the replays (a full state, not a snapshot).
  static bool HasReplays(const Checkpoint& checkpoint);

 private:
  void BeginSubtask(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved, ActMode mode,
                    Rng& rng);
  void EndSubtask(bool learn, Rng* rng);
  // The hindsight copies of the n transitions of the subtask just ended into D_l
  // (low_relabel > 0).
  void RelabelSubtask(int n, Rng& rng);
  // Transition j of the open subtask into D_l under subgoal g with the given reward, its goal
  // inputs g (or g - psi(s_j) and g - psi(s_j+1) with low_goal_relative).
  void AddLowTransition(int j, const Eigen::VectorXf& g, float reward);
  bool ObserveFlat(const StepResult& result, float mask, bool learn);
  // upright_bonus where the robot is up after the step, else 0.
  float UprightBonus(const StepResult& result) const {
    return result.fallen ? 0.0f : config_.upright_bonus;
  }
  // [obs; psi(s)] with observe_achieved, obs otherwise, into *out (net_obs_dim_).
  // What the networks see of a net observation: obs itself, or its normalized copy (in
  // net_input_) with normalize_obs.
  const Eigen::VectorXf& NetInput(const Eigen::VectorXf& obs);
  // NetInput with the entries low_egocentric hides set to 0 (in low_input_): what the low level
  // sees of a net observation.
  const Eigen::VectorXf& LowInput(const Eigen::VectorXf& obs);
  // The low level's action into *action for the net observation net_obs at psi(s) = achieved
  // towards the absolute subgoal: its goal input is the subgoal, or subgoal - psi(s) (written to
  // *goal) with low_goal_relative; its observation LowInput(net_obs). What Act and ActLow share.
  void LowAct(const Eigen::VectorXf& net_obs, const Eigen::VectorXf& achieved,
              const Eigen::VectorXf& subgoal, bool deterministic, Rng& rng, Eigen::VectorXf* goal,
              Eigen::VectorXf* action);
  // Draws a batch from `replay` into `batch`, its observations normalized when the agent
  // normalizes them (the same map NetInput applies before Act).
  void SampleBatch(const ReplayBuffer& replay, Rng& rng, Batch* batch) const;
  // A batch from `replay` into *batch and one step of `sac` on it, timed into *timing unless
  // that is null.
  SacUpdateStats SampleAndStep(const ReplayBuffer& replay, Sac& sac, Batch* batch, Rng& rng,
                               ActorExtraTerm* extra, StepProfile::Updates* timing);
  void NetObservation(const Eigen::VectorXf& obs, const Eigen::VectorXf& achieved,
                      Eigen::VectorXf* out) const;
  // The high SAC's action u and the relative subgoal g_rel, either way: g_rel = center + half * u
  // with high_normalized, u itself otherwise. Into sized vectors, allocating nothing.
  void HighActionToRelative(const Eigen::VectorXf& u, Eigen::VectorXf* relative) const;
  void RelativeToHighAction(const Eigen::VectorXf& relative, Eigen::VectorXf* u) const;
  // The episode's hindsight copies of its subtasks into D_h (high_relabel > 0).
  void RelabelEpisode(Rng& rng);

  BrhpoConfig config_;
  EnvSpec spec_;
  std::unique_ptr<Sac> low_, high_;                         // high_ null for the flat agent
  std::unique_ptr<ReplayBuffer> low_replay_, high_replay_;  // D_l and D_h
  Batch low_batch_, high_batch_;
  // normalize_obs: the statistics of every training observation; the networks' observation
  // inputs (Act's and the sampled batches') go through it. Null otherwise.
  std::unique_ptr<ObsNormalizer> obs_norm_;
  StepProfile* profile_ = nullptr;                     // set_profile
  Eigen::VectorXf net_input_;                          // NetInput's scratch (net_obs_dim_)
  std::unique_ptr<ActorExtraTerm> reachability_term_;  // lambda1 * R~ (null when lambda1 = 0)

  // The episode.
  Eigen::VectorXf desired_;   // task goal g-hat (goal_dim)
  Eigen::VectorXf obs_;       // s_t, observation the last action was chosen for (obs_dim)
  Eigen::VectorXf achieved_;  // psi(s_t) (goal_dim)
  Eigen::VectorXf action_;    // a_t, env units (action_dim)
  int net_obs_dim_ = 0;       // what both levels observe: obs_dim (+ goal_dim)
  Eigen::VectorXf next_obs_;  // scratch: the network observation after a step

  // The open subtask and its buffer (docs/algorithm.md, "The mutual response mechanism").
  bool subtask_started_ = false;
  int subtask_steps_ = 0;                  // transitions held so far (<= k)
  Eigen::VectorXf subgoal_;                // absolute g (goal_dim)
  Eigen::VectorXf relative_;               // g_rel (goal_dim)
  Eigen::VectorXf high_action_;            // the high SAC's action: u (normalized) or g_rel
  Eigen::VectorXf sub_center_, sub_half_;  // g_rel = center + half * u
  Eigen::VectorXf subtask_obs_;            // s_ik (obs_dim)
  Eigen::VectorXf subtask_start_;          // psi(s_ik) (goal_dim)
  Eigen::VectorXf subtask_end_;            // psi(s) after the latest step (goal_dim)
  Eigen::VectorXf end_obs_;                // s after the latest step (obs_dim)
  float high_reward_ = 0.0f;               // sum of task rewards so far (Eq. 2)
  bool subtask_terminated_ = false;        // a real termination inside the subtask
  Eigen::MatrixXf held_obs_;               // (obs_dim x k)
  Eigen::MatrixXf held_action_;            // (action_dim x k)
  Eigen::VectorXf held_reward_;            // r_l per step (k)
  Eigen::VectorXf held_upright_;           // upright_bonus or 0 per step (k)
  Eigen::MatrixXf held_next_obs_;          // (obs_dim x k)
  Eigen::VectorXf held_mask_;              // (k)
  Eigen::MatrixXf held_achieved_;          // psi(s) at subtask steps 0..k (goal_dim x k + 1)
  Eigen::VectorXf relabel_reward_;         // scratch: r_l per step for a relabelled subgoal (k)
  Eigen::VectorXf extra_;                  // [psi(s_ik); psi(s_end)] for D_h (2 goal_dim)
  SubtaskSummary last_;

  // The episode's subtasks, kept for hindsight relabelling (high_relabel > 0).
  int ep_steps_ = 0, ep_subtasks_ = 0;
  Eigen::MatrixXf ep_achieved_;  // psi(s_t), t = 0..steps (goal_dim x max_steps + 1)
  Eigen::MatrixXf ep_obs_, ep_action_, ep_next_obs_, ep_extra_;  // one column per subtask
  Eigen::VectorXf ep_mask_;
  Eigen::VectorXi ep_start_, ep_end_;  // step indices into ep_achieved_
  Eigen::VectorXf relabel_goal_;       // scratch (goal_dim)
  Eigen::VectorXf low_goal_;           // scratch: the low level's goal input (goal_dim)
  Eigen::VectorXf low_next_goal_;      // scratch: the same for a stored transition's s'
  Eigen::VectorXf probe_obs_, probe_goal_, probe_action_;  // ActLow's scratch
  Rng probe_rng_{0};                                       // ActLow draws nothing from it
  // low_egocentric: the net-observation entries the low level is not shown (empty when off),
  // and LowInput's scratch.
  std::vector<int> low_hidden_;
  Eigen::VectorXf low_input_;

  UpdateTotals totals_;
};

}  // namespace brhpo
