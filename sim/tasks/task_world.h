// Helpers shared by the tasks to turn a WorldSpec into a PhysicsWorld (internal to sim/tasks).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "robots/loader/robot_model.h"
#include "sim/env.h"
#include "sim/physics/physics_world.h"
#include "worlds/loader/world_spec.h"

namespace brhpo::tasks {

// Substep, substeps per control step and gravity from the world; Bullet defaults otherwise.
PhysicsConfig PhysicsConfigFor(const WorldSpec& spec);

// Adds the maze's static boxes (walls "wall_N", platforms "platform_N", StaticBoxes order) and
// its movable blocks ("block_N", WorldSpec::blocks order; handles appended to *blocks).
void AddMazeGeometry(const WorldSpec& spec, PhysicsWorld* physics, std::vector<int>* blocks);

// World from the robot's root at reset (before start noise):
// Translation(base_offset) * RotationZ(base_yaw) * RobotModel::initial_base_pose.
Eigen::Isometry3d RobotBasePose(const WorldSpec& spec, const RobotModel& model);

// Rotation from a joint's frame to the model's root link frame (product of joint origins).
Eigen::Matrix3d RootFromJointRotation(const RobotModel& model, int joint);

// Applies the world's `robot.effort` overrides to the actuators inferred from the URDF: a number
// sets every actuator's limit; a joint name sets that joint's (0 removes its actuator, a joint
// without one gets one, appended to the action order). Throws brhpo::Error at the world file's
// line for a joint that does not exist or cannot carry a motor.
void ApplyEffortOverrides(const WorldSpec& spec, RobotModel* model);

// The action box [-effort, effort] of the model's actuators, in action order.
BoxSpace ActuatorBox(const RobotModel& model);

// The maze's extent: every cell, from the ground to the top of the walls.
Eigen::AlignedBox3f MazeBounds(const WorldSpec& spec);

// Writes 7 numbers per visual (px, py, pz, qw, qx, qy, qz) into poses (already sized).
void WritePoses(const Scene& scene, Eigen::VectorXf* poses);

}  // namespace brhpo::tasks
