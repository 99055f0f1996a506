#include "render/world_scene.h"

#include <algorithm>
#include <memory>
#include <string>

#include "common/text.h"
#include "render/map_legend.h"
#include "render/overlay.h"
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
const Eigen::Vector4f kTrainRegion(0.25f, 0.5f, 1.0f, 0.2f);
const Eigen::Vector4f kPit(0.16f, 0.15f, 0.18f, 1.0f);

// A free cell (free, start, goal, block): where training goals may lie.
bool FreeCell(CellKind kind) {
  return kind == CellKind::kFree || kind == CellKind::kStart || kind == CellKind::kGoal ||
         kind == CellKind::kBlock;
}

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

void AddMapVisuals(const WorldSpec& spec, Scene* scene) {
  if (spec.kind != WorldKind::kMaze) return;
  const MazeGrid& g = spec.grid;
  const double half = spec.cell_size / 2.0;
  const double floor_z = spec.elevation;
  const double thin = 0.002 * spec.cell_size;  // below the start and goal pads (0.01 S)
  int regions = 0;
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j) {
      const CellKind kind = g.At(i, j);
      const Eigen::Vector2d c = CellCenter(spec, CellIndex{i, j});
      // A chasm: its pit floor, dark, on the ground.
      if (kind == CellKind::kChasm) {
        scene->visuals.push_back(Box("map_pit_" + std::to_string(i) + "_" + std::to_string(j),
                                     Eigen::Vector3d(c.x(), c.y(), thin),
                                     Eigen::Vector3d(half, half, thin), kPit));
        continue;
      }
      if (!FreeCell(kind)) continue;
      // The training-goal region's part of this cell.
      Eigen::Vector2d lo = c - Eigen::Vector2d::Constant(half);
      Eigen::Vector2d hi = c + Eigen::Vector2d::Constant(half);
      if (spec.train_goals.kind == GoalSampling::kBox) {
        lo = lo.cwiseMax(spec.train_goals.box_low.head<2>());
        hi = hi.cwiseMin(spec.train_goals.box_high.head<2>());
      } else if (spec.train_goals.kind != GoalSampling::kFreeCells) {
        continue;
      }
      if ((hi - lo).minCoeff() <= 0.0) continue;
      const Eigen::Vector2d m = 0.5 * (lo + hi);
      scene->visuals.push_back(Box(
          "map_train_" + std::to_string(regions++), Eigen::Vector3d(m.x(), m.y(), floor_z + thin),
          Eigen::Vector3d(0.5 * (hi - lo).x(), 0.5 * (hi - lo).y(), thin), kTrainRegion));
    }
  }
  if (spec.train_goals.kind == GoalSampling::kList) {
    for (const Eigen::VectorXd& p : spec.train_goals.points) {
      scene->visuals.push_back(
          Disc("map_train_" + std::to_string(regions++),
               Eigen::Vector3f(static_cast<float>(p[0]), static_cast<float>(p[1]),
                               static_cast<float>(floor_z + thin)),
               static_cast<float>(spec.success_radius), static_cast<float>(thin), kTrainRegion));
    }
  }
}

void ApplyMapStyle(const WorldSpec& spec, RenderOptions* options) {
  if (spec.kind != WorldKind::kMaze) return;
  options->floor_within_bounds = true;
  options->grid_spacing = static_cast<float>(spec.cell_size);
  options->grid_origin = Eigen::Vector2f::Constant(static_cast<float>(spec.cell_size / 2.0));
}

Image RenderWorldPreview(const WorldSpec& spec, const PreviewOptions& options) {
  const bool maze = spec.kind == WorldKind::kMaze;
  const CameraKind camera = options.camera.value_or(maze ? CameraKind::kTop : CameraKind::kFixed);
  const bool map = maze && camera == CameraKind::kTop;
  Scene scene = WorldPreviewScene(spec);
  if (map) AddMapVisuals(spec, &scene);

  // Size: as asked, or 800 wide with the grid's aspect (top camera) or 4:3.
  RenderOptions ro;
  ro.width = options.width > 0 ? options.width : 800;
  if (options.height > 0) {
    ro.height = options.height;
  } else {
    double aspect = 4.0 / 3.0;
    if (camera == CameraKind::kTop && !scene.bounds.isEmpty() && scene.bounds.sizes().y() > 0) {
      aspect = std::clamp(static_cast<double>(scene.bounds.sizes().x() / scene.bounds.sizes().y()),
                          0.5, 3.0);
    }
    ro.height = static_cast<int>(ro.width / aspect + 0.5);
    ro.height += ro.height % 2;
  }
  ro.supersample = options.supersample;
  ro.msaa_samples = options.msaa_samples;
  if (map) ApplyMapStyle(spec, &ro);
  SceneRenderer renderer(ro);
  const float margin = options.grid_labels ? kGridLabelMargin : 0.04f;
  const Camera cam = MakeCamera(camera, scene, ro.width, ro.height, margin);

  Overlay overlay;
  if (maze) {
    overlay.caption.push_back(spec.name + "  " + std::to_string(spec.grid.cols) + "x" +
                              std::to_string(spec.grid.rows) + " cells of " +
                              FormatNumber(spec.cell_size) + " m");
  } else {
    overlay.caption.push_back(spec.name + "  arm task");
  }
  // Every picture from above carries the legend, as the top camera of `brhpo render` does:
  // a maze's axes at the start, an arm world's at the robot's base, and the scale bar.
  if (camera == CameraKind::kTop) {
    MapLegendOptions lo;
    lo.grid_labels = options.grid_labels;
    overlay.legend = std::make_shared<const MapLegend>(MakeMapLegend(spec, lo));
  }
  if (map) {
    std::string key = "shaded: training goals";
    key += spec.eval_goals.points.size() > 1 ? "; 1, 2, ...: evaluation goals" : "";
    overlay.caption.push_back(key);
  }
  return renderer.Render(scene, cam, &overlay);
}

}  // namespace brhpo::render
