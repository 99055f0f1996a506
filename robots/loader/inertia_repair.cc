#include "robots/loader/inertia_repair.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>

namespace brhpo {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One solid of uniform density: its volume and its inertia per unit mass about its own centre,
// in the frame `frame` (link from the solid's centre frame).
struct Solid {
  double volume = 0.0;
  Eigen::Matrix3d unit_inertia = Eigen::Matrix3d::Zero();  // kg m^2 per kg
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  std::string kind;
};

Eigen::Matrix3d BoxUnitInertia(const Eigen::Vector3d& s) {
  return Eigen::Vector3d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                         s.x() * s.x() + s.y() * s.y())
             .asDiagonal() *
         (1.0 / 12.0);
}

// The solid of one collision shape, or volume 0 when it has none (an unloaded or flat mesh).
Solid SolidOf(const Collision& c) {
  Solid s;
  s.frame = c.origin;
  const Geometry& g = c.geometry;
  const double r = g.radius, l = g.length;
  switch (g.type) {
    case GeometryType::kBox:
      s.kind = "box";
      s.volume = g.size.prod();
      s.unit_inertia = BoxUnitInertia(g.size);
      break;
    case GeometryType::kSphere:
      s.kind = "sphere";
      s.volume = 4.0 / 3.0 * kPi * r * r * r;
      s.unit_inertia = Eigen::Matrix3d::Identity() * (0.4 * r * r);
      break;
    case GeometryType::kCylinder:
      s.kind = "cylinder";
      s.volume = kPi * r * r * l;
      s.unit_inertia =
          Eigen::Vector3d((3 * r * r + l * l) / 12, (3 * r * r + l * l) / 12, r * r / 2)
              .asDiagonal();
      break;
    case GeometryType::kCapsule: {
      // A cylinder of length l and two hemispheres (each about the capsule's centre).
      s.kind = "capsule";
      const double vc = kPi * r * r * l, vs = 4.0 / 3.0 * kPi * r * r * r;
      s.volume = vc + vs;
      const double mc = vc / s.volume, ms = vs / s.volume;  // mass fractions
      const double izz = mc * r * r / 2 + ms * 0.4 * r * r;
      const double ixx =
          mc * (l * l / 12 + r * r / 4) + ms * (0.4 * r * r + l * l / 4 + 3.0 * l * r / 8);
      s.unit_inertia = Eigen::Vector3d(ixx, ixx, izz).asDiagonal();
      break;
    }
    case GeometryType::kMesh: {
      s.kind = "mesh (as its bounding box)";
      if (!g.mesh || g.mesh->vertices.empty()) break;
      Eigen::AlignedBox3d box;
      for (const Eigen::Vector3d& v : g.mesh->vertices) box.extend(v);
      const Eigen::Vector3d size = box.sizes();
      s.volume = size.prod();
      s.unit_inertia = BoxUnitInertia(size);
      s.frame = c.origin * Eigen::Translation3d(box.center());
      break;
    }
  }
  return s;
}

}  // namespace

InertiaProblem ClassifyInertia(const Eigen::Matrix3d& inertia, Eigen::Vector3d* eigenvalues) {
  const Eigen::Vector3d eig =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia, Eigen::EigenvaluesOnly).eigenvalues();
  if (eigenvalues != nullptr) *eigenvalues = eig;
  const double largest = eig.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) return InertiaProblem::kZero;
  if (eig[0] < -kNearSingularRatio * largest) return InertiaProblem::kNotPositive;
  if (eig[0] <= kNearSingularRatio * largest) return InertiaProblem::kNearSingular;
  return InertiaProblem::kNone;
}

InertiaEstimate EstimateInertia(double mass, const Eigen::Isometry3d& link_from_com,
                                const std::vector<Collision>& collisions) {
  std::vector<Solid> solids;
  double volume = 0.0;
  std::map<std::string, int> counts;
  for (const Collision& c : collisions) {
    Solid s = SolidOf(c);
    if (!(s.volume > 0.0) || !std::isfinite(s.volume)) continue;
    volume += s.volume;
    ++counts[s.kind];
    solids.push_back(std::move(s));
  }
  InertiaEstimate out;
  if (solids.empty()) {
    out.inertia =
        Eigen::Matrix3d::Identity() * (mass * kFallbackGyrationRadius * kFallbackGyrationRadius);
    out.method = "a diagonal m * (0.01 m)^2 (no collision shape to compute it from)";
    return out;
  }
  // Each solid's share of the mass, its inertia rotated into the COM frame and moved there.
  const Eigen::Isometry3d com_from_link = link_from_com.inverse();
  for (const Solid& s : solids) {
    const double m = mass * s.volume / volume;
    const Eigen::Isometry3d com_from_solid = com_from_link * s.frame;
    const Eigen::Matrix3d rot = com_from_solid.rotation();
    const Eigen::Vector3d d = com_from_solid.translation();
    out.inertia += m * (rot * s.unit_inertia * rot.transpose()) +
                   m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  std::string list;
  for (const auto& [kind, n] : counts) {
    list += (list.empty() ? "" : ", ") + std::to_string(n) + " " + kind;
  }
  out.method = "its collision shapes (" + list + ") at the link's mass, spread by volume";
  return out;
}

}  // namespace brhpo
