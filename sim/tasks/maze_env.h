// MazeEnv: every grid world (AntMaze, AntMazeSmall, AntBigMaze, AntPush, AntFall, HumanoidMaze,
// PointMaze and any hand-written maze) as a goal environment.
//
// The Bullet world holds the ground plane, one static box per wall cell (and per platform cell
// of an elevated maze), one movable block per block cell, and the world's robot placed at the
// start cell. Two kinds of robot are accepted (sim/tasks/README.md has the layouts):
//   - a floating-base robot (ant, humanoid): observation = base xyz, base quaternion (w, x, y,
//     z), moving-joint angles in model order, base linear velocity (world frame), base angular
//     velocity (body frame), joint velocities; 13 + 2 n numbers (the ant: 29, the original
//     order of docs/tasks.md, "The original ant"); psi(s) = base (x, y) or (x, y, z);
//   - a fixed-base robot whose first two moving joints slide along world x and y (the point):
//     observation = ball (x, y), the other joints' positions, then every joint velocity;
//     psi(s) = the last link's world (x, y) or (x, y, z).
// Reset follows the original ant (docs/tasks.md, "The original ant", reset): every position
// coordinate gets U(-r, r) and every velocity r N(0, 1), with r = 0.1 (ant, point) or 0.01 (a robot
// with more than 12 joints: the humanoid, as gym's humanoid). Blocks go back to their cells.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "robots/loader/robot_model.h"
#include "sim/physics/physics_world.h"
#include "sim/tasks/task_env_base.h"

namespace brhpo::tasks {

class MazeEnv final : public TaskEnvBase {
 public:
  // Throws brhpo::Error when the robot fits neither kind above, or cannot be simulated.
  MazeEnv(WorldSpec spec, RobotModel robot, const EnvOptions& options);

  Scene Snapshot() const override;
  // With the world's fall_height: the base below it above the start's floor.
  bool counts_falls() const override { return spec_.fall_height > 0.0; }
  // psi(s) = (x, y[, z]) are observation entries 0, 1[, 2] (the point's z is not observed).
  std::vector<int> achieved_in_observation() const override;

  // For tests and scripted controllers: the physics and the handles in it.
  PhysicsWorld& physics() { return *physics_; }
  const PhysicsWorld& physics() const { return *physics_; }
  int robot() const { return robot_; }
  // Block handles, in WorldSpec::blocks order.
  const std::vector<int>& blocks() const { return blocks_; }
  bool floating_base() const { return floating_; }

 protected:
  void ResetPhysics(Rng& rng, const Eigen::VectorXf& goal, const Eigen::Vector2d& start) override;
  bool AdvancePhysics(const Eigen::VectorXf& action) override;
  void ApplyNoise(const Eigen::Vector3d& noise) override;
  void Observe(Eigen::VectorXf* observation, Eigen::VectorXf* achieved) override;
  void WriteVisualPoses(Eigen::VectorXf* poses) const override;
  bool Fallen() const override;
  int TaskStateSize() const override { return physics_->StateSize(); }
  void WriteTaskState(Eigen::Ref<Eigen::VectorXd> out) const override { physics_->GetState(out); }
  void ReadTaskState(const Eigen::Ref<const Eigen::VectorXd>& in) override {
    physics_->SetState(in);
  }

 private:
  std::unique_ptr<PhysicsWorld> physics_;
  int robot_ = -1;
  std::vector<int> blocks_;
  bool floating_ = false;
  int num_joints_ = 0;
  // Point robot: positions (in the q vector) of the x and y slide joints, their signs, and the
  // link whose world position is psi(s).
  int slide_x_ = -1, slide_y_ = -1;
  double sign_x_ = 1.0, sign_y_ = 1.0;
  int point_link_ = -1;
  double reset_range_ = 0.1;                                     // r of the reset noise above
  Eigen::Isometry3d base_pose_ = Eigen::Isometry3d::Identity();  // world from root at reset

  Eigen::VectorXd initial_state_;  // (StateSize), the world as built
  Eigen::VectorXd command_;        // (action_dim)
  Eigen::VectorXd q_;              // (num_joints)
  Eigen::VectorXd qd_;             // (num_joints)
  mutable Scene pose_scene_;       // scratch for WriteVisualPoses
};

}  // namespace brhpo::tasks
