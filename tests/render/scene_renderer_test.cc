// The renderer on hand-made scenes: expected colours at known pixels, every shape kind, the
// cameras, anti-aliasing settings, determinism. An OSMesa context that cannot be created
// fails these tests (the constructor throws); they never skip.
#include "render/scene_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "common/error.h"
#include "render/camera.h"
#include "render/overlay.h"
#include "tests/render/test_scenes.h"

namespace brhpo::render {
namespace {

using testing::WallScene;

// The pixel at a world point.
std::array<uint8_t, 3> At(const Image& image, const Camera& camera, const Eigen::Vector3f& p) {
  Eigen::Vector2f px;
  EXPECT_TRUE(camera.Project(p, image.width, image.height, &px));
  const int x = static_cast<int>(std::floor(px.x()));
  const int y = static_cast<int>(std::floor(px.y()));
  EXPECT_TRUE(x >= 0 && x < image.width && y >= 0 && y < image.height) << x << "," << y;
  return image.Pixel(std::clamp(x, 0, image.width - 1), std::clamp(y, 0, image.height - 1));
}

// Expected 8-bit colour of a lit face with normal n.
std::array<int, 3> Lit(const Eigen::Vector3f& rgb, const Eigen::Vector3f& n) {
  const float s = ShadeFactor(n.normalized());
  return {static_cast<int>(std::lround(rgb.x() * s * 255)),
          static_cast<int>(std::lround(rgb.y() * s * 255)),
          static_cast<int>(std::lround(rgb.z() * s * 255))};
}

void ExpectNear(const std::array<uint8_t, 3>& got, const std::array<int, 3>& want, int tol,
                const char* what) {
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(static_cast<int>(got[c]), want[c], tol)
        << what << ": channel " << c << " got (" << int(got[0]) << "," << int(got[1]) << ","
        << int(got[2]) << ") want (" << want[0] << "," << want[1] << "," << want[2] << ")";
  }
}

Trajectory LTrajectory() {
  // (-3, -3) -> (0, -3) -> (0, 3) in 60 steps, six subtasks of 10 steps.
  Trajectory t;
  t.task = "Hand";
  t.goal_dim = 2;
  t.desired_goal = Eigen::Vector2f(-3, 3);
  t.success = true;
  for (int i = 0; i <= 60; ++i) {
    const float u = static_cast<float>(i) / 60.0f;
    Eigen::Vector2f p = u < 1.0f / 3.0f ? Eigen::Vector2f(-3 + 9 * u, -3)
                                        : Eigen::Vector2f(0, -3 + 9 * (u - 1.0f / 3.0f));
    t.achieved.push_back(p);
  }
  for (int k = 0; k < 6; ++k) {
    SubtaskRecord s;
    s.start_step = 10 * k;
    s.end_step = 10 * k + 10;
    // 1.2 m beside the path (below the first leg, right of the second), so that the triangles'
    // anti-aliased edges keep clear of the pixels probed on the path and the floor.
    const Eigen::Vector2f beside =
        s.end_step <= 20 ? Eigen::Vector2f(0.0f, -1.2f) : Eigen::Vector2f(1.2f, 0.0f);
    s.subgoal = t.achieved[static_cast<size_t>(s.end_step)] + beside;
    s.reachability = 0.5f;
    t.subtasks.push_back(s);
  }
  return t;
}

RenderOptions SmallOptions() {
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.grid_spacing = 1.0f;
  o.goal_radius = 0.5f;
  return o;
}

TEST(SceneRenderer, CreatesAnOpenGlCoreContextOnOsMesa) {
  SceneRenderer renderer(SmallOptions());
  EXPECT_FALSE(renderer.gl_renderer().empty());
  EXPECT_NE(renderer.gl_version().find("Core"), std::string::npos) << renderer.gl_version();
}

TEST(SceneRenderer, KnownSceneHasExpectedColoursAtKnownPixels) {
  const RenderOptions options = SmallOptions();
  SceneRenderer renderer(options);
  const Scene scene = WallScene();
  const Trajectory traj = LTrajectory();
  Overlay overlay = TrajectoryOverlay(traj, -1, 0.05f);
  overlay.line_width = 5.0f;
  const Camera camera = MakeCamera(CameraKind::kTop, scene, options.width, options.height);
  const Image image = renderer.Render(scene, camera, &overlay);
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  ASSERT_EQ(image.rgb.size(), 320u * 240u * 3u);

  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  // The wall's top face, the floor in the middle of a grid cell, the goal sphere's top.
  ExpectNear(At(image, camera, {3.0f, 1.5f, 1.0f}), Lit({0.6f, 0.6f, 0.65f}, up), 3, "wall");
  ExpectNear(At(image, camera, {-1.5f, 0.5f, 0.0f}), Lit(options.floor_color, up), 3, "floor");
  ExpectNear(At(image, camera, {-3.0f, 3.0f, 0.7f}), Lit(options.goal_color.head<3>(), up), 10,
             "goal");
  // Grid line on the floor: darker than the middle of a cell.
  const auto line = At(image, camera, {-1.5f, 0.0f, 0.0f});
  const auto cell = At(image, camera, {-1.5f, 0.5f, 0.0f});
  EXPECT_LT(line[0] + 10, cell[0]) << "no grid line at y = 0";
  // The trajectory: pure red where it starts, pure blue where it ends, purple in between.
  ExpectNear(At(image, camera, {-3.0f, -3.0f, 0.05f}), {255, 0, 0}, 12, "start");
  ExpectNear(At(image, camera, {0.0f, 3.0f, 0.05f}), {0, 0, 255}, 12, "end");
  // (0, 0) is reached at step 40 of 60.
  const Eigen::Vector3f mid = TimeColor(40.0f / 60.0f) * 255.0f;
  ExpectNear(At(image, camera, {0.0f, 0.0f, 0.05f}), {int(mid.x()), int(mid.y()), int(mid.z())}, 14,
             "middle");
  // Subgoal triangles sit at the absolute subgoals in the colour of their stretch.
  for (const SubtaskRecord& s : traj.subtasks) {
    const Eigen::Vector3f c = TimeColor(0.5f * (s.start_step + s.end_step) / 60.0f) * 255.0f;
    const Eigen::Vector3f p(s.subgoal.x(), s.subgoal.y(), 0.05f);
    ExpectNear(At(image, camera, p), {int(c.x()), int(c.y()), int(c.z())}, 14, "subgoal");
  }
  // The caption band darkens the top-left corner.
  const auto corner = image.Pixel(1, 1);
  EXPECT_LT(corner[0], 120);
}

TEST(SceneRenderer, DrawsEveryShapeKindWithItsColour) {
  RenderOptions options = SmallOptions();
  options.draw_goal = false;
  SceneRenderer renderer(options);
  Scene scene;
  scene.bounds = Eigen::AlignedBox3f(Eigen::Vector3f(-5, -5, 0), Eigen::Vector3f(5, 5, 1));
  auto add = [&](ShapeKind kind, Eigen::Vector3f at, Eigen::Vector3f rgb) {
    SceneVisual v;
    v.kind = kind;
    v.name = "v" + std::to_string(scene.visuals.size());
    v.half_extents = Eigen::Vector3f(0.6f, 0.6f, 0.4f);
    v.radius = 0.6f;
    v.half_length = 0.3f;
    v.rgba << rgb, 1.0f;
    v.pose.translation() = at;
    scene.visuals.push_back(v);
    return &scene.visuals.back();
  };
  add(ShapeKind::kBox, {-3, 3, 0.4f}, {0.9f, 0.1f, 0.1f});
  add(ShapeKind::kSphere, {0, 3, 0.6f}, {0.1f, 0.9f, 0.1f});
  add(ShapeKind::kCylinder, {3, 3, 0.3f}, {0.1f, 0.1f, 0.9f});
  add(ShapeKind::kCapsule, {-3, -3, 0.9f}, {0.9f, 0.9f, 0.1f});
  // A square of two triangles, no normals (flat shading), wound counter-clockwise from above.
  auto mesh = std::make_shared<SceneMesh>();
  mesh->vertices = {{-0.7f, -0.7f, 0}, {0.7f, -0.7f, 0}, {0.7f, 0.7f, 0}, {-0.7f, 0.7f, 0}};
  mesh->indices = {0, 1, 2, 0, 2, 3};
  SceneVisual* m = add(ShapeKind::kMesh, {3, -3, 0.5f}, {0.9f, 0.1f, 0.9f});
  m->mesh = mesh;
  const Camera camera = MakeCamera(CameraKind::kTop, scene, options.width, options.height);
  const Image image = renderer.Render(scene, camera);
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  ExpectNear(At(image, camera, {-3, 3, 1}), Lit({0.9f, 0.1f, 0.1f}, up), 3, "box");
  ExpectNear(At(image, camera, {0, 3, 1}), Lit({0.1f, 0.9f, 0.1f}, up), 6, "sphere");
  ExpectNear(At(image, camera, {3, 3, 1}), Lit({0.1f, 0.1f, 0.9f}, up), 3, "cylinder");
  ExpectNear(At(image, camera, {-3, -3, 1}), Lit({0.9f, 0.9f, 0.1f}, up), 6, "capsule");
  ExpectNear(At(image, camera, {3, -3, 1}), Lit({0.9f, 0.1f, 0.9f}, up), 3, "mesh");
  // A capsule lying along x reaches past its cylinder by its radius (the caps).
  Scene lying;
  lying.bounds = scene.bounds;
  SceneVisual* c = nullptr;
  {
    SceneVisual v;
    v.kind = ShapeKind::kCapsule;
    v.radius = 0.5f;
    v.half_length = 1.0f;
    v.rgba = Eigen::Vector4f(0.9f, 0.9f, 0.1f, 1.0f);
    v.pose.linear() = Eigen::AngleAxisf(1.5707963f, Eigen::Vector3f::UnitY()).toRotationMatrix();
    v.pose.translation() = Eigen::Vector3f(0, 0, 0.5f);
    lying.visuals.push_back(v);
    c = &lying.visuals.back();
  }
  ASSERT_NE(c, nullptr);
  const Image side = renderer.Render(lying, camera);
  const auto cap = At(side, camera, {1.3f, 0.0f, 1.0f});   // inside the cap
  const auto past = At(side, camera, {1.7f, 0.0f, 1.0f});  // beyond it: floor
  EXPECT_GT(cap[1], 2 * cap[2]);
  EXPECT_LT(past[1], past[2] + 30);
}

TEST(SceneRenderer, TwoRendersAreIdentical) {
  const RenderOptions options = SmallOptions();
  const Scene scene = WallScene();
  const Overlay overlay = TrajectoryOverlay(LTrajectory(), -1, 0.05f);
  const Camera camera = MakeCamera(CameraKind::kTop, scene, options.width, options.height);
  SceneRenderer a(options);
  const Image first = a.Render(scene, camera, &overlay);
  const Image second = a.Render(scene, camera, &overlay);
  SceneRenderer b(options);
  const Image third = b.Render(scene, camera, &overlay);
  EXPECT_EQ(first.rgb, second.rgb);
  EXPECT_EQ(first.rgb, third.rgb);
  // And the render is not trivially constant.
  EXPECT_NE(std::count(first.rgb.begin(), first.rgb.end(), first.rgb[0]),
            static_cast<long>(first.rgb.size()));
}

TEST(SceneRenderer, SupersamplingAndNoMsaaKeepTheOutputSizeAndColours) {
  const Scene scene = WallScene();
  for (auto [samples, ss] : {std::pair{1, 1}, std::pair{1, 2}, std::pair{4, 2}}) {
    RenderOptions options = SmallOptions();
    options.msaa_samples = samples;
    options.supersample = ss;
    SceneRenderer renderer(options);
    const Camera camera = MakeCamera(CameraKind::kTop, scene, options.width, options.height);
    const Image image = renderer.Render(scene, camera);
    ASSERT_EQ(image.width, 320);
    ASSERT_EQ(image.height, 240);
    ExpectNear(At(image, camera, {3.0f, 1.5f, 1.0f}),
               Lit({0.6f, 0.6f, 0.65f}, Eigen::Vector3f::UnitZ()), 3, "wall");
  }
}

TEST(SceneRenderer, AntiAliasingSoftensEdges) {
  // Count distinct grey levels in a picture of a tilted wall: aliased, only background and wall.
  const Scene scene = WallScene();
  auto levels = [&](int samples) {
    RenderOptions options = SmallOptions();
    options.msaa_samples = samples;
    options.draw_floor = false;
    options.draw_goal = false;
    SceneRenderer renderer(options);
    Scene rotated = scene;
    rotated.visuals[0].pose.linear() =
        Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitZ()).toRotationMatrix();
    const Camera camera = MakeCamera(CameraKind::kTop, rotated, options.width, options.height);
    const Image image = renderer.Render(rotated, camera);
    std::set<int> values;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) values.insert(image.Pixel(x, y)[0]);
    }
    return values.size();
  };
  EXPECT_EQ(levels(1), 2u);
  EXPECT_GE(levels(4), 5u);
}

// Without multisampling, overlay lines still have soft edges: a black diagonal over a plain
// floor shows many grey levels, not two.
TEST(SceneRenderer, OverlayEdgesAreAntiAliasedWithoutMsaa) {
  RenderOptions options = SmallOptions();
  options.msaa_samples = 1;
  options.draw_goal = false;
  options.grid_spacing = 100.0f;  // no grid lines in view
  SceneRenderer renderer(options);
  Scene scene = WallScene();
  scene.visuals.clear();
  Overlay overlay;
  for (int i = 0; i <= 20; ++i) {
    const float u = -4.0f + 0.4f * static_cast<float>(i);
    overlay.path.push_back(Eigen::Vector3f(u, 0.6f * u, 0.05f));
    overlay.path_colors.push_back(Eigen::Vector3f::Zero());
  }
  overlay.line_width = 4.0f;
  const Camera camera = MakeCamera(CameraKind::kTop, scene, options.width, options.height);
  const Image image = renderer.Render(scene, camera, &overlay);
  std::set<int> values;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) values.insert(image.Pixel(x, y)[0]);
  }
  EXPECT_GE(values.size(), 12u);
  ExpectNear(At(image, camera, {2.0f, 1.2f, 0.05f}), {0, 0, 0}, 8, "line centre");
}

// The path's geometry kept between frames (a video's growing path) gives the same pictures as
// rebuilding it every frame, also when the next frame draws another trajectory.
TEST(SceneRenderer, KeptPathGeometryGivesTheSamePicturesAsRebuilding) {
  RenderOptions cached = SmallOptions();
  RenderOptions rebuilt = cached;
  rebuilt.cache_path = false;
  SceneRenderer a(cached), b(rebuilt);
  const Scene scene = WallScene();
  const Camera camera = MakeCamera(CameraKind::kTop, scene, cached.width, cached.height);
  const Trajectory l = LTrajectory();
  Trajectory other = l;
  for (Eigen::VectorXf& p : other.achieved) p = -p;
  for (int t : {0, 1, 2, 10, 30, 31, 60, 20, -1}) {
    for (const Trajectory* traj : std::initializer_list<const Trajectory*>{&l, &other}) {
      const Overlay overlay = TrajectoryOverlay(*traj, t, 0.05f);
      EXPECT_EQ(a.Render(scene, camera, &overlay).rgb, b.Render(scene, camera, &overlay).rgb)
          << "step " << t;
    }
  }
  // Frames of one growing path, as a video draws them.
  for (int t = 0; t <= 60; t += 3) {
    const Overlay overlay = TrajectoryOverlay(l, t, 0.05f);
    ASSERT_EQ(a.Render(scene, camera, &overlay).rgb, b.Render(scene, camera, &overlay).rgb)
        << "step " << t;
  }
}

// Drawing what stayed the same from the static layer gives the same pictures as drawing
// everything: while a ball moves over the wall scene, when the wall changes colour, when the
// number of visuals changes, and when the camera moves; with and without multisampling.
TEST(SceneRenderer, StaticLayerGivesTheSamePicturesAsDrawingEverything) {
  for (int samples : {1, 4}) {
    RenderOptions layered = SmallOptions();
    layered.msaa_samples = samples;
    RenderOptions plain = layered;
    plain.cache_static = false;
    SceneRenderer a(layered), b(plain);
    Scene scene = WallScene();
    SceneVisual ball;
    ball.name = "ball";
    ball.kind = ShapeKind::kSphere;
    ball.radius = 0.6f;
    ball.rgba = Eigen::Vector4f(0.9f, 0.1f, 0.9f, 1.0f);
    scene.visuals.push_back(ball);
    const Overlay overlay = TrajectoryOverlay(LTrajectory(), 30, 0.05f);
    for (int frame = 0; frame < 12; ++frame) {
      Scene s = scene;
      s.visuals[1].pose.translation() = Eigen::Vector3f(-4.0f + 0.7f * frame, 0.5f, 0.6f);
      if (frame >= 6) s.visuals[0].rgba = Eigen::Vector4f(0.3f, 0.5f, 0.9f, 1.0f);
      if (frame == 8) s.visuals.push_back(s.visuals[0]);
      Camera camera = MakeCamera(CameraKind::kTop, s, layered.width, layered.height);
      if (frame >= 10) camera = MakeCamera(CameraKind::kFollow, s, layered.width, layered.height);
      ASSERT_EQ(a.Render(s, camera, &overlay).rgb, b.Render(s, camera, &overlay).rgb)
          << "frame " << frame << ", " << samples << " samples";
    }
  }
}

TEST(SceneRenderer, FollowAndFixedCamerasLookAtTheirTargets) {
  RenderOptions options = SmallOptions();
  options.draw_goal = false;
  SceneRenderer renderer(options);
  Scene scene = WallScene();
  SceneVisual ball;
  ball.name = "robot";
  ball.kind = ShapeKind::kSphere;
  ball.radius = 0.5f;
  ball.rgba = Eigen::Vector4f(0.9f, 0.1f, 0.9f, 1.0f);
  ball.pose.translation() = Eigen::Vector3f(-2.0f, -1.0f, 0.5f);
  scene.visuals.push_back(ball);
  scene.focus = ball.pose.translation();
  for (CameraKind kind : {CameraKind::kFollow, CameraKind::kFixed}) {
    Scene s = scene;
    if (kind == CameraKind::kFixed) {
      s.visuals.back().pose.translation() = s.bounds.center();
      s.visuals.back().radius = 0.8f;
    }
    const Camera camera = MakeCamera(kind, s, options.width, options.height);
    EXPECT_FALSE(camera.orthographic);
    const Image image = renderer.Render(s, camera);
    const auto c = image.Pixel(160, 120);
    EXPECT_GT(c[0], 2 * c[1]) << CameraKindName(kind);
    EXPECT_GT(c[2], 2 * c[1]) << CameraKindName(kind);
  }
}

TEST(Camera, TopDownCentresTheBoundsAndPutsYDown) {
  const Scene scene = WallScene();
  const Camera camera = MakeCamera(CameraKind::kTop, scene, 320, 240);
  Eigen::Vector2f centre, plus_y, east;
  ASSERT_TRUE(camera.Project({0, 0, 0}, 320, 240, &centre));
  ASSERT_TRUE(camera.Project({0, 1, 0}, 320, 240, &plus_y));
  ASSERT_TRUE(camera.Project({1, 0, 0}, 320, 240, &east));
  EXPECT_NEAR(centre.x(), 160.0f, 1e-3f);
  EXPECT_NEAR(centre.y(), 120.0f, 1e-3f);
  // A map in the world files' convention: +y runs down the picture as it runs down the file.
  EXPECT_GT(plus_y.y(), centre.y());
  EXPECT_GT(east.x(), centre.x());                                     // +x is right
  EXPECT_NEAR(plus_y.y() - centre.y(), east.x() - centre.x(), 1e-3f);  // square pixels
  EXPECT_THROW(ParseCameraKind("sideways"), Error);
  EXPECT_EQ(ParseCameraKind("follow"), CameraKind::kFollow);
}

TEST(SceneRenderer, RefusesBadOptions) {
  RenderOptions options;
  options.width = 0;
  EXPECT_THROW(SceneRenderer{options}, Error);
  options = RenderOptions{};
  options.supersample = 0;
  EXPECT_THROW(SceneRenderer{options}, Error);
}

TEST(SceneRenderer, RefusesAMeshVisualWithoutMeshData) {
  SceneRenderer renderer(SmallOptions());
  Scene scene = WallScene();
  scene.visuals[0].kind = ShapeKind::kMesh;
  const Camera camera = MakeCamera(CameraKind::kTop, scene, 320, 240);
  EXPECT_THROW(renderer.Render(scene, camera), Error);
}

// A caption too wide for the picture even when drawn smaller is broken into lines: on a black
// picture 160 px wide, every pixel of white text lies left of the last 6 columns (the band's
// margin), and the text runs over more than one line (its ink is taller than one line).
TEST(DrawCaption, WrapsACaptionWiderThanThePicture) {
  Image image(160, 120);
  DrawCaption({"AntMazeSmall  step 500/500  success no  mean R 0.93"}, &image);
  int rightmost = -1, top = image.height, bottom = -1, ink = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.Pixel(x, y)[0] < 128) continue;
      ++ink;
      rightmost = std::max(rightmost, x);
      top = std::min(top, y);
      bottom = std::max(bottom, y);
    }
  }
  ASSERT_GT(ink, 100);
  EXPECT_LT(rightmost, image.width - 6);
  EXPECT_GT(rightmost, image.width / 2);
  // One line at this size is about 10 px of ink (cap height plus descender).
  EXPECT_GT(bottom - top, 20) << "one line only: " << top << ".." << bottom;
  // A caption that fits is drawn as before: one line, at its natural size.
  Image wide(640, 120);
  DrawCaption({"AntMazeSmall  step 500/500"}, &wide);
  int wide_bottom = -1;
  for (int y = 0; y < wide.height; ++y) {
    for (int x = 0; x < wide.width; ++x) {
      if (wide.Pixel(x, y)[0] >= 128) wide_bottom = std::max(wide_bottom, y);
    }
  }
  EXPECT_GT(wide_bottom, 0);
  EXPECT_LT(wide_bottom, 20);
}

}  // namespace
}  // namespace brhpo::render
