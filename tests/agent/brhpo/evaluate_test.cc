// Evaluate: the metrics against a scripted robot whose path does not depend on the actions, so
// every number is known in advance: success at any step against success at the last step, the
// final distance, the return, and the mean R over the subtasks.
#include "agent/brhpo/evaluate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "agent/brhpo/brhpo.h"
#include "agent/brhpo/brhpo_config.h"
#include "common/error.h"
#include "tests/agent/brhpo/scripted_env.h"

namespace brhpo {
namespace {

// psi(s_t) = (0.2 t, 0) for t = 0..10, whatever the action; goal (1, 0), success within 0.3
// (scripted_env.h). The robot passes through the goal (t = 4..6) and ends 1 m beyond it; with
// `stop_at_goal` it stays at (1, 0) from t = 5 on.
testing::ScriptedPathEnv ScriptedEnv(bool stop_at_goal) {
  return testing::ScriptedPathEnv(10, [stop_at_goal](int t) {
    return Eigen::Vector2f(0.2f * static_cast<float>(stop_at_goal ? std::min(t, 5) : t), 0.0f);
  });
}

BrhpoConfig Config(Algo algo) { return testing::ScriptedAgentConfig(algo); }

TEST(Evaluate, PassingThroughTheGoalIsSuccessButNotFinalSuccess) {
  for (bool stop : {false, true}) {
    SCOPED_TRACE(stop ? "stops at the goal" : "passes through");
    testing::ScriptedPathEnv env = ScriptedEnv(stop);
    Rng init(1), rng(2);
    BrhpoAgent agent(Config(Algo::kBrhpo), EnvSpec::Of(env), init);
    const EvalResult r = Evaluate(env, agent, 3, 3, rng, 1234);
    EXPECT_EQ(r.train_step, 1234);
    EXPECT_EQ(r.metrics.episodes, 3);
    EXPECT_FLOAT_EQ(r.metrics.success, 1.0f);
    EXPECT_FLOAT_EQ(r.metrics.success_final, stop ? 1.0f : 0.0f);
    EXPECT_NEAR(r.metrics.final_distance, stop ? 0.0f : 1.0f, 1e-5);
    float expected_return = 0;
    for (int t = 1; t <= 10; ++t) {
      expected_return -= std::abs(0.2f * static_cast<float>(stop ? std::min(t, 5) : t) - 1.0f);
    }
    EXPECT_NEAR(r.metrics.episode_return, expected_return, 1e-4);
    // Mean R over every subtask of every episode (k = 4: steps 1-4, 5-8, 9-10), as recorded.
    ASSERT_EQ(r.trajectories.size(), 3u);
    double r_sum = 0;
    int n = 0;
    for (const Trajectory& t : r.trajectories) {
      EXPECT_EQ(t.success, true);
      EXPECT_EQ(t.success_final, stop);
      ASSERT_EQ(t.subtasks.size(), 3u);
      ASSERT_EQ(t.achieved.size(), 11u);
      for (const SubtaskRecord& s : t.subtasks) {
        const Eigen::VectorXf& a = t.achieved[static_cast<size_t>(s.start_step)];
        const Eigen::VectorXf& b = t.achieved[static_cast<size_t>(s.end_step)];
        const float d0 = (a - s.subgoal).norm();
        EXPECT_NEAR(s.reachability, d0 > 1e-6f ? (b - s.subgoal).norm() / d0 : 0.0f, 1e-5);
        r_sum += s.reachability;
        ++n;
      }
    }
    EXPECT_NEAR(r.metrics.reachability, r_sum / n, 1e-5);
    // The first success is at step 4 (0.2 m from the goal), the first subtask's last step: the
    // subtasks begun before it are the first of each episode; the second begins after it.
    double first_sum = 0;
    for (const Trajectory& t : r.trajectories) first_sum += t.subtasks[0].reachability;
    EXPECT_NEAR(r.metrics.r_to_success, first_sum / 3.0, 1e-5);
    EXPECT_GT(std::abs(r.metrics.r_to_success - r.metrics.reachability), 1e-3);
    EXPECT_GE(r.metrics.r_max, r.metrics.r_p90);
    EXPECT_GE(r.metrics.r_p90, r.metrics.r_p50);
  }
  // The flat agent has no subtasks: R is NaN, the success measures are the same.
  testing::ScriptedPathEnv env = ScriptedEnv(false);
  Rng init(1), rng(2);
  BrhpoAgent flat(Config(Algo::kSac), EnvSpec::Of(env), init);
  const EvalResult r = Evaluate(env, flat, 2, 0, rng, 0);
  EXPECT_FLOAT_EQ(r.metrics.success, 1.0f);
  EXPECT_FLOAT_EQ(r.metrics.success_final, 0.0f);
  EXPECT_TRUE(std::isnan(r.metrics.reachability));
  EXPECT_TRUE(std::isnan(r.metrics.r_to_success));
  EXPECT_TRUE(r.trajectories.empty());
}

// An episode that never succeeds counts every subtask towards R to success; one that succeeds
// at its first step (the reset's state is already 0.2 m from the goal here) counts none.
TEST(Evaluate, RToSuccessCountsEverySubtaskOfAFailedEpisodeAndNoneAfterSuccess) {
  {
    testing::ScriptedPathEnv env(10, [](int t) {
      return Eigen::Vector2f(-0.2f * static_cast<float>(t), 0.0f);  // walks away from (1, 0)
    });
    Rng init(1), rng(2);
    BrhpoAgent agent(Config(Algo::kBrhpo), EnvSpec::Of(env), init);
    const EvalResult r = Evaluate(env, agent, 2, 0, rng, 0);
    EXPECT_FLOAT_EQ(r.metrics.success, 0.0f);
    ASSERT_TRUE(std::isfinite(r.metrics.reachability));
    EXPECT_NEAR(r.metrics.r_to_success, r.metrics.reachability, 1e-6);
  }
  {
    // In the goal's ball (0.2 m off) from the reset to step 4, still, then walking away.
    testing::ScriptedPathEnv env(10, [](int t) {
      return Eigen::Vector2f(t <= 4 ? 0.8f : 0.8f - 0.3f * static_cast<float>(t - 4), 0.0f);
    });
    Rng init(1), rng(2);
    BrhpoAgent agent(Config(Algo::kBrhpo), EnvSpec::Of(env), init);
    const EvalResult r = Evaluate(env, agent, 2, 2, rng, 0);
    EXPECT_FLOAT_EQ(r.metrics.success, 1.0f);
    EXPECT_FLOAT_EQ(r.metrics.success_final, 0.0f);
    // Only the first subtask (steps 1-4, standing still: R = 1) began before step 1's success.
    for (const Trajectory& t : r.trajectories) {
      ASSERT_EQ(t.subtasks.size(), 3u);
      EXPECT_NEAR(t.subtasks[0].reachability, 1.0f, 1e-5);
    }
    EXPECT_NEAR(r.metrics.r_to_success, 1.0f, 1e-5);
    EXPECT_GT(std::abs(r.metrics.reachability - 1.0f), 1e-3);
  }
}

// Episodes the physics ended count in physics_failed (a share of the episodes) and end there:
// their final distance and return are those of their last good step.
TEST(Evaluate, PhysicsFailuresAreCountedAndEndTheirEpisodes) {
  testing::ScriptedPathEnv env = ScriptedEnv(/*stop_at_goal=*/false);
  Rng init(1), rng(2);
  BrhpoAgent agent(Config(Algo::kBrhpo), EnvSpec::Of(env), init);
  EXPECT_FLOAT_EQ(Evaluate(env, agent, 4, 0, rng, 0).metrics.physics_failed, 0.0f);
  env.fail_at = 3;  // episodes 1 and 3 of 4 end at step 3, at psi (0.4, 0) of step 2
  const EvalResult r = Evaluate(env, agent, 4, 4, rng, 0);
  EXPECT_FLOAT_EQ(r.metrics.physics_failed, 0.5f);
  ASSERT_EQ(r.trajectories.size(), 4u);
  EXPECT_EQ(r.trajectories[0].achieved.size(), 4u);  // the reset and three steps
  EXPECT_EQ(r.trajectories[1].achieved.size(), 11u);
  EXPECT_NEAR(r.trajectories[0].final_distance, 0.6f, 1e-5);
  EXPECT_NEAR(r.trajectories[1].final_distance, 1.0f, 1e-5);
  EXPECT_NEAR(r.metrics.final_distance, 0.8f, 1e-5);
  EXPECT_THAT(FormatEvalLine("eval", r), ::testing::EndsWith("(4 episodes)  physics failed 0.50"));
}

// The policies' means by default: every episode from the same reset picks the same subgoals.
// With an explore Rng (`brhpo eval --stochastic`) they are sampled: they differ between
// episodes, and the same seed gives the same ones again.
TEST(Evaluate, StochasticActingSamplesFromTheGivenRngOnly) {
  testing::ScriptedPathEnv env = ScriptedEnv(false);
  Rng init(1);
  BrhpoAgent agent(Config(Algo::kBrhpo), EnvSpec::Of(env), init);
  const auto first_subgoals = [&](Rng* explore) {
    Rng rng(2);
    const EvalResult r = Evaluate(env, agent, 2, 2, rng, 0, nullptr, explore);
    return std::make_pair(r.trajectories[0].subtasks[0].subgoal,
                          r.trajectories[1].subtasks[0].subgoal);
  };
  const auto det = first_subgoals(nullptr);
  EXPECT_EQ(det.first, det.second);
  Rng explore_a(7), explore_b(7);
  const auto sto = first_subgoals(&explore_a);
  EXPECT_NE(sto.first, sto.second);
  EXPECT_NE(sto.first, det.first);
  const auto again = first_subgoals(&explore_b);
  EXPECT_EQ(sto.first, again.first);
  EXPECT_EQ(sto.second, again.second);
}

// The callback sees each episode's Reset (step 0, no result) and then each step, with the
// environment and the subgoal in force; it is what `brhpo render` records poses from.
TEST(Evaluate, TheCallbackSeesEachResetAndEachStep) {
  testing::ScriptedPathEnv env = ScriptedEnv(false);
  Rng init(1), rng(2);
  BrhpoAgent agent(Config(Algo::kBrhpo), EnvSpec::Of(env), init);
  std::vector<std::pair<int, int>> calls;  // (episode, step)
  int with_result = 0, ended = 0;
  const EvalStepCallback callback = [&](const GoalEnv& e, const EvalStepInfo& info) {
    EXPECT_EQ(&e, &env);
    calls.emplace_back(info.episode, info.step);
    EXPECT_EQ(info.result == nullptr, info.step == 0);
    EXPECT_EQ(info.subgoal == nullptr, info.step == 0);
    with_result += info.result != nullptr;
    ended += info.subtask_ended;
  };
  Evaluate(env, agent, 2, 0, rng, 0, callback);
  ASSERT_EQ(calls.size(), 22u);  // 2 episodes: the reset and 10 steps each
  for (int e = 0; e < 2; ++e) {
    for (int t = 0; t <= 10; ++t) {
      EXPECT_EQ(calls[static_cast<size_t>(11 * e + t)], std::make_pair(e, t));
    }
  }
  EXPECT_EQ(with_result, 20);
  EXPECT_EQ(ended, 6);  // k = 4: subtasks end at steps 4, 8 and 10 of each episode
}

TEST(Evaluate, FormatEvalLineIsTheCommandsLine) {
  EvalResult r;
  r.train_step = 5000;
  r.metrics.episodes = 10;
  r.metrics.success_final = 0.5f;
  r.metrics.success = 0.75f;
  r.metrics.final_distance = 1.25f;
  r.metrics.episode_return = -42.5f;
  r.metrics.reachability = 0.875f;
  EXPECT_EQ(FormatEvalLine("eval", r),
            "eval step 5000: success_final 0.50  (any step 0.75)  final_distance 1.250  return "
            "-42.50  reachability 0.875  (10 episodes)");
  r.metrics.r_to_success = 0.5f;
  r.metrics.fell = 0.25f;
  r.metrics.upright = 0.875f;
  EXPECT_EQ(FormatEvalLine("eval", r),
            "eval step 5000: success_final 0.50  (any step 0.75)  final_distance 1.250  return "
            "-42.50  reachability 0.875  (to success 0.500)  (10 episodes)  fell 0.25  upright "
            "0.88");
}

// With two or more listed evaluation goals, each one's episodes are counted apart: here the
// robot stops at (1, 0), so the episodes that ask for (1, 0) end there and those that ask for
// (2, 0) end 1 m short. The headline 0.5 is 1.0 on one goal and 0.0 on the other; the line names
// both. One listed goal gives no breakdown.
TEST(Evaluate, SuccessIsBrokenDownByTheListedEvalGoals) {
  testing::ScriptedPathEnv env = ScriptedEnv(/*stop_at_goal=*/true);
  env.eval_goals = {Eigen::Vector2f(1.0f, 0.0f), Eigen::Vector2f(2.0f, 0.0f)};
  Rng init(1), rng(2);
  BrhpoAgent agent(Config(Algo::kBrhpo), EnvSpec::Of(env), init);
  const EvalResult r = Evaluate(env, agent, 5, 0, rng, 10);
  EXPECT_FLOAT_EQ(r.metrics.success_final, 3.0f / 5.0f);
  ASSERT_EQ(r.metrics.by_goal.size(), 2u);
  const GoalOutcome& near = r.metrics.by_goal[0];
  const GoalOutcome& far = r.metrics.by_goal[1];
  EXPECT_EQ(near.goal, env.eval_goals[0]);
  EXPECT_EQ(far.goal, env.eval_goals[1]);
  EXPECT_EQ(near.episodes, 3);  // episodes 0, 2, 4
  EXPECT_EQ(far.episodes, 2);
  EXPECT_FLOAT_EQ(near.success_final, 1.0f);
  EXPECT_FLOAT_EQ(near.success, 1.0f);
  EXPECT_NEAR(near.final_distance, 0.0f, 1e-5f);
  EXPECT_FLOAT_EQ(far.success_final, 0.0f);
  EXPECT_FLOAT_EQ(far.success, 0.0f);
  EXPECT_NEAR(far.final_distance, 1.0f, 1e-5f);
  EXPECT_THAT(FormatEvalLine("eval", r),
              ::testing::EndsWith("(5 episodes)  by goal: (1, 0) 3/3, (2, 0) 0/2"));
  // A goal no episode asked for has no rates.
  const EvalResult one = Evaluate(env, agent, 1, 0, rng, 10);
  ASSERT_EQ(one.metrics.by_goal.size(), 2u);
  EXPECT_EQ(one.metrics.by_goal[0].episodes + one.metrics.by_goal[1].episodes, 1);
  const GoalOutcome& unasked = one.metrics.by_goal[one.metrics.by_goal[0].episodes == 0 ? 0 : 1];
  EXPECT_TRUE(std::isnan(unasked.success_final));
  EXPECT_THAT(FormatEvalLine("eval", one), ::testing::HasSubstr(" 0/0"));

  testing::ScriptedPathEnv single = ScriptedEnv(true);
  single.eval_goals = {Eigen::Vector2f(1.0f, 0.0f)};
  BrhpoAgent agent2(Config(Algo::kBrhpo), EnvSpec::Of(single), init);
  const EvalResult s = Evaluate(single, agent2, 2, 0, rng, 10);
  EXPECT_TRUE(s.metrics.by_goal.empty());
  EXPECT_EQ(FormatEvalLine("eval", s).find("by goal"), std::string::npos);
}

}  // namespace
}  // namespace brhpo
