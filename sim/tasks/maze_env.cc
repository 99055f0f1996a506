#include "sim/tasks/maze_env.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "common/error.h"
#include "common/text.h"
#include "sim/tasks/task_world.h"
#include "worlds/loader/world_geometry.h"

namespace brhpo::tasks {

namespace {

// Robots with more joints than this (the humanoid) get gym's smaller reset noise.
constexpr int kManyJoints = 12;

// How far below the start cell's floor a robot's collision shapes may start, m (contact slop).
constexpr double kStartPenetration = 0.02;

// The lowest world z of a link's collision shapes at its pose (boxes, meshes by their corners
// or vertices, round shapes exactly), and the link holding it; +inf without colliders.
std::pair<double, int> LowestCollider(const PhysicsWorld& physics, int robot) {
  const RobotModel& m = physics.Model(robot);
  double lowest = std::numeric_limits<double>::infinity();
  int at = -1;
  for (size_t l = 0; l < m.links.size(); ++l) {
    const Eigen::Isometry3d world_from_link = physics.LinkTransform(robot, static_cast<int>(l));
    for (const Collision& c : m.links[l].collisions) {
      const Eigen::Isometry3d t = world_from_link * c.origin;
      const Geometry& g = c.geometry;
      double z = std::numeric_limits<double>::infinity();
      auto corners = [&](const Eigen::Vector3d& half) {
        for (int k = 0; k < 8; ++k) {
          const Eigen::Vector3d p((k & 1 ? 1 : -1) * half.x(), (k & 2 ? 1 : -1) * half.y(),
                                  (k & 4 ? 1 : -1) * half.z());
          z = std::min(z, (t * p).z());
        }
      };
      switch (g.type) {
        case GeometryType::kBox:
          corners(g.size / 2);
          break;
        case GeometryType::kSphere:
          z = t.translation().z() - g.radius;
          break;
        case GeometryType::kCylinder:
          corners(Eigen::Vector3d(g.radius, g.radius, g.length / 2));
          break;
        case GeometryType::kCapsule: {
          const Eigen::Vector3d axis = t.linear().col(2) * (g.length / 2);
          z = std::min(t.translation().z() + axis.z(), t.translation().z() - axis.z()) - g.radius;
          break;
        }
        case GeometryType::kMesh:
          if (g.mesh) {
            for (const Eigen::Vector3d& v : g.mesh->vertices) z = std::min(z, (t * v).z());
          }
          break;
      }
      if (z < lowest) {
        lowest = z;
        at = static_cast<int>(l);
      }
    }
  }
  return {lowest, at};
}

}  // namespace

MazeEnv::MazeEnv(WorldSpec spec, RobotModel robot, const EnvOptions& options)
    : TaskEnvBase(std::move(spec), options) {
  physics_ = std::make_unique<PhysicsWorld>(PhysicsConfigFor(spec_));
  physics_->AddGroundPlane(0.0, 1.0);
  AddMazeGeometry(spec_, physics_.get(), &blocks_);

  // The robot at the start cell.
  floating_ = robot.floating_base;
  base_pose_ = RobotBasePose(spec_, robot);
  RobotOptions ro;
  ro.name = robot.name;
  ro.use_model_base_pose = false;
  ro.base_pose = base_pose_;
  ro.contacts = spec_.contacts ? RobotContacts::kNoSelfCollision : RobotContacts::kNone;
  robot_ = physics_->AddRobot(robot, ro);
  const RobotModel& model = physics_->Model(robot_);
  num_joints_ = physics_->num_joints(robot_);
  reset_range_ = num_joints_ > kManyJoints ? 0.01 : 0.1;

  // A legged robot must start on the floor, not in it (a URDF has no start height of its own
  // unless it says <brhpo:initial_base>).
  if (floating_ && spec_.contacts) {
    const auto [lowest, link] = LowestCollider(*physics_, robot_);
    if (lowest < spec_.elevation - kStartPenetration) {
      throw Error(Location{spec_.source_file, spec_.robot.line, spec_.robot.column, "robot"},
                  "robot '" + model.name + "' starts with link '" + model.links[link].name + "' " +
                      FormatNumber(spec_.elevation - lowest) +
                      " m below the floor; raise it by at least that much with the world's "
                      "robot.position (worlds/README.md, \"Third-party robots\")");
    }
  }

  int observation_dim = 0;
  if (floating_) {
    observation_dim = 13 + 2 * num_joints_;
  } else {
    // A point robot: find the slide joints along world x and y (axes in the root frame).
    const std::vector<int>& joints = physics_->JointIndices(robot_);
    for (int i = 0; i < num_joints_; ++i) {
      const Joint& j = model.joints[static_cast<size_t>(joints[static_cast<size_t>(i)])];
      if (j.type != JointType::kPrismatic) continue;
      const Eigen::Vector3d axis = RootFromJointRotation(model, joints[static_cast<size_t>(i)]) *
                                   base_pose_.linear() * j.axis;
      if (slide_x_ < 0 && std::abs(std::abs(axis.x()) - 1.0) < 1e-6) {
        slide_x_ = i;
        sign_x_ = axis.x() > 0 ? 1.0 : -1.0;
      } else if (slide_y_ < 0 && std::abs(std::abs(axis.y()) - 1.0) < 1e-6) {
        slide_y_ = i;
        sign_y_ = axis.y() > 0 ? 1.0 : -1.0;
      }
    }
    if (slide_x_ < 0 || slide_y_ < 0) {
      throw Error(Location{spec_.source_file, spec_.robot.line, spec_.robot.column, "robot"},
                  "robot '" + model.name + "' (" + model.source_file +
                      ") cannot run a maze: it needs a floating base (an ant, a humanoid) or "
                      "prismatic joints along world x and y (a point robot)");
    }
    point_link_ = model.joints[static_cast<size_t>(joints.back())].child_link;
    observation_dim = 2 + (num_joints_ - 2) + num_joints_;
  }
  if (spec_.fall_height > 0.0 && !floating_) {
    throw Error(Location{spec_.source_file, spec_.fall_height_line, spec_.fall_height_column,
                         "fall_height"},
                "only for a floating-base robot (an ant, a humanoid): robot '" + model.name +
                    "' slides on the floor and cannot fall");
  }
  if (physics_->num_actuators(robot_) == 0) {
    throw Error(Location{spec_.source_file, spec_.robot.line, spec_.robot.column, "robot"},
                "robot '" + model.name + "' has no actuators (no <limit effort> > 0)");
  }

  initial_state_ = physics_->GetState();
  command_ = Eigen::VectorXd::Zero(physics_->num_actuators(robot_));
  q_ = Eigen::VectorXd::Zero(num_joints_);
  qd_ = Eigen::VectorXd::Zero(num_joints_);
  Init(ActuatorBox(model), observation_dim);
}

void MazeEnv::ResetPhysics(Rng& rng, const Eigen::VectorXf& /*goal*/,
                           const Eigen::Vector2d& start) {
  // Blocks, time and commands back to the world as built.
  physics_->SetState(initial_state_);
  const RobotModel& model = physics_->Model(robot_);
  const std::vector<int>& joints = physics_->JointIndices(robot_);
  const double r = reset_range_;

  // Positions first (MuJoCo's qpos order), then velocities (qvel order), as the original.
  Eigen::Isometry3d pose = base_pose_;
  if (floating_) {
    Eigen::Vector3d p = base_pose_.translation();
    p.head<2>() += start;
    for (int i = 0; i < 3; ++i) p[i] += rng.Uniform(-r, r);
    const Eigen::Quaterniond q0(base_pose_.linear());
    Eigen::Vector4d wxyz(q0.w(), q0.x(), q0.y(), q0.z());
    for (int i = 0; i < 4; ++i) wxyz[i] += rng.Uniform(-r, r);
    wxyz.normalize();
    pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).toRotationMatrix();
    pose.translation() = p;
  }
  for (int i = 0; i < num_joints_; ++i) {
    q_[i] = model.joints[static_cast<size_t>(joints[static_cast<size_t>(i)])].initial_position +
            rng.Uniform(-r, r);
  }
  if (!floating_) {  // the point robot's slides carry its (x, y)
    q_[slide_x_] += sign_x_ * start.x();
    q_[slide_y_] += sign_y_ * start.y();
  }
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), w_body = Eigen::Vector3d::Zero();
  if (floating_) {
    for (int i = 0; i < 3; ++i) v[i] = r * rng.Normal();
    for (int i = 0; i < 3; ++i) w_body[i] = r * rng.Normal();
  }
  for (int i = 0; i < num_joints_; ++i) qd_[i] = r * rng.Normal();

  if (floating_) {
    physics_->SetBasePose(robot_, pose);
    physics_->SetBaseVelocity(robot_, v, pose.linear() * w_body);
  }
  physics_->SetJointPositions(robot_, q_);
  physics_->SetJointVelocities(robot_, qd_);
}

bool MazeEnv::Fallen() const {
  return floating_ && physics_->BasePosition(robot_).z() < spec_.elevation + spec_.fall_height;
}

bool MazeEnv::AdvancePhysics(const Eigen::VectorXf& action) {
  command_ = action.cast<double>();
  physics_->SetCommands(robot_, command_);
  return physics_->StepControl() == StepStatus::kOk;
}

void MazeEnv::ApplyNoise(const Eigen::Vector3d& noise) {
  // The original's commented-out perturbation: qpos[:2] += N(0, sigma), velocities untouched.
  if (floating_) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = physics_->BaseOrientation(robot_).toRotationMatrix();
    pose.translation() = physics_->BasePosition(robot_);
    pose.translation().x() += noise.x();
    pose.translation().y() += noise.y();
    const Eigen::Vector3d v = physics_->BaseLinearVelocity(robot_);
    const Eigen::Vector3d w = physics_->BaseAngularVelocityWorld(robot_);
    physics_->SetBasePose(robot_, pose);
    physics_->SetBaseVelocity(robot_, v, w);
  } else {
    physics_->GetJointPositions(robot_, q_);
    physics_->GetJointVelocities(robot_, qd_);
    q_[slide_x_] += sign_x_ * noise.x();
    q_[slide_y_] += sign_y_ * noise.y();
    physics_->SetJointPositions(robot_, q_);
    physics_->SetJointVelocities(robot_, qd_);
  }
}

std::vector<int> MazeEnv::achieved_in_observation() const {
  std::vector<int> at = {0, 1};
  if (spec_.goal_dim == 3) at.push_back(floating_ ? 2 : -1);
  return at;
}

void MazeEnv::Observe(Eigen::VectorXf* observation, Eigen::VectorXf* achieved) {
  Eigen::VectorXf& o = *observation;
  const int n = num_joints_;
  physics_->GetJointPositions(robot_, q_);
  physics_->GetJointVelocities(robot_, qd_);
  Eigen::Vector3d psi;
  if (floating_) {
    // The original ant's observation (docs/tasks.md): xyz, quaternion wxyz, q, v (world), w (body),
    // qd.
    psi = physics_->BasePosition(robot_);
    o.segment<3>(0) = psi.cast<float>();
    o.segment<4>(3) = physics_->BaseQuaternionWxyz(robot_).cast<float>();
    o.segment(7, n) = q_.cast<float>();
    o.segment<3>(7 + n) = physics_->BaseLinearVelocity(robot_).cast<float>();
    o.segment<3>(10 + n) = physics_->BaseAngularVelocityBody(robot_).cast<float>();
    o.segment(13 + n, n) = qd_.cast<float>();
  } else {
    // Point: world (x, y) of the ball, other joint positions, every joint velocity.
    psi = physics_->LinkTransform(robot_, point_link_).translation();
    o[0] = static_cast<float>(psi.x());
    o[1] = static_cast<float>(psi.y());
    int k = 2;
    for (int i = 0; i < n; ++i) {
      if (i != slide_x_ && i != slide_y_) o[k++] = static_cast<float>(q_[i]);
    }
    o.segment(k, n) = qd_.cast<float>();
  }
  *achieved = psi.head(spec_.goal_dim).cast<float>();
}

void MazeEnv::WriteVisualPoses(Eigen::VectorXf* poses) const {
  pose_scene_.visuals.clear();
  physics_->AppendToScene(&pose_scene_);
  WritePoses(pose_scene_, poses);
}

Scene MazeEnv::Snapshot() const {
  Scene scene;
  physics_->AppendToScene(&scene);
  scene.bounds = MazeBounds(spec_);
  scene.has_goal = true;
  const Eigen::VectorXf& g = desired_goal();
  scene.goal =
      Eigen::Vector3f(g[0], g[1], g.size() > 2 ? g[2] : static_cast<float>(spec_.elevation));
  if (floating_) {
    scene.focus = physics_->BasePosition(robot_).cast<float>();
  } else {
    scene.focus = physics_->LinkTransform(robot_, point_link_).translation().cast<float>();
  }
  return scene;
}

}  // namespace brhpo::tasks
