// The high level's map (high_qmap.h): every cell is the critic's value of that relative subgoal,
// the policy's subgoal is what the agent's own subtask start picks, rank and best agree with the
// grid, the text marks what it says it marks, and what it refuses.
#include "agent/brhpo/high_qmap.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "tests/agent/brhpo/point_env.h"
#include "tests/agent/brhpo/scripted_env.h"

namespace brhpo {
namespace {

using ::testing::HasSubstr;

// An off-centre subgoal box, so that the normalized high level's u <-> g_rel map is not the
// identity: x in [-1, 3], y in [-2, 0].
testing::PointEnv OffCentreEnv() {
  testing::PointEnv env;
  BoxSpace box;
  box.low = Eigen::Vector2f(-1, -2);
  box.high = Eigen::Vector2f(3, 0);
  env.set_subgoal_space(box);
  return env;
}

TEST(HighQMap, EveryCellIsTheCriticsValueAndThePolicyIsTheAgentsOwnChoice) {
  for (const bool normalized : {true, false}) {
    testing::PointEnv env = OffCentreEnv();
    Rng init(3), rng(4);
    BrhpoConfig config = testing::ScriptedAgentConfig(Algo::kBrhpo);
    config.high_normalized = normalized;
    config.clip_subgoals = false;
    BrhpoAgent agent(config, EnvSpec::Of(env), init);
    ResetResult reset;
    env.Reset(rng, GoalMode::kEval, &reset);
    HighQMapOptions options;
    options.cells = 5;
    const HighQMap map =
        MapHighQ(agent, reset.observation, reset.achieved_goal, reset.desired_goal, options);
    ASSERT_EQ(map.q.rows(), 5);
    ASSERT_EQ(map.q.cols(), 5);
    // The grid spans the box, rows along y, columns along x.
    EXPECT_EQ(map.At(0, 0), Eigen::Vector2f(-1, -2));
    EXPECT_EQ(map.At(4, 4), Eigen::Vector2f(3, 0));
    EXPECT_EQ(map.At(1, 3), Eigen::Vector2f(2, -1.5f));
    int above = 0;
    float best = -INFINITY;
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        EXPECT_EQ(map.q(i, j), agent.HighQ(reset.observation, reset.achieved_goal,
                                           reset.desired_goal, map.At(i, j)));
        if (map.q(i, j) > map.policy_q) ++above;
        best = std::max(best, map.q(i, j));
      }
    }
    EXPECT_EQ(map.policy_rank, above);
    EXPECT_EQ(map.best_q, best);
    EXPECT_GT(map.q.maxCoeff() - map.q.minCoeff(), 0.0f);  // an untrained critic still varies
    // The policy's subgoal is the one a deterministic subtask start picks at this state.
    agent.BeginEpisode(reset);
    agent.Act(reset.observation, reset.achieved_goal, ActMode::kDeterministic, rng);
    const Eigen::VectorXf picked = agent.subgoal() - reset.achieved_goal;
    EXPECT_LE((map.policy - picked).cwiseAbs().maxCoeff(), 1e-5f) << normalized;
    EXPECT_TRUE((map.policy.array() >= -2.0f - 1e-5f).all());  // inside the box
    EXPECT_TRUE((map.policy.array() <= 3.0f + 1e-5f).all());
  }
}

TEST(HighQMap, TextMarksDecilesTheRobotThePolicyTheBestAndWalls) {
  HighQMap map;
  map.achieved = Eigen::Vector2f(10, 20);
  map.desired = Eigen::Vector2f(30, 20);
  map.low = Eigen::Vector2f(-1, -1);
  map.high = Eigen::Vector2f(1, 1);
  map.cells = 3;
  map.q.resize(3, 3);
  map.q << 0, 1, 2,  //
      3, 4, 5,       //
      6, 7, 8;
  map.policy = Eigen::Vector2f(-0.9f, 1.0f);  // nearest cell: row 2, column 0
  map.policy_q = 6;
  map.policy_rank = 2;
  map.best = Eigen::Vector2f(1, 1);
  map.best_q = 8;
  // (x, y) = (11, 19) and (11, 20) are "walls".
  const auto free = [](double x, double y) { return !(x > 10.5 && y < 20.5); };
  const std::string text = FormatHighQMap(map, free);
  EXPECT_THAT(text, HasSubstr("high level at (10.0, 20.0) for the goal (30, 20)"));
  EXPECT_THAT(text, HasSubstr("the policy asks for (-0.9, +1.0), the absolute subgoal (9.1, "
                              "21.0): Q 6; 2 of the 9 grid subgoals are valued above it"));
  EXPECT_THAT(text, HasSubstr("the grid's best is (+1.0, +1.0)"));
  EXPECT_THAT(text, HasSubstr("the grid's values span 0 to 8"));
  // Deciles by rank of 9 values: 10 * rank / 9 -> 0 1 2 / 3 4 5 / 6 7 8.
  EXPECT_THAT(text, HasSubstr("    -1.0  0 1 #\n"));
  EXPECT_THAT(text, HasSubstr("    +0.0  3 R #\n"));
  EXPECT_THAT(text, HasSubstr("    +1.0  P 7 B\n"));
  // Without a free-space test no cell is a wall.
  EXPECT_THAT(FormatHighQMap(map, nullptr), HasSubstr("    -1.0  0 1 2\n"));
}

TEST(HighQMap, RefusesTheFlatAgentAndTooFewCells) {
  testing::PointEnv env;
  Rng init(1), rng(2);
  ResetResult reset;
  env.Reset(rng, GoalMode::kEval, &reset);
  BrhpoAgent flat(testing::ScriptedAgentConfig(Algo::kSac), EnvSpec::Of(env), init);
  EXPECT_THROW(MapHighQ(flat, reset.observation, reset.achieved_goal, reset.desired_goal), Error);
  BrhpoAgent agent(testing::ScriptedAgentConfig(Algo::kBrhpo), EnvSpec::Of(env), init);
  HighQMapOptions one;
  one.cells = 1;
  try {
    MapHighQ(agent, reset.observation, reset.achieved_goal, reset.desired_goal, one);
    FAIL() << "one cell was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cells: at least 2 per axis, got 1"));
  }
}

}  // namespace
}  // namespace brhpo
