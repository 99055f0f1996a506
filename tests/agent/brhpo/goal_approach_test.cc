// GoalApproach (`brhpo subtasks`): subtasks grouped by their start's distance to the goal, with
// the distances and shares computed from the recorded points.
#include "agent/brhpo/goal_approach.h"

#include <gtest/gtest.h>

#include <cmath>

namespace brhpo {
namespace {

Eigen::VectorXf P(float x) { return Eigen::Vector2f(x, 0); }

// One episode on a line towards the goal at x = 0 (radius 0.25): a subtask from 1.0 to 0.4
// (subgoal 0.3), one from 0.4 to 0.1 (subgoal 0), and one that starts inside the ball at 0.1 and
// is sent out to 0.6 (subgoal 0.5), the last.
Trajectory Episode() {
  Trajectory t;
  t.goal_dim = 2;
  t.desired_goal = P(0);
  t.achieved = {P(1.0f), P(0.7f), P(0.4f), P(0.2f), P(0.1f), P(0.3f), P(0.6f)};
  t.subtasks = {SubtaskRecord{0, 2, P(0.3f), 0.1f}, SubtaskRecord{2, 4, P(0.0f), 0.25f},
                SubtaskRecord{4, 6, P(0.5f), 0.25f}};
  return t;
}

TEST(GoalApproach, GroupsByTheStartsDistanceToTheGoal) {
  const std::vector<GoalApproachRow> rows = GoalApproach({Episode(), Episode()}, 0.25);
  ASSERT_EQ(rows.size(), 5u);
  const GoalApproachRow& all = rows[0];
  EXPECT_EQ(all.count, 6);
  EXPECT_NEAR(all.ended_in_ball, 1.0 / 3.0, 1e-9);  // only the middle subtask ends inside
  const GoalApproachRow& in = rows[1];              // the subtask that starts at 0.1
  EXPECT_EQ(in.count, 2);
  EXPECT_NEAR(in.start_to_goal, 0.1, 1e-6);
  EXPECT_NEAR(in.subgoal_step, 0.4, 1e-6);     // asked to go from 0.1 to 0.5
  EXPECT_NEAR(in.subgoal_to_goal, 0.5, 1e-6);  // a subgoal outside the ball
  EXPECT_NEAR(in.end_to_goal, 0.6, 1e-6);
  EXPECT_NEAR(in.end_to_subgoal, 0.1, 1e-6);
  EXPECT_NEAR(in.toward_subgoal, 0.5, 1e-6);  // 0.1 -> 0.6 along +x, the subgoal's way
  EXPECT_NEAR(in.reachability, 0.25, 1e-6);
  EXPECT_EQ(in.ended_in_ball, 0.0);
  const GoalApproachRow& near = rows[2];  // 0.4: between one and two radii
  EXPECT_EQ(near.count, 2);
  EXPECT_NEAR(near.end_to_goal, 0.1, 1e-6);
  EXPECT_NEAR(near.toward_subgoal, 0.3, 1e-6);
  EXPECT_EQ(near.ended_in_ball, 1.0);
  EXPECT_EQ(rows[3].count, 2);  // 1.0: beyond two radii
  EXPECT_NEAR(rows[3].subgoal_step, 0.7, 1e-6);
  EXPECT_NEAR(rows[3].toward_subgoal, 0.6, 1e-6);
  const GoalApproachRow& last = rows[4];
  EXPECT_EQ(last.count, 2);
  EXPECT_NEAR(last.start_to_goal, 0.1, 1e-6);
  // A radius that puts every start inside: the other groups are empty, their means NaN.
  const std::vector<GoalApproachRow> wide = GoalApproach({Episode()}, 5.0);
  EXPECT_EQ(wide[1].count, 3);
  EXPECT_EQ(wide[2].count, 0);
  EXPECT_TRUE(std::isnan(wide[2].end_to_goal));
  EXPECT_NE(FormatGoalApproach(wide).find("start in the goal ball"), std::string::npos);
}

// Progress towards the subgoal is signed: a subtask that goes the other way counts against it,
// one that holds still counts 0, and a subgoal at the start (no direction) counts 0.
TEST(GoalApproach, TowardTheSubgoalIsTheSignedProgressAlongIt) {
  Trajectory t;
  t.goal_dim = 2;
  t.desired_goal = P(0);
  t.achieved = {P(5.0f), P(4.0f), P(4.0f), Eigen::Vector2f(4.0f, 3.0f)};
  t.subtasks = {SubtaskRecord{0, 1, P(7.0f), 1.5f}, SubtaskRecord{1, 2, P(2.0f), 1.0f},
                SubtaskRecord{2, 3, P(4.0f), 0.0f}};
  const std::vector<GoalApproachRow> rows = GoalApproach({t}, 0.25);
  EXPECT_NEAR(rows[0].toward_subgoal, (-1.0 + 0.0 + 0.0) / 3.0, 1e-6);
  EXPECT_NE(FormatGoalApproach(rows).find("toward"), std::string::npos);
}

TEST(GoalApproach, SkipsMalformedEpisodesAndSubtasks) {
  Trajectory bad = Episode();
  bad.desired_goal = Eigen::Vector3f(0, 0, 0);  // not goal_dim
  Trajectory cut = Episode();
  cut.subtasks.push_back(SubtaskRecord{4, 99, P(0), 0});  // ends past the recorded points
  const std::vector<GoalApproachRow> rows = GoalApproach({bad, cut}, 0.25);
  EXPECT_EQ(rows[0].count, 3);
}

// EpisodeEnds (`brhpo subtasks`' second table): episodes grouped by the place of their last
// point, most first, with their successes, mean final distance, height and recording steps.
Trajectory EndingAt(const Eigen::VectorXf& end, int64_t step, bool success_final, float distance) {
  Trajectory t;
  t.goal_dim = static_cast<int>(end.size());
  t.desired_goal = Eigen::VectorXf::Zero(end.size());
  t.achieved = {Eigen::VectorXf::Zero(end.size()), end};
  t.train_step = step;
  t.success_final = success_final;
  t.final_distance = distance;
  return t;
}

TEST(EpisodeEnds, GroupsEpisodesByWhereTheyEnded) {
  // Places by the sign of x: two episodes end at x < 0 ("left"), three at x >= 0 ("right").
  const auto side = [](const Eigen::VectorXf& p) {
    return std::string(p[0] < 0 ? "left" : "right");
  };
  const std::vector<Trajectory> t = {EndingAt(Eigen::Vector3f(-1, 0, 4), 300, false, 10),
                                     EndingAt(Eigen::Vector3f(2, 0, 0), 100, true, 1),
                                     EndingAt(Eigen::Vector3f(3, 0, 1), 500, false, 3),
                                     EndingAt(Eigen::Vector3f(-2, 0, 5), 200, false, 12),
                                     EndingAt(Eigen::Vector3f(4, 0, 2), 400, true, 2)};
  const std::vector<EpisodeEndRow> rows = EpisodeEnds(t, side);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].place, "right");  // the most episodes first
  EXPECT_EQ(rows[0].count, 3);
  EXPECT_EQ(rows[0].succeeded, 2);
  EXPECT_NEAR(rows[0].final_distance, 2.0, 1e-9);
  EXPECT_NEAR(rows[0].height, 1.0, 1e-6);
  EXPECT_EQ(rows[0].first_step, 100);
  EXPECT_EQ(rows[0].last_step, 500);
  EXPECT_EQ(rows[1].place, "left");
  EXPECT_EQ(rows[1].count, 2);
  EXPECT_EQ(rows[1].succeeded, 0);
  EXPECT_NEAR(rows[1].final_distance, 11.0, 1e-9);
  EXPECT_NEAR(rows[1].height, 4.5, 1e-6);
  EXPECT_EQ(rows[1].first_step, 200);
  EXPECT_EQ(rows[1].last_step, 300);
  const std::string text = FormatEpisodeEnds(rows);
  EXPECT_NE(text.find("episodes ended in"), std::string::npos) << text;
  EXPECT_NE(text.find("100-500"), std::string::npos) << text;
}

TEST(EpisodeEnds, TwoDimensionalGoalsHaveNoHeightAndEmptyEpisodesAreSkipped) {
  const auto one = [](const Eigen::VectorXf&) { return std::string("maze"); };
  Trajectory empty = EndingAt(Eigen::Vector2f(1, 1), 0, false, 0);
  empty.achieved.clear();
  const std::vector<EpisodeEndRow> rows =
      EpisodeEnds({EndingAt(Eigen::Vector2f(1, 1), 50, false, 4), empty}, one);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].count, 1);
  EXPECT_TRUE(std::isnan(rows[0].height));
  EXPECT_NE(FormatEpisodeEnds(rows).find("      -  50-50"), std::string::npos)
      << FormatEpisodeEnds(rows);
  EXPECT_TRUE(EpisodeEnds({}, one).empty());
}

}  // namespace
}  // namespace brhpo
