// Trainer: the training loop of BrHPO as a resumable object, one env step per Step().
//
//   Trainer trainer(config, &env, &eval_env);
//   while (trainer.Step()) {
//     if (trainer.episode_finished()) ... trainer.last_episode() ...
//     if (trainer.eval_finished())    ... trainer.last_eval() ...
//   }
//
// Evaluation runs at the end of the training episode in which env_steps crossed a multiple of
// eval_every, and once more when training ends. Training ends at the first episode end at or
// after config.steps env steps, so every stop (and every checkpoint) is at an episode
// boundary: Save() there captures the whole state (both levels, both replays, every RNG and
// counter), and a Trainer that Load()s it continues bit for bit like the uninterrupted run.
// Evaluations draw from their own generator, seeded from (seed, env_steps), so they never
// perturb training. No files, logging or CLI here (train_run.h and run_directory.h).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "agent/brhpo/brhpo.h"
#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/evaluate.h"
#include "agent/brhpo/subtask_stats.h"
#include "agent/sac/checkpoint.h"
#include "common/rng.h"
#include "sim/env.h"

namespace brhpo {

// The generator every evaluation of a run with this seed starts from, so the evaluation at a
// step and `brhpo eval` of that step's checkpoint see the same episodes.
Rng EvalRng(uint64_t seed);

// The env steps of training a Trainer checkpoint was taken at (reads its "trainer" section;
// brhpo::Error naming the file when it is missing or malformed).
int64_t CheckpointEnvSteps(const Checkpoint& checkpoint);

// Refuses (brhpo::Error naming the file and the "trainer" section) a checkpoint that another run
// wrote: another algorithm, world or seed, or a config that differs in a key that decides how
// the agent acts (k, subgoal_range, high_normalized, clip_subgoals, observe_achieved, distance,
// the network sizes). Both values are named. `brhpo eval` and `brhpo render` use it on the
// checkpoint they are given.
void CheckCheckpointBelongsTo(const Checkpoint& checkpoint, const BrhpoConfig& config);

// A trained agent read back from a checkpoint of this run, and the env steps it was taken at.
struct TrainedPolicy {
  std::unique_ptr<BrhpoAgent> agent;
  int64_t env_steps = 0;
};
// CheckCheckpointBelongsTo, then the agent's weights and state (brhpo::Error naming the file on
// any mismatch, including the observation and action sizes of spec). What `brhpo eval` and
// `brhpo render` evaluate.
TrainedPolicy LoadTrainedPolicy(const Checkpoint& checkpoint, const BrhpoConfig& config,
                                const EnvSpec& spec);

// One finished training episode.
struct EpisodeMetrics {
  int64_t step = 0;          // env steps of training after the episode
  int64_t episode = 0;       // 1-based episode count
  int length = 0;            // env steps in the episode
  float episode_return = 0;  // sum of task rewards
  bool success = false;      // threshold met at some step
  float final_distance = 0;
  float reachability = 0;  // mean R over its subtasks (NaN for flat SAC)
  int subtasks = 0;
  bool random_phase = false;    // the episode began in the uniform start phase
  bool physics_failed = false;  // the episode ended in a physics failure
  UpdateTotals updates;         // update counts and summed losses during the episode
  // The high level's diagnostics over the episode's subtasks (NaN for flat SAC).
  float r_p50 = 0, r_p90 = 0, r_max = 0;  // quantiles of R
  float saturation = 0;                   // share of subgoal dimensions at the box face
  float subgoal_norm = 0;                 // mean |g_rel|
  float reach = 0;                        // mean |psi(s_end) - psi(s_start)|
  float subgoal_free = 0;                 // share of subgoals in free space
  float subgoal_clipped = 0;              // share clipped to the world's extent
  // 1 when the robot was down at some step (GoalEnv::counts_falls: HumanoidMaze), else 0; NaN
  // where the world does not count falls.
  float fell = std::numeric_limits<float>::quiet_NaN();
  // Share of the episode's steps with the robot up (not fallen); NaN as fell.
  float upright = std::numeric_limits<float>::quiet_NaN();
};

// A warning when one level's critic ended the episode's updates with a mean Q above the most
// any policy can be worth (UpdateTotals' value bounds, at the updates' temperatures): the
// critic has diverged, and the policy it trains follows values that no reward supports. high
// picks the high level's critic, otherwise the low level's (the flat SAC's for --algo sac).
// Empty when that critic is within its bound or did not update.
std::string CriticDivergenceWarning(const EpisodeMetrics& m, const BrhpoConfig& config, bool high);

class Trainer {
 public:
  // env and eval_env must outlive the trainer and may not be the same object. Builds the
  // agent from config (brhpo::Error for a bad field or a size mismatch).
  Trainer(const BrhpoConfig& config, GoalEnv* env, GoalEnv* eval_env);
  ~Trainer();

  // Runs one env step (starting an episode first when none is open) with the updates due,
  // and at an episode end the evaluation due. Returns false, without stepping, once training
  // is done.
  bool Step();
  // While profile is not null, every Step adds the seconds of its parts to it (StepProfile;
  // not owned; null turns profiling off). For benchmarks: it reads the clock about eight times
  // a step.
  void set_profile(StepProfile* profile);

  bool done() const;
  bool at_episode_boundary() const { return !episode_open_; }
  int64_t env_steps() const { return env_steps_; }
  int64_t episodes() const { return episodes_; }

  // Events of the last Step().
  bool episode_finished() const { return episode_finished_; }
  const EpisodeMetrics& last_episode() const { return last_episode_; }
  bool eval_finished() const { return eval_finished_; }
  const EvalResult& last_eval() const { return last_eval_; }
  // True when the last Step ended an episode in which env_steps crossed a multiple of
  // checkpoint_every (numbered checkpoints); the caller decides where to write it.
  bool checkpoint_due() const { return checkpoint_due_; }

  // Called with the evaluation environment before every evaluation (e.g. to rewind a task's
  // cycle of evaluation goals, so that every evaluation sees the same episodes).
  void set_before_eval(std::function<void(GoalEnv&)> hook) { before_eval_ = std::move(hook); }

  // Changes the training budget (e.g. a resumed run given a new --steps).
  void set_steps(int64_t steps) { config_.steps = steps; }
  const BrhpoConfig& config() const { return config_; }
  BrhpoAgent& agent() { return *agent_; }

  // Full state at an episode boundary (brhpo::Error otherwise); without with_replay, all but
  // the replays (a snapshot for eval and render, not for resuming). Load checks the stored
  // config against this trainer's (algo, world, sizes) and every section before changing
  // anything, and refuses a snapshot without replays.
  void Save(Checkpoint* checkpoint, bool with_replay = true) const;
  void Load(const Checkpoint& checkpoint);

 private:
  void BeginEpisode();
  void EndEpisode(const StepResult& last);
  void RunEvaluation();

  BrhpoConfig config_;
  GoalEnv* env_;
  GoalEnv* eval_env_;
  std::function<void(GoalEnv&)> before_eval_;
  std::unique_ptr<BrhpoAgent> agent_;
  StepProfile* profile_ = nullptr;  // set_profile
  Rng env_rng_;                     // episode resets
  Rng act_rng_;                     // exploration noise and the start phase's uniform draws
  Rng update_rng_;                  // replay sampling and update noise

  int64_t env_steps_ = 0;
  int64_t episodes_ = 0;
  int64_t last_eval_step_ = -1;  // env_steps at the latest evaluation (-1: none yet)
  bool episode_open_ = false;

  // The open episode.
  ResetResult state_;
  StepResult step_;
  int episode_length_ = 0;
  float episode_return_ = 0;
  bool episode_success_ = false;
  int episode_down_steps_ = 0;  // steps with the robot down (fell, upright)
  SubtaskStats episode_stats_;  // the episode's subtasks: R, saturation, ...
  bool episode_random_ = false;
  int64_t episode_start_step_ = 0;

  // Events of the last Step.
  bool episode_finished_ = false;
  bool eval_finished_ = false;
  bool checkpoint_due_ = false;
  EpisodeMetrics last_episode_;
  EvalResult last_eval_;
};

}  // namespace brhpo
