#include "sim/physics/physics_world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "robots/loader/urdf_loader.h"
#include "tests/sim/physics/test_models.h"

namespace brhpo {
namespace {

using ::testing::HasSubstr;

const std::string kAntUrdf = std::string(BRHPO_SOURCE_DIR) + "/robots/models/ant/ant.urdf";

// Upward component of the torso's z axis (1 upright, -1 on its back).
double Uprightness(const PhysicsWorld& world, int robot) {
  return (world.BaseOrientation(robot) * Eigen::Vector3d::UnitZ()).z();
}

Eigen::VectorXd RandomCommands(Rng& rng, int n, double limit) {
  Eigen::VectorXd u(n);
  for (int i = 0; i < n; ++i) u[i] = rng.Uniform(-limit, limit);
  return u;
}

// The analytic pose of every link from the model (URDF frames), for a floating or fixed base.
std::vector<Eigen::Isometry3d> ModelForwardKinematics(const RobotModel& m,
                                                      const Eigen::Isometry3d& base,
                                                      const Eigen::VectorXd& q,
                                                      const std::vector<int>& joint_indices) {
  std::vector<double> joint_q(m.joints.size(), 0.0);
  for (size_t k = 0; k < joint_indices.size(); ++k) joint_q[joint_indices[k]] = q[k];
  std::vector<Eigen::Isometry3d> pose(m.links.size(), Eigen::Isometry3d::Identity());
  std::vector<bool> done(m.links.size(), false);
  pose[m.root_link] = base;
  done[m.root_link] = true;
  bool progress = true;
  while (progress) {
    progress = false;
    for (size_t j = 0; j < m.joints.size(); ++j) {
      const Joint& joint = m.joints[j];
      if (!done[joint.parent_link] || done[joint.child_link]) continue;
      Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
      if (joint.type == JointType::kRevolute || joint.type == JointType::kContinuous) {
        motion.linear() = Eigen::AngleAxisd(joint_q[j], joint.axis).toRotationMatrix();
      } else if (joint.type == JointType::kPrismatic) {
        motion.translation() = joint_q[j] * joint.axis;
      }
      pose[joint.child_link] = pose[joint.parent_link] * joint.origin * motion;
      done[joint.child_link] = true;
      progress = true;
    }
  }
  return pose;
}

TEST(PhysicsWorld, AntStandsOnItsLegsAtRest) {
  PhysicsWorld world;
  world.AddGroundPlane();
  const int ant = world.AddRobot(test::MakeAntModel());
  for (int i = 0; i < 50; ++i) ASSERT_EQ(world.StepControl(), StepStatus::kOk);  // 5 s
  const Eigen::Vector3d p = world.BasePosition(ant);
  // Standing: the torso (r 0.25) well above the floor, carried by the legs, upright.
  EXPECT_GT(p.z(), 0.42);
  EXPECT_LT(p.z(), 0.6);
  EXPECT_GT(Uprightness(world, ant), 0.95);
  // The ankles started at 0, outside their ranges, and the soft limits pushed them in.
  Eigen::VectorXd q(8);
  world.GetJointPositions(ant, q);
  const RobotModel& m = world.Model(ant);
  for (int k = 0; k < 8; ++k) {
    const Joint& j = m.joints[world.JointIndices(ant)[k]];
    EXPECT_GT(q[k], j.lower - 0.1) << j.name;
    EXPECT_LT(q[k], j.upper + 0.1) << j.name;
  }
  EXPECT_NEAR(world.time(), 5.0, 1e-9);
}

TEST(PhysicsWorld, UrdfAntMatchesTheReferenceAnt) {
  const RobotModel urdf = LoadRobot(kAntUrdf);
  const RobotModel ref = test::MakeAntModel();
  ASSERT_EQ(urdf.actuators.size(), 8u);
  EXPECT_NEAR(urdf.TotalMass(), ref.TotalMass(), 1e-6);
  // Both stand at the same height after the same 3 s at rest.
  double z[2];
  for (int i = 0; i < 2; ++i) {
    PhysicsWorld world;
    world.AddGroundPlane();
    const int ant = world.AddRobot(i == 0 ? urdf : ref);
    EXPECT_EQ(world.num_joints(ant), 8);
    for (int s = 0; s < 30; ++s) ASSERT_EQ(world.StepControl(), StepStatus::kOk);
    z[i] = world.BasePosition(ant).z();
  }
  EXPECT_NEAR(z[0], z[1], 0.01);
}

// One open-loop trot of the ant for 10 s: diagonal legs (1, 3) and (2, 4) swing their hips in
// anti-phase and lift their ankles a quarter period ahead. Returns the planar distance walked;
// *flipped is set when the torso turned over, *end_z is the final torso height.
double TrotDistance(double period, double phase0, bool* flipped, double* end_z) {
  PhysicsWorld world;
  world.AddGroundPlane();
  const int ant = world.AddRobot(test::MakeAntModel());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(world.StepControl(), StepStatus::kOk);
  const Eigen::Vector3d start = world.BasePosition(ant);
  *flipped = false;
  Eigen::VectorXd u(8);
  for (int step = 0; step < 100; ++step) {
    const double phase = 2.0 * M_PI * world.time() / period + phase0;
    const double s = std::sin(phase), c = std::cos(phase);
    // leg i: hip torque, ankle torque (ankle sign: +1 lifts legs 1 and 4, -1 legs 2 and 3).
    // Action order: hip_4, ankle_4, hip_1, ankle_1, hip_2, ...
    const double hip[4] = {s, -s, s, -s};
    const double ankle[4] = {c, -c, -c, c};
    const double ankle_dir[4] = {1, -1, -1, 1};
    const int leg_of_action[4] = {3, 0, 1, 2};
    for (int a = 0; a < 4; ++a) {
      const int leg = leg_of_action[a];
      u[2 * a] = 30.0 * hip[leg];
      u[2 * a + 1] = 30.0 * ankle_dir[leg] * ankle[leg];
    }
    world.SetCommands(ant, u);
    EXPECT_EQ(world.StepControl(), StepStatus::kOk);
    if (Uprightness(world, ant) <= 0.0) *flipped = true;
  }
  const Eigen::Vector3d end = world.BasePosition(ant);
  *end_z = end.z();
  return (end - start).head<2>().norm();
}

// The ant is a chaotic contact system: one open-loop trot amplifies last-bit differences
// between CPUs and builds (one trot walked 0.28 m on an Intel Xeon where it walks over 1 m on
// an AMD EPYC). So the claim "the ant can walk" is judged over twenty trots (four periods, five
// start phases): half must walk more than 0.5 m, the median more than 0.6 m, and at most two
// may flip or end with the torso below 0.3 m. Measured on an AMD EPYC: 20 of 20 over 0.5 m
// (median 1.2 m) with -march=native, 15 of 20 (median 0.9 m) with BRHPO_NATIVE=OFF.
TEST(PhysicsWorld, AntWalksUnderOpenLoopGaits) {
  std::vector<double> distances;
  int flips = 0, low = 0;
  for (double period : {0.8, 1.0, 1.25, 0.9}) {
    for (double phase0 : {0.0, 0.4 * M_PI, 0.8 * M_PI, 1.2 * M_PI, 1.6 * M_PI}) {
      bool flipped = false;
      double end_z = 0.0;
      distances.push_back(TrotDistance(period, phase0, &flipped, &end_z));
      flips += flipped ? 1 : 0;
      low += end_z < 0.3 ? 1 : 0;
    }
  }
  std::vector<double> sorted = distances;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  const double median = 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  int walked = 0;
  for (double d : distances) walked += d > 0.5 ? 1 : 0;
  std::string all;
  for (double d : distances) all += std::to_string(d) + " ";
  EXPECT_GE(walked, static_cast<int>(n / 2)) << "distances: " << all;
  EXPECT_GT(median, 0.6) << "distances: " << all;
  EXPECT_LE(flips, 2) << "distances: " << all;
  EXPECT_LE(low, 2) << "torso below 0.3 m at the end";
  std::printf("trot distances (m): %s\n", all.c_str());
}

TEST(PhysicsWorld, SameCommandsGiveBitIdenticalStates) {
  Eigen::VectorXd states[2];
  for (int run = 0; run < 2; ++run) {
    PhysicsWorld world;
    world.AddGroundPlane();
    const int ant = world.AddRobot(test::MakeAntModel());
    Rng rng(7);
    for (int i = 0; i < 200; ++i) {
      world.SetCommands(ant, RandomCommands(rng, 8, 30.0));
      ASSERT_EQ(world.StepControl(), StepStatus::kOk);
    }
    states[run] = world.GetState();
  }
  ASSERT_EQ(states[0].size(), states[1].size());
  for (int i = 0; i < states[0].size(); ++i) {
    EXPECT_EQ(states[0][i], states[1][i]) << "entry " << i;  // exact, not near
  }
}

TEST(PhysicsWorld, RestoredStateRepeatsTheRunExactly) {
  PhysicsWorld world;
  world.AddGroundPlane();
  StaticBoxSpec wall;
  wall.name = "wall";
  wall.center = Eigen::Vector3d(1.5, 0, 0.5);
  wall.half_extents = Eigen::Vector3d(0.1, 2, 0.5);
  world.AddStaticBox(wall);
  const int ant = world.AddRobot(test::MakeAntModel());
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    world.SetCommands(ant, RandomCommands(rng, 8, 30.0));
    ASSERT_EQ(world.StepControl(), StepStatus::kOk);
  }
  // Save mid-run (in contact with the floor), go on, then come back and replay.
  const Eigen::VectorXd saved = world.GetState();
  const Rng rng_saved = rng;
  for (int i = 0; i < 100; ++i) {
    world.SetCommands(ant, RandomCommands(rng, 8, 30.0));
    ASSERT_EQ(world.StepControl(), StepStatus::kOk);
  }
  const Eigen::VectorXd first = world.GetState();
  // Something else in between, to change Bullet's internal caches.
  for (int i = 0; i < 30; ++i) {
    world.SetCommands(ant, RandomCommands(rng, 8, 30.0));
    world.StepControl();
  }
  world.SetState(saved);
  EXPECT_EQ(world.GetState(), saved);
  rng = rng_saved;
  for (int i = 0; i < 100; ++i) {
    world.SetCommands(ant, RandomCommands(rng, 8, 30.0));
    ASSERT_EQ(world.StepControl(), StepStatus::kOk);
  }
  const Eigen::VectorXd second = world.GetState();
  for (int i = 0; i < first.size(); ++i) EXPECT_EQ(first[i], second[i]) << "entry " << i;
  // A state of the wrong size is refused.
  EXPECT_THROW(world.SetState(Eigen::VectorXd::Zero(3)), Error);
  Eigen::VectorXd bad = saved;
  bad[1] = std::nan("");
  EXPECT_THROW(world.SetState(bad), Error);
}

TEST(PhysicsWorld, CommandsAreClippedAtTheEffortLimits) {
  PhysicsWorld world;
  world.AddGroundPlane();
  const int ant = world.AddRobot(test::MakeAntModel());
  Eigen::VectorXd u(8);
  u << 100, -100, 5, -5, 30, -30, 1e9, -31;
  world.SetCommands(ant, u);
  Eigen::VectorXd expected(8);
  expected << 30, -30, 5, -5, 30, -30, 30, -30;
  EXPECT_EQ(world.Commands(ant), expected);
  // A clipped command moves the robot exactly like the limit itself.
  const Eigen::VectorXd start = world.GetState();
  world.StepControl();
  const Eigen::VectorXd clipped = world.GetState();
  world.SetState(start);
  world.SetCommands(ant, expected);
  world.StepControl();
  EXPECT_EQ(world.GetState(), clipped);
  // Bad commands are refused.
  EXPECT_THROW(world.SetCommands(ant, Eigen::VectorXd::Zero(7)), Error);
  u[3] = std::nan("");
  try {
    world.SetCommands(ant, u);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("entry 3 is not finite"));
  }
}

TEST(PhysicsWorld, LinkTransformsFollowTheUrdfKinematics) {
  const RobotModel model = LoadRobot(kAntUrdf);
  PhysicsConfig config;
  config.gravity.setZero();
  PhysicsWorld world(config);
  const int ant = world.AddRobot(model);
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = Eigen::Quaterniond(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal())
                        .normalized()
                        .toRotationMatrix();
    base.translation() = Eigen::Vector3d(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(1, 3));
    Eigen::VectorXd q(8);
    for (int k = 0; k < 8; ++k) q[k] = rng.Uniform(-1.2, 1.2);
    world.SetBasePose(ant, base);
    world.SetJointPositions(ant, q);
    Eigen::VectorXd q_back(8);
    world.GetJointPositions(ant, q_back);
    EXPECT_TRUE(q_back.isApprox(q, 1e-5));
    const auto expected = ModelForwardKinematics(model, base, q, world.JointIndices(ant));
    for (size_t l = 0; l < model.links.size(); ++l) {
      const Eigen::Isometry3d got = world.LinkTransform(ant, int(l));
      EXPECT_LT((got.translation() - expected[l].translation()).norm(), 1e-4)
          << model.links[l].name;
      EXPECT_LT((got.linear() - expected[l].linear()).norm(), 1e-4) << model.links[l].name;
    }
    EXPECT_LT((world.BasePosition(ant) - base.translation()).norm(), 1e-5);
    const Eigen::Vector4d wxyz = world.BaseQuaternionWxyz(ant);
    const Eigen::Quaterniond qb(base.rotation());
    EXPECT_NEAR(std::abs(wxyz.dot(Eigen::Vector4d(qb.w(), qb.x(), qb.y(), qb.z()))), 1.0, 1e-5);
  }
}

TEST(PhysicsWorld, BaseVelocitiesInWorldAndBodyFrames) {
  PhysicsConfig config;
  config.gravity.setZero();
  PhysicsWorld world(config);
  const int ant = world.AddRobot(test::MakeAntModel());
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  base.translation() = Eigen::Vector3d(0, 0, 2);
  world.SetBasePose(ant, base);
  world.SetBaseVelocity(ant, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 0.5));
  EXPECT_TRUE(world.BaseLinearVelocity(ant).isApprox(Eigen::Vector3d(1, 2, 3), 1e-5));
  EXPECT_TRUE(world.BaseAngularVelocityWorld(ant).isApprox(Eigen::Vector3d(0, 0, 0.5), 1e-5));
  // World z is the body's -y after a quarter turn about x.
  EXPECT_TRUE(world.BaseAngularVelocityBody(ant).isApprox(Eigen::Vector3d(0, 0.5, 0), 1e-5))
      << world.BaseAngularVelocityBody(ant).transpose();
  // Free flight without gravity: the base keeps its linear velocity.
  ASSERT_EQ(world.StepControl(), StepStatus::kOk);
  EXPECT_NEAR(world.BaseLinearVelocity(ant).x(), 1.0, 0.05);
}

TEST(PhysicsWorld, BlockSlidesWhenPushedAndStopsAtAWall) {
  PhysicsWorld world;
  world.AddGroundPlane();
  StaticBoxSpec wall;
  wall.name = "wall";
  wall.center = Eigen::Vector3d(3.0, 0, 0.5);
  wall.half_extents = Eigen::Vector3d(0.5, 2, 0.5);
  world.AddStaticBox(wall);
  MovableBlockSpec spec;
  spec.name = "block";
  spec.center = Eigen::Vector3d(0, 0, 0.51);  // just above the floor: slides freely
  spec.half_extents = Eigen::Vector3d(0.5, 0.5, 0.5);
  spec.mass = 1.0;
  spec.joints = {BlockJointSpec{BlockAxis::kX}, BlockJointSpec{BlockAxis::kY}};
  const int block = world.AddMovableBlock(spec);
  // A ball (a one-link floating robot) rolls into it along +x.
  RobotModel ball;
  ball.name = "ball";
  ball.floating_base = true;
  Link link;
  link.name = "ball";
  Inertial in;
  in.mass = 2.0;
  in.inertia = 0.4 * 2.0 * 0.04 * Eigen::Matrix3d::Identity();
  link.inertial = in;
  Collision col;
  col.geometry.type = GeometryType::kSphere;
  col.geometry.radius = 0.2;
  link.collisions.push_back(col);
  ball.links.push_back(link);
  RobotOptions opt;
  opt.use_model_base_pose = false;
  opt.base_pose.translation() = Eigen::Vector3d(-1.5, 0, 0.4);
  opt.friction = 0.0;
  const int r = world.AddRobot(ball, opt);
  world.SetBaseVelocity(r, Eigen::Vector3d(2, 0, 0), Eigen::Vector3d::Zero());
  double max_x = 0;
  for (int i = 0; i < 40; ++i) {
    ASSERT_EQ(world.StepControl(), StepStatus::kOk);
    max_x = std::max(max_x, world.BlockPosition(block).x());
  }
  const Eigen::Vector3d p = world.BlockPosition(block);
  EXPECT_GT(p.x(), 1.0);               // it was pushed
  EXPECT_LT(max_x, 2.5 - 0.5 + 0.05);  // its face never passed the wall's face (x = 2.5)
  EXPECT_NEAR(p.y(), 0.0, 0.05);
  EXPECT_NEAR(p.z(), 0.51, 1e-9);  // no z joint: it cannot move in z
  // The scene shows the wall and the block where they are.
  Scene scene;
  world.AppendToScene(&scene);
  ASSERT_EQ(scene.visuals.size(), 2u);  // the ball has no visual; wall, block
  EXPECT_EQ(scene.visuals[1].name, "block");
  EXPECT_TRUE(scene.visuals[1].pose.translation().isApprox(p.cast<float>(), 1e-5f));
}

// A block on x and y slide joints resting on the floor cannot move along the contact normal:
// Bullet gives that contact row no effective mass. Such a row once stopped the solver after
// its first iteration for the whole world (AntPush: the ant far away flew off after a few
// seconds of random torques). The ant must move exactly as in a world without the blocks.
TEST(PhysicsWorld, BlocksRestingOnTheFloorLeaveOtherBodiesAlone) {
  const RobotModel model = LoadRobot(kAntUrdf);
  auto build = [&](PhysicsWorld& world, bool blocks) {
    world.AddGroundPlane();
    if (blocks) {
      MovableBlockSpec box;
      box.name = "box";
      box.center = Eigen::Vector3d(0, 8, 2);  // resting on the floor, AntPush's block
      box.half_extents = Eigen::Vector3d(4, 4, 2);
      box.mass = 0.5;
      box.friction = 0.1;
      box.joints = {BlockJointSpec{BlockAxis::kX}, BlockJointSpec{BlockAxis::kY}};
      world.AddMovableBlock(box);
      StaticBoxSpec table;
      table.name = "table";
      table.center = Eigen::Vector3d(-8, 0, 0.25);
      table.half_extents = Eigen::Vector3d(1, 1, 0.25);
      world.AddStaticBox(table);
      MovableBlockSpec puck;  // Pusher's puck: damped, with armature, on the table
      puck.name = "puck";
      puck.shape = BlockShape::kCylinder;
      puck.center = Eigen::Vector3d(-8, 0, 0.55);
      puck.half_extents = Eigen::Vector3d(0.1, 0.1, 0.05);
      BlockJointSpec jx{BlockAxis::kX};
      jx.damping = 0.5;
      jx.armature = 0.04;
      BlockJointSpec jy = jx;
      jy.axis = BlockAxis::kY;
      puck.joints = {jx, jy};
      world.AddMovableBlock(puck);
    }
    return world.AddRobot(model);
  };
  PhysicsWorld plain, with_blocks;
  const int a = build(plain, false);
  const int b = build(with_blocks, true);
  Rng rng(39);
  Eigen::VectorXd qa(8), qb(8);
  for (int i = 0; i < 60; ++i) {
    const Eigen::VectorXd u = RandomCommands(rng, 8, 30.0);
    plain.SetCommands(a, u);
    with_blocks.SetCommands(b, u);
    ASSERT_EQ(plain.StepControl(), StepStatus::kOk);
    ASSERT_EQ(with_blocks.StepControl(), StepStatus::kOk) << "step " << i;
    plain.GetJointVelocities(a, qa);
    with_blocks.GetJointVelocities(b, qb);
    ASSERT_EQ(plain.BasePosition(a), with_blocks.BasePosition(b)) << "step " << i;
    ASSERT_EQ(qa, qb) << "step " << i;
  }
  EXPECT_EQ(with_blocks.BlockPosition(0), Eigen::Vector3d(0, 8, 2));
  EXPECT_EQ(with_blocks.BlockPosition(1), Eigen::Vector3d(-8, 0, 0.55));
}

TEST(PhysicsWorld, LimitedBlockFallsIntoAChasmAndBearsTheAnt) {
  // AntFall in small: a platform with a gap; the block slides in y into the gap, drops in z
  // (limited to [-1, 0]) and then carries the ant's weight.
  PhysicsWorld world;
  world.AddGroundPlane();
  StaticBoxSpec platform;
  platform.name = "platform";
  platform.center = Eigen::Vector3d(0, 0, 0.5);
  platform.half_extents = Eigen::Vector3d(2, 2, 0.5);
  world.AddStaticBox(platform);
  MovableBlockSpec spec;
  spec.name = "block";
  spec.center = Eigen::Vector3d(0, 2.6, 1.5);  // half over the chasm, on the platform
  spec.half_extents = Eigen::Vector3d(0.99, 0.99, 0.5);
  spec.mass = 2.0;
  spec.joints = {BlockJointSpec{BlockAxis::kY, true, -3, 3},
                 BlockJointSpec{BlockAxis::kZ, true, -1, 0}};
  const int block = world.AddMovableBlock(spec);
  Eigen::VectorXd q(2);
  q << 0.8, 0.0;  // pushed over the edge
  world.SetBlockJointPositions(block, q);
  for (int i = 0; i < 30; ++i) ASSERT_EQ(world.StepControl(), StepStatus::kOk);
  const Eigen::Vector3d fallen = world.BlockPosition(block);
  EXPECT_NEAR(fallen.z(), 0.5, 0.05);  // dropped to its z limit, top flush with the platform
  // The ant stands on the block.
  RobotOptions opt;
  opt.use_model_base_pose = false;
  opt.base_pose.translation() = fallen + Eigen::Vector3d(0, 0, 1.25);
  const int ant = world.AddRobot(test::MakeAntModel(), opt);
  for (int i = 0; i < 30; ++i) ASSERT_EQ(world.StepControl(), StepStatus::kOk);
  EXPECT_GT(world.BasePosition(ant).z(), 1.0 + 0.3);
  EXPECT_NEAR(world.BlockPosition(block).z(), 0.5, 0.05);
}

TEST(PhysicsWorld, ArmWithFixedBaseMovesUnderTorqueWithinLimits) {
  PhysicsConfig config;
  config.gravity.setZero();
  config.substep = 0.01;
  config.substeps_per_control = 2;
  PhysicsWorld world(config);
  RobotOptions opt;
  opt.contacts = RobotContacts::kNone;
  const int arm = world.AddRobot(test::MakeArmModel(), opt);
  const Eigen::Vector3d base_before = world.BasePosition(arm);
  Eigen::VectorXd u(3), q(3), qd(3);
  u << 20, -20, 20;
  world.SetCommands(arm, u);
  double q_max = 0;
  for (int i = 0; i < 200; ++i) {  // 4 s against the limits
    ASSERT_EQ(world.StepControl(), StepStatus::kOk);
    world.GetJointPositions(arm, q);
    q_max = std::max(q_max, q.cwiseAbs().maxCoeff());
  }
  // Driven into its limits (+-1.5), held there softly.
  EXPECT_NEAR(q[0], 1.5, 0.1);
  EXPECT_NEAR(q[1], -1.5, 0.1);
  EXPECT_NEAR(q[2], 1.5, 0.1);
  EXPECT_LT(q_max, 1.7);  // soft limits: a small overshoot under full torque
  EXPECT_TRUE(world.BasePosition(arm).isApprox(base_before));
  // Released, with damping the arm comes to rest.
  world.SetCommands(arm, Eigen::VectorXd::Zero(3));
  for (int i = 0; i < 200; ++i) ASSERT_EQ(world.StepControl(), StepStatus::kOk);
  world.GetJointVelocities(arm, qd);
  EXPECT_LT(qd.norm(), 0.05);
  // Armature emulation: 1 N m on the elbow from rest accelerates it at about
  // 1 / (I_link + 0.04) rad/s^2, far below the bare link's rate.
  world.SetJointPositions(arm, Eigen::VectorXd::Zero(3));
  world.SetJointVelocities(arm, Eigen::VectorXd::Zero(3));
  u << 0, 0, 1;
  world.SetCommands(arm, u);
  world.StepControl();
  world.GetJointVelocities(arm, qd);
  // I about the elbow: 0.01 + 1 kg * 0.15^2 = 0.0325; with armature 0.0725; 0.02 s.
  EXPECT_NEAR(qd[2], 0.02 / 0.0725, 0.02 / 0.0725 * 0.3);
}

TEST(PhysicsWorld, BadStepsAreFlaggedAndTheStateStaysFinite) {
  {
    PhysicsWorld world;
    world.AddGroundPlane();
    const int ant = world.AddRobot(test::MakeAntModel());
    world.SetBaseVelocity(ant, Eigen::Vector3d(200, 0, 0), Eigen::Vector3d::Zero());
    const Eigen::VectorXd before = world.GetState();
    EXPECT_EQ(world.StepControl(), StepStatus::kTooFast);
    EXPECT_EQ(world.GetState(), before);  // put back
  }
  PhysicsConfig config;
  config.world_half_extent = 5.0;
  PhysicsWorld world(config);
  world.AddGroundPlane();
  const int ant = world.AddRobot(test::MakeAntModel());
  world.SetBaseVelocity(ant, Eigen::Vector3d(60, 0, 0), Eigen::Vector3d::Zero());
  StepStatus status = StepStatus::kOk;
  for (int i = 0; i < 10 && status == StepStatus::kOk; ++i) status = world.StepControl();
  EXPECT_EQ(status, StepStatus::kOutOfWorld);
  EXPECT_LT(world.BasePosition(ant).x(), 5.0);
  EXPECT_TRUE(world.GetState().allFinite());
  EXPECT_STREQ(StepStatusName(StepStatus::kNonFinite), "non-finite state");
}

TEST(PhysicsWorld, RefusesBadInput) {
  PhysicsConfig bad;
  bad.substep = 0;
  EXPECT_THROW(PhysicsWorld{bad}, Error);
  PhysicsWorld world;
  world.AddGroundPlane();
  EXPECT_THROW(world.AddGroundPlane(), Error);
  StaticBoxSpec box;
  box.name = "w";
  box.half_extents = Eigen::Vector3d(1, 0, 1);
  try {
    world.AddStaticBox(box);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("static box 'w': half extents must be positive"));
  }
  MovableBlockSpec block;
  block.name = "b";
  block.joints = {BlockJointSpec{BlockAxis::kX}, BlockJointSpec{BlockAxis::kX}};
  EXPECT_THROW(world.AddMovableBlock(block), Error);
  RobotModel massless = test::MakeArmModel();
  massless.floating_base = true;
  massless.links[0].inertial.reset();
  try {
    world.AddRobot(massless);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("link 'base': moves"));
  }
  EXPECT_THROW(world.BasePosition(5), Error);
  EXPECT_THROW(world.BlockPosition(0), Error);
}

TEST(PhysicsWorld, SceneHasEveryRobotVisualAtItsLinkPose) {
  PhysicsWorld world;
  world.AddGroundPlane(0.0);
  const RobotModel model = LoadRobot(kAntUrdf);
  const int ant = world.AddRobot(model);
  for (int i = 0; i < 5; ++i) world.StepControl();
  Scene scene;
  world.AppendToScene(&scene);
  int count = 0;
  for (const auto& l : model.links) count += int(l.visuals.size());
  ASSERT_EQ(int(scene.visuals.size()), count);
  EXPECT_EQ(scene.visuals[0].name, "ant/torso");
  EXPECT_EQ(scene.visuals[0].kind, ShapeKind::kMesh);  // the torso mesh of the URDF
  ASSERT_TRUE(scene.visuals[0].mesh);
  EXPECT_FALSE(scene.visuals[0].mesh->indices.empty());
  const Eigen::Isometry3d torso = world.LinkTransform(ant, model.root_link);
  EXPECT_TRUE(scene.visuals[0].pose.translation().isApprox(
      (torso * model.links[model.root_link].visuals[0].origin).translation().cast<float>(), 1e-5f));
}

// A link welded to the root by a fixed joint at offset (1, 0, 0) with a 90-degree turn about x
// is merged into the root's body, and its collider and visual keep their offsets. The base
// stands at (0.5, -0.3, 1) turned 90 degrees about z, so the arm link's frame is
// base * joint origin, its visual there times the visual's origin, and its collider box
// (0.2 x 0.2 x 0.8 at (0, 0, 0.2) in the link) lies in the world at (0.7, 0.7, 1) with half
// extents (0.4, 0.1, 0.1): its long axis along world x. The collider is found by contact:
// small blocks free to fall along z come to rest on its top (z = 1.1) where it is, and fall to
// the floor just beyond its ends and sides. Without the turn it would stand upright on a
// 0.2 x 0.2 m footprint around (0.5, 0.7); without the offset it would lie at y = -0.3.
TEST(PhysicsWorld, MergedLinkKeepsItsColliderAndVisualOffsets) {
  const std::string urdf = R"(<robot name="welded">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.05 0 0.2" rpy="0 0 0.3"/><geometry><box size="0.2 0.2 0.8"/></geometry></visual>
    <collision><origin xyz="0 0 0.2"/><geometry><box size="0.2 0.2 0.8"/></geometry></collision>
  </link>
  <joint name="weld" type="fixed">
    <parent link="base"/><child link="arm"/>
    <origin xyz="1 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>
</robot>)";
  const RobotModel model = LoadRobotFromString(urdf, "welded.urdf");
  const int arm_link = model.FindLink("arm");
  ASSERT_GE(arm_link, 0);
  PhysicsWorld world;
  world.AddGroundPlane(0.0);
  RobotOptions options;
  options.use_model_base_pose = false;
  options.base_mode = BaseMode::kFixed;
  options.base_pose =
      Eigen::Translation3d(0.5, -0.3, 1.0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  const int robot = world.AddRobot(model, options);
  EXPECT_EQ(world.num_joints(robot), 0);  // one body: the weld is merged

  // The link frame and the visual, from the poses written in the file.
  const Eigen::Isometry3d joint_origin(Eigen::Translation3d(1, 0, 0) *
                                       Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  const Eigen::Isometry3d visual_origin(Eigen::Translation3d(0.05, 0, 0.2) *
                                        Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Eigen::Isometry3d arm = options.base_pose * joint_origin;
  // Within single precision: the default Bullet build uses floats (docs/dependencies.md).
  EXPECT_TRUE(world.LinkTransform(robot, arm_link).isApprox(arm, 1e-6))
      << world.LinkTransform(robot, arm_link).matrix();
  Scene scene;
  world.AppendToScene(&scene);
  ASSERT_EQ(scene.visuals.size(), 1u);
  EXPECT_EQ(scene.visuals[0].name, "welded/arm");
  EXPECT_TRUE(scene.visuals[0].pose.isApprox((arm * visual_origin).cast<float>(), 1e-5f))
      << scene.visuals[0].pose.matrix() << "\nwanted\n"
      << (arm * visual_origin).matrix();
  // The collider's world pose: centre (0.7, 0.7, 1), the long axis along x.
  const Eigen::Vector3d centre = arm * Eigen::Vector3d(0, 0, 0.2);
  EXPECT_TRUE(centre.isApprox(Eigen::Vector3d(0.7, 0.7, 1.0), 1e-12)) << centre.transpose();

  // Probes: 2 cm cylinders free along z only, dropped from z = 1.5.
  struct Probe {
    Eigen::Vector2d xy;
    bool on_collider;
  };
  const std::vector<Probe> probes = {
      {{1.0, 0.7}, true},    // near the +x end (x in [0.3, 1.1])
      {{0.4, 0.7}, true},    // near the -x end
      {{0.7, 0.62}, true},   // near the -y side (y in [0.6, 0.8])
      {{1.2, 0.7}, false},   // 0.1 m beyond the +x end
      {{0.7, 0.86}, false},  // beyond the +y side
      {{0.7, -0.3}, false},  // where the collider would lie without the offset
  };
  std::vector<int> blocks;
  for (size_t i = 0; i < probes.size(); ++i) {
    MovableBlockSpec probe;
    probe.name = "probe_" + std::to_string(i);
    probe.shape = BlockShape::kCylinder;
    probe.center = Eigen::Vector3d(probes[i].xy.x(), probes[i].xy.y(), 1.5);
    probe.half_extents = Eigen::Vector3d(0.02, 0.02, 0.02);
    probe.mass = 0.1;
    probe.joints = {BlockJointSpec{BlockAxis::kZ}};
    blocks.push_back(world.AddMovableBlock(probe));
  }
  for (int i = 0; i < 20; ++i) ASSERT_EQ(world.StepControl(), StepStatus::kOk);  // 2 s
  for (size_t i = 0; i < probes.size(); ++i) {
    const double z = world.BlockPosition(blocks[i]).z();
    const double want = probes[i].on_collider ? 1.1 + 0.02 : 0.02;
    EXPECT_NEAR(z, want, 0.01) << "probe at " << probes[i].xy.transpose()
                               << (probes[i].on_collider ? " should rest on the collider"
                                                         : " should fall to the floor");
  }
}

}  // namespace
}  // namespace brhpo
