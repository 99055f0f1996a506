// SceneRenderer: draws a Scene (boxes, spheres, cylinders, capsules, triangle meshes) with
// simple lighting into an offscreen OSMesa OpenGL context, with a gridded floor, the goal
// marker and an optional Overlay, and returns the picture as an Image.
//
// Headless and deterministic: the same scene, camera and options give the same bytes. Needs
// Mesa's OSMesa (llvmpipe); construction throws brhpo::Error when no context can be made.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "render/camera.h"
#include "render/image.h"
#include "render/overlay.h"
#include "sim/scene.h"

namespace brhpo::render {

// What SceneRenderer accepts (it throws brhpo::Error naming the field otherwise), for the
// commands' own checks of their flags: sides of 1..kMaxImageSide px (image.h),
// 1..kMaxMsaaSamples samples per pixel, supersampling 1..kMaxSupersample.
inline constexpr int kMaxMsaaSamples = 64;
inline constexpr int kMaxSupersample = 8;

struct RenderOptions {
  int width = 640;   // output size, px (1..kMaxImageSide)
  int height = 480;  // px
  // Anti-aliasing: a multisample framebuffer of this many samples (1 = off) and/or rendering
  // at supersample x the size and averaging down (1 = off). Both may be combined. Overlays
  // (paths, subgoals, legend) are anti-aliased analytically either way; a top-down map's
  // walls are axis-aligned, so 1 sample is the video default (DefaultMsaa).
  int msaa_samples = 1;
  int supersample = 1;
  Eigen::Vector3f background{0.93f, 0.94f, 0.96f};  // RGB [0, 1], where nothing is drawn
  bool draw_floor = true;
  Eigen::Vector3f floor_color{0.86f, 0.85f, 0.82f};  // RGB [0, 1]
  Eigen::Vector3f grid_color{0.66f, 0.66f, 0.64f};   // RGB [0, 1]
  float grid_spacing = 0.0f;  // m between grid lines; 0 = auto (a round number, ~30 lines)
  Eigen::Vector2f grid_origin{0.0f, 0.0f};  // m, (x, y) a grid line of each direction crosses
  // Draw the floor only under Scene::bounds (x-y), the background elsewhere: top-down maps,
  // where the outside of the maze should not look like floor.
  bool floor_within_bounds = false;
  bool draw_goal = true;  // a sphere at Scene::goal when Scene::has_goal
  Eigen::Vector4f goal_color{0.10f, 0.78f, 0.22f, 1.0f};  // RGBA [0, 1]
  float goal_radius = 0.0f;  // m; 0 = auto (2 % of the bounds' larger side, at least 0.03)
  // Keep the trajectory's geometry between frames and add only the new points when a frame's
  // path extends the last one (same points, colours, camera): a video's frames. false = rebuild
  // it every frame (the benchmark's comparator); the picture is the same either way.
  bool cache_path = true;
  // Draw the floor, the goal marker and the opaque visuals that did not change since the
  // previous frame once, into a static layer, and copy it into the following frames before
  // drawing what moved (a video's walls and floor under a walking robot). false = draw
  // everything every frame (the benchmark's comparator). The pictures are the same either way.
  bool cache_static = true;
};

// The multisample count videos use by default: 1 for the top camera (axis-aligned walls,
// analytically smoothed overlays; 3x the frame rate of 4 samples), 4 for the perspective
// cameras, where slanted edges would show their steps.
int DefaultMsaa(CameraKind camera);

// The lighting model, exposed so tests can predict colours: a face with unit normal n and
// colour c is drawn as c * (kAmbient + (1 - kAmbient) * max(0, n . LightDirection())).
inline constexpr float kAmbient = 0.35f;
Eigen::Vector3f LightDirection();  // unit, towards the light
// The shade factor above for a normal (world frame, unit).
float ShadeFactor(const Eigen::Vector3f& normal);

class SceneRenderer {
 public:
  // Creates the OSMesa context, shaders and buffers. Throws brhpo::Error on bad options or
  // when OSMesa cannot give an OpenGL 3.3 core context.
  explicit SceneRenderer(const RenderOptions& options = {});
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Draws scene, goal marker and overlay (may be null) through camera into *out (resized to
  // options().width x height). Meshes are uploaded once per SceneMesh object and cached.
  void Render(const Scene& scene, const Camera& camera, const Overlay* overlay, Image* out);
  Image Render(const Scene& scene, const Camera& camera, const Overlay* overlay = nullptr);

  const RenderOptions& options() const { return options_; }
  // The OpenGL driver, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)", and version string.
  const std::string& gl_renderer() const;
  const std::string& gl_version() const;

 private:
  struct Impl;
  RenderOptions options_;
  std::unique_ptr<Impl> impl_;
};

// Burns caption lines into an image (top-left, or bottom-left with `bottom`; white text on a
// dark band); used by the renderer for Overlay::caption and by plots. Lines are drawn in order,
// one per row. Text that would be wider than the picture (less 6 px margins) is drawn smaller,
// down to 0.75 of its size, and what still does not fit is broken into more lines, between the
// fields (two spaces) first, then between words; only a single word wider than the picture is
// cut off at its right edge.
void DrawCaption(const std::vector<std::string>& lines, Image* image, bool bottom = false);

}  // namespace brhpo::render
