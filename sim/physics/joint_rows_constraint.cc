#include "sim/physics/joint_rows_constraint.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace brhpo::physics_detail {
namespace {

// MuJoCo's default joint-limit softness (solref, solimp).
constexpr double kTimeConst = 0.02;  // s; raised to 2 h when the substep is longer
constexpr double kDampRatio = 1.0;
constexpr double kImpedance0 = 0.9;
constexpr double kImpedanceWidth = 0.95;
constexpr double kWidth = 0.001;  // m or rad
constexpr double kMid = 0.5;
constexpr double kPower = 2.0;

// MuJoCo's impedance d(r): from kImpedance0 at r = 0 to kImpedanceWidth at |r| >= kWidth.
double Impedance(double violation) {
  const double x = std::min(1.0, std::abs(violation) / kWidth);
  double y;
  if (x <= kMid) {
    y = std::pow(x, kPower) / std::pow(kMid, kPower - 1.0);
  } else {
    y = 1.0 - std::pow(1.0 - x, kPower) / std::pow(1.0 - kMid, kPower - 1.0);
  }
  return kImpedance0 + y * (kImpedanceWidth - kImpedance0);
}

}  // namespace

JointRowsConstraint::JointRowsConstraint(btMultiBody* body, std::vector<DofRowSpec> dofs,
                                         double substep)
    : btMultiBodyConstraint(body, nullptr, -1, -1, 1, false, /*type=*/0),
      dofs_(std::move(dofs)),
      h_(substep) {
  dof_index_.reserve(dofs_.size());
  for (const auto& d : dofs_) dof_index_.push_back(6 + body->getLink(d.link).m_dofOffset);
  v_old_.assign(dofs_.size(), 0.0);
}

void JointRowsConstraint::RecordVelocities() {
  const btScalar* v = m_bodyA->getVelocityVector();
  for (size_t i = 0; i < dofs_.size(); ++i) v_old_[i] = v[dof_index_[i]];
}

btMultiBodySolverConstraint& JointRowsConstraint::AddUnitRow(btMultiBodyConstraintArray& rows,
                                                             btMultiBodyJacobianData& data, int dof,
                                                             double sign, double* diag,
                                                             double* rel_vel) {
  btMultiBody* mb = m_bodyA;
  const int ndof = mb->getNumDofs() + 6;
  btMultiBodySolverConstraint& row = rows.expandNonInitializing();
  row.m_solverBodyIdA = -1;
  row.m_solverBodyIdB = -1;
  row.m_multiBodyA = mb;
  row.m_multiBodyB = nullptr;
  row.m_linkA = -1;
  row.m_linkB = -1;
  row.m_orgConstraint = nullptr;
  row.m_orgDofIndex = -1;
  row.m_originalContactPoint = nullptr;
  row.m_overrideNumSolverIterations = -1;
  row.m_frictionIndex = 0;

  // Per-body delta-velocity slot, shared by every row of this body in this solve.
  row.m_deltaVelAindex = mb->getCompanionId();
  if (row.m_deltaVelAindex < 0) {
    row.m_deltaVelAindex = data.m_deltaVelocities.size();
    mb->setCompanionId(row.m_deltaVelAindex);
    data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof, btScalar(0));
  }
  // Jacobian: sign on the DOF, zero elsewhere; its response M^-1 J^T.
  row.m_jacAindex = data.m_jacobians.size();
  data.m_jacobians.resize(data.m_jacobians.size() + ndof, btScalar(0));
  data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + ndof,
                                           btScalar(0));
  btScalar* jac = &data.m_jacobians[row.m_jacAindex];
  jac[dof] = btScalar(sign);
  btScalar* response = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
  mb->calcAccelerationDeltasMultiDof(jac, response, data.scratch_r, data.scratch_v);
  *diag = sign * response[dof];
  *rel_vel = sign * mb->getVelocityVector()[dof];

  // Joint-space row: no Cartesian normals (they only feed constraint-force reporting).
  row.m_relpos1CrossNormal.setZero();
  row.m_contactNormal1.setZero();
  row.m_relpos2CrossNormal.setZero();
  row.m_contactNormal2.setZero();
  row.m_angularComponentA.setZero();
  row.m_angularComponentB.setZero();
  row.m_friction = 0;
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;
  row.m_rhsPenetration = 0;
  return row;
}

void JointRowsConstraint::createConstraintRows(btMultiBodyConstraintArray& rows,
                                               btMultiBodyJacobianData& data,
                                               const btContactSolverInfo& info) {
  const double tc = std::max(kTimeConst, 2.0 * h_);
  const double dmax = kImpedanceWidth;
  const double bb = 2.0 / (dmax * tc);
  const double k_base = 1.0 / (dmax * dmax * tc * tc * kDampRatio * kDampRatio);

  for (size_t i = 0; i < dofs_.size(); ++i) {
    const DofRowSpec& spec = dofs_[i];
    const int dof = dof_index_[i];
    const double v_old = v_old_[i];
    double diag = 0.0;
    double rel_vel = 0.0;

    // The soft limit that applies now, if any: sign s = +1 at the lower limit, -1 at the
    // upper; the row in DOF coordinates is v = s t_lim - c_lim mu, with s mu >= 0.
    double lim_sign = 0.0;
    double lim_target = 0.0;  // t_lim, along s
    double lim_c = 0.0;
    if (spec.limited) {
      const double q = m_bodyA->getJointPos(spec.link);
      const double r_lower = q - spec.lower;
      const double r_upper = spec.upper - q;
      const double r = std::min(r_lower, r_upper);
      if (r < 0.0) {
        lim_sign = r_lower < r_upper ? 1.0 : -1.0;
        const double d = Impedance(r);
        const double v = lim_sign * v_old;
        lim_target = v + h_ * (-bb * v - d * k_base * r);
        // MuJoCo's regularizer R = (1 - d) / d * invweight, invweight ~ 1 / (A + M_jj);
        // the factor invweight is applied once the row's D = 1 / M_jj is known.
        lim_c = (1.0 - d) / d;
      }
    }

    const double inertia = spec.armature + spec.damping * h_;
    if (inertia > 0.0) {
      // Armature and implicit damping: target t_a = v_old A / (A + b h), compliance
      // c_a = 1 / (A + b h). A violated limit on the same DOF is folded into this one row
      // (two rows with the same Jacobian converge very slowly under Gauss-Seidel): the
      // combined row has 1/c = 1/c_a + 1/c_lim and t = c (t_a/c_a + s t_lim/c_lim).
      btMultiBodySolverConstraint& row = AddUnitRow(rows, data, dof, 1.0, &diag, &rel_vel);
      const double c_a = 1.0 / inertia;
      const double t_a = v_old * spec.armature / inertia;
      double c = c_a;
      double target = t_a;
      if (lim_sign != 0.0) {
        const double c_lim = lim_c / (spec.armature + 1.0 / diag);
        // Is the limit needed? Predict the DOF velocity under the armature row alone.
        const double v_pred = (rel_vel * c_a + diag * t_a) / (c_a + diag);
        if (lim_sign * v_pred < lim_target) {
          c = 1.0 / (1.0 / c_a + 1.0 / c_lim);
          target = c * (t_a / c_a + lim_sign * lim_target / c_lim);
        }
      }
      row.m_jacDiagABInv = btScalar(1.0 / (diag + c));
      row.m_rhs = btScalar((target - rel_vel) / (diag + c));
      row.m_cfm = btScalar(c / (diag + c));
      row.m_lowerLimit = btScalar(-1e30);
      row.m_upperLimit = btScalar(1e30);
    } else if (lim_sign != 0.0) {
      // A limit on a DOF without armature or damping: a one-sided row of its own.
      btMultiBodySolverConstraint& row = AddUnitRow(rows, data, dof, lim_sign, &diag, &rel_vel);
      const double c = lim_c * diag;  // invweight = 1 / M_jj = D
      row.m_jacDiagABInv = btScalar(1.0 / (diag + c));
      row.m_rhs = btScalar((lim_target - rel_vel) / (diag + c));
      row.m_cfm = btScalar(c / (diag + c));
      row.m_lowerLimit = 0;
      row.m_upperLimit = btScalar(1e30);
    }

    // Dry friction: stop the joint with at most f h of impulse.
    if (spec.friction > 0.0) {
      btMultiBodySolverConstraint& row = AddUnitRow(rows, data, dof, 1.0, &diag, &rel_vel);
      row.m_jacDiagABInv = btScalar(1.0 / diag);
      row.m_rhs = btScalar(-rel_vel / diag);
      row.m_cfm = 0;
      row.m_lowerLimit = btScalar(-spec.friction * h_);
      row.m_upperLimit = btScalar(spec.friction * h_);
    }
  }
}

}  // namespace brhpo::physics_detail
