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
  EXPECT_NEAR(in.reachability, 0.25, 1e-6);
  EXPECT_EQ(in.ended_in_ball, 0.0);
  const GoalApproachRow& near = rows[2];  // 0.4: between one and two radii
  EXPECT_EQ(near.count, 2);
  EXPECT_NEAR(near.end_to_goal, 0.1, 1e-6);
  EXPECT_EQ(near.ended_in_ball, 1.0);
  EXPECT_EQ(rows[3].count, 2);  // 1.0: beyond two radii
  EXPECT_NEAR(rows[3].subgoal_step, 0.7, 1e-6);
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

TEST(GoalApproach, SkipsMalformedEpisodesAndSubtasks) {
  Trajectory bad = Episode();
  bad.desired_goal = Eigen::Vector3f(0, 0, 0);  // not goal_dim
  Trajectory cut = Episode();
  cut.subtasks.push_back(SubtaskRecord{4, 99, P(0), 0});  // ends past the recorded points
  const std::vector<GoalApproachRow> rows = GoalApproach({bad, cut}, 0.25);
  EXPECT_EQ(rows[0].count, 3);
}

}  // namespace
}  // namespace brhpo
