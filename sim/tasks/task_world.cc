#include "sim/tasks/task_world.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"
#include "common/text.h"
#include "worlds/loader/world_geometry.h"

namespace brhpo::tasks {

PhysicsConfig PhysicsConfigFor(const WorldSpec& spec) {
  PhysicsConfig config;
  config.substep = spec.physics_substep;
  config.substeps_per_control = spec.substeps();
  config.gravity = spec.gravity;
  return config;
}

void AddMazeGeometry(const WorldSpec& spec, PhysicsWorld* physics, std::vector<int>* blocks) {
  int walls = 0, platforms = 0;
  for (const StaticBox& box : StaticBoxes(spec)) {
    StaticBoxSpec s;
    s.center = box.center;
    s.half_extents = box.half_size;
    if (box.kind == StaticBox::Kind::kWall) {
      s.name = "wall_" + std::to_string(walls++);
    } else {
      s.name = "platform_" + std::to_string(platforms++);
      s.rgba = Eigen::Vector4d(0.45, 0.5, 0.45, 1.0);
    }
    physics->AddStaticBox(s);
  }
  int index = 0;
  for (const BlockSpec& block : spec.blocks) {
    MovableBlockSpec b;
    b.name = "block_" + std::to_string(index++);
    b.center = block.initial_center;
    b.half_extents = block.half_size;
    b.mass = block.mass;
    b.friction = block.friction;
    const bool moves[3] = {block.moves_x, block.moves_y, block.moves_z};
    const BlockAxis axes[3] = {BlockAxis::kX, BlockAxis::kY, BlockAxis::kZ};
    for (int a = 0; a < 3; ++a) {
      if (!moves[a]) continue;
      BlockJointSpec j;
      j.axis = axes[a];
      j.damping = block.damping;
      j.limited = std::isfinite(block.travel_low[a]) && std::isfinite(block.travel_high[a]);
      j.lower = j.limited ? block.travel_low[a] : 0.0;
      j.upper = j.limited ? block.travel_high[a] : 0.0;
      b.joints.push_back(j);
    }
    blocks->push_back(physics->AddMovableBlock(b));
  }
}

Eigen::Isometry3d RobotBasePose(const WorldSpec& spec, const RobotModel& model) {
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
  placement.translation() = spec.robot.base_offset;
  placement.linear() =
      Eigen::AngleAxisd(spec.robot.base_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return placement * model.initial_base_pose;
}

Eigen::Matrix3d RootFromJointRotation(const RobotModel& model, int joint) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  int j = joint;
  while (j >= 0) {
    const Joint& jt = model.joints[static_cast<size_t>(j)];
    r = jt.origin.linear() * r;
    j = model.links[static_cast<size_t>(jt.parent_link)].parent_joint;
  }
  return r;
}

void ApplyEffortOverrides(const WorldSpec& spec, RobotModel* model) {
  for (const RobotSpec::EffortOverride& o : spec.robot.effort) {
    const std::string field = o.joint.empty() ? "robot.effort" : "robot.effort." + o.joint;
    const Location at{spec.source_file, o.line, o.column, field};
    if (o.joint.empty()) {
      for (Actuator& a : model->actuators) a.effort = o.effort;
      continue;
    }
    const int j = model->FindJoint(o.joint);
    if (j < 0) {
      std::string known;
      for (int m : model->MovableJoints()) {
        known += (known.empty() ? "" : ", ") + model->joints[static_cast<size_t>(m)].name;
      }
      throw Error(at, "robot '" + model->name + "' has no joint '" + o.joint +
                          "' (moving joints: " + known + ")");
    }
    const JointType type = model->joints[static_cast<size_t>(j)].type;
    if (type == JointType::kFixed || type == JointType::kFloating) {
      throw Error(
          at, "joint '" + o.joint + "' is " + JointTypeName(type) + " and cannot carry a motor");
    }
    auto it = std::find_if(model->actuators.begin(), model->actuators.end(),
                           [&](const Actuator& a) { return a.joint == j; });
    if (o.effort == 0.0) {
      if (it != model->actuators.end()) model->actuators.erase(it);
    } else if (it != model->actuators.end()) {
      it->effort = o.effort;
    } else {
      model->actuators.push_back(Actuator{o.joint, j, o.effort});
    }
  }
}

BoxSpace ActuatorBox(const RobotModel& model) {
  BoxSpace box;
  const int n = static_cast<int>(model.actuators.size());
  box.low.resize(n);
  box.high.resize(n);
  for (int i = 0; i < n; ++i) {
    const float e = static_cast<float>(model.actuators[static_cast<size_t>(i)].effort);
    box.low[i] = -e;
    box.high[i] = e;
  }
  return box;
}

Eigen::AlignedBox3f MazeBounds(const WorldSpec& spec) {
  const double h = spec.cell_size / 2.0;
  const Eigen::Vector2d a = CellCenter(spec, CellIndex{0, 0});
  const Eigen::Vector2d b = CellCenter(spec, CellIndex{spec.grid.rows - 1, spec.grid.cols - 1});
  const Eigen::Vector3f lo(static_cast<float>(std::min(a.x(), b.x()) - h),
                           static_cast<float>(std::min(a.y(), b.y()) - h), 0.0f);
  const Eigen::Vector3f hi(static_cast<float>(std::max(a.x(), b.x()) + h),
                           static_cast<float>(std::max(a.y(), b.y()) + h),
                           static_cast<float>(spec.elevation + spec.wall_height));
  return Eigen::AlignedBox3f(lo, hi);
}

void WritePoses(const Scene& scene, Eigen::VectorXf* poses) {
  Eigen::VectorXf& p = *poses;
  const size_t n = std::min(scene.visuals.size(), static_cast<size_t>(p.size() / 7));
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Isometry3f& t = scene.visuals[i].pose;
    const Eigen::Quaternionf q(t.linear());
    const int k = static_cast<int>(7 * i);
    p.segment<3>(k) = t.translation();
    p[k + 3] = q.w();
    p[k + 4] = q.x();
    p[k + 5] = q.y();
    p[k + 6] = q.z();
  }
}

}  // namespace brhpo::tasks
