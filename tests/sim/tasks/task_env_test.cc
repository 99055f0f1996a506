// The GoalEnv guarantees of sim/tasks on the two fast mazes (PointMaze, AntMaze): sizes and
// observation contents, action checks and clipping, determinism, reward and success formulas,
// truncation, goals, noise.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "sim/tasks/maze_env.h"
#include "tests/sim/tasks/task_test_util.h"
#include "worlds/loader/world_geometry.h"
#include "worlds/loader/world_loader.h"

namespace brhpo {
namespace {

using tasks_test::RandomAction;
using tasks_test::RunEpisode;
using ::testing::HasSubstr;

TEST(TaskEnvTest, PointMazeSizesAndSpaces) {
  auto env = MakeEnv("PointMaze");
  EXPECT_EQ(env->name(), "PointMaze");
  EXPECT_EQ(env->observation_dim(), 4);
  EXPECT_EQ(env->action_dim(), 2);
  EXPECT_EQ(env->goal_dim(), 2);
  EXPECT_EQ(env->max_episode_steps(), 500);
  EXPECT_FLOAT_EQ(env->success_radius(), 2.5f);
  EXPECT_DOUBLE_EQ(env->control_period(), 0.1);
  EXPECT_EQ(env->subgoal_space().dim(), 2);
  EXPECT_FLOAT_EQ(env->subgoal_space().high[0], 10.0f);
  EXPECT_FLOAT_EQ(env->subgoal_space().low[1], -10.0f);
  ResetResult r;
  Rng rng(1);
  env->Reset(rng, GoalMode::kTrain, &r);
  EXPECT_EQ(r.observation.size(), 4);
  EXPECT_EQ(r.achieved_goal.size(), 2);
  EXPECT_EQ(r.desired_goal.size(), 2);
  // psi(s) is the ball's (x, y), also the first two observation entries; it starts near 0.
  EXPECT_EQ(r.achieved_goal[0], r.observation[0]);
  EXPECT_EQ(r.achieved_goal[1], r.observation[1]);
  EXPECT_LE(r.achieved_goal.cwiseAbs().maxCoeff(), 0.1f);
}

TEST(TaskEnvTest, AntObservationIsTheOriginalLayout) {
  auto made = MakeEnv("AntMaze");
  auto* env = dynamic_cast<tasks::MazeEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->observation_dim(), 29);
  EXPECT_EQ(env->action_dim(), 8);
  EXPECT_FLOAT_EQ(env->action_space().high[0], 30.0f);
  EXPECT_FLOAT_EQ(env->action_space().low[7], -30.0f);
  Rng rng(3);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  // Reset noise of the original ant (docs/tasks.md, "The original ant"): xy within 0.1 of the
  // origin, z within 0.1 of 0.75.
  EXPECT_LE(std::abs(r.observation[0]), 0.1f);
  EXPECT_LE(std::abs(r.observation[1]), 0.1f);
  EXPECT_NEAR(r.observation[2], 0.75f, 0.1f);
  EXPECT_NEAR(r.observation.segment<4>(3).norm(), 1.0f, 1e-5f);

  Rng action_rng(4);
  StepResult s;
  for (int t = 0; t < 5; ++t) env->Step(RandomAction(*env, action_rng), &s);
  const PhysicsWorld& p = env->physics();
  const int robot = env->robot();
  const Eigen::VectorXf& o = s.observation;
  // 0-2 torso xyz, 3-6 quaternion wxyz.
  EXPECT_TRUE(o.segment<3>(0).isApprox(p.BasePosition(robot).cast<float>(), 1e-6f));
  EXPECT_TRUE(o.segment<4>(3).isApprox(p.BaseQuaternionWxyz(robot).cast<float>(), 1e-6f));
  // 7-14 hinge angles in the order hip_1, ankle_1, ..., hip_4, ankle_4.
  const RobotModel& model = p.Model(robot);
  const std::vector<int>& joints = p.JointIndices(robot);
  ASSERT_EQ(joints.size(), 8u);
  const char* order[] = {"hip_1", "ankle_1", "hip_2", "ankle_2",
                         "hip_3", "ankle_3", "hip_4", "ankle_4"};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(model.joints[joints[i]].name, order[i]);
  Eigen::VectorXd q(8), qd(8);
  p.GetJointPositions(robot, q);
  p.GetJointVelocities(robot, qd);
  EXPECT_TRUE(o.segment<8>(7).isApprox(q.cast<float>(), 1e-6f));
  // 15-17 world linear velocity, 18-20 body angular velocity, 21-28 hinge velocities.
  EXPECT_TRUE(o.segment<3>(15).isApprox(p.BaseLinearVelocity(robot).cast<float>(), 1e-6f));
  EXPECT_TRUE(o.segment<3>(18).isApprox(p.BaseAngularVelocityBody(robot).cast<float>(), 1e-6f));
  EXPECT_TRUE(o.segment<8>(21).isApprox(qd.cast<float>(), 1e-6f));
  // psi(s) = torso (x, y).
  EXPECT_EQ(s.achieved_goal[0], o[0]);
  EXPECT_EQ(s.achieved_goal[1], o[1]);
  // The action order is the actuator order (hip_4 first), not the observation order.
  EXPECT_EQ(model.joints[model.actuators[0].joint].name, "hip_4");
}

TEST(TaskEnvTest, SameSeedSameEpisodeBitForBit) {
  for (const char* name : {"PointMaze", "AntMaze"}) {
    auto a = MakeEnv(name);
    auto b = MakeEnv(name);
    const auto ea = RunEpisode(*a, 11, 60);
    const auto eb = RunEpisode(*b, 11, 60);
    // Also the same env instance run twice (Reset restores everything).
    const auto ec = RunEpisode(*a, 11, 60);
    ASSERT_EQ(ea.numbers.size(), eb.numbers.size()) << name;
    EXPECT_EQ(0, std::memcmp(ea.numbers.data(), eb.numbers.data(), 4 * ea.numbers.size())) << name;
    EXPECT_EQ(0, std::memcmp(ea.numbers.data(), ec.numbers.data(), 4 * ea.numbers.size())) << name;
    const auto ed = RunEpisode(*b, 12, 60);
    EXPECT_NE(ea.numbers, ed.numbers) << name << ": another seed must give another episode";
  }
}

TEST(TaskEnvTest, NonFiniteActionIsRefused) {
  auto env = MakeEnv("PointMaze");
  Rng rng(1);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  StepResult s;
  Eigen::VectorXf a = Eigen::VectorXf::Zero(2);
  a[1] = std::numeric_limits<float>::quiet_NaN();
  try {
    env->Step(a, &s);
    FAIL() << "a NaN action was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("PointMaze: action[1] is not finite"));
  }
  a[1] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(env->Step(a, &s), Error);
  try {
    env->Step(Eigen::VectorXf::Zero(3), &s);
    FAIL() << "a wrong-size action was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("PointMaze: action has 3 entries, expected 2"));
  }
  // The refused actions did not step the episode: a good action still works.
  EXPECT_NO_THROW(env->Step(Eigen::VectorXf::Zero(2), &s));
}

TEST(TaskEnvTest, StepWithoutResetIsRefused) {
  auto env = MakeEnv("PointMaze");
  StepResult s;
  try {
    env->Step(Eigen::VectorXf::Zero(2), &s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("call Reset first"));
  }
}

TEST(TaskEnvTest, OutOfRangeActionIsClipped) {
  for (const char* name : {"PointMaze", "AntMaze"}) {
    auto a = MakeEnv(name);
    auto b = MakeEnv(name);
    Rng ra(5), rb(5);
    ResetResult r;
    a->Reset(ra, GoalMode::kTrain, &r);
    b->Reset(rb, GoalMode::kTrain, &r);
    StepResult sa, sb;
    const BoxSpace& box = a->action_space();
    Eigen::VectorXf big(box.dim()), edge(box.dim());
    for (int i = 0; i < box.dim(); ++i) {
      big[i] = (i % 2 == 0) ? 1e6f : -1e6f;
      edge[i] = (i % 2 == 0) ? box.high[i] : box.low[i];
    }
    for (int t = 0; t < 10; ++t) {
      a->Step(big, &sa);
      b->Step(edge, &sb);
      ASSERT_EQ(sa.observation, sb.observation) << name << " step " << t;
    }
  }
}

TEST(TaskEnvTest, RewardAndSuccessFormulas) {
  auto env = MakeEnv("PointMaze");
  Rng rng(9), action_rng(10);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  StepResult s;
  for (int t = 0; t < 50; ++t) {
    env->Step(RandomAction(*env, action_rng), &s);
    const float d = (s.achieved_goal - r.desired_goal).norm();
    EXPECT_FLOAT_EQ(s.distance, d);
    EXPECT_FLOAT_EQ(s.reward, -d);
    EXPECT_EQ(s.success, d <= 2.5f);
    EXPECT_FLOAT_EQ(env->TaskReward(s.achieved_goal, r.desired_goal), -d);
  }
  // TaskReward on chosen points: dense -distance.
  EXPECT_FLOAT_EQ(env->TaskReward(Eigen::Vector2f(0, 0), Eigen::Vector2f(3, 4)), -5.0f);
  EXPECT_THROW(env->TaskReward(Eigen::Vector3f(0, 0, 0), Eigen::Vector2f(3, 4)), Error);
}

TEST(TaskEnvTest, SparseRewardInAMazeWorld) {
  // `reward: sparse` and `success_radius` of the world file: 0 within the radius, else -1.
  std::string text = tasks_test::ReadShippedWorld("PointMaze");
  text = tasks_test::ReplaceKey(text, "reward", "sparse");
  text = tasks_test::ReplaceKey(text, "success_radius", "1.5");
  auto env = MakeEnv(LoadWorldFromString(text, "sparse.yaml"));
  EXPECT_FLOAT_EQ(env->success_radius(), 1.5f);
  EXPECT_FLOAT_EQ(env->TaskReward(Eigen::Vector2f(0, 0), Eigen::Vector2f(0.0f, 1.5f)), 0.0f);
  EXPECT_FLOAT_EQ(env->TaskReward(Eigen::Vector2f(0, 0), Eigen::Vector2f(0.0f, 1.501f)), -1.0f);
  Rng rng(9), action_rng(10);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  StepResult s;
  for (int t = 0; t < 50; ++t) {
    env->Step(RandomAction(*env, action_rng), &s);
    const float d = (s.achieved_goal - r.desired_goal).norm();
    EXPECT_FLOAT_EQ(s.distance, d);
    EXPECT_EQ(s.success, d <= 1.5f);
    EXPECT_EQ(s.reward, s.success ? 0.0f : -1.0f);
  }
}

TEST(TaskEnvTest, SuccessAtTheStepTheRobotIsWithinTheRadius) {
  // Teleport-free check: put the goal where the robot is (a one-point training list).
  std::string text = tasks_test::ReadShippedWorld("PointMaze");
  text = tasks_test::ReplaceKey(text, "train_goals", "{sample: list, points: [[0, 0]]}");
  auto env = MakeEnv(LoadWorldFromString(text, "at_goal.yaml"));
  Rng rng(2);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  StepResult s;
  env->Step(Eigen::VectorXf::Zero(2), &s);
  EXPECT_TRUE(s.success);
  EXPECT_LT(s.distance, 0.2f);
  EXPECT_FALSE(s.terminated);  // no early termination in mazes
}

TEST(TaskEnvTest, TruncatedExactlyAtTheEpisodeLength) {
  auto env = MakeEnv("PointMaze");
  Rng rng(1), action_rng(2);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  StepResult s;
  for (int t = 1; t <= 500; ++t) {
    env->Step(RandomAction(*env, action_rng), &s);
    ASSERT_EQ(s.truncated, t == 500) << "step " << t;
    ASSERT_FALSE(s.terminated);
    ASSERT_FALSE(s.physics_failed);
    ASSERT_TRUE(s.observation.allFinite());
  }
  EXPECT_THROW(env->Step(Eigen::VectorXf::Zero(2), &s), Error);
  // A new Reset starts a new episode.
  env->Reset(rng, GoalMode::kTrain, &r);
  EXPECT_NO_THROW(env->Step(Eigen::VectorXf::Zero(2), &s));
}

TEST(TaskEnvTest, TrainingGoalsAreNeverInsideWalls) {
  for (const char* name : {"PointMaze", "AntMaze"}) {
    auto env = MakeEnv(name);
    Rng rng(17);
    ResetResult r;
    bool outside_inner_wall_box = false;
    for (int i = 0; i < 2000; ++i) {
      env->Reset(rng, GoalMode::kTrain, &r);
      const Eigen::Vector2d g = r.desired_goal.cast<double>();
      ASSERT_TRUE(IsFree(env->spec(), g.x(), g.y())) << name << " goal " << g.transpose();
      // The inner wall of the U: x < 3/2 S, S/2 < y < 3/2 S.
      const double S = env->spec().cell_size;
      ASSERT_FALSE(g.x() < 1.5 * S && g.y() > 0.5 * S && g.y() < 1.5 * S) << g.transpose();
      ASSERT_GE(g.minCoeff(), -S / 2);
      ASSERT_LE(g.maxCoeff(), 2.5 * S);
      outside_inner_wall_box |= g.y() > 1.5 * S;
    }
    EXPECT_TRUE(outside_inner_wall_box);
  }
}

TEST(TaskEnvTest, TrainingStartsAnywhereOnTheFloorWhenTheWorldSaysSo) {
  // `train_starts: free`: a training episode starts at a floor cell's centre (plus the reset
  // noise), the robot standing there; an evaluation episode at the start cell, as always.
  for (const char* name : {"PointMaze", "AntBigMaze"}) {
    WorldSpec spec = LoadWorldByName(name);
    spec.train_starts = StartSampling::kFreeCells;
    auto env = MakeEnv(spec);
    Rng rng(11);
    ResetResult r;
    StepResult s;
    std::set<std::pair<int, int>> cells;
    for (int i = 0; i < 60; ++i) {
      env->Reset(rng, GoalMode::kTrain, &r);
      const Eigen::Vector2d a = r.achieved_goal.cast<double>();
      const std::optional<CellIndex> cell = CellAt(spec, a.x(), a.y());
      ASSERT_TRUE(cell.has_value()) << name << " " << a.transpose();
      const CellKind k = spec.grid.At(cell->row, cell->col);
      ASSERT_TRUE(k == CellKind::kFree || k == CellKind::kStart || k == CellKind::kGoal);
      EXPECT_LE((a - CellCenter(spec, *cell)).norm(), 0.15) << name;
      cells.insert({cell->row, cell->col});
      if (i < 3) {  // it stands where it was put
        for (int t = 0; t < 10; ++t) env->Step(Eigen::VectorXf::Zero(env->action_dim()), &s);
        EXPECT_FALSE(s.physics_failed);
        EXPECT_LE((s.achieved_goal.cast<double>() - a).norm(), 0.5) << name;
      }
    }
    EXPECT_GE(cells.size(), 5u) << name;
    for (int i = 0; i < 3; ++i) {
      env->Reset(rng, GoalMode::kEval, &r);
      EXPECT_LE(r.achieved_goal.cwiseAbs().maxCoeff(), 0.15f) << name;
    }
  }
}

// The message of the brhpo::Error that f throws; fails the test when it throws none.
template <typename F>
void ExpectErrorContains(F f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one containing: " << text;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(text));
  }
}

TEST(TaskEnvTest, EvaluationStartsWhereTheOptionsSay) {
  // EnvOptions::eval_start (`brhpo eval --start`): every evaluation episode starts there, the
  // robot standing; training starts stay at S; a point off the floor, or an arm world, is
  // refused with the place named.
  for (const char* name : {"PointMaze", "AntBigMaze"}) {
    WorldSpec spec = LoadWorldByName(name);
    const Eigen::Vector2d at =
        std::string(name) == "PointMaze" ? Eigen::Vector2d(8, 3) : Eigen::Vector2d(48, 16);
    EnvOptions options;
    options.eval_start = at;
    auto env = MakeEnv(spec, options);
    Rng rng(5);
    ResetResult r;
    StepResult s;
    for (int i = 0; i < 3; ++i) {
      env->Reset(rng, GoalMode::kEval, &r);
      EXPECT_LE((r.achieved_goal.cast<double>() - at).norm(), 0.15) << name;
      for (int t = 0; t < 10; ++t) env->Step(Eigen::VectorXf::Zero(env->action_dim()), &s);
      EXPECT_FALSE(s.physics_failed) << name;
      EXPECT_LE((s.achieved_goal.cast<double>() - at).norm(), 0.5) << name;
      env->Reset(rng, GoalMode::kTrain, &r);
      EXPECT_LE(r.achieved_goal.cwiseAbs().maxCoeff(), 0.15f) << name;
    }
  }
  EnvOptions wall;
  wall.eval_start = Eigen::Vector2d(56, 0);
  ExpectErrorContains([&] { MakeEnv("AntBigMaze", wall); },
                      "eval start: (56, 0) is not on the floor of AntBigMaze (cell (1, 8) at "
                      "(56, 0): wall)");
  EnvOptions outside;
  outside.eval_start = Eigen::Vector2d(-20, 0);
  ExpectErrorContains([&] { MakeEnv("AntBigMaze", outside); }, "(outside the grid)");
  EnvOptions arm;
  arm.eval_start = Eigen::Vector2d(0, 0);
  ExpectErrorContains([&] { MakeEnv("Reacher3D", arm); },
                      "eval start: only for maze worlds (Reacher3D is an arm world)");
}

TEST(TaskEnvTest, EvalGoalsAreExactlyAsSpecified) {
  struct Case {
    const char* name;
    Eigen::Vector2f goal;
  };
  for (const Case& c : {Case{"PointMaze", {0, 8}}, Case{"AntMaze", {0, 16}}}) {
    auto env = MakeEnv(c.name);
    Rng rng(1);
    ResetResult r;
    for (int i = 0; i < 3; ++i) {
      env->Reset(rng, GoalMode::kEval, &r);
      EXPECT_EQ(r.desired_goal, c.goal) << c.name;
    }
  }
}

// The point robot at rest with zero force, reset and stepped once from seeds 0 .. seeds-1 in
// three envs: `base` (no noise), `noisy` and `quiet` (whose noise must change nothing: its
// observation equals base's). Returns the (x, y) differences noisy - base, two per seed.
std::vector<double> NoiseDisplacements(GoalEnv& base, GoalEnv& noisy, GoalEnv& quiet, int seeds) {
  std::vector<double> d;
  ResetResult r;
  StepResult s0, s1, s2;
  const Eigen::VectorXf zero_action = Eigen::VectorXf::Zero(2);
  for (int seed = 0; seed < seeds; ++seed) {
    Rng a(seed), b(seed), c(seed);
    base.Reset(a, GoalMode::kTrain, &r);
    noisy.Reset(b, GoalMode::kTrain, &r);
    quiet.Reset(c, GoalMode::kTrain, &r);
    base.Step(zero_action, &s0);
    noisy.Step(zero_action, &s1);
    quiet.Step(zero_action, &s2);
    EXPECT_EQ(s0.observation, s2.observation) << "zero noise must change nothing, seed " << seed;
    if (s0.observation != s2.observation) break;
    for (int k = 0; k < 2; ++k) d.push_back(s1.achieved_goal[k] - s0.achieved_goal[k]);
  }
  return d;
}

TEST(TaskEnvTest, NoiseHasTheGivenSigmaAndZeroChangesNothing) {
  // The point robot at rest with zero force: after one step its (x, y) differs from the
  // noise-free run by exactly the noise sample.
  EnvOptions noisy;
  noisy.noise_sigma = 0.1;
  EnvOptions zero;
  zero.noise_sigma = 0.0;
  auto base = MakeEnv("PointMaze");
  auto with_noise = MakeEnv("PointMaze", noisy);
  auto with_zero = MakeEnv("PointMaze", zero);
  EXPECT_DOUBLE_EQ(with_noise->noise_sigma(), 0.1);
  const std::vector<double> d = NoiseDisplacements(*base, *with_noise, *with_zero, 300);
  ASSERT_EQ(d.size(), 600u);
  double sum = 0, sum2 = 0;
  for (double x : d) {
    sum += x;
    sum2 += x * x;
  }
  const double n = double(d.size());
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.015);
  EXPECT_NEAR(stddev, 0.1, 0.01);
  EnvOptions bad;
  bad.noise_sigma = -1.0;
  EXPECT_THROW(MakeEnv("PointMaze", bad), Error);
}

TEST(TaskEnvTest, WorldFileNoiseSigmaIsUsedAndEnvOptionsOverrideIt) {
  // The paper's stochastic variants written in the world file (`noise_sigma: 0.05`).
  std::string text = tasks_test::ReadShippedWorld("PointMaze");
  text = tasks_test::ReplaceKey(text, "noise_sigma", "0.05");
  const WorldSpec noisy_world = LoadWorldFromString(text, "noisy.yaml");
  auto from_file = MakeEnv(noisy_world);
  EXPECT_DOUBLE_EQ(from_file->noise_sigma(), 0.05);
  EnvOptions off;
  off.noise_sigma = 0.0;
  auto overridden = MakeEnv(noisy_world, off);
  EXPECT_DOUBLE_EQ(overridden->noise_sigma(), 0.0);
  auto base = MakeEnv("PointMaze");
  EXPECT_DOUBLE_EQ(base->noise_sigma(), 0.0);
  const std::vector<double> d = NoiseDisplacements(*base, *from_file, *overridden, 200);
  ASSERT_EQ(d.size(), 400u);
  double sum2 = 0;
  for (double x : d) sum2 += x * x;
  EXPECT_NEAR(std::sqrt(sum2 / double(d.size())), 0.05, 0.006);
  // NoiseOptions, the training config's noise_sigma: negative keeps the world's, >= 0 sets it.
  EXPECT_DOUBLE_EQ(MakeEnv(noisy_world, NoiseOptions(-1.0))->noise_sigma(), 0.05);
  EXPECT_DOUBLE_EQ(MakeEnv(noisy_world, NoiseOptions(0.0))->noise_sigma(), 0.0);
  EXPECT_DOUBLE_EQ(MakeEnv("PointMaze", NoiseOptions(0.1))->noise_sigma(), 0.1);
  EXPECT_FALSE(NoiseOptions(-1.0).noise_sigma.has_value());
}

TEST(TaskEnvTest, AntNoiseMovesTheTorsoByTheSample) {
  EnvOptions noisy;
  noisy.noise_sigma = 0.05;
  auto base = MakeEnv("AntMaze");
  auto with_noise = MakeEnv("AntMaze", noisy);
  double sum2 = 0;
  int n = 0;
  ResetResult r;
  StepResult s0, s1;
  for (uint64_t seed = 0; seed < 100; ++seed) {
    Rng a(seed), b(seed);
    base->Reset(a, GoalMode::kTrain, &r);
    with_noise->Reset(b, GoalMode::kTrain, &r);
    base->Step(Eigen::VectorXf::Zero(8), &s0);
    with_noise->Step(Eigen::VectorXf::Zero(8), &s1);
    EXPECT_FLOAT_EQ(s1.observation[2], s0.observation[2]);  // z untouched
    for (int k = 0; k < 2; ++k) {
      const double d = s1.achieved_goal[k] - s0.achieved_goal[k];
      sum2 += d * d;
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.05, 0.008);
}

TEST(TaskEnvTest, RecordsVisualPosesWhenAsked) {
  EnvOptions options;
  options.record_poses = true;
  auto env = MakeEnv("AntMaze", options);
  const Scene scene = env->Snapshot();
  ASSERT_EQ(env->visual_names().size(), scene.visuals.size());
  ASSERT_EQ(env->visual_poses().size(), static_cast<int>(7 * scene.visuals.size()));
  Rng rng(1), action_rng(2);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  StepResult s;
  for (int t = 0; t < 3; ++t) env->Step(RandomAction(*env, action_rng), &s);
  const Scene now = env->Snapshot();
  for (size_t i = 0; i < now.visuals.size(); ++i) {
    EXPECT_EQ(env->visual_names()[i], now.visuals[i].name);
    const Eigen::Vector3f p = env->visual_poses().segment<3>(static_cast<int>(7 * i));
    EXPECT_TRUE(p.isApprox(now.visuals[i].pose.translation(), 1e-6f)) << now.visuals[i].name;
  }
  EXPECT_TRUE(now.has_goal);
  EXPECT_EQ(now.goal.head<2>(), r.desired_goal);
  // Without the option nothing is recorded.
  EXPECT_EQ(MakeEnv("PointMaze")->visual_poses().size(), 0);
}

// SaveEpisode / RestoreEpisode: a branch that wanders off and comes back replays the rest of the
// episode bit for bit, with the per-step noise on (the noise stream is part of the state), on a
// maze with the ant and on both arm worlds (their tip noise and puck are kept too).
TEST(TaskEnvTest, RestoredEpisodeReplaysBitForBit) {
  for (const char* world : {"AntMaze", "PointMaze", "Reacher3D", "Pusher"}) {
    SCOPED_TRACE(world);
    EnvOptions options;
    options.noise_sigma = 0.05;
    auto env = MakeEnv(world, options);
    ASSERT_TRUE(env->can_save_episode());
    Rng rng(5), actions(6);
    ResetResult r;
    env->Reset(rng, GoalMode::kEval, &r);
    StepResult s;
    for (int t = 0; t < 30; ++t) env->Step(RandomAction(*env, actions), &s);
    EpisodeState saved;
    env->SaveEpisode(&saved);
    const Rng actions_saved = actions;
    std::vector<float> first, second;
    const auto run = [&](std::vector<float>* out) {
      for (int t = 0; t < 40; ++t) {
        env->Step(RandomAction(*env, actions), &s);
        out->insert(out->end(), s.observation.data(), s.observation.data() + s.observation.size());
        out->push_back(s.reward);
        out->push_back(s.distance);
      }
    };
    run(&first);
    // Somewhere else in between: other actions, then a new episode.
    for (int t = 0; t < 20; ++t) env->Step(RandomAction(*env, actions), &s);
    env->Reset(rng, GoalMode::kTrain, &r);
    env->RestoreEpisode(saved);
    actions = actions_saved;
    run(&second);
    ASSERT_EQ(first.size(), second.size());
    for (size_t i = 0; i < first.size(); ++i) ASSERT_EQ(first[i], second[i]) << "number " << i;
    // The episode ends where it would have: 30 + 40 steps taken, the rest until truncation.
    int left = 0;
    do {
      env->Step(RandomAction(*env, actions), &s);
      ++left;
    } while (!s.truncated && !s.terminated && !s.physics_failed);
    EXPECT_EQ(30 + 40 + left, env->max_episode_steps());
  }
}

// achieved_in_observation names the observation entries that hold psi(s) (low_egocentric hides
// them): the mazes' x, y (and z), none of the arm's tip.
TEST(TaskEnvTest, AchievedGoalEntriesOfTheObservation) {
  for (const char* world : {"PointMaze", "AntMaze", "AntFall", "Reacher3D"}) {
    SCOPED_TRACE(world);
    auto env = MakeEnv(world);
    const std::vector<int> at = env->achieved_in_observation();
    ASSERT_EQ(static_cast<int>(at.size()), env->goal_dim());
    Rng rng(2), actions(3);
    ResetResult r;
    env->Reset(rng, GoalMode::kTrain, &r);
    StepResult s;
    for (int t = 0; t < 5; ++t) env->Step(RandomAction(*env, actions), &s);
    for (int i = 0; i < env->goal_dim(); ++i) {
      if (std::string(world) == "Reacher3D") {
        EXPECT_EQ(at[i], -1);
      } else {
        ASSERT_GE(at[i], 0);
        EXPECT_EQ(s.observation[at[i]], s.achieved_goal[i]) << "entry " << i;
      }
    }
  }
}

TEST(TaskEnvTest, AnotherWorldsEpisodeStateIsRefused) {
  auto point = MakeEnv("PointMaze");
  auto ant = MakeEnv("AntMaze");
  Rng rng(1);
  ResetResult r;
  point->Reset(rng, GoalMode::kEval, &r);
  EpisodeState state;
  point->SaveEpisode(&state);
  try {
    ant->RestoreEpisode(state);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("AntMaze: an episode state of"));
    EXPECT_THAT(e.what(), HasSubstr("saved by another environment"));
  }
  state.numbers[4] = std::nanf("");
  EXPECT_THROW(point->RestoreEpisode(state), Error);
}

}  // namespace
}  // namespace brhpo
