// A scene snapshot: the shape, pose and colour of every visual, as plain data.
//
// sim produces it from a Bullet world (or from a WorldSpec without physics); render draws it.
// Conventions: SI units, z up; cylinders and capsules lie along their local z axis.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace brhpo {

// An indexed triangle mesh in its own frame (already scaled).
struct SceneMesh {
  std::vector<Eigen::Vector3f> vertices;  // (n)
  std::vector<Eigen::Vector3f> normals;   // (n) per-vertex, or empty (flat shading)
  std::vector<uint32_t> indices;          // (3 * triangles)
};

enum class ShapeKind { kBox, kSphere, kCylinder, kCapsule, kMesh };

struct SceneVisual {
  std::string name;  // e.g. "ant/torso" or "wall_3"
  ShapeKind kind = ShapeKind::kBox;
  Eigen::Vector3f half_extents{0.5f, 0.5f, 0.5f};  // box, m
  float radius = 0.0f;                             // sphere, cylinder, capsule, m
  float half_length = 0.0f;               // cylinder; capsule's cylindrical part; m (along local z)
  std::shared_ptr<const SceneMesh> mesh;  // kMesh only
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.7f, 1.0f};
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();  // world from shape
};

struct Scene {
  std::vector<SceneVisual> visuals;
  float floor_height = 0.0f;   // z of the ground plane, m
  Eigen::AlignedBox3f bounds;  // region of interest (the maze or the arm's workspace)
  bool has_goal = false;
  Eigen::Vector3f goal = Eigen::Vector3f::Zero();   // task goal marker position, m
  Eigen::Vector3f focus = Eigen::Vector3f::Zero();  // what a following camera looks at (robot)
};

}  // namespace brhpo
