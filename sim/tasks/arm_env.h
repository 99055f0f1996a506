// ArmEnv: the arm worlds (Reacher3D, Pusher) as goal environments.
//
// A fixed-base arm (RobotModel with a fixed root) reaches for a target (Reacher3D: no gravity,
// no contacts; the target is only a marker) or pushes a puck, a cylinder sliding on x and y
// over a table, onto a fixed target (Pusher). psi(s) is the tip position (the model's link
// named "end_effector", "tip", "tips_arm" or "ee_link", the first found). Layouts
// (sim/tasks/README.md):
//   Reacher3D: q (n), target xyz (3), qd (n)            -> 17 for the 7-DOF arm
//   Pusher:    q (n), qd (n), tip xyz (3), puck xyz (3) -> 20
// Reward and success: sparse, on ||tip - target|| (Reacher3D) or ||puck - target|| (Pusher);
// StepResult::distance is that task distance. Noise (sigma > 0): each step a fresh N(0, sigma^2)
// offset per axis is added to the reported tip (psi(s), Pusher's tip entry), and Reacher3D's
// observed target moves by minus that offset (the target-relative view); the arm itself is not
// moved.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "robots/loader/robot_model.h"
#include "sim/physics/physics_world.h"
#include "sim/tasks/task_env_base.h"

namespace brhpo::tasks {

class ArmEnv final : public TaskEnvBase {
 public:
  // Throws brhpo::Error when the robot has a floating base or no tip link, or cannot be
  // simulated.
  ArmEnv(WorldSpec spec, RobotModel robot, const EnvOptions& options);

  Scene Snapshot() const override;
  // The ball around the first moving joint's pivot that the tip cannot leave (radius: the
  // summed joint offsets from that pivot down to the tip, plus any prismatic travel).
  GoalBall goal_reach() const override;
  // Inside goal_reach().
  bool IsFreeGoal(const Eigen::Ref<const Eigen::VectorXf>& goal) const override;

  PhysicsWorld& physics() { return *physics_; }
  int robot() const { return robot_; }
  int puck() const { return puck_; }  // block handle, -1 without a puck
  // World position of the tip (without noise), m.
  Eigen::Vector3d TipPosition() const;

 protected:
  void ResetPhysics(Rng& rng, const Eigen::VectorXf& goal, const Eigen::Vector2d& start) override;
  bool AdvancePhysics(const Eigen::VectorXf& action) override;
  void ApplyNoise(const Eigen::Vector3d& noise) override;
  void Observe(Eigen::VectorXf* observation, Eigen::VectorXf* achieved) override;
  float TaskDistance(const Eigen::VectorXf& achieved, const Eigen::VectorXf& goal) const override;
  void WriteVisualPoses(Eigen::VectorXf* poses) const override;
  // psi(s), the tip, is not an observation entry.
  std::vector<int> achieved_in_observation() const override { return {-1, -1, -1}; }
  // The physics, this step's tip noise and the last observed puck position.
  int TaskStateSize() const override { return physics_->StateSize() + 6; }
  void WriteTaskState(Eigen::Ref<Eigen::VectorXd> out) const override;
  void ReadTaskState(const Eigen::Ref<const Eigen::VectorXd>& in) override;

 private:
  std::unique_ptr<PhysicsWorld> physics_;
  int robot_ = -1;
  int puck_ = -1;
  int tip_link_ = -1;
  int num_joints_ = 0;
  Eigen::Vector3f reach_center_ = Eigen::Vector3f::Zero();   // world, m
  float reach_radius_ = 0.0f;                                // m
  Eigen::VectorXd initial_state_;                            // (StateSize)
  Eigen::VectorXd command_;                                  // (action_dim)
  Eigen::VectorXd q_;                                        // (num_joints)
  Eigen::VectorXd qd_;                                       // (num_joints)
  Eigen::Vector2d puck_offset_ = Eigen::Vector2d::Zero();    // scratch, m
  Eigen::Vector3d noise_ = Eigen::Vector3d::Zero();          // this step's tip offset, m
  Eigen::Vector3f puck_position_ = Eigen::Vector3f::Zero();  // last observed, m
  mutable Scene pose_scene_;
};

}  // namespace brhpo::tasks
