#include "sim/slave_forces.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "sim/mjcf/model_names.h"
#include "sim/mujoco_model.h"

namespace spmtwin::sim {
namespace {

using Eigen::Vector3d;

Vector3d At(const double* p) { return Eigen::Map<const Vector3d>(p); }

// A site's rotation (site frame to world).
Eigen::Matrix3d SiteRotation(const mjData* d, int site) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
}

}  // namespace

SlaveForceSensing::SlaveForceSensing(const mjModel* m) {
  namespace names = mjcf::names;
  instrument_body_ = RequireId(m, mjOBJ_BODY, "slave_instrument");
  wrist_body_ = RequireId(m, mjOBJ_BODY, names::kWristBody);
  tissue_geom_ = RequireId(m, mjOBJ_GEOM, names::kTissueGeom);
  tip_site_ = RequireId(m, mjOBJ_SITE, names::kToolTipSite);
  ft_site_ = RequireId(m, mjOBJ_SITE, names::kForceTorqueSite);
  force_sensor_ = m->sensor_adr[RequireId(m, mjOBJ_SENSOR, names::kForceSensor)];
  torque_sensor_ = m->sensor_adr[RequireId(m, mjOBJ_SENSOR, names::kTorqueSensor)];
  tissue_joint_ = RequireId(m, mjOBJ_JOINT, names::kTissueJoint);
  tissue_sensor_ =
      m->sensor_adr[RequireId(m, mjOBJ_SENSOR, names::JointSensor(names::kTissueJoint))];
  for (std::size_t i = 0; i < dof_.size(); ++i)
    dof_[i] = m->jnt_dofadr[RequireId(m, mjOBJ_JOINT, names::kSlaveJoints[i])];
  wrist_mass_kg_ = m->body_subtreemass[wrist_body_];
  jacp_.resize(3 * static_cast<std::size_t>(m->nv));
  rcm_ = At(m->body_pos + 3 * RequireId(m, mjOBJ_BODY, names::kSlaveFirstLink));
}

bool SlaveForceSensing::OnInstrument(const mjModel* m, int geom) const {
  // The instrument's subtree: the shaft, the wrist and the jaws.
  for (int body = m->geom_bodyid[geom]; body > 0; body = m->body_parentid[body]) {
    if (body == instrument_body_) return true;
  }
  return false;
}

SlaveForceReadings SlaveForceSensing::Read(const mjModel* m, const mjData* d) const {
  SlaveForceReadings r;
  r.time_s = d->time - m->opt.timestep;  // the state the step solved (d->time is already past it)

  // The truth: every instrument-tissue contact's force, on the instrument.
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool instrument_is_1 = OnInstrument(m, c.geom1) && c.geom2 == tissue_geom_;
    const bool instrument_is_2 = OnInstrument(m, c.geom2) && c.geom1 == tissue_geom_;
    if (!instrument_is_1 && !instrument_is_2) continue;
    double local[6];
    mj_contactForce(m, d, i, local);
    // The contact frame's rows are its axes in the world; the force is geom1's on geom2.
    const Eigen::Matrix3d frame =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(c.frame);
    Vector3d force = frame.transpose() * Vector3d(local[0], local[1], local[2]);
    if (instrument_is_1) force = -force;
    r.contact.force_N += force;
    r.contact.moment_rcm_Nm += (At(c.pos) - rcm_).cross(force);
    ++r.contacts;
  }

  // The F/T sensor: the shaft's force and torque on the wrist (in the site frame, torque
  // about the site). Without contact they hold the wrist's weight; remove it, and what is
  // left is the environment's force on the wrist, seen from the other side.
  const Vector3d gravity = At(m->opt.gravity);
  const Eigen::Matrix3d R_site = SiteRotation(d, ft_site_);
  const Vector3d p_site = At(d->site_xpos + 3 * ft_site_);
  const Vector3d weight = wrist_mass_kg_ * gravity;
  const Vector3d com_from_site = At(d->subtree_com + 3 * wrist_body_) - p_site;
  const Vector3d sensed_force = R_site * At(d->sensordata + force_sensor_);
  const Vector3d sensed_torque = R_site * At(d->sensordata + torque_sensor_);
  r.sensor.force_N = -sensed_force - weight;
  const Vector3d moment_site = -sensed_torque - com_from_site.cross(weight);
  r.sensor.moment_rcm_Nm = moment_site + (p_site - rcm_).cross(r.sensor.force_N);

  // The servos' estimate: what the joints' efforts do not explain by gravity and damping.
  mj_jacSite(m, d, jacp_.data(), nullptr, tip_site_);  // 3 x nv, row-major
  Eigen::Matrix<double, 3, 4> J;  // the tip's position over q1, q2, q3, insertion
  Eigen::Vector4d tau;
  for (std::size_t i = 0; i < dof_.size(); ++i) {
    const int v = dof_[i];
    for (int row = 0; row < 3; ++row)
      J(row, static_cast<Eigen::Index>(i)) = jacp_[static_cast<std::size_t>(row * m->nv + v)];
    tau(static_cast<Eigen::Index>(i)) = d->qfrc_bias[v] - d->qfrc_actuator[v] - d->qfrc_passive[v];
  }
  // J^T F = tau in the least-squares sense (J J^T is regular while the tip is off the RCM).
  const Eigen::Matrix3d JJt = J * J.transpose();
  const Vector3d tip = At(d->site_xpos + 3 * tip_site_);
  // With the tip at the RCM (insertion ~0) the joints cannot tell a force: no estimate.
  r.servo_estimate_valid = (tip - rcm_).norm() > kMinLeverForEstimate_m;
  if (r.servo_estimate_valid) r.servo_estimate.force_N = JJt.ldlt().solve(J * tau);
  r.servo_estimate.moment_rcm_Nm = (tip - rcm_).cross(r.servo_estimate.force_N);

  // The tissue's own state and its law, positive into the tissue: the spring's rest holds the
  // block's weight at q = 0, so what the instrument must push is k d + c d'.
  const int vadr = m->jnt_dofadr[tissue_joint_];
  r.tissue_indentation_m = -d->sensordata[tissue_sensor_];  // the solved step's position
  r.tissue_rate_m_s = -d->qvel[vadr];
  r.tissue_model_force_N = m->jnt_stiffness[tissue_joint_] * r.tissue_indentation_m +
                           m->dof_damping[vadr] * r.tissue_rate_m_s;
  return r;
}

}  // namespace spmtwin::sim
