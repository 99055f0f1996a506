#include "sim/tasks/arm_env.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "common/error.h"
#include "sim/tasks/task_world.h"

namespace brhpo::tasks {

namespace {

// The tip link names the arm tasks accept, in order of preference.
constexpr const char* kTipNames[] = {"end_effector", "tip", "tips_arm", "ee_link"};

// Thickness of the table box under its top surface, m.
constexpr double kTableHalfThickness = 0.05;

}  // namespace

ArmEnv::ArmEnv(WorldSpec spec, RobotModel robot, const EnvOptions& options)
    : TaskEnvBase(std::move(spec), options) {
  const Location where{spec_.source_file, spec_.robot.line, spec_.robot.column, "robot"};
  if (robot.floating_base) {
    throw Error(where, "robot '" + robot.name + "' (" + robot.source_file +
                           ") has a floating base; an arm world needs a fixed base (a root link "
                           "named \"world\", or a root of mass 0 as in PyBullet)");
  }
  if (!spec_.robot.tip.empty()) {
    // psi(s) named by the world: any link, also one merged into its parent by a fixed joint.
    tip_link_ = robot.FindFrame(spec_.robot.tip);
    if (tip_link_ < 0) {
      std::string names;
      for (const Link& l : robot.links) names += (names.empty() ? "" : ", ") + l.name;
      throw Error(
          Location{spec_.source_file, spec_.robot.tip_line, spec_.robot.tip_column, "robot.tip"},
          "robot '" + robot.name + "' has no link or frame '" + spec_.robot.tip +
              "' (links: " + names + ")");
    }
  } else {
    for (const char* n : kTipNames) {
      tip_link_ = robot.FindLink(n);
      if (tip_link_ >= 0) break;
    }
  }
  if (tip_link_ < 0) {
    throw Error(where, "robot '" + robot.name + "' (" + robot.source_file +
                           ") has no tip link (a link named \"end_effector\", \"tip\", "
                           "\"tips_arm\" or \"ee_link\"; or name one with robot.tip): psi(s) is "
                           "its position");
  }
  if (spec_.goal_dim != 3) {
    throw Error(
        Location{spec_.source_file, 0, 0, "goal_dim"},
        "an arm world needs goal_dim 3 (the tip's x, y, z), got " + std::to_string(spec_.goal_dim));
  }

  physics_ = std::make_unique<PhysicsWorld>(PhysicsConfigFor(spec_));
  if (spec_.table.present) {
    StaticBoxSpec t;
    t.name = "table";
    t.center = Eigen::Vector3d(spec_.table.center.x(), spec_.table.center.y(),
                               spec_.table.top_z - kTableHalfThickness);
    t.half_extents =
        Eigen::Vector3d(spec_.table.half_size.x(), spec_.table.half_size.y(), kTableHalfThickness);
    t.friction = spec_.table.friction;
    t.rgba = Eigen::Vector4d(0.75, 0.75, 0.75, 1.0);
    physics_->AddStaticBox(t);
  }
  if (spec_.puck.present) {
    // The original's puck: slide joints along x and y, damping 0.5, armature 0.04.
    MovableBlockSpec p;
    p.name = "puck";
    p.shape = BlockShape::kCylinder;
    p.center =
        Eigen::Vector3d(spec_.puck.start_mean.x(), spec_.puck.start_mean.y(), spec_.puck.start_z);
    p.half_extents = Eigen::Vector3d(spec_.puck.radius, spec_.puck.radius, spec_.puck.half_height);
    p.mass = spec_.puck.mass;
    p.friction = spec_.puck.friction;
    for (BlockAxis axis : {BlockAxis::kX, BlockAxis::kY}) {
      BlockJointSpec j;
      j.axis = axis;
      j.damping = 0.5;
      j.armature = 0.04;
      p.joints.push_back(j);
    }
    puck_ = physics_->AddMovableBlock(p);
  }

  RobotOptions ro;
  ro.name = robot.name;
  ro.use_model_base_pose = false;
  ro.base_pose = RobotBasePose(spec_, robot);
  ro.base_mode = BaseMode::kFixed;
  ro.contacts = spec_.contacts ? RobotContacts::kNoSelfCollision : RobotContacts::kNone;
  robot_ = physics_->AddRobot(robot, ro);
  num_joints_ = physics_->num_joints(robot_);
  if (physics_->num_actuators(robot_) == 0) {
    throw Error(where, "robot '" + robot.name + "' has no actuators (no <limit effort> > 0)");
  }

  // The tip's reach: walking the chain from the tip to the root, the distance from the pivot of
  // the topmost moving joint to the tip is at most the sum of the joint offsets below it
  // (rigid links; a prismatic joint adds its travel).
  {
    double length = 0.0, below = 0.0;
    int pivot_link = tip_link_;
    for (int link = tip_link_; robot.links[static_cast<size_t>(link)].parent_joint >= 0;) {
      const Joint& j = robot.joints[static_cast<size_t>(robot.links[link].parent_joint)];
      if (j.type != JointType::kFixed) {
        if (j.type == JointType::kPrismatic) {
          below += std::max(std::abs(j.lower), std::abs(j.upper));
        }
        length = below;  // the tip's distance bound from this joint's pivot
        pivot_link = link;
      }
      below += j.origin.translation().norm();
      link = j.parent_link;
    }
    reach_center_ = physics_->LinkTransform(robot_, pivot_link).translation().cast<float>();
    reach_radius_ = static_cast<float>(length);
  }

  initial_state_ = physics_->GetState();
  command_ = Eigen::VectorXd::Zero(physics_->num_actuators(robot_));
  q_ = Eigen::VectorXd::Zero(num_joints_);
  qd_ = Eigen::VectorXd::Zero(num_joints_);
  const int observation_dim = puck_ >= 0 ? 2 * num_joints_ + 6 : 2 * num_joints_ + 3;
  Init(ActuatorBox(physics_->Model(robot_)), observation_dim);
}

GoalEnv::GoalBall ArmEnv::goal_reach() const {
  GoalBall b;
  b.center = reach_center_;
  b.radius = reach_radius_;
  return b;
}

bool ArmEnv::IsFreeGoal(const Eigen::Ref<const Eigen::VectorXf>& goal) const {
  return goal.size() == 3 && (goal - reach_center_).norm() <= reach_radius_;
}

Eigen::Vector3d ArmEnv::TipPosition() const {
  return physics_->LinkTransform(robot_, tip_link_).translation();
}

void ArmEnv::ResetPhysics(Rng& rng, const Eigen::VectorXf& /*goal*/,
                          const Eigen::Vector2d& /*start*/) {
  // The arm at its initial pose (docs/tasks.md, "The original Reacher3D" and "The original
  // Pusher"); Pusher: small joint velocities U(-0.005, 0.005) and the puck at its start plus
  // N(0, sigma^2) per axis.
  physics_->SetState(initial_state_);
  const RobotModel& model = physics_->Model(robot_);
  const std::vector<int>& joints = physics_->JointIndices(robot_);
  for (int i = 0; i < num_joints_; ++i) {
    q_[i] = model.joints[static_cast<size_t>(joints[static_cast<size_t>(i)])].initial_position;
    qd_[i] = 0.0;
  }
  if (puck_ >= 0) {
    for (int i = 0; i < num_joints_; ++i) qd_[i] = rng.Uniform(-0.005, 0.005);
    puck_offset_.x() = spec_.puck.start_sigma.x() * rng.Normal();
    puck_offset_.y() = spec_.puck.start_sigma.y() * rng.Normal();
    physics_->SetBlockJointPositions(puck_, puck_offset_);
  }
  physics_->SetJointPositions(robot_, q_);
  physics_->SetJointVelocities(robot_, qd_);
  noise_.setZero();
}

bool ArmEnv::AdvancePhysics(const Eigen::VectorXf& action) {
  command_ = action.cast<double>();
  physics_->SetCommands(robot_, command_);
  noise_.setZero();
  return physics_->StepControl() == StepStatus::kOk;
}

void ArmEnv::WriteTaskState(Eigen::Ref<Eigen::VectorXd> out) const {
  const int n = physics_->StateSize();
  physics_->GetState(out.head(n));
  out.segment<3>(n) = noise_;
  out.segment<3>(n + 3) = puck_position_.cast<double>();
}

void ArmEnv::ReadTaskState(const Eigen::Ref<const Eigen::VectorXd>& in) {
  const int n = physics_->StateSize();
  physics_->SetState(in.head(n));
  noise_ = in.segment<3>(n);
  puck_position_ = in.segment<3>(n + 3).cast<float>();
}

void ArmEnv::ApplyNoise(const Eigen::Vector3d& noise) { noise_ = noise; }

void ArmEnv::Observe(Eigen::VectorXf* observation, Eigen::VectorXf* achieved) {
  Eigen::VectorXf& o = *observation;
  const int n = num_joints_;
  physics_->GetJointPositions(robot_, q_);
  physics_->GetJointVelocities(robot_, qd_);
  const Eigen::Vector3f tip = (TipPosition() + noise_).cast<float>();
  o.head(n) = q_.cast<float>();
  if (puck_ < 0) {
    // Reacher3D: q, target (as seen from the noisy tip), qd.
    o.segment<3>(n) = desired_goal() - noise_.cast<float>();
    o.segment(n + 3, n) = qd_.cast<float>();
  } else {
    // Pusher: q, qd, tip, puck.
    const Eigen::Vector3f puck = physics_->BlockPosition(puck_).cast<float>();
    o.segment(n, n) = qd_.cast<float>();
    o.segment<3>(2 * n) = tip;
    o.segment<3>(2 * n + 3) = puck;
    if (puck.allFinite()) puck_position_ = puck;
  }
  *achieved = tip;
}

float ArmEnv::TaskDistance(const Eigen::VectorXf& achieved, const Eigen::VectorXf& goal) const {
  if (puck_ >= 0) return (puck_position_ - goal).norm();
  return (achieved - goal).norm();
}

void ArmEnv::WriteVisualPoses(Eigen::VectorXf* poses) const {
  pose_scene_.visuals.clear();
  physics_->AppendToScene(&pose_scene_);
  WritePoses(pose_scene_, poses);
}

Scene ArmEnv::Snapshot() const {
  Scene scene;
  physics_->AppendToScene(&scene);
  const Eigen::Vector3f base = physics_->LinkTransform(robot_, physics_->Model(robot_).root_link)
                                   .translation()
                                   .cast<float>();
  scene.bounds = Eigen::AlignedBox3f(base - Eigen::Vector3f(1.2f, 1.2f, 1.2f),
                                     base + Eigen::Vector3f(1.2f, 1.2f, 1.2f));
  scene.floor_height = spec_.table.present ? static_cast<float>(spec_.table.top_z)
                                           : static_cast<float>(base.z() - 1.2f);
  scene.has_goal = true;
  scene.goal = desired_goal().head<3>();
  scene.focus = TipPosition().cast<float>();
  return scene;
}

}  // namespace brhpo::tasks
