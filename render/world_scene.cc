#include "render/world_scene.h"

#include <algorithm>
#include <string>

#include "worlds/loader/world_geometry.h"

namespace brhpo::render {
namespace {

SceneVisual Box(const std::string& name, const Eigen::Vector3d& center,
                const Eigen::Vector3d& half_size, const Eigen::Vector4f& rgba) {
  SceneVisual v;
  v.name = name;
  v.kind = ShapeKind::kBox;
  v.half_extents = half_size.cast<float>();
  v.rgba = rgba;
  v.pose.translation() = center.cast<float>();
  return v;
}

SceneVisual Disc(const std::string& name, const Eigen::Vector3f& center, float radius,
                 float half_height, const Eigen::Vector4f& rgba) {
  SceneVisual v;
  v.name = name;
  v.kind = ShapeKind::kCylinder;
  v.radius = radius;
  v.half_length = half_height;
  v.rgba = rgba;
  v.pose.translation() = center;
  return v;
}

Eigen::Vector3f GoalPoint(const Eigen::VectorXd& g, float plane_z) {
  if (g.size() >= 3) return g.head<3>().cast<float>();
  return Eigen::Vector3f(static_cast<float>(g[0]), static_cast<float>(g[1]), plane_z);
}

const Eigen::Vector4f kWall(0.6f, 0.6f, 0.65f, 1.0f);       // sim/physics StaticBoxSpec default
const Eigen::Vector4f kPlatform(0.45f, 0.5f, 0.45f, 1.0f);  // sim/tasks platforms
const Eigen::Vector4f kBlock(0.85f, 0.55f, 0.2f, 1.0f);     // sim/physics MovableBlockSpec
const Eigen::Vector4f kStart(0.95f, 0.82f, 0.15f, 1.0f);
const Eigen::Vector4f kGoalPad(0.45f, 0.85f, 0.5f, 1.0f);

}  // namespace

Scene WorldPreviewScene(const WorldSpec& spec) {
  Scene scene;
  scene.floor_height = 0.0f;
  if (spec.kind == WorldKind::kMaze) {
    // Fixed boxes and blocks at reset.
    int walls = 0, platforms = 0;
    for (const StaticBox& box : StaticBoxes(spec)) {
      const bool wall = box.kind == StaticBox::Kind::kWall;
      scene.visuals.push_back(
          Box(wall ? "wall_" + std::to_string(walls++) : "platform_" + std::to_string(platforms++),
              box.center, box.half_size, wall ? kWall : kPlatform));
    }
    for (size_t i = 0; i < spec.blocks.size(); ++i) {
      const StaticBox b = BlockInitialBox(spec.blocks[i]);
      scene.visuals.push_back(Box("block_" + std::to_string(i), b.center, b.half_size, kBlock));
    }
    // Start and goal pads lying on the floor of their cells.
    const float floor_z = static_cast<float>(spec.elevation);
    const float pad = static_cast<float>(0.18 * spec.cell_size);
    const float thin = static_cast<float>(0.005 * spec.cell_size);
    scene.visuals.push_back(
        Disc("start", Eigen::Vector3f(0, 0, floor_z + thin), pad, thin, kStart));
    for (size_t i = 0; i < spec.eval_goals.points.size(); ++i) {
      const Eigen::Vector3f g = GoalPoint(spec.eval_goals.points[i], floor_z);
      scene.visuals.push_back(
          Disc("goal_" + std::to_string(i), Eigen::Vector3f(g.x(), g.y(), floor_z + thin),
               static_cast<float>(std::min<double>(spec.success_radius, pad)), thin, kGoalPad));
    }
    // Bounds: the whole grid, floor to wall tops.
    const double h = spec.cell_size / 2.0;
    const Eigen::Vector2d a = CellCenter(spec, CellIndex{0, 0});
    const Eigen::Vector2d b = CellCenter(spec, CellIndex{spec.grid.rows - 1, spec.grid.cols - 1});
    scene.bounds =
        Eigen::AlignedBox3f(Eigen::Vector3f(static_cast<float>(std::min(a.x(), b.x()) - h),
                                            static_cast<float>(std::min(a.y(), b.y()) - h), 0.0f),
                            Eigen::Vector3f(static_cast<float>(std::max(a.x(), b.x()) + h),
                                            static_cast<float>(std::max(a.y(), b.y()) + h),
                                            static_cast<float>(spec.elevation + spec.wall_height)));
    if (!spec.eval_goals.points.empty()) {
      scene.has_goal = true;
      scene.goal = GoalPoint(spec.eval_goals.points[0], floor_z);
    }
    scene.focus = Eigen::Vector3f(0, 0, floor_z);
    return scene;
  }

  // Arm worlds: table, puck, the robot's base.
  const Eigen::Vector3f base = spec.robot.base_offset.cast<float>();
  if (spec.table.present) {
    const double thickness = 0.05;
    scene.visuals.push_back(Box(
        "table",
        Eigen::Vector3d(spec.table.center.x(), spec.table.center.y(), spec.table.top_z - thickness),
        Eigen::Vector3d(spec.table.half_size.x(), spec.table.half_size.y(), thickness),
        Eigen::Vector4f(0.75f, 0.75f, 0.75f, 1.0f)));
  }
  if (spec.puck.present) {
    scene.visuals.push_back(Disc("puck",
                                 Eigen::Vector3f(static_cast<float>(spec.puck.start_mean.x()),
                                                 static_cast<float>(spec.puck.start_mean.y()),
                                                 static_cast<float>(spec.puck.start_z)),
                                 static_cast<float>(spec.puck.radius),
                                 static_cast<float>(spec.puck.half_height),
                                 Eigen::Vector4f(0.2f, 0.2f, 0.25f, 1.0f)));
  }
  scene.visuals.push_back(Disc("base", base, 0.08f, 0.05f, Eigen::Vector4f(0.4f, 0.4f, 0.45f, 1)));
  scene.bounds = Eigen::AlignedBox3f(base - Eigen::Vector3f::Constant(1.2f),
                                     base + Eigen::Vector3f::Constant(1.2f));
  scene.floor_height = spec.table.present ? static_cast<float>(spec.table.top_z) : base.z() - 1.2f;
  if (!spec.eval_goals.points.empty()) {
    scene.has_goal = true;
    scene.goal = GoalPoint(spec.eval_goals.points[0], base.z());
  }
  scene.focus = base;
  return scene;
}

}  // namespace brhpo::render
