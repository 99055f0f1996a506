// Robot models built in C++ for the physics tests, independent of the URDF loader.
#pragma once

#include "robots/loader/robot_model.h"

namespace brhpo::test {

// The MuJoCo ant of docs/tasks.md, "The original ant": torso sphere r 0.25 (0.327 kg), four legs of
// capsules r 0.08 (a welded thigh, a hip hinge about z, an ankle hinge about the leg's
// diagonal), armature 1 and damping 1 on every hinge, 8 torque motors of 30 N m in the
// original action order (hip_4, ankle_4, hip_1, ankle_1, ...). Joints in observation order.
// The torso starts at (0, 0, 0.75) with every hinge at 0 (ankles outside their ranges).
RobotModel MakeAntModel();

// A fixed-base 3-hinge arm (z, y, y) with capsule links, armature 0.04 and damping 1 on each
// hinge, limits +-1.5 rad, 20 N m motors, as a small Reacher3D-like chain.
RobotModel MakeArmModel();

}  // namespace brhpo::test
