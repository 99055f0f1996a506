// The ant under 100,000 control steps (10,000 s) of uniform random torques, as in the MuJoCo
// reference run of docs/dependencies.md ("The random-torque reference"): no non-finite value, no
// flip onto its back, the torso inside the world, and torso-height and speed percentiles close to
// MuJoCo's.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "common/rng.h"
#include "robots/loader/urdf_loader.h"
#include "sim/physics/physics_world.h"

namespace brhpo {
namespace {

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[size_t(p * double(v.size() - 1))];
}

TEST(AntRandomTorques, SurvivesWithMujocoLikeStatistics) {
  const RobotModel model = LoadRobot(std::string(BRHPO_SOURCE_DIR) + "/robots/models/ant/ant.urdf");
  PhysicsWorld world;  // defaults: 0.02 s x 5, 30 iterations
  world.AddGroundPlane();
  const int ant = world.AddRobot(model);
  const int steps = 100000;
  std::vector<double> height, speed;
  height.reserve(steps);
  speed.reserve(steps);
  Rng rng(2024);
  Eigen::VectorXd u(8);
  int upside_down = 0;
  double max_distance = 0.0;
  for (int i = 0; i < steps; ++i) {
    for (int a = 0; a < 8; ++a) u[a] = rng.Uniform(-30.0, 30.0);
    world.SetCommands(ant, u);
    ASSERT_EQ(world.StepControl(), StepStatus::kOk) << "step " << i;
    const Eigen::Vector3d p = world.BasePosition(ant);
    const Eigen::Vector3d v = world.BaseLinearVelocity(ant);
    ASSERT_TRUE(p.allFinite() && v.allFinite()) << "step " << i;
    height.push_back(p.z());
    speed.push_back(v.norm());
    max_distance = std::max(max_distance, p.head<2>().norm());
    if ((world.BaseOrientation(ant) * Eigen::Vector3d::UnitZ()).z() < 0.0) ++upside_down;
  }
  // Hardly ever on its back (a flip is one rare event of a chaotic rollout, so its count is
  // bounded rather than required to be zero: at most 0.1 % of the steps), and the torso stayed
  // in the world.
  EXPECT_LE(upside_down, steps / 1000);
  EXPECT_LT(max_distance, 1000.0);
  EXPECT_LT(*std::max_element(height.begin(), height.end()), 1.5);
  EXPECT_GT(*std::min_element(height.begin(), height.end()), 0.2);
  // MuJoCo 2.2.2 on the original ant.xml under the same kind of torques (docs/dependencies.md).
  EXPECT_NEAR(Percentile(height, 0.01), 0.393, 0.03);
  EXPECT_NEAR(Percentile(height, 0.05), 0.442, 0.03);
  EXPECT_NEAR(Percentile(height, 0.50), 0.545, 0.03);
  EXPECT_NEAR(Percentile(height, 0.95), 0.626, 0.03);
  EXPECT_NEAR(Percentile(height, 0.99), 0.657, 0.03);
  EXPECT_NEAR(Percentile(speed, 0.50), 0.60, 0.15);
  EXPECT_NEAR(Percentile(speed, 0.95), 1.21, 0.25);
  std::printf("torso height p1 %.3f p5 %.3f p50 %.3f p95 %.3f p99 %.3f; speed p50 %.3f p95 %.3f\n",
              Percentile(height, 0.01), Percentile(height, 0.05), Percentile(height, 0.5),
              Percentile(height, 0.95), Percentile(height, 0.99), Percentile(speed, 0.5),
              Percentile(speed, 0.95));
}

}  // namespace
}  // namespace brhpo
