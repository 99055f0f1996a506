// The shipped worlds: every one loads and passes the checks, with the goals, sizes and path
// lengths of docs/tasks.md.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "common/rng.h"
#include "worlds/loader/world_geometry.h"
#include "worlds/loader/world_loader.h"

namespace brhpo {
namespace {

const std::vector<std::string> kShipped = {"AntBigMaze",   "AntFall", "AntMaze",
                                           "AntMazeSmall", "AntPush", "HumanoidMaze",
                                           "PointMaze",    "Pusher",  "Reacher3D"};

Eigen::VectorXd V(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

TEST(ShippedWorlds, ListIsExactlyTheNineTasks) {
  std::vector<std::string> names;
  for (const std::string& f : ShippedWorldFiles()) {
    names.push_back(std::filesystem::path(f).stem().string());
  }
  EXPECT_EQ(names, kShipped);
}

TEST(ShippedWorlds, EveryWorldLoadsByNameAndByFile) {
  for (const std::string& name : kShipped) {
    SCOPED_TRACE(name);
    const WorldSpec by_name = LoadWorldByName(name);
    EXPECT_EQ(by_name.name, name);
    const WorldSpec by_file =
        LoadWorld(std::string(BRHPO_SOURCE_DIR) + "/worlds/" + name + ".yaml");
    EXPECT_EQ(by_file.name, name);
    EXPECT_EQ(by_file.eval_goals.points.size(), by_name.eval_goals.points.size());
    EXPECT_FALSE(by_name.description.empty());
    EXPECT_TRUE(by_name.agent.k.has_value());
  }
}

// Every shipped world's files are there and pass the checks; a missing robot URDF is a failure
// (the robots ship with the project), never a skip.
TEST(ShippedWorlds, EveryWorldPassesTheFileChecks) {
  for (const std::string& name : kShipped) {
    SCOPED_TRACE(name);
    const WorldSpec spec = LoadWorldByName(name);
    EXPECT_TRUE(std::filesystem::exists(spec.robot.urdf)) << spec.robot.urdf_as_written;
    for (const Error& e : CheckWorldFiles(spec)) ADD_FAILURE() << e.what();
  }
}

TEST(ShippedWorlds, RobotPathsResolveIntoTheSourceTree) {
  const std::string root = BRHPO_SOURCE_DIR;
  EXPECT_EQ(LoadWorldByName("AntMaze").robot.urdf, root + "/robots/models/ant/ant.urdf");
  EXPECT_EQ(LoadWorldByName("Reacher3D").robot.urdf, root + "/robots/models/arm/arm.urdf");
  EXPECT_EQ(LoadWorldByName("Pusher").robot.urdf,
            root + "/robots/models/pusher_arm/pusher_arm.urdf");
  EXPECT_EQ(LoadWorldByName("HumanoidMaze").robot.urdf,
            root + "/robots/models/humanoid/humanoid.urdf");
  EXPECT_EQ(LoadWorldByName("PointMaze").robot.urdf, root + "/robots/models/point/point.urdf");
}

TEST(ShippedWorlds, EvalGoalsExactlyAsSpecified) {
  struct Case {
    std::string name;
    std::vector<Eigen::VectorXd> goals;
    double success;
    int steps;
    EvalPick pick;
  };
  const std::vector<Case> cases = {
      {"AntMaze", {V({0, 16})}, 5.0, 500, EvalPick::kCycle},
      {"AntMazeSmall", {V({0, 8})}, 2.5, 500, EvalPick::kCycle},
      {"AntPush", {V({0, 19})}, 5.0, 500, EvalPick::kCycle},
      {"AntFall", {V({0, 27, 4.5})}, 5.0, 500, EvalPick::kCycle},
      {"AntBigMaze", {V({32, 8}), V({66, 0})}, 5.0, 1000, EvalPick::kRandom},
      {"PointMaze", {V({0, 8})}, 2.5, 500, EvalPick::kCycle},
      {"HumanoidMaze", {V({0, 8})}, 2.5, 1000, EvalPick::kCycle},
      {"Pusher", {V({0.45, -0.05, -0.323})}, 0.25, 100, EvalPick::kCycle},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const WorldSpec spec = LoadWorldByName(c.name);
    ASSERT_EQ(spec.eval_goals.points.size(), c.goals.size());
    for (size_t i = 0; i < c.goals.size(); ++i) {
      EXPECT_EQ(spec.eval_goals.points[i], c.goals[i]) << i;
    }
    EXPECT_EQ(spec.goal_dim, c.goals[0].size());
    EXPECT_EQ(spec.success_radius, c.success);
    EXPECT_EQ(spec.episode_steps, c.steps);
    EXPECT_EQ(spec.eval_goals.pick, c.pick);
  }
}

TEST(ShippedWorlds, AntBigMazePicksEitherGoalAtRandom) {
  const WorldSpec spec = LoadWorldByName("AntBigMaze");
  Rng rng(3);
  int b = 0, a = 0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::VectorXd g = EvalGoal(spec, rng);
    if (g == V({32, 8})) ++b;
    if (g == V({66, 0})) ++a;
  }
  EXPECT_EQ(a + b, 1000);
  EXPECT_GT(a, 400);
  EXPECT_GT(b, 400);
}

TEST(ShippedWorlds, MazeTaskNumbers) {
  for (const std::string name : {"AntMaze", "AntMazeSmall", "AntBigMaze", "AntPush", "AntFall"}) {
    SCOPED_TRACE(name);
    const WorldSpec spec = LoadWorldByName(name);
    EXPECT_EQ(spec.kind, WorldKind::kMaze);
    EXPECT_EQ(spec.control_period, 0.1);
    EXPECT_EQ(spec.reward, RewardKind::kDense);
    EXPECT_EQ(spec.subgoal_low, Eigen::VectorXd::Constant(spec.goal_dim, -10.0));
    EXPECT_EQ(spec.subgoal_high, Eigen::VectorXd::Constant(spec.goal_dim, 10.0));
    EXPECT_EQ(spec.noise_sigma, 0.0);
    EXPECT_EQ(spec.wall_height, spec.cell_size / 2);
    EXPECT_EQ(spec.robot.urdf_as_written, "robots/models/ant/ant.urdf");
  }
  EXPECT_EQ(LoadWorldByName("AntMaze").cell_size, 8.0);
  EXPECT_EQ(LoadWorldByName("AntMazeSmall").cell_size, 4.0);
  EXPECT_EQ(LoadWorldByName("HumanoidMaze").cell_size, 4.0);
  EXPECT_EQ(LoadWorldByName("PointMaze").cell_size, 4.0);
}

TEST(ShippedWorlds, AgentDefaultsFollowThePaperTable) {
  struct Row {
    std::string name;
    int k;
    double l1, l2;
    bool auto_entropy;
  };
  for (const Row& r : std::vector<Row>{{"AntMaze", 20, 2, 10, false},
                                       {"AntBigMaze", 20, 2, 10, false},
                                       {"AntPush", 20, 0.5, 10, true},
                                       {"AntFall", 20, 0.5, 10, true},
                                       {"Reacher3D", 10, 2, 5, false},
                                       {"Pusher", 10, 2, 5, false}}) {
    SCOPED_TRACE(r.name);
    const AgentDefaults a = LoadWorldByName(r.name).agent;
    EXPECT_EQ(a.k, r.k);
    EXPECT_EQ(a.lambda1, r.l1);
    EXPECT_EQ(a.lambda2, r.l2);
    // The auto-entropy column is the paper preset's (tests/agent/brhpo/config_test.cc): the
    // project's default tunes the normalized high level's temperature on every task.
    EXPECT_FALSE(a.high_auto_entropy.has_value());
    (void)r.auto_entropy;
  }
}

// Training goals never inside walls (or chasms), and inside the declared box.
TEST(ShippedWorlds, TrainingGoalsNeverInsideWalls) {
  for (const std::string& name : kShipped) {
    SCOPED_TRACE(name);
    const WorldSpec spec = LoadWorldByName(name);
    Rng rng(11);
    for (int n = 0; n < 20000; ++n) {
      const Eigen::VectorXd g = SampleTrainingGoal(spec, rng);
      ASSERT_EQ(g.size(), spec.goal_dim);
      ASSERT_TRUE(g.allFinite());
      if (spec.kind != WorldKind::kMaze) continue;
      ASSERT_TRUE(IsFree(spec, g[0], g[1])) << g.transpose();
      // Not inside any wall box either (independent of IsFree's cell arithmetic).
      for (const StaticBox& b : StaticBoxes(spec)) {
        if (b.kind != StaticBox::Kind::kWall) continue;
        ASSERT_FALSE(std::abs(g[0] - b.center.x()) < b.half_size.x() &&
                     std::abs(g[1] - b.center.y()) < b.half_size.y())
            << g.transpose() << " inside the wall at " << b.center.transpose();
      }
      if (spec.train_goals.kind == GoalSampling::kBox) {
        ASSERT_TRUE((g.array() >= spec.train_goals.box_low.array()).all());
        ASSERT_TRUE((g.array() <= spec.train_goals.box_high.array()).all());
      }
    }
  }
}

// AntMaze's sampler is the original rejection sampler: uniform on [-4, 20]^2 outside the inner
// wall x < 12, 4 < y < 12. Its free area is 24^2 - 16 * 8 = 448 m^2; the mass in the
// connecting cell (x in [12, 20], y in [4, 12]) is 64 / 448 of the draws.
TEST(ShippedWorlds, AntMazeTrainingGoalsAreUniformOverTheU) {
  const WorldSpec spec = LoadWorldByName("AntMaze");
  Rng rng(5);
  const int n = 40000;
  int in_connector = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd g = SampleTrainingGoal(spec, rng);
    ASSERT_FALSE(g[0] < 12 && g[1] > 4 && g[1] < 12) << g.transpose();
    if (g[0] >= 12 && g[1] > 4 && g[1] < 12) ++in_connector;
  }
  EXPECT_NEAR(static_cast<double>(in_connector) / n, 64.0 / 448.0, 0.01);
}

TEST(ShippedWorlds, AntBigMazeTrainingGoalsCoverEveryFreeCell) {
  const WorldSpec spec = LoadWorldByName("AntBigMaze");
  EXPECT_EQ(spec.train_goals.kind, GoalSampling::kFreeCells);
  std::vector<int> hits(static_cast<size_t>(spec.grid.rows * spec.grid.cols), 0);
  Rng rng(9);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::VectorXd g = SampleTrainingGoal(spec, rng);
    const CellIndex c = *CellAt(spec, g[0], g[1]);
    ++hits[static_cast<size_t>(c.row * spec.grid.cols + c.col)];
  }
  int free_cells = 0;
  for (int i = 0; i < spec.grid.rows; ++i) {
    for (int j = 0; j < spec.grid.cols; ++j) {
      const int h = hits[static_cast<size_t>(i * spec.grid.cols + j)];
      if (spec.grid.At(i, j) == CellKind::kWall) {
        EXPECT_EQ(h, 0) << i << "," << j;
      } else {
        ++free_cells;
        EXPECT_GT(h, 20000 / 20 / 2) << i << "," << j;  // 19 free cells: ~1050 each
      }
    }
  }
  EXPECT_EQ(free_cells, 19);
}

TEST(ShippedWorlds, Reacher3DEvalTargetsAreFixedDrawsFromTheTrainingDistribution) {
  const WorldSpec a = LoadWorldByName("Reacher3D");
  const WorldSpec b = LoadWorldByName("Reacher3D");
  ASSERT_EQ(a.eval_goals.points.size(), 10u);
  for (size_t i = 0; i < 10; ++i) EXPECT_EQ(a.eval_goals.points[i], b.eval_goals.points[i]);
  // The list is seed 20240612's first ten draws of (0, 0.25, 0) + N(0, 0.1^2) per axis.
  Rng rng(20240612);
  for (size_t i = 0; i < 10; ++i) {
    Eigen::VectorXd expected(3);
    for (int k = 0; k < 3; ++k) expected[k] = rng.Normal(k == 1 ? 0.25 : 0.0, 0.1);
    EXPECT_EQ(a.eval_goals.points[i], expected) << i;
  }
  EXPECT_EQ(a.train_goals.kind, GoalSampling::kNormal);
  EXPECT_EQ(a.reward, RewardKind::kSparse);
  EXPECT_EQ(a.success_radius, 0.25);
  EXPECT_EQ(a.control_period, 0.02);
  EXPECT_EQ(a.gravity, Eigen::Vector3d::Zero());
  EXPECT_FALSE(a.contacts);
  EXPECT_EQ(a.episode_steps, 100);
}

TEST(ShippedWorlds, PusherTablePuckAndTarget) {
  const WorldSpec p = LoadWorldByName("Pusher");
  EXPECT_EQ(p.kind, WorldKind::kArm);
  EXPECT_TRUE(p.table.present);
  EXPECT_EQ(p.table.top_z, -0.325);
  ASSERT_TRUE(p.puck.present);
  EXPECT_EQ(p.puck.start_mean, Eigen::Vector2d(0.60, -0.30));
  EXPECT_EQ(p.puck.start_sigma, Eigen::Vector2d(0.025, 0.025));
  EXPECT_DOUBLE_EQ(p.puck.start_z, -0.275);
  EXPECT_EQ(p.control_period, 0.04);
  EXPECT_EQ(p.substeps(), 4);
  EXPECT_EQ(p.train_goals.kind, GoalSampling::kList);
  EXPECT_EQ(p.train_goals.points[0], V({0.45, -0.05, -0.323}));
}

// Breadth-first cell paths: 48 m in AntMaze; in AntBigMaze 56 m to B and 128 m to A's centre,
// so 130 m to the goal (66, 0).
TEST(ShippedWorlds, BfsPathLengths) {
  const WorldSpec maze = LoadWorldByName("AntMaze");
  const auto p = BfsPath(maze, {0, 16});
  EXPECT_EQ(p.size(), 7u);
  EXPECT_DOUBLE_EQ(PathLength(p), 48.0);
  EXPECT_EQ(p.front(), Eigen::Vector2d(0, 0));
  EXPECT_EQ(p[3], Eigen::Vector2d(16, 8));
  EXPECT_EQ(p.back(), Eigen::Vector2d(0, 16));

  const WorldSpec big = LoadWorldByName("AntBigMaze");
  EXPECT_DOUBLE_EQ(PathLength(BfsPath(big, {32, 8})), 56.0);
  const auto to_a = BfsPath(big, {66, 0});
  EXPECT_DOUBLE_EQ(PathLength(to_a), 128.0);
  EXPECT_EQ(to_a.back(), Eigen::Vector2d(64, 0));
  EXPECT_DOUBLE_EQ(PathLength(to_a) + (Eigen::Vector2d(66, 0) - to_a.back()).norm(), 130.0);
  // Every step of a path moves one cell along one axis, over free cells.
  for (size_t i = 1; i < to_a.size(); ++i) {
    EXPECT_DOUBLE_EQ((to_a[i] - to_a[i - 1]).lpNorm<1>(), 8.0);
    EXPECT_TRUE(IsFree(big, to_a[i].x(), to_a[i].y()));
  }

  const WorldSpec small = LoadWorldByName("AntMazeSmall");
  EXPECT_DOUBLE_EQ(PathLength(BfsPath(small, {0, 8})), 24.0);
}

// AntPush: the path goes through the block's cell (the block can be pushed away); AntFall: it
// crosses the chasm only where the block can fall in (column 2), never the open pit.
TEST(ShippedWorlds, BfsPathsThroughBlocksAndBridgedChasm) {
  const WorldSpec push = LoadWorldByName("AntPush");
  const auto p = BfsPath(push, {0, 19});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[1], Eigen::Vector2d(0, 8));

  const WorldSpec fall = LoadWorldByName("AntFall");
  const auto f = BfsPath(fall, {0, 27});
  ASSERT_FALSE(f.empty());
  EXPECT_DOUBLE_EQ(PathLength(f), 40.0);
  bool crossed_at_block_column = false;
  for (const Eigen::Vector2d& c : f) {
    EXPECT_FALSE(c == Eigen::Vector2d(0, 16)) << "crossed the open pit";
    if (c == Eigen::Vector2d(8, 16)) crossed_at_block_column = true;
  }
  EXPECT_TRUE(crossed_at_block_column);
  EXPECT_FALSE(IsPassable(fall, {3, 1}));
  EXPECT_TRUE(IsPassable(fall, {3, 2}));
}

}  // namespace
}  // namespace brhpo
