#include "sim/physics/physics_world.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/BroadphaseCollision/btOverlappingPairCache.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/ConstraintSolver/btTypedConstraint.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <utility>

#include "common/error.h"
#include "robots/loader/body_tree.h"
#include "sim/physics/joint_rows_constraint.h"

namespace brhpo {

using physics_detail::DofRowSpec;
using physics_detail::JointRowsConstraint;

const char* StepStatusName(StepStatus status) {
  switch (status) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kNonFinite:
      return "non-finite state";
    case StepStatus::kOutOfWorld:
      return "body outside the world";
    case StepStatus::kTooFast:
      return "body too fast";
  }
  return "unknown";
}

const char* BulletPrecisionName() { return sizeof(btScalar) == 8 ? "double" : "float"; }

namespace {

// ---- Conversions between Eigen (double) and Bullet (btScalar) -------------------------------
btVector3 ToBt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
btQuaternion ToBt(const Eigen::Quaterniond& q) {
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}
btTransform ToBt(const Eigen::Isometry3d& t) {
  return btTransform(ToBt(Eigen::Quaterniond(t.rotation())),
                     ToBt(Eigen::Vector3d(t.translation())));
}
Eigen::Vector3d FromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
Eigen::Quaterniond FromBt(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}
Eigen::Isometry3d FromBt(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = FromBt(t.getRotation()).normalized().toRotationMatrix();
  out.translation() = FromBt(t.getOrigin());
  return out;
}

bool Finite(double x) { return std::isfinite(x); }
bool Finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

Error ArgError(const std::string& field, const std::string& message) {
  return Error(Location{"", 0, 0, field}, message);
}

void CheckFinite(const Eigen::Ref<const Eigen::VectorXd>& v, const std::string& field) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw ArgError(field, "entry " + std::to_string(i) + " is not finite");
    }
  }
}

// Who a collision object belongs to (its user index points into Impl::tags).
enum class Owner { kStatic, kRobot, kBlock };
struct ColliderTag {
  Owner owner = Owner::kStatic;
  int index = -1;  // robot or block handle
  int body = -1;   // robot body index (0 = base), for the self-collision rules
  bool fixed = false;
};

// Drops broadphase pairs that must never collide (see RobotContacts).
struct ContactFilter : public btOverlapFilterCallback {
  const std::vector<ColliderTag>* tags = nullptr;
  // Per robot: contacts mode and body parents (body 0 = base, parent -1).
  const std::vector<RobotContacts>* robot_contacts = nullptr;
  const std::vector<std::vector<int>>* robot_parents = nullptr;

  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    const auto* o0 = static_cast<const btCollisionObject*>(p0->m_clientObject);
    const auto* o1 = static_cast<const btCollisionObject*>(p1->m_clientObject);
    const ColliderTag& a = (*tags)[o0->getUserIndex()];
    const ColliderTag& b = (*tags)[o1->getUserIndex()];
    if (a.fixed && b.fixed) return false;
    if (a.owner == Owner::kRobot && (*robot_contacts)[a.index] == RobotContacts::kNone) {
      return false;
    }
    if (b.owner == Owner::kRobot && (*robot_contacts)[b.index] == RobotContacts::kNone) {
      return false;
    }
    if (a.owner == b.owner && a.index == b.index) {
      if (a.owner != Owner::kRobot) return false;
      if ((*robot_contacts)[a.index] != RobotContacts::kAll) return false;
      if (a.body == b.body) return false;
      const std::vector<int>& parent = (*robot_parents)[a.index];
      if (parent[a.body] == b.body || parent[b.body] == a.body) return false;
    }
    return true;
  }
};

// A dispatcher that puts the contact manifolds in a canonical order (by the two colliders'
// creation indices) after each narrow phase. Bullet's own order depends on the history of
// broadphase pairs; the solver's result depends on the order; so without this a restored
// state would not repeat the original run bit for bit.
class CanonicalDispatcher : public btCollisionDispatcher {
 public:
  explicit CanonicalDispatcher(btCollisionConfiguration* config) : btCollisionDispatcher(config) {}

  void dispatchAllCollisionPairs(btOverlappingPairCache* pairs, const btDispatcherInfo& info,
                                 btDispatcher* dispatcher) override {
    btCollisionDispatcher::dispatchAllCollisionPairs(pairs, info, dispatcher);
    // Insertion sort: few manifolds, mostly sorted already.
    const int n = m_manifoldsPtr.size();
    for (int i = 1; i < n; ++i) {
      btPersistentManifold* m = m_manifoldsPtr[i];
      const auto key = Key(m);
      int j = i - 1;
      while (j >= 0 && Key(m_manifoldsPtr[j]) > key) {
        m_manifoldsPtr[j + 1] = m_manifoldsPtr[j];
        --j;
      }
      m_manifoldsPtr[j + 1] = m;
    }
    for (int i = 0; i < n; ++i) m_manifoldsPtr[i]->m_index1a = i;
  }

  // Empties every manifold's contact cache (warm-start impulses, cached points).
  void ClearAllManifolds() {
    for (int i = 0; i < m_manifoldsPtr.size(); ++i) m_manifoldsPtr[i]->clearManifold();
  }

 private:
  static std::pair<int, int> Key(const btPersistentManifold* m) {
    const int a = m->getBody0()->getUserIndex();
    const int b = m->getBody1()->getUserIndex();
    return {std::min(a, b), std::max(a, b)};
  }
};

// Works around Bullet 3.24: with split islands off, MultiBodyInplaceSolverIslandCallback passes
// the number of typed constraints as the number of multibody constraints, so multibody
// constraints are silently ignored in a world without typed constraints. One empty typed
// constraint per multibody constraint makes the two counts equal.
class EmptyConstraint : public btTypedConstraint {
 public:
  explicit EmptyConstraint(btRigidBody& anchor)
      : btTypedConstraint(POINT2POINT_CONSTRAINT_TYPE, anchor, anchor) {}
  void getInfo1(btConstraintInfo1* info) override {
    info->m_numConstraintRows = 0;
    info->nub = 0;
  }
  void getInfo2(btConstraintInfo2*) override {}
  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0; }
};

// Works around Bullet 3.24 stopping the solver after its first iteration for the whole world
// when one contact row has no effective mass, i.e. a body that cannot move along the contact
// normal (a block on x and y slide joints resting on the ground, the Pusher puck on its table).
// Bullet "disables" such a row with m_jacDiagABInv = 0; the row's residual is then 0 / 0 = NaN,
// btMax(r, NaN) is NaN and btMax(NaN, r) is r, so the iteration's residual can come out as 0,
// which passes the residual test even with a threshold of 0: every other body (the ant far
// away) got one Gauss-Seidel sweep instead of solver_iterations. Here such a row is made inert
// with a finite residual: unit scaling, no target, impulse fixed at 0. A normal row with zero
// impulse also zeroes its friction rows' bounds, so the contact does nothing, as Bullet meant.
class MultiBodySolver : public btMultiBodyConstraintSolver {
 protected:
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                        btPersistentManifold** manifolds, int num_manifolds,
                                        btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info,
                                        btIDebugDraw* debug_drawer) override {
    const btScalar r = btMultiBodyConstraintSolver::solveGroupCacheFriendlySetup(
        bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info,
        debug_drawer);
    for (btMultiBodyConstraintArray* rows :
         {&m_multiBodyNonContactConstraints, &m_multiBodyNormalContactConstraints,
          &m_multiBodyFrictionContactConstraints, &m_multiBodyTorsionalFrictionContactConstraints,
          &m_multiBodySpinningFrictionContactConstraints}) {
      for (int i = 0; i < rows->size(); ++i) {
        btMultiBodySolverConstraint& row = (*rows)[i];
        if (row.m_jacDiagABInv != btScalar(0)) continue;
        row.m_jacDiagABInv = 1;
        row.m_rhs = 0;
        row.m_cfm = 0;
        row.m_lowerLimit = 0;
        row.m_upperLimit = 0;
        row.m_appliedImpulse = 0;
      }
    }
    return r;
  }
};

// Bullet shape for a URDF geometry (collision).
std::unique_ptr<btCollisionShape> MakeShape(const Geometry& g, const std::string& field) {
  switch (g.type) {
    case GeometryType::kBox: {
      const Eigen::Vector3d half = 0.5 * g.size;
      auto shape = std::make_unique<btBoxShape>(ToBt(half));
      shape->setMargin(btScalar(std::min(0.04, 0.5 * half.minCoeff())));
      return shape;
    }
    case GeometryType::kSphere:
      return std::make_unique<btSphereShape>(btScalar(g.radius));
    case GeometryType::kCylinder: {
      auto shape = std::make_unique<btCylinderShapeZ>(
          btVector3(btScalar(g.radius), btScalar(g.radius), btScalar(0.5 * g.length)));
      shape->setMargin(btScalar(std::min(0.04, 0.5 * std::min(g.radius, 0.5 * g.length))));
      return shape;
    }
    case GeometryType::kCapsule:
      return std::make_unique<btCapsuleShapeZ>(btScalar(g.radius), btScalar(g.length));
    case GeometryType::kMesh: {
      if (!g.mesh || g.mesh->vertices.empty()) {
        throw ArgError(field, "mesh '" + g.mesh_uri + "' has no vertices loaded");
      }
      auto shape = std::make_unique<btConvexHullShape>();
      for (const auto& v : g.mesh->vertices) shape->addPoint(ToBt(v), false);
      shape->recalcLocalAabb();
      shape->setMargin(btScalar(0.001));
      return shape;
    }
  }
  throw ArgError(field, "unknown geometry type");
}

// The scene description of a URDF visual geometry.
SceneVisual MakeSceneVisual(const Geometry& g, std::shared_ptr<const SceneMesh> mesh) {
  SceneVisual v;
  switch (g.type) {
    case GeometryType::kBox:
      v.kind = ShapeKind::kBox;
      v.half_extents = (0.5 * g.size).cast<float>();
      break;
    case GeometryType::kSphere:
      v.kind = ShapeKind::kSphere;
      v.radius = float(g.radius);
      break;
    case GeometryType::kCylinder:
      v.kind = ShapeKind::kCylinder;
      v.radius = float(g.radius);
      v.half_length = float(0.5 * g.length);
      break;
    case GeometryType::kCapsule:
      v.kind = ShapeKind::kCapsule;
      v.radius = float(g.radius);
      v.half_length = float(0.5 * g.length);
      break;
    case GeometryType::kMesh:
      v.kind = ShapeKind::kMesh;
      v.mesh = std::move(mesh);
      break;
  }
  return v;
}

// Mass properties of a body made of welded links, in the body root link frame.
struct MassProperties {
  double mass = 0.0;
  Eigen::Isometry3d root_from_com = Eigen::Isometry3d::Identity();  // principal axes
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();
};

}  // namespace

// ---- Impl ------------------------------------------------------------------------------------

struct PhysicsWorld::Impl {
  struct Collider {
    std::unique_ptr<btMultiBodyLinkCollider> object;
    int body = 0;                // robot body index (0 = base)
    btTransform com_from_shape;  // body COM frame from shape frame
  };
  struct VisualRef {
    int link = 0;
    const Visual* visual = nullptr;
    std::shared_ptr<const SceneMesh> mesh;  // kMesh only
  };
  struct Robot {
    RobotModel model;
    std::string name;
    bool floating = true;
    RobotContacts contacts = RobotContacts::kNoSelfCollision;
    std::unique_ptr<btMultiBody> mb;
    std::unique_ptr<JointRowsConstraint> rows;
    // Bodies: 0 = base, k + 1 = Bullet link k.
    std::vector<int> body_parent;                  // (bodies), -1 for the base
    std::vector<Eigen::Isometry3d> com_from_root;  // body COM from body root link, (bodies)
    // Per model link: its body and body-root-from-link transform.
    std::vector<int> link_body;
    std::vector<Eigen::Isometry3d> root_from_link;
    std::vector<int> joint_indices;  // moving model joints, model order
    std::vector<int> joint_bt_link;  // Bullet link of each, same order
    std::vector<int> actuator_bt_link;
    std::vector<double> actuator_effort;  // <= 0: unlimited
    Eigen::VectorXd commands;             // (actuators), clipped
    std::vector<Collider> colliders;
    std::vector<VisualRef> visuals;
    // Scratch for forward kinematics, (bodies).
    std::vector<btQuaternion> world_to_local;
    std::vector<btVector3> com_origin;
  };
  struct Block {
    MovableBlockSpec spec;
    std::unique_ptr<btMultiBody> mb;
    std::unique_ptr<btMultiBodyLinkCollider> collider;
    std::unique_ptr<JointRowsConstraint> rows;
    std::vector<Eigen::Vector3d> axes;  // world axis per joint
  };
  struct StaticBox {
    StaticBoxSpec spec;
    std::unique_ptr<btCollisionObject> object;
  };

  explicit Impl(const PhysicsConfig& c) : config(c) {
    if (!(config.substep > 0.0) || !std::isfinite(config.substep)) {
      throw ArgError("substep", "must be a positive number of seconds");
    }
    if (config.substeps_per_control < 1) {
      throw ArgError("substeps_per_control", "must be at least 1");
    }
    if (config.solver_iterations < 1) throw ArgError("solver_iterations", "must be at least 1");
    if (!(config.solver_residual_threshold >= 0.0)) {
      throw ArgError("solver_residual_threshold", "must be >= 0");
    }
    if (!config.gravity.allFinite()) throw ArgError("gravity", "must be finite");
    if (!(config.world_half_extent > 0.0)) {
      throw ArgError("world_half_extent", "must be positive");
    }
    if (!(config.max_linear_speed > 0.0)) throw ArgError("max_linear_speed", "must be positive");
    collision_config = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher = std::make_unique<CanonicalDispatcher>(collision_config.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<MultiBodySolver>();
    world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                       solver.get(), collision_config.get());
    world->setGravity(ToBt(config.gravity));
    // Static boxes never move: their bounding boxes are computed once when added.
    world->setForceUpdateAllAabbs(false);
    btContactSolverInfo& info = world->getSolverInfo();
    info.m_numIterations = config.solver_iterations;
    info.m_leastSquaresResidualThreshold = btScalar(config.solver_residual_threshold);
    info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
    info.m_solverMode &= ~SOLVER_USE_ARTICULATED_WARMSTARTING;
    // One solver call for everything: island numbering depends on history (see
    // CanonicalDispatcher); our worlds are small.
    world->getSimulationIslandManager()->setSplitIslands(false);
    filter.tags = &tags;
    filter.robot_contacts = &robot_contacts;
    filter.robot_parents = &robot_parents;
    world->getPairCache()->setOverlapFilterCallback(&filter);
    anchor = std::make_unique<btRigidBody>(
        btRigidBody::btRigidBodyConstructionInfo(0, nullptr, nullptr, btVector3(0, 0, 0)));
  }

  void AddRowsConstraint(JointRowsConstraint* c) {
    world->addMultiBodyConstraint(c);
    empties.push_back(std::make_unique<EmptyConstraint>(*anchor));
    world->addConstraint(empties.back().get(), false);
  }

  ~Impl() {
    for (auto& e : empties) world->removeConstraint(e.get());
    for (auto& r : robots) {
      if (r->rows) world->removeMultiBodyConstraint(r->rows.get());
      for (auto& c : r->colliders) world->removeCollisionObject(c.object.get());
      world->removeMultiBody(r->mb.get());
    }
    for (auto& b : blocks) {
      if (b->rows) world->removeMultiBodyConstraint(b->rows.get());
      world->removeCollisionObject(b->collider.get());
      world->removeMultiBody(b->mb.get());
    }
    for (auto& s : statics) world->removeCollisionObject(s->object.get());
    if (ground) world->removeCollisionObject(ground.get());
  }

  Robot& GetRobot(int robot) {
    if (robot < 0 || robot >= int(robots.size())) {
      throw ArgError("robot", "no robot with handle " + std::to_string(robot));
    }
    return *robots[robot];
  }
  const Robot& GetRobot(int robot) const { return const_cast<Impl*>(this)->GetRobot(robot); }
  Block& GetBlock(int block) {
    if (block < 0 || block >= int(blocks.size())) {
      throw ArgError("block", "no block with handle " + std::to_string(block));
    }
    return *blocks[block];
  }
  const Block& GetBlock(int block) const { return const_cast<Impl*>(this)->GetBlock(block); }

  int AddTag(Owner owner, int index, int body, bool fixed) {
    tags.push_back(ColliderTag{owner, index, body, fixed});
    return int(tags.size()) - 1;
  }

  void AddObject(btCollisionObject* object, bool is_static) {
    if (is_static) {
      object->setCollisionFlags(object->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
      // Inactive: its bounding box is computed once here, not every step (the world does not
      // force updates of all boxes; a plain btCollisionObject would otherwise stay active).
      object->setActivationState(ISLAND_SLEEPING);
      world->addCollisionObject(object, btBroadphaseProxy::StaticFilter,
                                btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    } else {
      object->setActivationState(DISABLE_DEACTIVATION);
      world->addCollisionObject(object, btBroadphaseProxy::DefaultFilter,
                                btBroadphaseProxy::AllFilter);
    }
  }

  // World transform of every body's COM frame, from the multibody's coordinates.
  void ForwardKinematics(Robot& r) const {
    btMultiBody* mb = r.mb.get();
    r.world_to_local[0] = mb->getWorldToBaseRot();
    r.com_origin[0] = mb->getBasePos();
    for (int k = 0; k < mb->getNumLinks(); ++k) {
      const int parent = mb->getParent(k) + 1;
      r.world_to_local[k + 1] = mb->getParentToLocalRot(k) * r.world_to_local[parent];
      r.com_origin[k + 1] =
          r.com_origin[parent] + quatRotate(r.world_to_local[k + 1].inverse(), mb->getRVector(k));
    }
  }

  btTransform BodyWorld(const Robot& r, int body) const {
    return btTransform(r.world_to_local[body].inverse(), r.com_origin[body]);
  }

  void UpdateColliders() {
    for (auto& rp : robots) {
      Robot& r = *rp;
      ForwardKinematics(r);
      for (auto& c : r.colliders) {
        c.object->setWorldTransform(BodyWorld(r, c.body) * c.com_from_shape);
      }
    }
    for (auto& bp : blocks) {
      Block& b = *bp;
      btTransform t;
      t.setIdentity();
      t.setOrigin(ToBt(BlockCenter(b)));
      b.collider->setWorldTransform(t);
    }
  }

  Eigen::Vector3d BlockCenter(const Block& b) const {
    Eigen::Vector3d p = b.spec.center;
    for (int k = 0; k < b.mb->getNumLinks(); ++k) p += double(b.mb->getJointPos(k)) * b.axes[k];
    return p;
  }

  // True when every coordinate and velocity is finite.
  bool AllFinite() const {
    for (const auto& rp : robots) {
      const btMultiBody* mb = rp->mb.get();
      if (!Finite(mb->getBasePos()) || !Finite(mb->getBaseVel()) || !Finite(mb->getBaseOmega())) {
        return false;
      }
      const btQuaternion& q = mb->getWorldToBaseRot();
      if (!Finite(q.x()) || !Finite(q.y()) || !Finite(q.z()) || !Finite(q.w())) return false;
      for (int k = 0; k < mb->getNumLinks(); ++k) {
        if (!Finite(mb->getJointPos(k)) || !Finite(mb->getJointVel(k))) return false;
      }
    }
    for (const auto& bp : blocks) {
      for (int k = 0; k < bp->mb->getNumLinks(); ++k) {
        if (!Finite(bp->mb->getJointPos(k)) || !Finite(bp->mb->getJointVel(k))) return false;
      }
    }
    return true;
  }

  StepStatus CheckBounds() const {
    const double limit = config.world_half_extent;
    const double vmax2 = config.max_linear_speed * config.max_linear_speed;
    for (const auto& rp : robots) {
      for (const auto& p : rp->com_origin) {
        if (std::abs(p.x()) > limit || std::abs(p.y()) > limit || std::abs(p.z()) > limit) {
          return StepStatus::kOutOfWorld;
        }
      }
      if (double(rp->mb->getBaseVel().length2()) > vmax2) return StepStatus::kTooFast;
    }
    for (const auto& bp : blocks) {
      const Eigen::Vector3d p = BlockCenter(*bp);
      if (p.cwiseAbs().maxCoeff() > limit) return StepStatus::kOutOfWorld;
      double v2 = 0.0;
      for (int k = 0; k < bp->mb->getNumLinks(); ++k) {
        v2 += double(bp->mb->getJointVel(k)) * double(bp->mb->getJointVel(k));
      }
      if (v2 > vmax2) return StepStatus::kTooFast;
    }
    return StepStatus::kOk;
  }

  void RecomputeStateSize() {
    int n = 1;
    for (const auto& rp : robots) {
      if (rp->floating) n += 13;
      n += 2 * rp->mb->getNumLinks() + int(rp->commands.size());
    }
    for (const auto& bp : blocks) n += 2 * bp->mb->getNumLinks();
    state_size = n;
    last_good.resize(n);
  }

  void WriteState(Eigen::Ref<Eigen::VectorXd> s) const {
    int i = 0;
    s[i++] = time;
    for (const auto& rp : robots) {
      const btMultiBody* mb = rp->mb.get();
      if (rp->floating) {
        const btVector3& p = mb->getBasePos();
        const btQuaternion& q = mb->getWorldToBaseRot();
        const btVector3 w = mb->getBaseOmega();
        const btVector3 v = mb->getBaseVel();
        for (int a = 0; a < 3; ++a) s[i++] = p[a];
        s[i++] = q.x();
        s[i++] = q.y();
        s[i++] = q.z();
        s[i++] = q.w();
        for (int a = 0; a < 3; ++a) s[i++] = w[a];
        for (int a = 0; a < 3; ++a) s[i++] = v[a];
      }
      for (int k = 0; k < mb->getNumLinks(); ++k) s[i++] = mb->getJointPos(k);
      for (int k = 0; k < mb->getNumLinks(); ++k) s[i++] = mb->getJointVel(k);
      for (Eigen::Index a = 0; a < rp->commands.size(); ++a) s[i++] = rp->commands[a];
    }
    for (const auto& bp : blocks) {
      for (int k = 0; k < bp->mb->getNumLinks(); ++k) s[i++] = bp->mb->getJointPos(k);
      for (int k = 0; k < bp->mb->getNumLinks(); ++k) s[i++] = bp->mb->getJointVel(k);
    }
  }

  void ReadState(const Eigen::Ref<const Eigen::VectorXd>& s) {
    int i = 0;
    time = s[i++];
    for (auto& rp : robots) {
      btMultiBody* mb = rp->mb.get();
      if (rp->floating) {
        mb->setBasePos(btVector3(btScalar(s[i]), btScalar(s[i + 1]), btScalar(s[i + 2])));
        i += 3;
        mb->setWorldToBaseRot(btQuaternion(btScalar(s[i]), btScalar(s[i + 1]), btScalar(s[i + 2]),
                                           btScalar(s[i + 3])));
        i += 4;
        mb->setBaseOmega(btVector3(btScalar(s[i]), btScalar(s[i + 1]), btScalar(s[i + 2])));
        i += 3;
        mb->setBaseVel(btVector3(btScalar(s[i]), btScalar(s[i + 1]), btScalar(s[i + 2])));
        i += 3;
      }
      for (int k = 0; k < mb->getNumLinks(); ++k) mb->setJointPos(k, btScalar(s[i++]));
      for (int k = 0; k < mb->getNumLinks(); ++k) mb->setJointVel(k, btScalar(s[i++]));
      for (Eigen::Index a = 0; a < rp->commands.size(); ++a) rp->commands[a] = s[i++];
    }
    for (auto& bp : blocks) {
      for (int k = 0; k < bp->mb->getNumLinks(); ++k) bp->mb->setJointPos(k, btScalar(s[i++]));
      for (int k = 0; k < bp->mb->getNumLinks(); ++k) bp->mb->setJointVel(k, btScalar(s[i++]));
    }
    AfterStateChange();
  }

  // Derived data after coordinates were set from outside: colliders, contact caches, and the
  // activation flags Bullet may have changed.
  void AfterStateChange() {
    UpdateColliders();
    dispatcher->ClearAllManifolds();
    for (auto& rp : robots) {
      for (auto& c : rp->colliders) c.object->forceActivationState(DISABLE_DEACTIVATION);
    }
    for (auto& bp : blocks) bp->collider->forceActivationState(DISABLE_DEACTIVATION);
  }

  PhysicsConfig config;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<CanonicalDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<MultiBodySolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  ContactFilter filter;
  std::vector<ColliderTag> tags;
  std::vector<RobotContacts> robot_contacts;    // per robot
  std::vector<std::vector<int>> robot_parents;  // per robot: body parents

  std::unique_ptr<btRigidBody> anchor;  // body of the empty constraints, not in the world
  std::vector<std::unique_ptr<EmptyConstraint>> empties;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btCollisionObject> ground;
  double ground_height = 0.0;
  std::vector<std::unique_ptr<StaticBox>> statics;
  std::vector<std::unique_ptr<Robot>> robots;
  std::vector<std::unique_ptr<Block>> blocks;

  double time = 0.0;
  int state_size = 1;
  Eigen::VectorXd last_good = Eigen::VectorXd::Zero(1);  // state before the current step
};

// ---- PhysicsWorld ------------------------------------------------------------------------------

PhysicsWorld::PhysicsWorld(const PhysicsConfig& config) : impl_(std::make_unique<Impl>(config)) {}
PhysicsWorld::~PhysicsWorld() = default;

const PhysicsConfig& PhysicsWorld::config() const { return impl_->config; }
double PhysicsWorld::control_period() const {
  return impl_->config.substep * impl_->config.substeps_per_control;
}
double PhysicsWorld::time() const { return impl_->time; }
int PhysicsWorld::num_robots() const { return int(impl_->robots.size()); }
int PhysicsWorld::num_blocks() const { return int(impl_->blocks.size()); }
int PhysicsWorld::num_static_boxes() const { return int(impl_->statics.size()); }

void PhysicsWorld::AddGroundPlane(double height, double friction) {
  Impl& w = *impl_;
  if (w.ground) throw ArgError("ground", "the world already has a ground plane");
  if (!std::isfinite(height)) throw ArgError("ground height", "must be finite");
  if (!(friction >= 0.0) || !std::isfinite(friction)) {
    throw ArgError("ground friction", "must be a finite number >= 0");
  }
  auto shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), btScalar(height));
  w.ground = std::make_unique<btCollisionObject>();
  w.ground->setCollisionShape(shape.get());
  w.ground->setFriction(btScalar(friction));
  w.ground->setRestitution(0);
  w.ground->setUserIndex(w.AddTag(Owner::kStatic, -1, -1, true));
  w.shapes.push_back(std::move(shape));
  w.AddObject(w.ground.get(), true);
  w.ground_height = height;
}

int PhysicsWorld::AddStaticBox(const StaticBoxSpec& spec) {
  Impl& w = *impl_;
  const std::string field = "static box '" + spec.name + "'";
  if (!spec.center.allFinite()) throw ArgError(field, "center must be finite");
  if (!spec.half_extents.allFinite() || spec.half_extents.minCoeff() <= 0.0) {
    throw ArgError(field, "half extents must be positive");
  }
  if (!(spec.friction >= 0.0) || !std::isfinite(spec.friction)) {
    throw ArgError(field, "friction must be a finite number >= 0");
  }
  auto shape = std::make_unique<btBoxShape>(ToBt(spec.half_extents));
  shape->setMargin(btScalar(std::min(0.04, 0.5 * spec.half_extents.minCoeff())));
  auto box = std::make_unique<Impl::StaticBox>();
  box->spec = spec;
  box->spec.rotation.normalize();
  box->object = std::make_unique<btCollisionObject>();
  box->object->setCollisionShape(shape.get());
  box->object->setWorldTransform(btTransform(ToBt(box->spec.rotation), ToBt(spec.center)));
  box->object->setFriction(btScalar(spec.friction));
  box->object->setRestitution(0);
  box->object->setUserIndex(w.AddTag(Owner::kStatic, int(w.statics.size()), -1, true));
  w.shapes.push_back(std::move(shape));
  w.AddObject(box->object.get(), true);
  w.statics.push_back(std::move(box));
  return int(w.statics.size()) - 1;
}

int PhysicsWorld::AddMovableBlock(const MovableBlockSpec& spec) {
  Impl& w = *impl_;
  const std::string field = "block '" + spec.name + "'";
  if (!spec.center.allFinite()) throw ArgError(field, "center must be finite");
  if (!spec.half_extents.allFinite() || spec.half_extents.minCoeff() <= 0.0) {
    throw ArgError(field, "half extents must be positive");
  }
  if (!(spec.mass > 0.0) || !std::isfinite(spec.mass)) {
    throw ArgError(field, "mass must be positive");
  }
  if (!(spec.friction >= 0.0) || !std::isfinite(spec.friction)) {
    throw ArgError(field, "friction must be a finite number >= 0");
  }
  if (spec.joints.empty() || spec.joints.size() > 3) {
    throw ArgError(field, "needs 1 to 3 joints, got " + std::to_string(spec.joints.size()));
  }
  bool used[3] = {false, false, false};
  for (const auto& j : spec.joints) {
    const int a = int(j.axis);
    if (used[a]) throw ArgError(field, "two joints along the same axis");
    used[a] = true;
    if (j.limited && !(j.lower <= j.upper)) {
      throw ArgError(field, "joint lower limit above upper limit");
    }
    if (!(j.damping >= 0.0) || !(j.armature >= 0.0)) {
      throw ArgError(field, "joint damping and armature must be >= 0");
    }
  }

  auto b = std::make_unique<Impl::Block>();
  b->spec = spec;
  const int n = int(spec.joints.size());
  // Inertia of the box (or cylinder) about its centre; only translation is possible, but the
  // multibody wants positive values.
  const Eigen::Vector3d h = spec.half_extents;
  Eigen::Vector3d inertia;
  if (spec.shape == BlockShape::kBox) {
    inertia = spec.mass / 3.0 *
              Eigen::Vector3d(h.y() * h.y() + h.z() * h.z(), h.x() * h.x() + h.z() * h.z(),
                              h.x() * h.x() + h.y() * h.y());
  } else {
    const double r = h.x();
    const double lz = 2.0 * h.z();
    const double ixy = spec.mass * (3.0 * r * r + lz * lz) / 12.0;
    inertia = Eigen::Vector3d(ixy, ixy, 0.5 * spec.mass * r * r);
  }
  // A fixed base at the start centre and one prismatic link per joint; the intermediate links
  // are nearly massless carriers, the last one is the block.
  b->mb = std::make_unique<btMultiBody>(n, btScalar(1), btVector3(1, 1, 1), true, false);
  b->mb->setBasePos(ToBt(spec.center));
  b->mb->setWorldToBaseRot(btQuaternion::getIdentity());
  std::vector<DofRowSpec> rows;
  for (int k = 0; k < n; ++k) {
    const auto& j = spec.joints[k];
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    axis[int(j.axis)] = 1.0;
    b->axes.push_back(axis);
    const bool last = k == n - 1;
    const double m = last ? spec.mass : 1e-3 * spec.mass;
    const Eigen::Vector3d inert = last ? inertia : 1e-3 * inertia;
    b->mb->setupPrismatic(k, btScalar(m), ToBt(inert), k - 1, btQuaternion::getIdentity(),
                          ToBt(axis), btVector3(0, 0, 0), btVector3(0, 0, 0), true);
    if (j.limited || j.damping > 0.0 || j.armature > 0.0) {
      rows.push_back(DofRowSpec{k, j.armature, j.damping, 0.0, j.limited, j.lower, j.upper});
    }
  }
  b->mb->finalizeMultiDof();
  b->mb->setLinearDamping(0);
  b->mb->setAngularDamping(0);
  b->mb->setMaxCoordinateVelocity(btScalar(1e4));
  b->mb->setHasSelfCollision(false);
  w.world->addMultiBody(b->mb.get());
  if (!rows.empty()) {
    b->rows = std::make_unique<JointRowsConstraint>(b->mb.get(), std::move(rows), w.config.substep);
    w.AddRowsConstraint(b->rows.get());
  }

  std::unique_ptr<btCollisionShape> shape;
  if (spec.shape == BlockShape::kBox) {
    auto box = std::make_unique<btBoxShape>(ToBt(h));
    box->setMargin(btScalar(std::min(0.04, 0.5 * h.minCoeff())));
    shape = std::move(box);
  } else {
    auto cyl = std::make_unique<btCylinderShapeZ>(ToBt(Eigen::Vector3d(h.x(), h.x(), h.z())));
    cyl->setMargin(btScalar(std::min(0.04, 0.5 * std::min(h.x(), h.z()))));
    shape = std::move(cyl);
  }
  b->collider = std::make_unique<btMultiBodyLinkCollider>(b->mb.get(), n - 1);
  b->collider->setCollisionShape(shape.get());
  b->collider->setFriction(btScalar(spec.friction));
  b->collider->setRestitution(0);
  b->collider->setUserIndex(w.AddTag(Owner::kBlock, int(w.blocks.size()), 0, false));
  w.shapes.push_back(std::move(shape));
  w.blocks.push_back(std::move(b));
  w.AddObject(w.blocks.back()->collider.get(), false);
  w.RecomputeStateSize();
  w.UpdateColliders();
  return int(w.blocks.size()) - 1;
}

int PhysicsWorld::AddRobot(const RobotModel& model, const RobotOptions& options) {
  Impl& w = *impl_;
  const std::string where = model.source_file.empty() ? model.name : model.source_file;
  auto fail = [&](const std::string& field, const std::string& message) {
    return Error(Location{where, 0, 0, field}, message);
  };
  const int num_links = int(model.links.size());
  if (num_links == 0) throw fail("robot", "the model has no links");
  if (model.root_link < 0 || model.root_link >= num_links) {
    throw fail("robot", "root link index out of range");
  }
  for (const auto& j : model.joints) {
    if (j.parent_link < 0 || j.parent_link >= num_links || j.child_link < 0 ||
        j.child_link >= num_links) {
      throw fail("joint '" + j.name + "'", "links out of range");
    }
    if (j.type == JointType::kFloating) {
      throw fail("joint '" + j.name + "'",
                 "floating joints are only supported as the root (RobotModel::floating_base)");
    }
  }
  if (!(options.friction >= 0.0) || !std::isfinite(options.friction)) {
    throw ArgError("robot friction", "must be a finite number >= 0");
  }

  auto r = std::make_unique<Impl::Robot>();
  r->model = model;
  const RobotModel& m = r->model;
  r->name = options.name.empty() ? m.name : options.name;
  r->floating = options.base_mode == BaseMode::kFromModel
                    ? m.floating_base
                    : options.base_mode == BaseMode::kFloating;
  r->contacts = options.contacts;
  const int robot_index = int(w.robots.size());

  // Bodies: links welded by fixed joints merged into one (robots/loader/body_tree.h).
  const BodyTree tree = MergeFixedJoints(m);
  r->link_body = tree.link_body;
  r->root_from_link = tree.root_from_link;
  const int num_bodies = int(tree.bodies.size());
  std::vector<int> body_root_link;  // model link at each body's root
  std::vector<int> body_joint;      // moving joint into each body (-1 for the base)
  for (const RigidBody& body : tree.bodies) {
    body_root_link.push_back(body.root_link);
    body_joint.push_back(body.joint);
    r->body_parent.push_back(body.parent_body);
  }

  // Mass properties of each body, in its root link frame, principal axes.
  std::vector<MassProperties> props(num_bodies);
  for (int b = 0; b < num_bodies; ++b) {
    const RigidBody& body = tree.bodies[b];
    for (int l : body.links) {
      const auto& in = m.links[l].inertial;
      if (in && (!(in->mass >= 0.0) || !std::isfinite(in->mass))) {
        throw fail("link '" + m.links[l].name + "' <inertial>", "mass must be >= 0");
      }
    }
    MassProperties& p = props[b];
    p.mass = body.mass;
    const bool fixed_base_body = b == 0 && !r->floating;
    if (body.mass <= 0.0) {
      if (!fixed_base_body) {
        throw fail("link '" + m.links[body_root_link[b]].name + "'",
                   "moves (behind a non-fixed joint or as a floating base) but has no mass");
      }
      p.mass = 1.0;  // never used: the base is welded to the world
      p.principal_inertia = Eigen::Vector3d::Ones();
      continue;
    }
    p.principal_inertia = body.principal_inertia;
    if (!(p.principal_inertia.minCoeff() > 0.0)) {
      throw fail("link '" + m.links[body_root_link[b]].name + "' <inertial>",
                 "inertia of the body is not positive definite");
    }
    p.root_from_com = body.root_from_com;
  }
  r->com_from_root.resize(num_bodies);
  for (int b = 0; b < num_bodies; ++b) r->com_from_root[b] = props[b].root_from_com.inverse();

  // The multibody: base = body 0, Bullet link k = body k + 1.
  const int n = num_bodies - 1;
  r->mb = std::make_unique<btMultiBody>(n, btScalar(props[0].mass),
                                        ToBt(props[0].principal_inertia), !r->floating, false);
  btMultiBody* mb = r->mb.get();
  std::vector<DofRowSpec> rows;
  for (int b = 1; b < num_bodies; ++b) {
    const Joint& j = m.joints[body_joint[b]];
    const int parent = r->body_parent[b];
    // Joint frame (= child link frame at q = 0) in the parent's COM frame, and the child's
    // COM frame from its root link frame.
    const Eigen::Isometry3d parent_com_from_joint =
        r->com_from_root[parent] * r->root_from_link[j.parent_link] * j.origin;
    const Eigen::Isometry3d child_com_from_joint = r->com_from_root[b];
    const Eigen::Quaterniond rot_parent_to_this(child_com_from_joint.rotation() *
                                                parent_com_from_joint.rotation().transpose());
    const Eigen::Vector3d axis = child_com_from_joint.rotation() * j.axis.normalized();
    const Eigen::Vector3d parent_com_to_pivot = parent_com_from_joint.translation();
    const Eigen::Vector3d pivot_to_com = -child_com_from_joint.translation();
    const int link = b - 1;
    if (j.type == JointType::kPrismatic) {
      mb->setupPrismatic(link, btScalar(props[b].mass), ToBt(props[b].principal_inertia),
                         parent - 1, ToBt(rot_parent_to_this), ToBt(axis),
                         ToBt(parent_com_to_pivot), ToBt(pivot_to_com), true);
    } else {
      mb->setupRevolute(link, btScalar(props[b].mass), ToBt(props[b].principal_inertia), parent - 1,
                        ToBt(rot_parent_to_this), ToBt(axis), ToBt(parent_com_to_pivot),
                        ToBt(pivot_to_com), true);
    }
    const bool limited = j.limited && j.type != JointType::kContinuous;
    if (limited && !(j.lower <= j.upper)) {
      throw fail("joint '" + j.name + "' <limit>", "lower limit above upper limit");
    }
    if (!(j.damping >= 0.0) || !(j.armature >= 0.0) || !(j.friction >= 0.0)) {
      throw fail("joint '" + j.name + "' <dynamics>",
                 "damping, friction and armature must be >= 0");
    }
    if (limited || j.damping > 0.0 || j.armature > 0.0 || j.friction > 0.0) {
      rows.push_back(
          DofRowSpec{link, j.armature, j.damping, j.friction, limited, j.lower, j.upper});
    }
  }
  mb->finalizeMultiDof();
  mb->setLinearDamping(0);
  mb->setAngularDamping(0);
  mb->setMaxCoordinateVelocity(btScalar(1e4));
  mb->setHasSelfCollision(r->contacts == RobotContacts::kAll);
  mb->setUseGyroTerm(true);
  w.world->addMultiBody(mb);
  if (!rows.empty()) {
    r->rows = std::make_unique<JointRowsConstraint>(mb, std::move(rows), w.config.substep);
    w.AddRowsConstraint(r->rows.get());
  }

  // Joints in model order, and actuators.
  std::vector<int> joint_bt_link_of(m.joints.size(), -1);
  for (int b = 1; b < num_bodies; ++b) joint_bt_link_of[body_joint[b]] = b - 1;
  for (int j = 0; j < int(m.joints.size()); ++j) {
    if (joint_bt_link_of[j] < 0) continue;
    r->joint_indices.push_back(j);
    r->joint_bt_link.push_back(joint_bt_link_of[j]);
  }
  for (const auto& a : m.actuators) {
    if (a.joint < 0 || a.joint >= int(m.joints.size()) || joint_bt_link_of[a.joint] < 0) {
      throw fail("actuator '" + a.name + "'",
                 "does not drive a revolute, continuous or prismatic joint");
    }
    r->actuator_bt_link.push_back(joint_bt_link_of[a.joint]);
    r->actuator_effort.push_back(a.effort);
  }
  r->commands = Eigen::VectorXd::Zero(int(m.actuators.size()));

  // Colliders: one per URDF collision element, on its body. The filter needs the robot's
  // contact rules as soon as the first collider enters the broadphase.
  w.robot_contacts.push_back(r->contacts);
  w.robot_parents.push_back(r->body_parent);
  if (r->contacts != RobotContacts::kNone) {
    for (int l = 0; l < num_links; ++l) {
      const int b = r->link_body[l];
      for (size_t c = 0; c < m.links[l].collisions.size(); ++c) {
        const Collision& col = m.links[l].collisions[c];
        auto shape = MakeShape(col.geometry, "link '" + m.links[l].name + "' <collision>");
        Impl::Collider collider;
        collider.body = b;
        collider.com_from_shape = ToBt(r->com_from_root[b] * r->root_from_link[l] * col.origin);
        collider.object = std::make_unique<btMultiBodyLinkCollider>(mb, b - 1);
        collider.object->setCollisionShape(shape.get());
        collider.object->setFriction(btScalar(options.friction));
        collider.object->setRestitution(0);
        const bool fixed = b == 0 && !r->floating;
        collider.object->setUserIndex(w.AddTag(Owner::kRobot, robot_index, b, fixed));
        w.shapes.push_back(std::move(shape));
        w.AddObject(collider.object.get(), fixed);
        r->colliders.push_back(std::move(collider));
      }
    }
  }

  // Visuals, with meshes converted once.
  for (int l = 0; l < num_links; ++l) {
    for (const Visual& v : m.links[l].visuals) {
      Impl::VisualRef ref;
      ref.link = l;
      ref.visual = &v;
      if (v.geometry.type == GeometryType::kMesh && v.geometry.mesh) {
        auto mesh = std::make_shared<SceneMesh>();
        for (const auto& p : v.geometry.mesh->vertices) mesh->vertices.push_back(p.cast<float>());
        for (const auto& p : v.geometry.mesh->normals) mesh->normals.push_back(p.cast<float>());
        mesh->indices = v.geometry.mesh->indices;
        ref.mesh = std::move(mesh);
      }
      r->visuals.push_back(std::move(ref));
    }
  }

  r->world_to_local.resize(num_bodies);
  r->com_origin.resize(num_bodies);
  w.robots.push_back(std::move(r));
  w.RecomputeStateSize();

  // Start pose: the base where asked, joints at their initial positions, at rest.
  const int handle = int(w.robots.size()) - 1;
  Impl::Robot& rr = *w.robots.back();
  const Eigen::Isometry3d base =
      options.use_model_base_pose ? m.initial_base_pose : options.base_pose;
  {
    const Eigen::Isometry3d world_from_com = base * props[0].root_from_com;
    rr.mb->setBasePos(ToBt(Eigen::Vector3d(world_from_com.translation())));
    rr.mb->setWorldToBaseRot(ToBt(Eigen::Quaterniond(world_from_com.rotation()).inverse()));
    rr.mb->setBaseVel(btVector3(0, 0, 0));
    rr.mb->setBaseOmega(btVector3(0, 0, 0));
  }
  for (size_t k = 0; k < rr.joint_indices.size(); ++k) {
    rr.mb->setJointPos(rr.joint_bt_link[k],
                       btScalar(rr.model.joints[rr.joint_indices[k]].initial_position));
    rr.mb->setJointVel(rr.joint_bt_link[k], 0);
  }
  w.AfterStateChange();
  return handle;
}

void PhysicsWorld::SetCommands(int robot, const Eigen::Ref<const Eigen::VectorXd>& commands) {
  Impl::Robot& r = impl_->GetRobot(robot);
  if (commands.size() != r.commands.size()) {
    throw ArgError("commands", "expected " + std::to_string(r.commands.size()) + " values, got " +
                                   std::to_string(commands.size()));
  }
  CheckFinite(commands, "commands");
  for (Eigen::Index a = 0; a < commands.size(); ++a) {
    const double limit = r.actuator_effort[a];
    r.commands[a] = limit > 0.0 ? std::clamp(commands[a], -limit, limit) : commands[a];
  }
}

const Eigen::VectorXd& PhysicsWorld::Commands(int robot) const {
  return impl_->GetRobot(robot).commands;
}
int PhysicsWorld::num_actuators(int robot) const {
  return int(impl_->GetRobot(robot).commands.size());
}

StepStatus PhysicsWorld::StepControl() {
  Impl& w = *impl_;
  w.WriteState(w.last_good);
  // A control step starts from positions and velocities only (see CanonicalDispatcher).
  w.dispatcher->ClearAllManifolds();
  const btScalar h = btScalar(w.config.substep);
  StepStatus status = StepStatus::kOk;
  for (int s = 0; s < w.config.substeps_per_control; ++s) {
    // Torques are cleared by Bullet after every step: apply them before each one.
    for (auto& rp : w.robots) {
      if (rp->rows) rp->rows->RecordVelocities();
      for (size_t a = 0; a < rp->actuator_bt_link.size(); ++a) {
        rp->mb->addJointTorque(rp->actuator_bt_link[a], btScalar(rp->commands[a]));
      }
    }
    for (auto& bp : w.blocks) {
      if (bp->rows) bp->rows->RecordVelocities();
    }
    w.UpdateColliders();
    w.world->stepSimulation(h, 0, h);
    if (!w.AllFinite()) {
      status = StepStatus::kNonFinite;
      break;
    }
  }
  if (status == StepStatus::kOk) {
    w.time += control_period();
    w.UpdateColliders();
    status = w.CheckBounds();
  }
  if (status != StepStatus::kOk) w.ReadState(w.last_good);
  return status;
}

// ---- Robot queries ------------------------------------------------------------------------------

Eigen::Isometry3d PhysicsWorld::LinkTransform(int robot, int link) const {
  const Impl::Robot& r = impl_->GetRobot(robot);
  if (link < 0 || link >= int(r.model.links.size())) {
    throw ArgError("link", "no link with index " + std::to_string(link));
  }
  const int b = r.link_body[link];
  return FromBt(impl_->BodyWorld(r, b)) * r.com_from_root[b] * r.root_from_link[link];
}

Eigen::Vector3d PhysicsWorld::BasePosition(int robot) const {
  return LinkTransform(robot, impl_->GetRobot(robot).model.root_link).translation();
}

Eigen::Quaterniond PhysicsWorld::BaseOrientation(int robot) const {
  return Eigen::Quaterniond(
      LinkTransform(robot, impl_->GetRobot(robot).model.root_link).rotation());
}

Eigen::Vector4d PhysicsWorld::BaseQuaternionWxyz(int robot) const {
  const Eigen::Quaterniond q = BaseOrientation(robot);
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

Eigen::Vector3d PhysicsWorld::BaseLinearVelocity(int robot) const {
  const Impl::Robot& r = impl_->GetRobot(robot);
  const Eigen::Vector3d v_com = FromBt(r.mb->getBaseVel());
  const Eigen::Vector3d w = FromBt(r.mb->getBaseOmega());
  const Eigen::Vector3d com = FromBt(r.com_origin[0]);
  return v_com + w.cross(BasePosition(robot) - com);
}

Eigen::Vector3d PhysicsWorld::BaseAngularVelocityWorld(int robot) const {
  return FromBt(impl_->GetRobot(robot).mb->getBaseOmega());
}

Eigen::Vector3d PhysicsWorld::BaseAngularVelocityBody(int robot) const {
  return BaseOrientation(robot).conjugate() * BaseAngularVelocityWorld(robot);
}

const std::vector<int>& PhysicsWorld::JointIndices(int robot) const {
  return impl_->GetRobot(robot).joint_indices;
}
int PhysicsWorld::num_joints(int robot) const {
  return int(impl_->GetRobot(robot).joint_indices.size());
}

void PhysicsWorld::GetJointPositions(int robot, Eigen::Ref<Eigen::VectorXd> q) const {
  const Impl::Robot& r = impl_->GetRobot(robot);
  if (q.size() != int(r.joint_bt_link.size())) throw ArgError("q", "wrong size");
  for (size_t k = 0; k < r.joint_bt_link.size(); ++k) q[k] = r.mb->getJointPos(r.joint_bt_link[k]);
}

void PhysicsWorld::GetJointVelocities(int robot, Eigen::Ref<Eigen::VectorXd> qd) const {
  const Impl::Robot& r = impl_->GetRobot(robot);
  if (qd.size() != int(r.joint_bt_link.size())) throw ArgError("qd", "wrong size");
  for (size_t k = 0; k < r.joint_bt_link.size(); ++k) {
    qd[k] = r.mb->getJointVel(r.joint_bt_link[k]);
  }
}

const RobotModel& PhysicsWorld::Model(int robot) const { return impl_->GetRobot(robot).model; }

void PhysicsWorld::SetBasePose(int robot, const Eigen::Isometry3d& world_from_root) {
  Impl::Robot& r = impl_->GetRobot(robot);
  if (!r.floating) throw ArgError("robot '" + r.name + "'", "has a fixed base");
  if (!world_from_root.matrix().allFinite()) throw ArgError("base pose", "must be finite");
  const Eigen::Isometry3d world_from_com = world_from_root * r.com_from_root[0].inverse();
  r.mb->setBasePos(ToBt(Eigen::Vector3d(world_from_com.translation())));
  r.mb->setWorldToBaseRot(
      ToBt(Eigen::Quaterniond(world_from_com.rotation()).normalized().inverse()));
  impl_->AfterStateChange();
}

void PhysicsWorld::SetBaseVelocity(int robot, const Eigen::Vector3d& linear,
                                   const Eigen::Vector3d& angular) {
  Impl::Robot& r = impl_->GetRobot(robot);
  if (!r.floating) throw ArgError("robot '" + r.name + "'", "has a fixed base");
  if (!linear.allFinite() || !angular.allFinite())
    throw ArgError("base velocity", "must be finite");
  const Eigen::Vector3d com = FromBt(r.com_origin[0]);
  const Eigen::Vector3d v_com = linear + angular.cross(com - BasePosition(robot));
  r.mb->setBaseVel(ToBt(v_com));
  r.mb->setBaseOmega(ToBt(angular));
}

void PhysicsWorld::SetJointPositions(int robot, const Eigen::Ref<const Eigen::VectorXd>& q) {
  Impl::Robot& r = impl_->GetRobot(robot);
  if (q.size() != int(r.joint_bt_link.size())) throw ArgError("q", "wrong size");
  CheckFinite(q, "q");
  for (size_t k = 0; k < r.joint_bt_link.size(); ++k) {
    r.mb->setJointPos(r.joint_bt_link[k], btScalar(q[k]));
  }
  impl_->AfterStateChange();
}

void PhysicsWorld::SetJointVelocities(int robot, const Eigen::Ref<const Eigen::VectorXd>& qd) {
  Impl::Robot& r = impl_->GetRobot(robot);
  if (qd.size() != int(r.joint_bt_link.size())) throw ArgError("qd", "wrong size");
  CheckFinite(qd, "qd");
  for (size_t k = 0; k < r.joint_bt_link.size(); ++k) {
    r.mb->setJointVel(r.joint_bt_link[k], btScalar(qd[k]));
  }
}

// ---- Blocks -------------------------------------------------------------------------------------

Eigen::Vector3d PhysicsWorld::BlockPosition(int block) const {
  return impl_->BlockCenter(impl_->GetBlock(block));
}

Eigen::Vector3d PhysicsWorld::BlockVelocity(int block) const {
  const Impl::Block& b = impl_->GetBlock(block);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int k = 0; k < b.mb->getNumLinks(); ++k) v += double(b.mb->getJointVel(k)) * b.axes[k];
  return v;
}

void PhysicsWorld::SetBlockJointPositions(int block, const Eigen::Ref<const Eigen::VectorXd>& q) {
  Impl::Block& b = impl_->GetBlock(block);
  if (q.size() != b.mb->getNumLinks()) throw ArgError("block q", "wrong size");
  CheckFinite(q, "block q");
  for (int k = 0; k < b.mb->getNumLinks(); ++k) {
    b.mb->setJointPos(k, btScalar(q[k]));
    b.mb->setJointVel(k, 0);
  }
  impl_->AfterStateChange();
}

// ---- State --------------------------------------------------------------------------------------

int PhysicsWorld::StateSize() const { return impl_->state_size; }

void PhysicsWorld::GetState(Eigen::Ref<Eigen::VectorXd> state) const {
  if (state.size() != impl_->state_size) {
    throw ArgError("state", "expected " + std::to_string(impl_->state_size) + " values, got " +
                                std::to_string(state.size()));
  }
  impl_->WriteState(state);
}

Eigen::VectorXd PhysicsWorld::GetState() const {
  Eigen::VectorXd s(impl_->state_size);
  impl_->WriteState(s);
  return s;
}

void PhysicsWorld::SetState(const Eigen::Ref<const Eigen::VectorXd>& state) {
  if (state.size() != impl_->state_size) {
    throw ArgError("state", "expected " + std::to_string(impl_->state_size) + " values, got " +
                                std::to_string(state.size()));
  }
  CheckFinite(state, "state");
  impl_->ReadState(state);
}

// ---- Scene --------------------------------------------------------------------------------------

void PhysicsWorld::AppendToScene(Scene* scene) const {
  const Impl& w = *impl_;
  if (w.ground) scene->floor_height = float(w.ground_height);
  for (int ri = 0; ri < int(w.robots.size()); ++ri) {
    const Impl::Robot& r = *w.robots[ri];
    for (const auto& ref : r.visuals) {
      SceneVisual v = MakeSceneVisual(ref.visual->geometry, ref.mesh);
      v.name = r.name + "/" + r.model.links[ref.link].name;
      v.rgba = ref.visual->rgba.cast<float>();
      v.pose = (LinkTransform(ri, ref.link) * ref.visual->origin).cast<float>();
      scene->visuals.push_back(std::move(v));
    }
  }
  for (const auto& s : w.statics) {
    SceneVisual v;
    v.name = s->spec.name;
    v.kind = ShapeKind::kBox;
    v.half_extents = s->spec.half_extents.cast<float>();
    v.rgba = s->spec.rgba.cast<float>();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = s->spec.rotation.toRotationMatrix();
    pose.translation() = s->spec.center;
    v.pose = pose.cast<float>();
    scene->visuals.push_back(std::move(v));
  }
  for (const auto& b : w.blocks) {
    SceneVisual v;
    v.name = b->spec.name;
    if (b->spec.shape == BlockShape::kBox) {
      v.kind = ShapeKind::kBox;
      v.half_extents = b->spec.half_extents.cast<float>();
    } else {
      v.kind = ShapeKind::kCylinder;
      v.radius = float(b->spec.half_extents.x());
      v.half_length = float(b->spec.half_extents.z());
    }
    v.rgba = b->spec.rgba.cast<float>();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = w.BlockCenter(*b);
    v.pose = pose.cast<float>();
    scene->visuals.push_back(std::move(v));
  }
}

}  // namespace brhpo
