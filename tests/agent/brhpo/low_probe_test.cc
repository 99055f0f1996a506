// The low-level probe (low_probe.h): its numbers against a robot whose path is known whatever the
// action, its branches leave the evaluation exactly as it was, ActLow is the low level's action,
// and what it refuses.
#include "agent/brhpo/low_probe.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "agent/brhpo/evaluate.h"
#include "common/error.h"
#include "tests/agent/brhpo/point_env.h"
#include "tests/agent/brhpo/scripted_env.h"

namespace brhpo {
namespace {

using ::testing::HasSubstr;

// psi(s_t) = (0.05 t, 0) whatever the action, for 40 steps; goal (1, 0), success within 0.3
// (scripted_env.h). Subgoals with y < -0.5 are "in a wall". Its episode can be saved unless
// `savable` is false.
testing::ScriptedPathEnv DriftEnv(bool savable = true) {
  return testing::ScriptedPathEnv(
      40, [](int t) { return Eigen::Vector2f(0.05f * static_cast<float>(t), 0.0f); }, savable,
      [](const Eigen::Ref<const Eigen::VectorXf>& g) { return g[1] >= -0.5f; });
}

BrhpoConfig Config(Algo algo = Algo::kBrhpo) { return testing::ScriptedAgentConfig(algo); }

const LowProbeRow& Find(const LowProbeResult& r, const std::string& region, bool own,
                        double asked) {
  for (const LowProbeRow& row : r.rows) {
    if (row.region == region && row.own == own && (own || row.asked == asked)) return row;
  }
  throw Error("no row " + region);
}

// Every subtask moves the robot 0.2 m along x (4 steps of 0.05), so towards a subgoal d ahead
// along x it walks 0.2 (a share of 0.2 / d) and ends |d - 0.2| from it; towards one at right
// angles it walks 0. Subtasks start at x = 0 (the episode's start), 0.2, ..., 1.8: those at 0.8,
// 1.0 and 1.2 are within the goal's radius of (1, 0), the other six are on the way.
TEST(LowProbe, MeasuresHowFarTheLowLevelWalksTowardsEachSubgoal) {
  testing::ScriptedPathEnv env = DriftEnv();
  Rng init(1), rng(2);
  BrhpoAgent agent(Config(), EnvSpec::Of(env), init);
  LowProbeOptions options;
  options.distances = {0.5, 0.1};
  options.directions = 4;  // +x, +y, -x, -y
  options.episodes = 2;
  const LowProbeResult r = ProbeLowLevel(env, agent, options, rng);
  ASSERT_EQ(r.rows.size(), 9u);
  EXPECT_EQ(r.subtasks, 20);
  EXPECT_EQ(r.episodes, 2);

  const LowProbeRow& far_goal = Find(r, "at the goal", false, 0.5);
  // -y at 0.5 lies at y = -0.5, still free; all four directions are driven.
  EXPECT_EQ(far_goal.count, 2 * 3 * 4);
  EXPECT_EQ(far_goal.skipped, 0);
  EXPECT_DOUBLE_EQ(far_goal.asked, 0.5);
  // toward: 0.2 (+x), 0 (+y), -0.2 (-x), 0 (-y): mean 0.
  EXPECT_NEAR(far_goal.toward, 0.0, 1e-6);
  EXPECT_NEAR(far_goal.share, 0.0, 1e-6);
  // left: 0.3 (+x), sqrt(0.2^2 + 0.5^2) twice, 0.7 (-x).
  const double side = std::sqrt(0.04 + 0.25);
  EXPECT_NEAR(far_goal.end_to_subgoal, (0.3 + 0.7 + 2 * side) / 4, 1e-6);
  EXPECT_NEAR(far_goal.reachability, (0.3 + 0.7 + 2 * side) / 4 / 0.5, 1e-6);
  EXPECT_NEAR(far_goal.reachability_p50, side / 0.5, 1e-6);

  const LowProbeRow& far_way = Find(r, "on the way", false, 0.5);
  EXPECT_EQ(far_way.count, 2 * 6 * 4);
  EXPECT_EQ(Find(r, "at the start", false, 0.5).count, 2 * 4);
  // The last subtask of each episode starts at 1.8 and still walks 0.2 (40 steps = 10 x 4).
  EXPECT_NEAR(far_way.toward, 0.0, 1e-6);

  // At 0.1 it overshoots: +x ends 0.1 beyond, a share of 2.
  const LowProbeRow& near_way = Find(r, "on the way", false, 0.1);
  EXPECT_EQ(near_way.count, 2 * 6 * 4);
  EXPECT_NEAR(near_way.reachability_p50, std::sqrt(0.04 + 0.01) / 0.1, 1e-5);

  // Its own subgoals: every subtask, grouped the same way.
  EXPECT_EQ(Find(r, "at the goal", true, 0).count, 2 * 3);
  EXPECT_EQ(Find(r, "on the way", true, 0).count, 2 * 6);
  EXPECT_EQ(Find(r, "at the start", true, 0).count, 2);
  // The evaluation ended where the drift ends: 2 m, outside the goal.
  EXPECT_FLOAT_EQ(r.success_final, 0.0f);
  EXPECT_NEAR(r.final_distance, 1.0f, 1e-5);
  EXPECT_EQ(r.probe_steps, 2 * 10 * 2 * 4 * 4);
}

TEST(LowProbe, SubgoalsOutsideFreeSpaceAreSkipped) {
  testing::ScriptedPathEnv env = DriftEnv();
  Rng init(1), rng(2);
  BrhpoAgent agent(Config(), EnvSpec::Of(env), init);
  LowProbeOptions options;
  options.distances = {0.8};
  options.directions = 4;
  options.episodes = 1;
  const LowProbeResult r = ProbeLowLevel(env, agent, options, rng);
  const LowProbeRow& row = Find(r, "on the way", false, 0.8);
  EXPECT_EQ(row.skipped, 6);  // -y at 0.8 lies at y = -0.8, in the "wall"
  EXPECT_EQ(row.count, 6 * 3);
}

// On PointEnv the actions move the point, so a branch that leaked into the evaluation would
// change it: the evaluation under the probe equals Evaluate's, number for number.
TEST(LowProbe, LeavesTheEvaluationItRidesOnUnchanged) {
  for (bool relative : {false, true}) {
    SCOPED_TRACE(relative ? "low_goal_relative" : "absolute low goals");
    testing::PointEnv env(40);
    BrhpoConfig config = Config();
    config.low_goal_relative = relative;
    Rng init(3);
    BrhpoAgent agent(config, EnvSpec::Of(env), init);
    Rng eval_rng(9), probe_rng(9);
    const EvalResult plain = Evaluate(env, agent, 3, 0, eval_rng, 0);
    LowProbeOptions options;
    options.distances = {0.3, 1.0};
    options.directions = 6;
    options.episodes = 3;
    const LowProbeResult r = ProbeLowLevel(env, agent, options, probe_rng);
    EXPECT_EQ(r.success_final, plain.metrics.success_final);
    EXPECT_EQ(r.final_distance, plain.metrics.final_distance);
    EXPECT_NEAR(r.reachability, plain.metrics.reachability, 1e-6);
    EXPECT_EQ(r.subtasks, 3 * 10);
    EXPECT_GT(r.probe_steps, 0);
    // The probe's generator drew what the evaluation's drew.
    EXPECT_EQ(probe_rng, eval_rng);
  }
}

// ActLow under the subgoal in force is the action Act took.
TEST(LowProbe, ActLowIsTheLowLevelsActionForThatSubgoal) {
  for (bool relative : {false, true}) {
    testing::PointEnv env(40);
    BrhpoConfig config = Config();
    config.low_goal_relative = relative;
    config.normalize_obs = true;
    Rng init(4), rng(5), noise(6);
    BrhpoAgent agent(config, EnvSpec::Of(env), init);
    ResetResult reset;
    env.Reset(rng, GoalMode::kEval, &reset);
    agent.BeginEpisode(reset);
    StepResult step;
    for (int t = 0; t < 10; ++t) {
      const Eigen::VectorXf a =
          agent.Act(reset.observation, reset.achieved_goal, ActMode::kDeterministic, noise);
      const Eigen::VectorXf g = agent.subgoal();
      EXPECT_EQ(agent.ActLow(reset.observation, reset.achieved_goal, g), a) << "step " << t;
      // Another subgoal gives another action and leaves the subtask's alone.
      const Eigen::VectorXf other = g + Eigen::Vector2f(0.7f, -0.4f);
      EXPECT_NE(agent.ActLow(reset.observation, reset.achieved_goal, other), a);
      EXPECT_EQ(agent.subgoal(), g);
      env.Step(a, &step);
      agent.Observe(step, false);
      reset.observation = step.observation;
      reset.achieved_goal = step.achieved_goal;
    }
  }
}

TEST(LowProbe, RefusesWhatItCannotProbe) {
  const auto message = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  testing::ScriptedPathEnv env = DriftEnv();
  Rng init(1), rng(2);
  BrhpoAgent agent(Config(), EnvSpec::Of(env), init);
  LowProbeOptions options;
  options.distances = {0.5};
  options.episodes = 1;
  BrhpoAgent flat(Config(Algo::kSac), EnvSpec::Of(env), init);
  EXPECT_THAT(message([&] { ProbeLowLevel(env, flat, options, rng); }), HasSubstr("flat agent"));
  testing::ScriptedPathEnv fixed = DriftEnv(false);
  EXPECT_THAT(message([&] { ProbeLowLevel(fixed, agent, options, rng); }),
              HasSubstr("Scripted cannot save its episode state"));
  LowProbeOptions bad = options;
  bad.distances = {0.5, -1.0};
  EXPECT_THAT(message([&] { ProbeLowLevel(env, agent, bad, rng); }),
              HasSubstr("a distance must be a positive number"));
  bad = options;
  bad.episodes = 0;
  EXPECT_THAT(message([&] { ProbeLowLevel(env, agent, bad, rng); }), HasSubstr("episodes"));
  EXPECT_THAT(message([] { ProbeDirections(4, 8); }), HasSubstr("4 dimensions"));
  EXPECT_THAT(message([] { ProbeDirections(2, 0); }), HasSubstr("at least 1"));
}

TEST(LowProbe, DirectionsAreUnitAndSpread) {
  for (int dim : {2, 3}) {
    const std::vector<Eigen::VectorXf> dirs = ProbeDirections(dim, 16);
    ASSERT_EQ(dirs.size(), 16u);
    Eigen::VectorXf sum = Eigen::VectorXf::Zero(dim);
    for (const Eigen::VectorXf& u : dirs) {
      EXPECT_NEAR(u.norm(), 1.0f, 1e-5);
      sum += u;
    }
    EXPECT_LT(sum.norm() / 16, 0.1f) << dim;  // no side is favoured
  }
  BoxSpace box;
  box.low = Eigen::Vector2f(-5.0f, -3.0f);
  box.high = Eigen::Vector2f(5.0f, 3.0f);
  EXPECT_EQ(DefaultProbeDistances(box), (std::vector<double>{0.5, 1.25, 2.5, 5.0}));
}

}  // namespace
}  // namespace brhpo
