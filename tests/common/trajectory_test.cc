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
