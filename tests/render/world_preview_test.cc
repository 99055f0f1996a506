// A preview of every shipped world renders, and shows the walls, the start and the goal
// where the world file puts them.
#include <gtest/gtest.h>

#include <cmath>

#include "render/camera.h"
#include "render/scene_renderer.h"
#include "render/world_scene.h"
#include "worlds/loader/world_geometry.h"
#include "worlds/loader/world_loader.h"

namespace brhpo::render {
namespace {

std::array<uint8_t, 3> At(const Image& image, const Camera& camera, const Eigen::Vector3f& p) {
  Eigen::Vector2f px;
  EXPECT_TRUE(camera.Project(p, image.width, image.height, &px));
  return image.Pixel(std::clamp(static_cast<int>(px.x()), 0, image.width - 1),
                     std::clamp(static_cast<int>(px.y()), 0, image.height - 1));
}

TEST(WorldPreview, EveryShippedWorldRenders) {
  const std::vector<std::string> files = ShippedWorldFiles();
  ASSERT_GE(files.size(), 7u);
  RenderOptions options;
  options.width = 240;
  options.height = 180;
  SceneRenderer renderer(options);
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const WorldSpec spec = LoadWorld(file);
    const Scene scene = WorldPreviewScene(spec);
    const CameraKind kind = spec.kind == WorldKind::kMaze ? CameraKind::kTop : CameraKind::kFixed;
    const Camera camera = MakeCamera(kind, scene, options.width, options.height);
    const Image image = renderer.Render(scene, camera);
    ASSERT_EQ(image.width, 240);
    // Not a blank picture.
    EXPECT_NE(std::count(image.rgb.begin(), image.rgb.end(), image.rgb[0]),
              static_cast<long>(image.rgb.size()));
    if (spec.kind != WorldKind::kMaze) continue;

    // The top of the first wall cell shows the wall colour, the start cell its yellow pad.
    const float top = static_cast<float>(spec.elevation + spec.wall_height);
    bool checked_wall = false;
    for (const StaticBox& box : StaticBoxes(spec)) {
      if (box.kind != StaticBox::Kind::kWall) continue;
      const Eigen::Vector3f c(static_cast<float>(box.center.x()),
                              static_cast<float>(box.center.y()), top);
      const auto wall = At(image, camera, c);
      const float s = ShadeFactor(Eigen::Vector3f::UnitZ());
      EXPECT_NEAR(wall[0], std::lround(0.6f * s * 255), 4);
      EXPECT_NEAR(wall[2], std::lround(0.65f * s * 255), 4);
      checked_wall = true;
      break;
    }
    EXPECT_TRUE(checked_wall);
    const auto start = At(image, camera, {0, 0, static_cast<float>(spec.elevation)});
    EXPECT_GT(start[0], start[2] + 80) << "start pad";
    EXPECT_GT(start[1], start[2] + 60) << "start pad";
    // The goal marker (green) at the first evaluation goal.
    const Eigen::VectorXd& g = spec.eval_goals.points.at(0);
    const auto goal =
        At(image, camera, {static_cast<float>(g[0]), static_cast<float>(g[1]), top + 0.5f});
    EXPECT_GT(goal[1], goal[0] + 40) << "goal marker";
    EXPECT_GT(goal[1], goal[2] + 40) << "goal marker";
  }
}

// In every shipped maze the follow camera looks over the walls: a robot-sized magenta ball on
// the start cell (the ant's torso is 0.25 m) shows whole in the middle of the picture, the walls
// around the start hide none of it.
TEST(WorldPreview, FollowCameraSeesTheRobotOverTheWalls) {
  RenderOptions options;
  options.width = 240;
  options.height = 180;
  options.draw_goal = false;
  SceneRenderer renderer(options);
  for (const std::string& file : ShippedWorldFiles()) {
    const WorldSpec spec = LoadWorld(file);
    if (spec.kind != WorldKind::kMaze) continue;
    SCOPED_TRACE(file);
    Scene scene = WorldPreviewScene(spec);
    SceneVisual ball;
    ball.name = "robot";
    ball.kind = ShapeKind::kSphere;
    ball.radius = 0.25f;
    ball.rgba = Eigen::Vector4f(0.9f, 0.1f, 0.9f, 1.0f);
    ball.pose.translation() = Eigen::Vector3f(0, 0, static_cast<float>(spec.elevation) + 0.6f);
    scene.visuals.push_back(ball);
    scene.focus = ball.pose.translation();
    const Camera camera = MakeCamera(CameraKind::kFollow, scene, options.width, options.height);
    const Image image = renderer.Render(scene, camera);
    int magenta = 0;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const auto c = image.Pixel(x, y);
        const bool m = c[0] > 2 * c[1] && c[2] > 2 * c[1];
        magenta += m;
        if (m) {
          EXPECT_TRUE(std::abs(x - 120) < 40 && std::abs(y - 90) < 40) << x << "," << y;
        }
      }
    }
    // The ball's projected disc: radius r * f / distance pixels, f the focal length in pixels.
    const float distance = (camera.eye - scene.focus).norm();
    const float f = 0.5f * options.height / std::tan(0.5f * 50.0f * 3.14159265f / 180.0f);
    const float disc = 3.14159265f * std::pow(ball.radius * f / distance, 2.0f);
    EXPECT_GT(magenta, 0.7f * disc) << "of a disc of " << disc << " px";
    EXPECT_GT(disc, 80.0f) << "the robot is too small to see";
  }
}

}  // namespace
}  // namespace brhpo::render
