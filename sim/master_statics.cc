#include "sim/master_statics.h"

#include <algorithm>
#include <string>

#include <Eigen/QR>

#include "sim/mjcf/model_names.h"
#include "sim/mujoco_model.h"
#include "src/core/joint_angles.h"

namespace spmtwin::sim {
namespace names = mjcf::names;

MasterStatics::MasterStatics(const mjModel* m) {
  for (std::size_t i = 0; i < kin::kBaseJoints.size(); ++i) {
    const char* joint = kin::JointName(kin::kBaseJoints[i]);
    motors_[i] = RequireId(m, mjOBJ_ACTUATOR, names::Motor(joint));
  }
  slider_motor_ = RequireId(m, mjOBJ_ACTUATOR, names::kSliderMotor);
  for (int actuator : {motors_[0], motors_[1], motors_[2], slider_motor_}) {
    if (!m->actuator_ctrllimited[actuator] || !(m->actuator_ctrlrange[2 * actuator + 1] > 0.0))
      throw MujocoError(std::string("the master's actuator '") +
                        mj_id2name(m, mjOBJ_ACTUATOR, actuator) +
                        "' has no limit (ctrllimited and a positive ctrlrange): the motors' "
                        "saturation needs one");
  }
  motor_limit_Nm_ = m->actuator_ctrlrange[2 * motors_[0] + 1];
  slider_limit_N_ = m->actuator_ctrlrange[2 * slider_motor_ + 1];

  const auto dof_of = [m](const char* joint) {
    return m->jnt_dofadr[RequireId(m, mjOBJ_JOINT, joint)];
  };
  free_dofs_ = {dof_of(kin::JointName(kin::MasterJoint::k1A)),
                dof_of(kin::JointName(kin::MasterJoint::k1B)),
                dof_of(kin::JointName(kin::MasterJoint::k1C)), dof_of(names::kSliderJoint),
                dof_of(names::kTriggerJoint)};
  // The master's joints: its hinges (a pinned master has no theta5A), the platform's free
  // joint, the slider and the trigger.
  std::vector<int> master_joints;
  for (const char* joint : kin::kMasterJointNames) {
    const int id = mj_name2id(m, mjOBJ_JOINT, joint);
    if (id >= 0) master_joints.push_back(id);
  }
  for (const char* joint : {names::kPlatformJoint, names::kSliderJoint, names::kTriggerJoint})
    master_joints.push_back(RequireId(m, mjOBJ_JOINT, joint));
  std::vector<bool> master_body(static_cast<std::size_t>(m->nbody), false);
  for (int joint : master_joints) {
    const int count = m->jnt_type[joint] == mjJNT_FREE ? 6 : 1;
    for (int k = 0; k < count; ++k) {
      const int dof = m->jnt_dofadr[joint] + k;
      if (std::find(free_dofs_.begin(), free_dofs_.end(), dof) == free_dofs_.end())
        passive_dofs_.push_back(dof);
    }
    master_body[static_cast<std::size_t>(m->jnt_bodyid[joint])] = true;
  }
  // A body moves with the master when it or a body it hangs from carries a master joint.
  for (int b = 1; b < m->nbody; ++b) {
    bool moves = false;
    for (int a = b; a > 0; a = m->body_parentid[a])
      moves |= master_body[static_cast<std::size_t>(a)];
    if (moves && m->body_mass[b] > 0.0) master_bodies_.push_back(b);
  }
  grip_body_ = mj_name2id(m, mjOBJ_BODY, names::kGripBody);
  for (const char* leg : {"A", "B", "C"})
    closure_welds_.push_back(RequireId(m, mjOBJ_EQUALITY, names::ClosureWeld(leg)));
}

Eigen::MatrixXd MasterStatics::AdmissibleVelocities(const mjModel* m, const mjData* d) const {
  // The closure welds' rows of the constraint Jacobian (dense or sparse storage).
  std::vector<int> rows;
  for (int i = 0; i < d->nefc; ++i) {
    if (d->efc_type[i] == mjCNSTR_EQUALITY &&
        std::find(closure_welds_.begin(), closure_welds_.end(), d->efc_id[i]) !=
            closure_welds_.end())
      rows.push_back(i);
  }
  if (rows.empty()) throw MujocoError("the master's closure welds are not in the constraints");
  const Eigen::Index nrows = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd Jc = Eigen::MatrixXd::Zero(nrows, m->nv);
  for (Eigen::Index r = 0; r < nrows; ++r) {
    const int i = rows[static_cast<std::size_t>(r)];
    if (mj_isSparse(m)) {
      for (int k = 0; k < d->efc_J_rownnz[i]; ++k) {
        const int adr = d->efc_J_rowadr[i] + k;
        Jc(r, d->efc_J_colind[adr]) = d->efc_J[adr];
      }
    } else {
      for (int v = 0; v < m->nv; ++v) Jc(r, v) = d->efc_J[i * m->nv + v];
    }
  }
  const Eigen::Index nfree = kMasterFreeCoordinates;
  const Eigen::Index npassive = static_cast<Eigen::Index>(passive_dofs_.size());
  Eigen::MatrixXd Jc_free(nrows, nfree), Jc_passive(nrows, npassive);
  for (Eigen::Index k = 0; k < nfree; ++k)
    Jc_free.col(k) = Jc.col(free_dofs_[static_cast<std::size_t>(k)]);
  for (Eigen::Index k = 0; k < npassive; ++k)
    Jc_passive.col(k) = Jc.col(passive_dofs_[static_cast<std::size_t>(k)]);
  // qp = -Jc_p^+ Jc_a qa: Jc_p has full column rank away from the serial singularities.
  const Eigen::MatrixXd passive_rates = -Jc_passive.colPivHouseholderQr().solve(Jc_free);
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(m->nv, nfree);
  for (Eigen::Index k = 0; k < nfree; ++k) N(free_dofs_[static_cast<std::size_t>(k)], k) = 1.0;
  for (Eigen::Index k = 0; k < npassive; ++k)
    N.row(passive_dofs_[static_cast<std::size_t>(k)]) = passive_rates.row(k);
  return N;
}

MasterEfforts MasterStatics::GravityCompensation(const mjModel* m, const mjData* d,
                                                 double carried_on_grip_kg) const {
  // G = sum over the master's bodies of Jcom^T m g: the generalized gravity force.
  Eigen::VectorXd G = Eigen::VectorXd::Zero(m->nv);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, m->nv);
  const Eigen::Map<const Eigen::Vector3d> gravity(m->opt.gravity);
  for (int b : master_bodies_) {
    mj_jacBodyCom(m, d, jacp.data(), nullptr, b);
    const double mass = m->body_mass[b] - (b == grip_body_ ? carried_on_grip_kg : 0.0);
    G += jacp.transpose() * (mass * gravity);
  }
  const Eigen::VectorXd efforts = -AdmissibleVelocities(m, d).transpose() * G;
  MasterEfforts out;
  out.motor_torques_Nm = efforts.head<3>();
  out.slider_force_N = efforts(static_cast<Eigen::Index>(MasterFreeCoordinate::kSlider));
  return out;
}

}  // namespace spmtwin::sim
