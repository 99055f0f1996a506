// Cameras for the scene renderer: OpenGL view and projection matrices plus the projection of a
// world point to a pixel (used by overlays and by tests to find where something landed).
//
// Conventions: world z up. Pixels: x right, y down, (0, 0) the top-left corner of the image;
// pixel (i, j) covers [i, i + 1) x [j, j + 1), so its centre is (i + 0.5, j + 0.5).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "sim/scene.h"

namespace brhpo::render {

struct Camera {
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();  // world -> eye
  Eigen::Matrix4f projection =
      Eigen::Matrix4f::Identity();                // eye -> clip (OpenGL, NDC z in [-1, 1])
  Eigen::Vector3f eye = Eigen::Vector3f::Zero();  // camera position, world, m
  bool orthographic = false;

  // The pixel where a world point lands in a width x height image. Returns false (pixel
  // untouched) when the point is behind a perspective camera.
  bool Project(const Eigen::Vector3f& world, int width, int height, Eigen::Vector2f* pixel) const;
};

enum class CameraKind {
  kTop,     // orthographic, straight down, fitted to Scene::bounds; a map: +x right, +y down
  kFollow,  // perspective, behind and above Scene::focus (the robot)
  kFixed,   // perspective, fixed, looking at the centre of Scene::bounds (arm tasks)
};

// "top", "follow" or "fixed"; throws brhpo::Error naming `field` otherwise.
CameraKind ParseCameraKind(const std::string& text, const std::string& field = "--camera");
const char* CameraKindName(CameraKind kind);

// A perspective camera at `eye` looking at `target`. fov_y in degrees, aspect = width / height.
Camera LookAtCamera(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                    const Eigen::Vector3f& up, float fov_y_deg, float aspect, float near_m,
                    float far_m);

// Orthographic, straight down, showing the x-y extent of `bounds` plus `margin` (a fraction of
// the larger side) on each side, widened along one axis to match `aspect`. Depth covers
// bounds.z and floor_z. An empty box is treated as the unit square around the origin.
// The image is a map in the world files' convention: +x to the right, +y DOWN (a maze's row 0
// at the top, as written in its file). A right-handed z-up world seen from above has +y up, so
// this picture is that view reflected top to bottom (a robot's left and right swap); the map
// legend (map_legend.h) draws the axes so that a reader sees which way they run.
Camera TopDownCamera(const Eigen::AlignedBox3f& bounds, float floor_z, float aspect,
                     float margin = 0.04f);

struct FollowOptions {
  // m from the focus; 0 = auto (0.15 of the bounds' larger side, 1.5..8: close enough to see
  // the robot; with the elevation, steep enough to look over a maze's walls)
  float distance = 0.0f;
  float elevation_deg = 60.0f;  // above the horizon
  float azimuth_deg = -90.0f;   // direction from the focus to the camera; -90 = from -y
  float fov_y_deg = 50.0f;
};
Camera FollowCamera(const Scene& scene, float aspect, const FollowOptions& options = {});

// A fixed three-quarter view of Scene::bounds (the arm tasks' workspace).
Camera FixedCamera(const Scene& scene, float aspect);

// The camera of `kind` for `scene` in a width x height image; `top_margin` is the top camera's
// margin (TopDownCamera), unused by the others.
Camera MakeCamera(CameraKind kind, const Scene& scene, int width, int height,
                  float top_margin = 0.04f);

}  // namespace brhpo::render
