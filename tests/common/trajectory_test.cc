#include "common/trajectory.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "tests/support/temp_path.h"

namespace brhpo {
namespace {

std::string TempPath(const std::string& name) { return testing::UniqueTempPath(name); }

Trajectory Sample() {
  Trajectory t;
  t.task = "PointMaze";
  t.algo = "brhpo";
  t.train_step = 1234;
  t.goal_dim = 2;
  t.desired_goal = Eigen::Vector2f(0, 8);
  t.success = true;
  t.final_distance = 1.5f;
  t.episode_return = -42.25f;
  for (int i = 0; i < 5; ++i) t.achieved.push_back(Eigen::Vector2f(0.5f * i, 0.25f * i));
  t.subtasks.push_back({0, 2, Eigen::Vector2f(1, 1), 0.5f});
  t.subtasks.push_back({2, 4, Eigen::Vector2f(2, 3), 0.0f});
  return t;
}

TEST(TrajectoryTest, RoundTripIsExact) {
  const std::string path = TempPath("traj.json");
  const Trajectory t = Sample();
  WriteTrajectory(t, path);
  const Trajectory r = ReadTrajectory(path);
  EXPECT_EQ(r.task, t.task);
  EXPECT_EQ(r.train_step, 1234);
  ASSERT_EQ(r.achieved.size(), t.achieved.size());
  for (size_t i = 0; i < t.achieved.size(); ++i) EXPECT_EQ(r.achieved[i], t.achieved[i]);
  ASSERT_EQ(r.subtasks.size(), 2u);
  EXPECT_EQ(r.subtasks[1].subgoal, Eigen::Vector2f(2, 3));
  EXPECT_EQ(r.subtasks[0].reachability, 0.5f);
  EXPECT_EQ(r.episode_return, -42.25f);
  std::remove(path.c_str());
}

TEST(TrajectoryTest, MalformedFilesNameTheField) {
  const std::string path = TempPath("bad_traj.json");
  Trajectory t = Sample();
  t.subtasks[1].end_step = 9;  // beyond the 5 recorded steps
  WriteTrajectory(t, path);
  try {
    ReadTrajectory(path);
    FAIL() << "accepted a subtask outside the trajectory";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": error: subtasks[1].end: step range outside the trajectory");
  }
  WriteFileAtomically(path, "{ not json");
  EXPECT_THROW(ReadTrajectory(path), Error);
  std::remove(path.c_str());
  EXPECT_THROW(ReadTrajectory(path), Error);
}

// A 2-D walk along x, 0.4 m a step, poses of one visual per point, subtasks of 10 steps.
Trajectory Walk(int steps) {
  Trajectory t;
  t.goal_dim = 2;
  t.desired_goal = Eigen::Vector2f(8, 0);
  t.visual_names = {"ball"};
  for (int i = 0; i <= steps; ++i) {
    t.achieved.push_back(Eigen::Vector2f(0.4f * i, 0));
    t.poses.push_back({0.4f * i, 0, 0, 1, 0, 0, 0});
  }
  for (int s = 0; s < steps; s += 10) t.subtasks.push_back({s, s + 10, Eigen::Vector2f(1, 0), 0});
  return t;
}

TEST(TruncateTrajectory, KeepsTheFirstStepsAndTheSubtasksStartedByThen) {
  Trajectory t = Walk(40);
  TruncateTrajectory(14, &t);
  ASSERT_EQ(t.achieved.size(), 15u);  // steps 0..14
  EXPECT_EQ(t.poses.size(), 15u);
  EXPECT_FLOAT_EQ(t.achieved.back().x(), 0.4f * 14);
  ASSERT_EQ(t.subtasks.size(), 2u);  // those starting at 0 and 10; 20 and 30 dropped
  EXPECT_EQ(t.subtasks[0].end_step, 10);
  EXPECT_EQ(t.subtasks[1].start_step, 10);
  EXPECT_EQ(t.subtasks[1].end_step, 14);  // clamped
  // A subtask starting at the last step kept is kept, ending there.
  Trajectory u = Walk(40);
  TruncateTrajectory(20, &u);
  ASSERT_EQ(u.subtasks.size(), 3u);
  EXPECT_EQ(u.subtasks[2].start_step, 20);
  EXPECT_EQ(u.subtasks[2].end_step, 20);
}

TEST(TruncateTrajectory, LeavesWholeEpisodesAlone) {
  for (int last : {-1, 0, 40, 41, 100}) {
    Trajectory t = Walk(40);
    TruncateTrajectory(last, &t);
    EXPECT_EQ(t.achieved.size(), 41u) << last;
    EXPECT_EQ(t.poses.size(), 41u) << last;
    EXPECT_EQ(t.subtasks.size(), 4u) << last;
  }
  Trajectory no_poses = Walk(40);
  no_poses.poses.clear();
  TruncateTrajectory(5, &no_poses);
  EXPECT_EQ(no_poses.achieved.size(), 6u);
  EXPECT_TRUE(no_poses.poses.empty());
}

TEST(FirstSuccessStep, FindsTheFirstPointWithinTheRadius) {
  const Trajectory t = Walk(40);  // 8 - 0.4 i <= 2.5 first at i = 14 (13.75)
  EXPECT_EQ(FirstSuccessStep(t, 2.5), 14);
  EXPECT_EQ(FirstSuccessStep(t, 2.8), 13);  // 8 - 5.2
  EXPECT_EQ(FirstSuccessStep(t, 8.0), 0);   // exactly on the radius counts
  Trajectory never = Walk(5);               // reaches x = 2, 6 m away
  EXPECT_EQ(FirstSuccessStep(never, 2.5), -1);
  Trajectory no_goal = Walk(40);
  no_goal.desired_goal.resize(0);  // not goal_dim numbers
  EXPECT_EQ(FirstSuccessStep(no_goal, 2.5), -1);
}

TEST(AtomicFileTest, ReplacesWholeFileAndLeavesNoTemporary) {
  const std::string path = TempPath("atomic.txt");
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, "second version");
  EXPECT_EQ(ReadWholeFile(path), "second version");
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
    EXPECT_EQ(e.path().string().find(path + ".tmp"), std::string::npos);
  }
  std::remove(path.c_str());
  EXPECT_THROW(WriteFileAtomically("/nonexistent_dir/x.txt", "x"), Error);
}

}  // namespace
}  // namespace brhpo
