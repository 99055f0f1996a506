#include "render/camera.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace brhpo::render {
namespace {

constexpr float kPi = 3.14159265358979f;

Eigen::Matrix4f LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                       const Eigen::Vector3f& up) {
  const Eigen::Vector3f f = (target - eye).normalized();
  Eigen::Vector3f s = f.cross(up);
  if (s.norm() < 1e-6f) s = f.cross(Eigen::Vector3f::UnitY());  // looking along `up`
  s.normalize();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::AlignedBox3f NonEmpty(const Eigen::AlignedBox3f& box) {
  if (box.isEmpty())
    return Eigen::AlignedBox3f(Eigen::Vector3f(-1, -1, 0), Eigen::Vector3f(1, 1, 1));
  return box;
}

}  // namespace

bool Camera::Project(const Eigen::Vector3f& world, int width, int height,
                     Eigen::Vector2f* pixel) const {
  const Eigen::Vector4f clip = projection * view * world.homogeneous();
  if (clip.w() <= 1e-6f) return false;
  const float ndc_x = clip.x() / clip.w();
  const float ndc_y = clip.y() / clip.w();
  *pixel = Eigen::Vector2f((ndc_x + 1.0f) * 0.5f * width, (1.0f - ndc_y) * 0.5f * height);
  return true;
}

CameraKind ParseCameraKind(const std::string& text, const std::string& field) {
  if (text == "top") return CameraKind::kTop;
  if (text == "follow") return CameraKind::kFollow;
  if (text == "fixed") return CameraKind::kFixed;
  throw Error(Location{"", 0, 0, field},
              "unknown camera '" + text + "' (expected one of top, follow, fixed)");
}

const char* CameraKindName(CameraKind kind) {
  switch (kind) {
    case CameraKind::kTop:
      return "top";
    case CameraKind::kFollow:
      return "follow";
    case CameraKind::kFixed:
      return "fixed";
  }
  return "?";
}

Camera LookAtCamera(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                    const Eigen::Vector3f& up, float fov_y_deg, float aspect, float near_m,
                    float far_m) {
  Camera camera;
  camera.eye = eye;
  camera.view = LookAt(eye, target, up);
  const float f = 1.0f / std::tan(fov_y_deg * kPi / 360.0f);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = f / aspect;
  p(1, 1) = f;
  p(2, 2) = (far_m + near_m) / (near_m - far_m);
  p(2, 3) = 2.0f * far_m * near_m / (near_m - far_m);
  p(3, 2) = -1.0f;
  camera.projection = p;
  return camera;
}

Camera TopDownCamera(const Eigen::AlignedBox3f& bounds_in, float floor_z, float aspect,
                     float margin) {
  const Eigen::AlignedBox3f bounds = NonEmpty(bounds_in);
  const Eigen::Vector3f c = bounds.center();
  float hx = 0.5f * bounds.sizes().x();
  float hy = 0.5f * bounds.sizes().y();
  const float pad = margin * 2.0f * std::max(hx, hy);
  hx += pad;
  hy += pad;
  if (hx < 1e-3f) hx = 1e-3f;
  if (hy < 1e-3f) hy = 1e-3f;
  // Widen one axis so that the picture keeps its aspect ratio.
  if (hx / hy > aspect) {
    hy = hx / aspect;
  } else {
    hx = hy * aspect;
  }
  const float top = std::max(bounds.max().z(), floor_z) + 1.0f;
  const float bottom = std::min(bounds.min().z(), floor_z) - 1.0f;
  Camera camera;
  camera.orthographic = true;
  camera.eye = Eigen::Vector3f(c.x(), c.y(), top);
  camera.view = LookAt(camera.eye, Eigen::Vector3f(c.x(), c.y(), bottom), Eigen::Vector3f::UnitY());
  const float near_m = 0.0f;
  const float far_m = top - bottom;
  // The picture is a map in the world files' convention (worlds/README.md): x to the right and
  // y DOWN, so that row 0 of a layout is at the top, as in the file. Seen from above, a
  // right-handed world with z up has y pointing up, so this is the view from above reflected
  // in its horizontal axis: the negative scale on NDC y. Nothing in the renderer culls faces,
  // so the reversed winding changes nothing else; lighting is computed in the world frame.
  Eigen::Matrix4f p = Eigen::Matrix4f::Identity();
  p(0, 0) = 1.0f / hx;
  p(1, 1) = -1.0f / hy;
  p(2, 2) = -2.0f / (far_m - near_m);
  p(2, 3) = -(far_m + near_m) / (far_m - near_m);
  camera.projection = p;
  return camera;
}

Camera FollowCamera(const Scene& scene, float aspect, const FollowOptions& options) {
  const Eigen::AlignedBox3f bounds = NonEmpty(scene.bounds);
  float distance = options.distance;
  if (distance <= 0.0f) {
    distance = std::clamp(0.15f * bounds.sizes().head<2>().maxCoeff(), 1.5f, 8.0f);
  }
  const float el = options.elevation_deg * kPi / 180.0f;
  const float az = options.azimuth_deg * kPi / 180.0f;
  const Eigen::Vector3f dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3f eye = scene.focus + distance * dir;
  const float far_m = distance + 4.0f * bounds.sizes().norm() + 50.0f;
  return LookAtCamera(eye, scene.focus, Eigen::Vector3f::UnitZ(), options.fov_y_deg, aspect, 0.05f,
                      far_m);
}

Camera FixedCamera(const Scene& scene, float aspect) {
  const Eigen::AlignedBox3f bounds = NonEmpty(scene.bounds);
  const Eigen::Vector3f c = bounds.center();
  const float radius = std::max(0.5f * bounds.sizes().norm(), 0.1f);
  const Eigen::Vector3f dir = Eigen::Vector3f(0.9f, -1.4f, 1.0f).normalized();
  const float fov = 45.0f;
  const float distance = radius / std::sin(0.5f * fov * kPi / 180.0f) * 1.05f;
  return LookAtCamera(c + distance * dir, c, Eigen::Vector3f::UnitZ(), fov, aspect, 0.01f,
                      distance + 4.0f * radius + 10.0f);
}

Camera MakeCamera(CameraKind kind, const Scene& scene, int width, int height, float top_margin) {
  const float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
  switch (kind) {
    case CameraKind::kTop:
      return TopDownCamera(scene.bounds, scene.floor_height, aspect, top_margin);
    case CameraKind::kFollow:
      return FollowCamera(scene, aspect);
    case CameraKind::kFixed:
      return FixedCamera(scene, aspect);
  }
  return TopDownCamera(scene.bounds, scene.floor_height, aspect, top_margin);
}

}  // namespace brhpo::render
