// JointRowsConstraint: MuJoCo's joint model for one btMultiBody as implicit solver rows
// (internal to sim/physics; includes Bullet).
//
// Per 1-DOF joint, solved by Bullet's multibody solver together with the contacts:
//   - armature A and damping b: one unbounded velocity row with a unit Jacobian on the DOF,
//     target v_old * A / (A + b h) and compliance c = 1 / (A + b h), so its impulse is
//     -A (v_new - v_old) - b h v_new (MuJoCo's armature with implicit damping);
//   - dry friction f (URDF <dynamics friction>): a row with target 0 and bounds [-f h, f h];
//   - limits: one-sided soft rows, emitted only while the joint is beyond a limit, with
//     MuJoCo's reference acceleration -bb v - k r and impedance d(r) from the default solref
//     (0.02, 1; the time constant raised to 2 h as MuJoCo does) and solimp (0.9, 0.95, 0.001).
// v_old is the DOF velocity recorded by RecordVelocities() just before each stepSimulation.
// The rows do not depend on any history besides v_old, so the constraint holds no state that
// a saved world state would miss.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include <vector>

namespace brhpo::physics_detail {

struct DofRowSpec {
  int link = 0;           // btMultiBody link index (1-DOF revolute or prismatic)
  double armature = 0.0;  // kg m^2 or kg
  double damping = 0.0;   // N m s/rad or N s/m
  double friction = 0.0;  // N m or N
  bool limited = false;
  double lower = 0.0;  // rad or m
  double upper = 0.0;  // rad or m
};

class JointRowsConstraint : public btMultiBodyConstraint {
 public:
  // body must outlive the constraint; substep h in seconds.
  JointRowsConstraint(btMultiBody* body, std::vector<DofRowSpec> dofs, double substep);

  // Stores each DOF's current velocity as v_old for the next solver call.
  void RecordVelocities();

  void finalizeMultiDof() override {}
  // No island (-1): the world then neither merges islands through this constraint nor orders
  // it by the history-dependent island numbering, which keeps runs bit-identical after a
  // restore. The world solves all islands at once (split islands off).
  int getIslandIdA() const override { return -1; }
  int getIslandIdB() const override { return -1; }
  void debugDraw(btIDebugDraw*) override {}
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;

 private:
  // Appends one row with a unit Jacobian on velocity index `dof` of the body, scaled by
  // `sign`; returns D = J M^-1 J^T and writes the row's current relative velocity.
  btMultiBodySolverConstraint& AddUnitRow(btMultiBodyConstraintArray& rows,
                                          btMultiBodyJacobianData& data, int dof, double sign,
                                          double* diag, double* rel_vel);

  std::vector<DofRowSpec> dofs_;  // (num dofs)
  std::vector<int> dof_index_;    // velocity-vector index 6 + dof offset, (num dofs)
  std::vector<double> v_old_;     // recorded velocities, (num dofs)
  double h_;                      // substep, s
};

}  // namespace brhpo::physics_detail
