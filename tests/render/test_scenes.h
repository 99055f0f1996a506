// Hand-made scenes shared by the render tests.
#pragma once

#include "sim/scene.h"

namespace brhpo::render::testing {

// A 10 m x 10 m area on a floor at z = 0: one grey wall box at x in [2, 4], y in [-4, 4],
// 1 m high, and the goal at (-3, 3, 0.2).
inline Scene WallScene() {
  Scene scene;
  scene.floor_height = 0.0f;
  scene.bounds = Eigen::AlignedBox3f(Eigen::Vector3f(-5, -5, 0), Eigen::Vector3f(5, 5, 1));
  SceneVisual wall;
  wall.name = "wall_0";
  wall.kind = ShapeKind::kBox;
  wall.half_extents = Eigen::Vector3f(1.0f, 4.0f, 0.5f);
  wall.rgba = Eigen::Vector4f(0.6f, 0.6f, 0.65f, 1.0f);
  wall.pose.translation() = Eigen::Vector3f(3.0f, 0.0f, 0.5f);
  scene.visuals.push_back(wall);
  scene.has_goal = true;
  scene.goal = Eigen::Vector3f(-3.0f, 3.0f, 0.2f);
  scene.focus = Eigen::Vector3f(0.0f, 0.0f, 0.5f);
  return scene;
}

}  // namespace brhpo::render::testing
