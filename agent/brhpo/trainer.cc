#include "agent/brhpo/trainer.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "common/clock.h"
#include "common/error.h"

namespace brhpo {
namespace {

constexpr uint32_t kTrainerStateVersion = 1;

}  // namespace

Rng EvalRng(uint64_t seed) { return Rng(seed ^ 0x9E3779B97F4A7C15ULL); }

namespace {

// The fixed head of a checkpoint's "trainer" section, in the order Trainer::Save writes it.
struct TrainerHeader {
  std::string algo;
  std::string world;
  uint64_t seed = 0;
  std::string config_text;  // the run's resolved config, as `config.txt` has it
  int64_t env_steps = 0;
  int64_t episodes = 0;
  int64_t last_eval_step = 0;
};

TrainerHeader ReadTrainerHeader(SectionReader& r) {
  if (r.U32() != kTrainerStateVersion) r.Fail("unsupported trainer state version");
  TrainerHeader h;
  h.algo = r.String();
  h.world = r.String();
  h.seed = r.U64();
  h.config_text = r.String();
  h.env_steps = r.I64();
  h.episodes = r.I64();
  h.last_eval_step = r.I64();
  return h;
}

// Refuses a checkpoint of another algorithm, world (by name: a world file may have moved; the
// sizes are checked by the agent) or seed, naming both values.
void CheckIdentity(const SectionReader& r, const TrainerHeader& h, const BrhpoConfig& config) {
  if (h.algo != AlgoName(config.algo)) {
    r.Fail("algo is '" + h.algo + "' in the file, '" + AlgoName(config.algo) + "' in this run");
  }
  if (WorldName(h.world) != WorldName(config.world)) {
    r.Fail("world is '" + WorldName(h.world) + "' in the file, '" + WorldName(config.world) +
           "' in this run");
  }
  if (h.seed != config.seed) {
    r.Fail("seed is " + std::to_string(h.seed) + " in the file, " + std::to_string(config.seed) +
           " in this run");
  }
}

}  // namespace

int64_t CheckpointEnvSteps(const Checkpoint& checkpoint) {
  SectionReader r(checkpoint, "trainer");
  return ReadTrainerHeader(r).env_steps;
}

void CheckCheckpointBelongsTo(const Checkpoint& checkpoint, const BrhpoConfig& config) {
  SectionReader r(checkpoint, "trainer");
  const TrainerHeader h = ReadTrainerHeader(r);
  CheckIdentity(r, h, config);
  BrhpoConfig stored = DefaultConfigFor(config.world);
  try {
    ApplyConfigText(&stored, h.config_text, checkpoint.path() + " (trainer config)");
  } catch (const Error& e) {
    r.Fail(std::string("its config does not read back: ") + e.what());
  }
  // What the networks' shapes and the meaning of their outputs depend on. Learning rates,
  // lambdas and the like only shape training, and a resume may change them with --set.
  static const char* const kActing[] = {"k",
                                        "subgoal_range",
                                        "high_normalized",
                                        "clip_subgoals",
                                        "observe_achieved",
                                        "normalize_obs",
                                        "distance",
                                        "hidden_width",
                                        "hidden_layers"};
  for (const std::string key : kActing) {
    const std::string mine = GetConfigValue(config, key), theirs = GetConfigValue(stored, key);
    if (mine != theirs) {
      r.Fail(key + " is " + theirs + " in the file, " + mine +
             " in this run (a checkpoint of another run?)");
    }
  }
}

TrainedPolicy LoadTrainedPolicy(const Checkpoint& checkpoint, const BrhpoConfig& config,
                                const EnvSpec& spec) {
  CheckCheckpointBelongsTo(checkpoint, config);
  TrainedPolicy policy;
  Rng unused(0);  // the weights come from the file
  policy.agent = std::make_unique<BrhpoAgent>(config, spec, unused);
  policy.agent->Load(checkpoint, /*need_replay=*/false);
  policy.env_steps = CheckpointEnvSteps(checkpoint);
  return policy;
}

Trainer::Trainer(const BrhpoConfig& config, GoalEnv* env, GoalEnv* eval_env)
    : config_(config), env_(env), eval_env_(eval_env) {
  if (env == nullptr || eval_env == nullptr || env == eval_env) {
    throw Error("Trainer needs two distinct environments (training and evaluation)");
  }
  config_.Validate();
  // One seed, split into independent streams: weights, resets, acting, updates.
  Rng root(config_.seed);
  Rng init_rng(root.Split());
  env_rng_ = Rng(root.Split());
  act_rng_ = Rng(root.Split());
  update_rng_ = Rng(root.Split());
  agent_ = std::make_unique<BrhpoAgent>(config_, EnvSpec::Of(*env), init_rng);
  // Room for an episode's subtasks (at most ceil(T / k) + 1), so that Add never allocates.
  episode_stats_ = SubtaskStats(env->max_episode_steps() / config_.k + 2);
}

Trainer::~Trainer() = default;

bool Trainer::done() const { return !episode_open_ && env_steps_ >= config_.steps; }

void Trainer::BeginEpisode() {
  env_->Reset(env_rng_, GoalMode::kTrain, &state_);
  agent_->BeginEpisode(state_);
  episode_open_ = true;
  episode_length_ = 0;
  episode_return_ = 0;
  episode_success_ = false;
  episode_down_steps_ = 0;
  episode_stats_.Clear();
  episode_random_ = env_steps_ < config_.start_steps;
  episode_start_step_ = env_steps_;
}

bool Trainer::Step() {
  episode_finished_ = eval_finished_ = checkpoint_due_ = false;
  if (done()) return false;
  const bool timed = profile_ != nullptr;
  const double t0 = timed ? SteadySeconds() : 0.0;
  if (!episode_open_) BeginEpisode();
  const double t1 = timed ? SteadySeconds() : 0.0;

  // Act (uniformly during the start phase), step, learn.
  const ActMode mode = env_steps_ < config_.start_steps ? ActMode::kRandom : ActMode::kExplore;
  const Eigen::VectorXf& action =
      agent_->Act(state_.observation, state_.achieved_goal, mode, act_rng_);
  const double t2 = timed ? SteadySeconds() : 0.0;
  env_->Step(action, &step_);
  const double t3 = timed ? SteadySeconds() : 0.0;
  const bool subtask_ended = agent_->Observe(step_, /*learn=*/true, &update_rng_);
  const double t4 = timed ? SteadySeconds() : 0.0;
  ++env_steps_;
  agent_->UpdateAfterStep(env_steps_, update_rng_);

  // Episode bookkeeping.
  ++episode_length_;
  episode_return_ += step_.reward;
  episode_success_ = episode_success_ || step_.success;
  episode_down_steps_ += step_.fallen ? 1 : 0;
  if (subtask_ended) {
    const SubtaskSummary& sub = agent_->last_subtask();
    episode_stats_.Add(sub, env_->IsFreeGoal(sub.subgoal));
  }
  state_.observation = step_.observation;
  state_.achieved_goal = step_.achieved_goal;
  if (step_.terminated || step_.truncated || step_.physics_failed ||
      agent_->FallEndsEpisode(step_)) {
    EndEpisode(step_);
  }
  if (timed) {
    profile_->total += SteadySeconds() - t0;
    profile_->env += (t1 - t0) + (t3 - t2);  // the reset at an episode start counts as env
    profile_->act += t2 - t1;
    profile_->observe += t4 - t3;
    ++profile_->steps;
  }
  return true;
}

void Trainer::set_profile(StepProfile* profile) {
  profile_ = profile;
  agent_->set_profile(profile);
}

void Trainer::EndEpisode(const StepResult& last) {
  episode_open_ = false;
  ++episodes_;
  EpisodeMetrics& m = last_episode_;
  m.step = env_steps_;
  m.episode = episodes_;
  m.length = episode_length_;
  m.episode_return = episode_return_;
  m.success = episode_success_;
  m.final_distance = last.distance;
  m.subtasks = episode_stats_.count();
  m.reachability = episode_stats_.MeanR();
  m.random_phase = episode_random_;
  m.physics_failed = last.physics_failed;
  m.r_p50 = episode_stats_.RQuantile(0.5);
  m.r_p90 = episode_stats_.RQuantile(0.9);
  m.r_max = episode_stats_.RQuantile(1.0);
  m.saturation = episode_stats_.Saturation();
  m.subgoal_norm = episode_stats_.SubgoalNorm();
  m.reach = episode_stats_.Reach();
  m.subgoal_free = episode_stats_.FreeShare();
  m.subgoal_clipped = episode_stats_.ClippedShare();
  m.fell = env_->counts_falls() ? (episode_down_steps_ > 0 ? 1.0f : 0.0f) : std::nanf("");
  m.upright = env_->counts_falls() && episode_length_ > 0
                  ? 1.0f - static_cast<float>(episode_down_steps_) / episode_length_
                  : std::nanf("");
  m.updates = agent_->TakeUpdateTotals();
  episode_finished_ = true;

  const auto crossed = [this](int64_t every) {
    return every > 0 && env_steps_ / every > episode_start_step_ / every;
  };
  checkpoint_due_ = crossed(config_.checkpoint_every);
  if (crossed(config_.eval_every) || (done() && last_eval_step_ != env_steps_)) RunEvaluation();
}

void Trainer::RunEvaluation() {
  Rng rng = EvalRng(config_.seed);
  if (before_eval_) before_eval_(*eval_env_);
  last_eval_ = Evaluate(*eval_env_, *agent_, config_.eval_episodes, config_.record_episodes, rng,
                        env_steps_);
  last_eval_step_ = env_steps_;
  eval_finished_ = true;
}

void Trainer::Save(Checkpoint* checkpoint, bool with_replay) const {
  if (episode_open_) throw Error("Trainer::Save: only between episodes");
  agent_->Save(checkpoint, with_replay);
  SectionWriter w;
  w.U32(kTrainerStateVersion);
  w.String(AlgoName(config_.algo));
  w.String(config_.world);
  w.U64(config_.seed);
  w.String(ConfigToText(config_));
  w.I64(env_steps_);
  w.I64(episodes_);
  w.I64(last_eval_step_);
  w.String(env_rng_.SaveState());
  w.String(act_rng_.SaveState());
  w.String(update_rng_.SaveState());
  checkpoint->Put("trainer", w.Take());
}

void Trainer::Load(const Checkpoint& checkpoint) {
  // Read and check the trainer's own section before anything changes.
  SectionReader r(checkpoint, "trainer");
  const TrainerHeader h = ReadTrainerHeader(r);
  Rng env_rng, act_rng, update_rng;
  env_rng.RestoreState(r.String());
  act_rng.RestoreState(r.String());
  update_rng.RestoreState(r.String());
  r.Finish();
  CheckIdentity(r, h, config_);
  agent_->Load(checkpoint);
  env_steps_ = h.env_steps;
  episodes_ = h.episodes;
  last_eval_step_ = h.last_eval_step;
  env_rng_ = env_rng;
  act_rng_ = act_rng;
  update_rng_ = update_rng;
  episode_open_ = false;
  episode_finished_ = eval_finished_ = checkpoint_due_ = false;
}

std::string CriticDivergenceWarning(const EpisodeMetrics& m, const BrhpoConfig& config, bool high) {
  const UpdateTotals& u = m.updates;
  const int64_t n = high ? u.high_updates : u.low_updates;
  if (n <= 0) return "";
  const double mean_q = (high ? u.high_mean_q : u.low_mean_q) / static_cast<double>(n);
  const double bound = (high ? u.high_value_bound : u.low_value_bound) / static_cast<double>(n);
  if (!(mean_q > bound)) return "";
  const std::string level = !config.hierarchical() ? "critic"
                            : high                 ? "high-level critic"
                                                   : "low-level critic";
  char head[256];
  std::snprintf(head, sizeof(head),
                "warning: step %lld: the %s's mean Q is %+.1f, above %+.1f, the most any policy "
                "can be worth here (no reward above %g, entropy at most the action box's)",
                static_cast<long long>(m.step), level.c_str(), mean_q, bound,
                high ? 0.0 : static_cast<double>(config.LowRewardMax()));
  std::string text = head;
  text += ": it has diverged, and its policy follows values no reward supports.";
  text += config.value_cap
              ? " value_cap is on and did not hold it."
              : " `--set value_cap=true` caps its targets at that bound (agent/brhpo/README.md, "
                "\"A diverged critic is named in the log\").";
  return text;
}

}  // namespace brhpo
