// Every shipped task: runs by name and by file, sizes, determinism, finite random episodes,
// reward/success formulas, truncation, goals (smoke: a full episode of each task).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "sim/tasks/arm_env.h"
#include "sim/tasks/maze_env.h"
#include "tests/sim/tasks/task_test_util.h"
#include "worlds/loader/world_geometry.h"
#include "worlds/loader/world_loader.h"

namespace brhpo {
namespace {

using tasks_test::RandomAction;
using tasks_test::RunEpisode;

struct TaskCase {
  const char* name;
  int observation_dim;
  int action_dim;
  int goal_dim;
  int episode_steps;
  bool sparse;
};

void PrintTo(const TaskCase& c, std::ostream* os) { *os << c.name; }

class AllTasksTest : public ::testing::TestWithParam<TaskCase> {};

TEST_P(AllTasksTest, RunsByNameAndByFileWithTheDocumentedSizes) {
  const TaskCase& c = GetParam();
  auto by_name = MakeEnv(c.name);
  auto by_file = MakeEnv(WorldsDir() + "/" + c.name + ".yaml");
  for (const TaskEnv* env : {by_name.get(), by_file.get()}) {
    EXPECT_EQ(env->name(), c.name);
    EXPECT_EQ(env->observation_dim(), c.observation_dim);
    EXPECT_EQ(env->action_dim(), c.action_dim);
    EXPECT_EQ(env->goal_dim(), c.goal_dim);
    EXPECT_EQ(env->max_episode_steps(), c.episode_steps);
    EXPECT_EQ(env->subgoal_space().dim(), c.goal_dim);
  }
  ResetResult r;
  Rng rng(1);
  by_name->Reset(rng, GoalMode::kTrain, &r);
  EXPECT_EQ(r.observation.size(), c.observation_dim);
  EXPECT_EQ(r.achieved_goal.size(), c.goal_dim);
  EXPECT_EQ(r.desired_goal.size(), c.goal_dim);
}

TEST_P(AllTasksTest, SameSeedSameEpisode) {
  const TaskCase& c = GetParam();
  auto a = MakeEnv(c.name);
  auto b = MakeEnv(c.name);
  const auto ea = RunEpisode(*a, 3, 40);
  const auto eb = RunEpisode(*b, 3, 40);
  ASSERT_EQ(ea.numbers.size(), eb.numbers.size());
  EXPECT_EQ(0, std::memcmp(ea.numbers.data(), eb.numbers.data(), 4 * ea.numbers.size()));
}

// Three full random episodes. The formulas (reward, success, truncation) must hold at every
// step of every episode. A physics failure under random torques is a rare event of a chaotic
// rollout (which step it hits depends on the CPU's last bits), so it is bounded, not forbidden:
// at most one of the three episodes may end that way, flagged and with finite numbers.
TEST_P(AllTasksTest, FullRandomEpisodesAreFiniteWithTheRewardFormulaAndTruncation) {
  const TaskCase& c = GetParam();
  auto env = MakeEnv(c.name);
  const bool pusher = std::string(c.name) == "Pusher";
  int failed_episodes = 0;
  for (uint64_t seed : {21, 23, 25}) {
    Rng rng(seed), action_rng(seed + 1);
    ResetResult r;
    env->Reset(rng, GoalMode::kTrain, &r);
    StepResult s;
    int t = 0;
    while (true) {
      env->Step(RandomAction(*env, action_rng), &s);
      ++t;
      ASSERT_TRUE(s.observation.allFinite()) << "seed " << seed << " step " << t;
      ASSERT_TRUE(s.achieved_goal.allFinite()) << "seed " << seed << " step " << t;
      if (s.physics_failed) {
        ASSERT_TRUE(s.terminated) << "a physics failure ends the episode";
        ++failed_episodes;
        break;
      }
      if (!pusher) {
        ASSERT_FLOAT_EQ(s.distance, (s.achieved_goal - r.desired_goal).norm());
      }
      ASSERT_EQ(s.success, s.distance <= env->success_radius());
      if (c.sparse) {
        ASSERT_EQ(s.reward, s.success ? 0.0f : -1.0f);
      } else {
        ASSERT_FLOAT_EQ(s.reward, -s.distance);
      }
      ASSERT_FALSE(s.terminated);
      if (s.truncated) break;
      ASSERT_LT(t, c.episode_steps);
    }
    if (!s.physics_failed) {
      EXPECT_EQ(t, c.episode_steps) << "seed " << seed;
    }
  }
  EXPECT_LE(failed_episodes, 1);
}

TEST_P(AllTasksTest, TrainingGoalsAreOutsideWalls) {
  const TaskCase& c = GetParam();
  auto env = MakeEnv(c.name);
  if (env->spec().kind != WorldKind::kMaze) GTEST_SKIP() << "no walls";
  Rng rng(5);
  ResetResult r;
  for (int i = 0; i < 300; ++i) {
    env->Reset(rng, GoalMode::kTrain, &r);
    ASSERT_TRUE(IsFree(env->spec(), r.desired_goal[0], r.desired_goal[1]))
        << r.desired_goal.transpose();
  }
}

// The extent a subgoal is clipped to and the free-space test of the diagnostics.
TEST(TaskExtent, MazeBoundsAreTheNonWallCellsAndWallsAreNotFree) {
  auto env = MakeEnv("PointMaze");  // 5 x 5 grid, S = 4, free cells in columns and rows 1-3
  const BoxSpace b = env->goal_bounds();
  ASSERT_EQ(b.dim(), 2);
  EXPECT_FLOAT_EQ(b.low[0], -2.0f);
  EXPECT_FLOAT_EQ(b.low[1], -2.0f);
  EXPECT_FLOAT_EQ(b.high[0], 10.0f);
  EXPECT_FLOAT_EQ(b.high[1], 10.0f);
  EXPECT_TRUE(env->IsFreeGoal(Eigen::Vector2f(0, 0)));
  EXPECT_TRUE(env->IsFreeGoal(Eigen::Vector2f(8, 4)));
  EXPECT_FALSE(env->IsFreeGoal(Eigen::Vector2f(0, 4)));   // the U's middle wall
  EXPECT_FALSE(env->IsFreeGoal(Eigen::Vector2f(0, -5)));  // the outer wall
  EXPECT_FALSE(env->IsFreeGoal(Eigen::Vector2f(0, 50)));  // outside the grid
  auto fall = MakeEnv("AntFall");
  EXPECT_EQ(fall->goal_bounds().dim(), 3);
  EXPECT_LT(fall->goal_bounds().low[2], fall->goal_bounds().high[2]);
  auto arm = MakeEnv("Reacher3D");  // no walls: an unbounded box, free where the arm reaches
  EXPECT_TRUE(std::isinf(arm->goal_bounds().high[0]));
  EXPECT_FALSE(arm->IsFreeGoal(Eigen::Vector3f(5, 5, 5)));
  EXPECT_TRUE(std::isinf(env->goal_reach().radius));  // the mazes declare no reach ball
}

// The arm's reach ball: centred on the shoulder, as big as the straight arm, never left.
TEST(TaskExtent, ArmTipStaysInsideItsReachBall) {
  for (const char* world : {"Reacher3D", "Pusher"}) {
    auto made = MakeEnv(world);
    auto* env = dynamic_cast<tasks::ArmEnv*>(made.get());
    ASSERT_NE(env, nullptr);
    const GoalEnv::GoalBall ball = env->goal_reach();
    ASSERT_EQ(ball.center.size(), 3);
    // Centred on the shoulder pan's pivot, 0.188 m (Pusher 0.6 m) in front of the origin.
    EXPECT_NEAR(ball.center.x(), 0.0f, 1e-6f) << world;
    EXPECT_NEAR(ball.center.y(), std::string(world) == "Pusher" ? -0.6f : -0.188f, 1e-6f);
    EXPECT_NEAR(ball.center.z(), 0.0f, 1e-6f) << world;
    if (std::string(world) == "Reacher3D") {
      // The chain: 0.1 + 0.4 + 0.321 + 0.16828 m of offsets below the shoulder pan.
      EXPECT_NEAR(ball.radius, 0.98928f, 1e-4f);
    }
    EXPECT_TRUE(env->IsFreeGoal(ball.center));
    EXPECT_FALSE(env->IsFreeGoal(ball.center + Eigen::Vector3f(0, 0, 1.05f * ball.radius)));
    Rng rng(5), action_rng(6);
    ResetResult r;
    StepResult s;
    // Both arms start straight: the tip on the ball's surface.
    env->Reset(rng, GoalMode::kTrain, &r);
    EXPECT_NEAR((r.achieved_goal - ball.center).norm(), ball.radius, 1e-4f) << world;
    float farthest = 0.0f;
    for (int episode = 0; episode < 5; ++episode) {
      env->Reset(rng, GoalMode::kTrain, &r);
      for (int t = 0; t < 100; ++t) {
        env->Step(RandomAction(*env, action_rng), &s);
        const float d = (env->TipPosition().cast<float>() - ball.center).norm();
        ASSERT_LE(d, ball.radius + 1e-3f) << world << " episode " << episode << " step " << t;
        farthest = std::max(farthest, d);
      }
    }
    // A bound, not a loose one: random torques take the tip past half of it.
    EXPECT_GT(farthest, 0.5f * ball.radius) << world;
  }
}

INSTANTIATE_TEST_SUITE_P(Tasks, AllTasksTest,
                         ::testing::Values(TaskCase{"PointMaze", 4, 2, 2, 500, false},
                                           TaskCase{"AntMaze", 29, 8, 2, 500, false},
                                           TaskCase{"AntMazeSmall", 29, 8, 2, 500, false},
                                           TaskCase{"AntBigMaze", 29, 8, 2, 1000, false},
                                           TaskCase{"AntPush", 29, 8, 2, 500, false},
                                           TaskCase{"AntFall", 29, 8, 3, 500, false},
                                           TaskCase{"HumanoidMaze", 47, 17, 2, 1000, false},
                                           TaskCase{"Reacher3D", 17, 7, 3, 100, true},
                                           TaskCase{"Pusher", 20, 7, 3, 100, true}),
                         [](const ::testing::TestParamInfo<TaskCase>& info) {
                           return std::string(info.param.name);
                         });

// ---- Observation contents, maze task by maze task --------------------------------------------

struct MazeObsCase {
  const char* name;
  int moving_joints;                      // n of the layout
  double start_z;                         // torso z at reset (floating base), or NaN for the point
  std::vector<std::string> first_joints;  // the model's first moving joints, observation order
};

void PrintTo(const MazeObsCase& c, std::ostream* os) { *os << c.name; }

class MazeObservationTest : public ::testing::TestWithParam<MazeObsCase> {};

// Every entry of the observation and psi(s) against the physics state it documents
// (sim/tasks/README.md: the floating-base layout, the point layout).
TEST_P(MazeObservationTest, ContentsAreTheDocumentedPhysicsState) {
  const MazeObsCase& c = GetParam();
  auto made = MakeEnv(c.name);
  auto* env = dynamic_cast<tasks::MazeEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  const PhysicsWorld& p = env->physics();
  const int robot = env->robot();
  const RobotModel& model = p.Model(robot);
  const std::vector<int>& joints = p.JointIndices(robot);
  const int n = c.moving_joints;
  ASSERT_EQ(static_cast<int>(joints.size()), n);
  for (size_t i = 0; i < c.first_joints.size(); ++i) {
    EXPECT_EQ(model.joints[static_cast<size_t>(joints[i])].name, c.first_joints[i]) << i;
  }
  Rng rng(6), action_rng(7);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  const int gd = env->goal_dim();
  if (env->floating_base()) {
    ASSERT_EQ(env->observation_dim(), 13 + 2 * n);
    EXPECT_NEAR(r.observation[2], c.start_z, 0.1) << "torso z at reset";
  } else {
    ASSERT_EQ(env->observation_dim(), 2 * n);
  }
  StepResult s;
  for (int t = 0; t < 5; ++t) env->Step(RandomAction(*env, action_rng), &s);
  const Eigen::VectorXf& o = s.observation;
  Eigen::VectorXd q(n), qd(n);
  p.GetJointPositions(robot, q);
  p.GetJointVelocities(robot, qd);
  if (env->floating_base()) {
    EXPECT_TRUE(o.segment<3>(0).isApprox(p.BasePosition(robot).cast<float>(), 1e-6f));
    EXPECT_TRUE(o.segment<4>(3).isApprox(p.BaseQuaternionWxyz(robot).cast<float>(), 1e-6f));
    EXPECT_NEAR(o.segment<4>(3).norm(), 1.0f, 1e-5f);
    EXPECT_TRUE(o.segment(7, n).isApprox(q.cast<float>(), 1e-6f));
    EXPECT_TRUE(o.segment<3>(7 + n).isApprox(p.BaseLinearVelocity(robot).cast<float>(), 1e-6f));
    EXPECT_TRUE(
        o.segment<3>(10 + n).isApprox(p.BaseAngularVelocityBody(robot).cast<float>(), 1e-6f));
    EXPECT_TRUE(o.segment(13 + n, n).isApprox(qd.cast<float>(), 1e-6f));
    // psi(s): the torso's (x, y) or (x, y, z).
    EXPECT_EQ(s.achieved_goal, o.head(gd));
  } else {
    // The point: ball (x, y) = its last link's world position, then the joint velocities.
    const int ball = model.joints[static_cast<size_t>(joints.back())].child_link;
    const Eigen::Vector3d at = p.LinkTransform(robot, ball).translation();
    EXPECT_NEAR(o[0], at.x(), 1e-5);
    EXPECT_NEAR(o[1], at.y(), 1e-5);
    EXPECT_TRUE(o.segment(n, n).isApprox(qd.cast<float>(), 1e-6f));
    EXPECT_EQ(s.achieved_goal, o.head(gd));
  }
  EXPECT_GT(o.tail(n).norm(), 0.0f) << "joint velocities after random actions";
}

INSTANTIATE_TEST_SUITE_P(
    Tasks, MazeObservationTest,
    ::testing::Values(
        MazeObsCase{"PointMaze", 2, std::nan(""), {}},
        MazeObsCase{"AntMazeSmall", 8, 0.75, {"hip_1", "ankle_1", "hip_2", "ankle_2"}},
        MazeObsCase{"AntBigMaze", 8, 0.75, {"hip_1", "ankle_1", "hip_2", "ankle_2"}},
        MazeObsCase{"AntPush", 8, 0.75, {"hip_1", "ankle_1", "hip_2", "ankle_2"}},
        // Elevated by 4 m: the torso stands on the platform, and psi(s) is 3-D.
        MazeObsCase{"AntFall", 8, 4.75, {"hip_1", "ankle_1", "hip_2", "ankle_2"}},
        MazeObsCase{
            "HumanoidMaze", 17, 1.4, {"abdomen_z", "abdomen_y", "abdomen_x", "right_hip_x"}}),
    [](const ::testing::TestParamInfo<MazeObsCase>& info) { return std::string(info.param.name); });

// ---- Goals, task by task --------------------------------------------------------------------

Eigen::VectorXf EvalGoalOf(const char* name) {
  auto env = MakeEnv(name);
  Rng rng(1);
  ResetResult r;
  env->Reset(rng, GoalMode::kEval, &r);
  return r.desired_goal;
}

TEST(TaskGoalsTest, FixedEvalGoals) {
  EXPECT_EQ(EvalGoalOf("AntMaze"), Eigen::Vector2f(0, 16));
  EXPECT_EQ(EvalGoalOf("AntMazeSmall"), Eigen::Vector2f(0, 8));
  EXPECT_EQ(EvalGoalOf("PointMaze"), Eigen::Vector2f(0, 8));
  EXPECT_EQ(EvalGoalOf("HumanoidMaze"), Eigen::Vector2f(0, 8));
  EXPECT_EQ(EvalGoalOf("AntPush"), Eigen::Vector2f(0, 19));
  EXPECT_EQ(EvalGoalOf("AntFall"), Eigen::Vector3f(0, 27, 4.5));
  EXPECT_EQ(EvalGoalOf("Pusher"), Eigen::Vector3f(0.45f, -0.05f, -0.323f));
}

TEST(TaskGoalsTest, AntPushAndAntFallTrainOnTheirTaskGoal) {
  for (auto [name, goal] :
       {std::pair<const char*, Eigen::VectorXf>{"AntPush", Eigen::Vector2f(0, 19)},
        {"AntFall", Eigen::Vector3f(0, 27, 4.5)}}) {
    auto env = MakeEnv(name);
    Rng rng(2);
    ResetResult r;
    for (int i = 0; i < 5; ++i) {
      env->Reset(rng, GoalMode::kTrain, &r);
      EXPECT_EQ(r.desired_goal, goal) << name;
    }
  }
}

// Falls (worlds/README.md, `fall_height`): HumanoidMaze counts a step with the torso below 1 m
// as fallen; without torques the humanoid collapses, and the flag follows the torso's height.
// The ant worlds do not count falls.
TEST(TaskFallsTest, HumanoidMazeCountsItsFallsAndTheAntWorldsDoNot) {
  auto made = MakeEnv("HumanoidMaze");
  auto* env = dynamic_cast<tasks::MazeEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  EXPECT_TRUE(env->counts_falls());
  Rng rng(3);
  ResetResult r;
  env->Reset(rng, GoalMode::kEval, &r);
  EXPECT_GT(env->physics().BasePosition(env->robot()).z(), 1.2) << "it starts upright";
  StepResult s;
  const Eigen::VectorXf zero = Eigen::VectorXf::Zero(env->action_dim());
  int first_fall = -1, up = 0, down = 0;
  for (int t = 0; t < 100 && !s.truncated; ++t) {  // 5 s
    env->Step(zero, &s);
    ASSERT_FALSE(s.physics_failed);
    ASSERT_FALSE(s.terminated) << "a fall does not end the episode";
    const double z = env->physics().BasePosition(env->robot()).z();
    EXPECT_EQ(s.fallen, z < 1.0) << "step " << t << ", torso at " << z;
    if (s.fallen && first_fall < 0) first_fall = t;
    (s.fallen ? down : up) += 1;
  }
  EXPECT_GE(first_fall, 1) << "upright at its first step";
  EXPECT_GT(down, 50) << "a humanoid without torques must end up on the floor";
  EXPECT_GT(up, 0);

  auto ant = MakeEnv("AntMaze");
  EXPECT_FALSE(ant->counts_falls());
  ant->Reset(rng, GoalMode::kEval, &r);
  for (int t = 0; t < 20; ++t) {
    ant->Step(Eigen::VectorXf::Zero(ant->action_dim()), &s);
    EXPECT_FALSE(s.fallen);
  }
}

// The humanoid's physics holds under its full torques. Torques at the action bounds, a sign
// drawn per joint every 10 control steps: with the 10 g frame links between the hinges of one
// MuJoCo body at 1e-5 kg m^2 every such episode blew up (base above 100 m/s, a physics
// failure) within 1000 steps, and a trained policy's first 7-11 steps did it; at 1e-3 none does
// (robots/models/make_models.py, DUMMY_INERTIA). Joint speeds stay at what torques of that size
// can give.
TEST(TaskPhysicsTest, HumanoidSurvivesBangBangTorques) {
  auto made = MakeEnv("HumanoidMaze");
  auto* env = dynamic_cast<tasks::MazeEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  const BoxSpace& space = env->action_space();
  Rng rng(11);
  ResetResult r;
  StepResult s;
  Eigen::VectorXf a(env->action_dim());
  Eigen::VectorXd qd(env->physics().num_joints(env->robot()));
  double fastest_base = 0.0, fastest_joint = 0.0;
  for (int episode = 0; episode < 4; ++episode) {
    env->Reset(rng, GoalMode::kTrain, &r);
    for (int t = 0; t < 400; ++t) {
      if (t % 10 == 0) {
        for (int i = 0; i < a.size(); ++i)
          a[i] = rng.Uniform() < 0.5 ? space.low[i] : space.high[i];
      }
      env->Step(a, &s);
      ASSERT_FALSE(s.physics_failed) << "episode " << episode << ", step " << t;
      fastest_base = std::max(fastest_base, env->physics().BaseLinearVelocity(env->robot()).norm());
      env->physics().GetJointVelocities(env->robot(), qd);
      fastest_joint = std::max(fastest_joint, qd.cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(fastest_base, 10.0) << "m/s";
  EXPECT_LT(fastest_joint, 100.0) << "rad/s";  // the knees swing at up to 60 under 80 N m
}

TEST(TaskFallsTest, FallHeightErrors) {
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      MakeEnv(LoadWorldFromString(text, "w.yaml"));
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  const std::string maze = "layout: |\n  #####\n  #S.G#\n  #####\n";
  EXPECT_EQ(error_of(maze + "robot: robots/models/point/point.urdf\nfall_height: 0.5\n"),
            "w.yaml:6:14: error: fall_height: only for a floating-base robot (an ant, a "
            "humanoid): robot 'point' slides on the floor and cannot fall");
  EXPECT_EQ(error_of(maze + "fall_height: 0\n"),
            "w.yaml:5:14: error: fall_height: must be > 0, got 0");
  EXPECT_EQ(error_of("kind: arm\nrobot: robots/models/arm/arm.urdf\nfall_height: 1\n"),
            "w.yaml:3:1: error: fall_height: only for maze worlds (kind is arm)");
}

TEST(TaskGoalsTest, AntBigMazePicksOneOfTwoEvalGoalsAtRandom) {
  auto env = MakeEnv("AntBigMaze");
  Rng rng(4);
  ResetResult r;
  int b = 0, a = 0;
  for (int i = 0; i < 40; ++i) {
    env->Reset(rng, GoalMode::kEval, &r);
    if (r.desired_goal == Eigen::Vector2f(32, 8)) {
      ++b;
    } else {
      ASSERT_EQ(r.desired_goal, Eigen::Vector2f(66, 0));
      ++a;
    }
  }
  EXPECT_GT(a, 5);
  EXPECT_GT(b, 5);
  // The list an evaluation breaks its success down by (EvalMetrics::by_goal), in the file's
  // order; a one-goal world lists its goal alone.
  const std::vector<Eigen::VectorXf> points = env->eval_goal_points();
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0], Eigen::Vector2f(32, 8));
  EXPECT_EQ(points[1], Eigen::Vector2f(66, 0));
  EXPECT_EQ(MakeEnv("PointMaze")->eval_goal_points().size(), 1u);
}

TEST(TaskGoalsTest, Reacher3DEvalTargetsAreAFixedList) {
  auto one = MakeEnv("Reacher3D");
  auto two = MakeEnv("Reacher3D");
  const int n = static_cast<int>(one->spec().eval_goals.points.size());
  ASSERT_EQ(n, 10);
  ResetResult r1, r2;
  std::set<std::vector<float>> distinct;
  for (int i = 0; i < 2 * n; ++i) {
    Rng a(i), b(1000 + i);  // the rng does not matter for the fixed list
    one->Reset(a, GoalMode::kEval, &r1);
    two->Reset(b, GoalMode::kEval, &r2);
    ASSERT_EQ(r1.desired_goal, r2.desired_goal);
    ASSERT_EQ(r1.desired_goal, EvalGoal(one->spec(), i).cast<float>());
    // Drawn from (0, 0.25, 0) + N(0, 0.1^2): within 5 sigma.
    EXPECT_LT((r1.desired_goal - Eigen::Vector3f(0, 0.25f, 0)).cwiseAbs().maxCoeff(), 0.5f);
    distinct.insert({r1.desired_goal[0], r1.desired_goal[1], r1.desired_goal[2]});
  }
  EXPECT_EQ(static_cast<int>(distinct.size()), n);
  // set_eval_episode restarts the cycle.
  one->set_eval_episode(0);
  Rng a(0);
  one->Reset(a, GoalMode::kEval, &r1);
  EXPECT_EQ(r1.desired_goal, EvalGoal(one->spec(), 0).cast<float>());
}

TEST(TaskGoalsTest, Reacher3DTrainTargetsFollowTheSpecifiedNormal) {
  auto env = MakeEnv("Reacher3D");
  Rng rng(8);
  ResetResult r;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    env->Reset(rng, GoalMode::kTrain, &r);
    const Eigen::Vector3d g = r.desired_goal.cast<double>();
    sum += g;
    sum2 += g.cwiseProduct(g);
  }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d sd = (sum2 / n - mean.cwiseProduct(mean)).cwiseSqrt();
  EXPECT_NEAR(mean.x(), 0.0, 0.01);
  EXPECT_NEAR(mean.y(), 0.25, 0.01);
  EXPECT_NEAR(mean.z(), 0.0, 0.01);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sd[k], 0.1, 0.008);
}

// ---- Arm observations -----------------------------------------------------------------------

TEST(ArmTasksTest, Reacher3DObservationAndTip) {
  auto made = MakeEnv("Reacher3D");
  auto* env = dynamic_cast<tasks::ArmEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  Rng rng(3);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  // The arm starts straight along +x: the tip at the original's (0.98928, -0.188, 0).
  EXPECT_NEAR(r.achieved_goal[0], 0.98928f, 2e-3f);
  EXPECT_NEAR(r.achieved_goal[1], -0.188f, 2e-3f);
  EXPECT_NEAR(r.achieved_goal[2], 0.0f, 2e-3f);
  EXPECT_EQ(r.observation.head<7>(), Eigen::VectorXf::Zero(7));
  EXPECT_EQ(r.observation.segment<3>(7), r.desired_goal);  // the target, 7-9
  StepResult s;
  Rng action_rng(4);
  env->Step(RandomAction(*env, action_rng), &s);
  EXPECT_TRUE(s.achieved_goal.isApprox(env->TipPosition().cast<float>(), 1e-6f));
  EXPECT_GT(s.observation.segment<7>(10).norm(), 0.0f);  // joint velocities, 10-16
  EXPECT_FLOAT_EQ(env->TaskReward(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.2f, 0, 0)), 0.0f);
  EXPECT_FLOAT_EQ(env->TaskReward(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.3f, 0, 0)), -1.0f);
}

TEST(ArmTasksTest, PusherObservationTipAndPuck) {
  auto made = MakeEnv("Pusher");
  auto* env = dynamic_cast<tasks::ArmEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  Rng rng(3);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  const Eigen::Vector3f puck = r.observation.segment<3>(17);
  EXPECT_NEAR(puck.x(), 0.60f, 0.1f);
  EXPECT_NEAR(puck.y(), -0.30f, 0.1f);
  EXPECT_TRUE(r.observation.segment<3>(14).isApprox(r.achieved_goal, 1e-6f));  // tip, 14-16
  StepResult s;
  Rng action_rng(4);
  env->Step(RandomAction(*env, action_rng), &s);
  // Distance, reward and success judge the puck, not the tip.
  const Eigen::Vector3f p = s.observation.segment<3>(17);
  EXPECT_FLOAT_EQ(s.distance, (p - r.desired_goal).norm());
  EXPECT_EQ(s.success, s.distance <= 0.25f);
}

TEST(ArmTasksTest, ArmNoiseOffsetsTheReportedTip) {
  EnvOptions noisy;
  noisy.noise_sigma = 0.05;
  auto base = MakeEnv("Reacher3D");
  auto with_noise = MakeEnv("Reacher3D", noisy);
  double sum2 = 0;
  int n = 0;
  ResetResult r;
  StepResult s0, s1;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    Rng a(seed), b(seed);
    base->Reset(a, GoalMode::kTrain, &r);
    with_noise->Reset(b, GoalMode::kTrain, &r);
    base->Step(Eigen::VectorXf::Zero(7), &s0);
    with_noise->Step(Eigen::VectorXf::Zero(7), &s1);
    const Eigen::Vector3f d = s1.achieved_goal - s0.achieved_goal;
    // The observed target moves the other way (the target-relative view).
    EXPECT_TRUE((s1.observation.segment<3>(7) - s0.observation.segment<3>(7)).isApprox(-d, 1e-4f));
    for (int k = 0; k < 3; ++k) sum2 += d[k] * d[k];
    n += 3;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.05, 0.005);
}

}  // namespace
}  // namespace brhpo
