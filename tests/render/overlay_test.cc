// Overlay data built from a trajectory: colours over time, subgoal colours, the caption.
#include "render/overlay.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace brhpo::render {
namespace {

Trajectory Line(int steps) {
  Trajectory t;
  t.task = "PointMaze";
  t.goal_dim = 2;
  t.desired_goal = Eigen::Vector2f(0, 8);
  for (int i = 0; i <= steps; ++i) t.achieved.push_back(Eigen::Vector2f(0.1f * i, 0));
  for (int k = 0; k * 10 < steps; ++k) {
    SubtaskRecord s;
    s.start_step = 10 * k;
    s.end_step = std::min(10 * k + 10, steps);
    s.subgoal = Eigen::Vector2f(1.0f * k, 2.0f);
    s.reachability = 0.2f * static_cast<float>(k + 1);
    t.subtasks.push_back(s);
  }
  return t;
}

TEST(TimeColor, RunsFromRedToBlue) {
  EXPECT_TRUE(TimeColor(0.0f).isApprox(Eigen::Vector3f(1, 0, 0)));
  EXPECT_TRUE(TimeColor(1.0f).isApprox(Eigen::Vector3f(0, 0, 1)));
  EXPECT_TRUE(TimeColor(0.25f).isApprox(Eigen::Vector3f(0.75f, 0, 0.25f)));
  EXPECT_TRUE(TimeColor(-1.0f).isApprox(TimeColor(0.0f)));
  EXPECT_TRUE(TimeColor(2.0f).isApprox(TimeColor(1.0f)));
}

TEST(TrajectoryOverlay, ColoursPointsByTimeAndSubgoalsByTheirStretch) {
  const Trajectory t = Line(40);
  const Overlay o = TrajectoryOverlay(t, -1, 0.3f);
  ASSERT_EQ(o.path.size(), 41u);
  EXPECT_TRUE(o.path[5].isApprox(Eigen::Vector3f(0.5f, 0, 0.3f)));
  EXPECT_TRUE(o.path_colors.front().isApprox(Eigen::Vector3f(1, 0, 0)));
  EXPECT_TRUE(o.path_colors.back().isApprox(Eigen::Vector3f(0, 0, 1)));
  ASSERT_EQ(o.subgoals.size(), 4u);
  EXPECT_TRUE(o.subgoals[2].position.isApprox(Eigen::Vector3f(2, 2, 0.3f)));
  EXPECT_TRUE(o.subgoals[2].color.isApprox(TimeColor(25.0f / 40.0f)));
  ASSERT_EQ(o.caption.size(), 1u);
}

TEST(TrajectoryOverlay, APrefixKeepsTheWholeEpisodesColours) {
  const Trajectory t = Line(40);
  const Overlay o = TrajectoryOverlay(t, 15, 0.0f);
  ASSERT_EQ(o.path.size(), 16u);
  EXPECT_TRUE(o.path_colors.back().isApprox(TimeColor(15.0f / 40.0f)));
  EXPECT_EQ(o.subgoals.size(), 2u);  // subtasks starting at 0 and 10
}

TEST(TrajectoryOverlay, ThreeDimensionalGoalsKeepTheirHeight) {
  Trajectory t;
  t.task = "AntFall";
  t.goal_dim = 3;
  t.achieved = {Eigen::Vector3f(0, 0, 4.5f), Eigen::Vector3f(0, 1, 4.6f)};
  const Overlay o = TrajectoryOverlay(t, -1, 0.0f);
  EXPECT_TRUE(o.path[1].isApprox(Eigen::Vector3f(0, 1, 4.6f)));
}

TEST(TrajectoryOverlay, RefusesEmptyTrajectoriesAndMismatchedSubgoals) {
  Trajectory empty;
  EXPECT_THROW(TrajectoryOverlay(empty, -1, 0.0f), Error);
  Trajectory t = Line(20);
  t.subtasks[0].subgoal = Eigen::Vector3f(1, 2, 3);
  EXPECT_THROW(TrajectoryOverlay(t, -1, 0.0f), Error);
}

TEST(TrajectoryCaption, NamesTaskStepSuccessAndMeanR) {
  Trajectory t = Line(40);
  t.success = true;
  EXPECT_EQ(TrajectoryCaption(t, 5), "PointMaze  step 5/40  success yes  mean R -");
  // Subtasks ending by step 20: R = 0.2 and 0.4.
  EXPECT_EQ(TrajectoryCaption(t, 20), "PointMaze  step 20/40  success yes  mean R 0.30");
  t.success = false;
  EXPECT_EQ(TrajectoryCaption(t, -1), "PointMaze  step 40/40  success no  mean R 0.50");
}

}  // namespace
}  // namespace brhpo::render
