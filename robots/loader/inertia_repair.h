// Inertia repair: what the loader puts in place of a link's inertia tensor that is missing, zero or
// near-singular (robots/README.md, "Repairs"). Plain geometry, no I/O.
//
// A link with mass needs a positive definite inertia; files written for PyBullet often give none
// (PyBullet computes one from the collision shapes by default) or all zeros. The estimate spreads
// the link's mass over its collision shapes in proportion to their volumes (boxes, spheres,
// cylinders, capsules exactly; a mesh as its axis-aligned bounding box) and sums their inertias
// about the link's centre of mass (the <inertial> <origin>), rotated into that frame
// (parallel-axis theorem). Without a collision shape it is a diagonal m * r^2 with r = 1 cm.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "robots/loader/robot_model.h"

namespace brhpo {

enum class InertiaProblem {
  kNone,          // positive definite and well conditioned: used as written
  kZero,          // every eigenvalue is 0 (or within rounding of it)
  kNearSingular,  // smallest eigenvalue <= kNearSingularRatio * largest (>= -that, rounding)
  kNotPositive,   // a clearly negative eigenvalue: an error, never repaired
};

// Condition limit of a usable inertia: smallest / largest principal moment.
inline constexpr double kNearSingularRatio = 1e-9;
// Gyration radius of the fallback inertia m * r^2 * identity, m.
inline constexpr double kFallbackGyrationRadius = 0.01;

// Classifies a symmetric 3x3 tensor; `eigenvalues` (optional) receives them, ascending.
InertiaProblem ClassifyInertia(const Eigen::Matrix3d& inertia,
                               Eigen::Vector3d* eigenvalues = nullptr);

struct InertiaEstimate {
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the COM, COM frame axes, kg m^2
  std::string method;  // e.g. "its collision shapes (1 sphere, 2 boxes)" or "m * (0.01 m)^2"
};

// `mass` > 0; `link_from_com` the <inertial> <origin>. Meshes that were not loaded are skipped.
InertiaEstimate EstimateInertia(double mass, const Eigen::Isometry3d& link_from_com,
                                const std::vector<Collision>& collisions);

}  // namespace brhpo
