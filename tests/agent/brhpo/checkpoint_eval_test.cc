// EvaluateCheckpoint: a run's checkpoint evaluated after training gives the run's own last
// evaluation again, records every visual's pose with each trajectory when asked, and refuses
// another run's checkpoint; EvalJson; TrainRun: a whole training run as `brhpo train` makes it,
// resumed, and the flags a resume refuses.
#include "agent/brhpo/checkpoint_eval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "agent/brhpo/run_directory.h"
#include "agent/brhpo/train_run.h"
#include "agent/brhpo/trainer.h"
#include "common/error.h"
#include "tests/agent/brhpo/point_env.h"
#include "tests/support/temp_path.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;
using testing::PointEnv;

// PointEnv with a pose vector as sim/tasks' TaskEnv keeps it (record_poses): one visual,
// "point", at (x, y, 0) with the identity rotation, updated after every Reset and Step.
class PosedPointEnv final : public GoalEnv {
 public:
  std::string name() const override { return env_.name(); }
  int observation_dim() const override { return env_.observation_dim(); }
  int action_dim() const override { return env_.action_dim(); }
  int goal_dim() const override { return env_.goal_dim(); }
  const BoxSpace& action_space() const override { return env_.action_space(); }
  const BoxSpace& subgoal_space() const override { return env_.subgoal_space(); }
  int max_episode_steps() const override { return env_.max_episode_steps(); }
  float success_radius() const override { return env_.success_radius(); }
  double control_period() const override { return env_.control_period(); }
  float TaskReward(const Eigen::Ref<const Eigen::VectorXf>& a,
                   const Eigen::Ref<const Eigen::VectorXf>& d) const override {
    return env_.TaskReward(a, d);
  }
  Scene Snapshot() const override { return env_.Snapshot(); }
  void Reset(Rng& rng, GoalMode mode, ResetResult* out) override {
    env_.Reset(rng, mode, out);
    Keep(out->achieved_goal);
  }
  void Step(const Eigen::Ref<const Eigen::VectorXf>& action, StepResult* out) override {
    env_.Step(action, out);
    Keep(out->achieved_goal);
  }
  const Eigen::VectorXf& poses() const { return poses_; }

 private:
  void Keep(const Eigen::VectorXf& xy) {
    poses_.resize(7);
    poses_ << xy[0], xy[1], 0, 1, 0, 0, 0;
  }
  PointEnv env_;
  Eigen::VectorXf poses_;
};

BrhpoConfig TinyConfig() {
  BrhpoConfig c;
  c.world = "PointTest";
  c.seed = 5;
  c.k = 5;
  c.batch_size = 16;
  c.low_replay = 5000;
  c.high_replay = 1000;
  c.hidden_width = 16;
  c.threads = 1;
  c.steps = 100;
  c.start_steps = 60;
  c.eval_every = 100;
  c.eval_episodes = 2;
  c.record_episodes = 0;
  c.checkpoint_every = 100;
  return c;
}

TEST(EvaluateCheckpoint, GivesTheRunsEvaluationAgainWithThePosesWhenAsked) {
  const std::string run = testing::UniqueTempPath("ckpt_eval");
  fs::remove_all(run);
  const BrhpoConfig c = TinyConfig();
  EvalResult last;
  {
    PointEnv env, eval_env;
    Trainer t(c, &env, &eval_env);
    RunDirectory dir = RunDirectory::Create(run, c);
    TrainLoopOptions o;
    o.on_episode = [&](const Trainer& tr) {
      if (tr.eval_finished()) last = tr.last_eval();
    };
    TrainInRunDirectory(&t, &dir, o);
  }
  ASSERT_EQ(last.train_step, 100);
  const std::string ckpt = run + "/checkpoints/latest.ckpt";

  PosedPointEnv env;
  CheckpointEvalOptions options;
  options.episodes = 2;
  options.record = 2;
  options.visual_poses = &env.poses();
  options.visual_names = {"point"};
  const EvalResult r = EvaluateCheckpoint(ckpt, c, env, options);
  EXPECT_EQ(r.train_step, 100);
  EXPECT_EQ(r.metrics.episodes, 2);
  EXPECT_EQ(r.metrics.success_final, last.metrics.success_final);
  EXPECT_EQ(r.metrics.final_distance, last.metrics.final_distance);
  EXPECT_EQ(r.metrics.episode_return, last.metrics.episode_return);
  ASSERT_EQ(r.trajectories.size(), 2u);
  for (const Trajectory& t : r.trajectories) {
    EXPECT_EQ(t.visual_names, std::vector<std::string>{"point"});
    ASSERT_EQ(t.poses.size(), t.achieved.size());  // after the reset, then after each step
    ASSERT_EQ(t.achieved.size(), 51u);
    for (size_t i = 0; i < t.poses.size(); ++i) {
      ASSERT_EQ(t.poses[i].size(), 7u);
      EXPECT_EQ(t.poses[i][0], t.achieved[i][0]) << i;
      EXPECT_EQ(t.poses[i][1], t.achieved[i][1]) << i;
    }
  }
  // Without poses: the trajectories alone, as `brhpo eval --record` writes them.
  options.visual_poses = nullptr;
  options.record = 1;
  const EvalResult plain = EvaluateCheckpoint(ckpt, c, env, options);
  ASSERT_EQ(plain.trajectories.size(), 1u);
  EXPECT_TRUE(plain.trajectories[0].poses.empty());
  EXPECT_EQ(plain.metrics.final_distance, r.metrics.final_distance);
  // Stochastic actions (sampled from Rng(seed + 1)): another path from the same start.
  options.stochastic = true;
  const EvalResult sampled = EvaluateCheckpoint(ckpt, c, env, options);
  EXPECT_NE(sampled.trajectories[0].achieved.back(), plain.trajectories[0].achieved.back());

  // Another run's checkpoint (another seed) is refused, naming the file.
  BrhpoConfig other = c;
  other.seed = 6;
  try {
    EvaluateCheckpoint(ckpt, other, env, options);
    FAIL() << "evaluated another run's checkpoint";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(ckpt + ": error: trainer: seed is 5 in the file, 6", 0),
              0u)
        << e.what();
  }
  fs::remove_all(run);
}

TEST(EvalJson, OneObjectWithTheMetrics) {
  EvalResult r;
  r.train_step = 300;
  r.metrics.episodes = 4;
  r.metrics.success_final = 0.25f;
  r.metrics.success = 0.5f;
  r.metrics.final_distance = 1.5f;
  r.metrics.episode_return = -10.0f;
  r.metrics.reachability = 0.75f;
  r.metrics.r_to_success = 0.625f;
  r.metrics.physics_failed = 0.25f;
  r.metrics.fell = 0.5f;
  r.metrics.upright = 0.75f;
  const nlohmann::json j = nlohmann::json::parse(EvalJson(r, "run/x.ckpt", true));
  EXPECT_EQ(j.size(), 15u);
  EXPECT_TRUE(j.at("by_goal").is_null());  // no listed goals
  EXPECT_EQ(j.at("checkpoint"), "run/x.ckpt");
  EXPECT_EQ(j.at("step"), 300);
  EXPECT_EQ(j.at("episodes"), 4);
  EXPECT_EQ(j.at("success_final"), 0.25);
  EXPECT_EQ(j.at("success"), 0.5);
  EXPECT_EQ(j.at("final_distance"), 1.5);
  EXPECT_EQ(j.at("return"), -10.0);
  EXPECT_EQ(j.at("reachability"), 0.75);
  EXPECT_EQ(j.at("r_to_success"), 0.625);
  EXPECT_EQ(j.at("physics_failed"), 0.25);
  EXPECT_EQ(j.at("fell"), 0.5);
  EXPECT_EQ(j.at("upright"), 0.75);
  EXPECT_EQ(j.at("stochastic"), true);
  EXPECT_TRUE(j.at("start").is_null());  // the world's start
  const nlohmann::json moved =
      nlohmann::json::parse(EvalJson(r, "run/x.ckpt", true, Eigen::Vector2d(48, 16)));
  EXPECT_EQ(moved.at("start"), nlohmann::json::parse("[48.0, 16.0]"));
  // Where the world counts no falls both are null.
  r.metrics.fell = r.metrics.upright = std::nanf("");
  const nlohmann::json none = nlohmann::json::parse(EvalJson(r, "run/x.ckpt", true));
  EXPECT_TRUE(none.at("fell").is_null());
  EXPECT_TRUE(none.at("upright").is_null());
  // Per listed evaluation goal, in the list's order; a goal no episode asked for has null rates.
  r.metrics.by_goal = {
      GoalOutcome{Eigen::Vector2f(32, 8), 3, 1.0f, 1.0f, 2.5f},
      GoalOutcome{Eigen::Vector2f(66, 0), 0, std::nanf(""), std::nanf(""), std::nanf("")}};
  const nlohmann::json goals = nlohmann::json::parse(EvalJson(r, "run/x.ckpt", false));
  ASSERT_TRUE(goals.at("by_goal").is_array());
  ASSERT_EQ(goals.at("by_goal").size(), 2u);
  const nlohmann::json& g0 = goals.at("by_goal")[0];
  EXPECT_EQ(g0.at("goal"), nlohmann::json::parse("[32.0, 8.0]"));
  EXPECT_EQ(g0.at("episodes"), 3);
  EXPECT_EQ(g0.at("success_final"), 1.0);
  EXPECT_EQ(g0.at("success"), 1.0);
  EXPECT_EQ(g0.at("final_distance"), 2.5);
  EXPECT_EQ(goals.at("by_goal")[1].at("episodes"), 0);
  EXPECT_TRUE(goals.at("by_goal")[1].at("success_final").is_null());
}

int LineCount(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TrainWorld PointWorld(int* evaluations, std::vector<double>* sigmas = nullptr) {
  TrainWorld world;
  world.make_env = [sigmas](const std::string& name, double sigma) -> std::unique_ptr<GoalEnv> {
    if (sigmas) sigmas->push_back(sigma);
    if (name != "PointTest") throw Error("unknown test world '" + name + "'");
    return std::make_unique<PointEnv>();
  };
  world.before_eval = [evaluations](GoalEnv&) { ++*evaluations; };
  world.agent_block = [](const std::string&) {
    return std::vector<std::pair<std::string, std::string>>{{"k", "5"}};
  };
  return world;
}

TEST(TrainRun, ANewRunThenItsResumeWithALargerBudget) {
  const std::string run = testing::UniqueTempPath("train_run");
  fs::remove_all(run);
  int evaluations = 0;
  TrainRequest request;
  request.sources.world = "PointTest";
  request.sources.steps = 100;
  request.sources.seed = 3;
  request.sources.sets = {"batch_size=16",   "low_replay=5000", "high_replay=1000",
                          "hidden_width=16", "threads=1",       "start_steps=60",
                          "eval_every=100",  "eval_episodes=1", "checkpoint_every=100"};
  request.out = run;
  std::vector<double> sigmas;
  const TrainLoopResult first = TrainRun(request, PointWorld(&evaluations, &sigmas));
  // Both environments (training, evaluation) with the config's noise_sigma: the world's.
  EXPECT_EQ(sigmas.size(), 2u);
  for (double s : sigmas) EXPECT_LT(s, 0.0);
  EXPECT_FALSE(first.interrupted);
  // The numbered checkpoint of the budget's step, written after latest.ckpt.
  EXPECT_EQ(first.last_checkpoint, run + "/checkpoints/step_000000100.ckpt");
  EXPECT_TRUE(fs::exists(run + "/checkpoints/latest.ckpt"));
  EXPECT_EQ(evaluations, 1);  // at step 100, the end
  const BrhpoConfig written = RunDirectory::Open(run).config();
  EXPECT_EQ(written.seed, 3u);
  EXPECT_EQ(written.k, 5);  // the world's agent block
  EXPECT_EQ(written.batch_size, 16);
  // The run's own directory is refused to a new run.
  EXPECT_THROW(TrainRun(request, PointWorld(&evaluations)), Error);

  // Resumed with more steps (and a --set): continues from step 100 to 200.
  TrainRequest resume;
  resume.resume = run;
  resume.sources.steps = 200;
  resume.sources.sets = {"eval_episodes=2", "noise_sigma=0.05"};
  sigmas.clear();
  const TrainLoopResult second = TrainRun(resume, PointWorld(&evaluations, &sigmas));
  EXPECT_EQ(sigmas, (std::vector<double>{0.05f, 0.05f}));
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(evaluations, 2);
  EXPECT_EQ(RunDirectory::Open(run).config().steps, 200);
  EXPECT_EQ(RunDirectory::Open(run).config().eval_episodes, 2);
  EXPECT_EQ(LineCount(run + "/eval.csv"), 3);  // header, step 100, step 200

  // A resume takes the run's own configuration: a flag of a new run is refused.
  for (int i = 0; i < 6; ++i) {
    TrainRequest bad = resume;
    if (i == 0) bad.sources.world = "PointTest";
    if (i == 1) bad.sources.algo = "sac";
    if (i == 2) bad.sources.seed = 1;
    if (i == 3) bad.sources.config_file = "c.txt";
    if (i == 4) bad.out = run + "_other";
    if (i == 5) bad.sources.preset = "paper";
    try {
      TrainRun(bad, PointWorld(&evaluations));
      ADD_FAILURE() << "resumed with flag " << i;
    } catch (const Error& e) {
      EXPECT_STREQ(e.what(),
                   "error: --resume takes the run's own configuration; only --steps and --set "
                   "may be given with it")
          << i;
    }
  }
  fs::remove_all(run);
}

}  // namespace
}  // namespace brhpo
