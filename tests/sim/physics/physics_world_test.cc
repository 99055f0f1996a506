#include "sim/physics/physics_world.h"

#include <gtest/gtest.h>

#include "tests/sim/physics/test_models.h"

namespace brhpo {
namespace {

TEST(PhysicsWorld, AntStands) {
  PhysicsWorld world;
  world.AddGroundPlane();
  const int ant = world.AddRobot(test::MakeAntModel());
  for (int i = 0; i < 50; ++i) ASSERT_EQ(world.StepControl(), StepStatus::kOk);
  const Eigen::Vector3d p = world.BasePosition(ant);
  EXPECT_GT(p.z(), 0.4);
  EXPECT_LT(p.z(), 0.6);
}

}  // namespace
}  // namespace brhpo
