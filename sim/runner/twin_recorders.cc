#include "sim/runner/twin_recorders.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "src/math/rotation.h"

namespace spmtwin::sim {

void GroundTruthRecorder::Record(const ControlTick& tick, LogRow& row) {
  const Eigen::Quaterniond truth = binding_.PlatformQuaternion(tick.data);
  const Eigen::Quaterniond q = kin::CanonicalQuaternion(truth);
  const kin::EulerZXZ euler = kin::EulerFromRotation(truth.toRotationMatrix());
  row.Number("time_s", tick.time_s);
  row.Number("gt_qw", q.w());
  row.Number("gt_qx", q.x());
  row.Number("gt_qy", q.y());
  row.Number("gt_qz", q.z());
  row.Number("gt_psi_rad", euler.psi);
  row.Number("gt_theta_rad", euler.theta);
  row.Number("gt_phi_rad", euler.phi);
}

void MechanismRecorder::Record(const ControlTick& tick, LogRow& row) {
  const ClosureResidual closure = binding_.Closure(tick.data);
  const double hand_lag =
      kin::RotationAngleBetween(hand_.At(tick.time_s), binding_.PlatformQuaternion(tick.data));
  closure_rad_.Add(closure.max_angle_rad);
  closure_m_.Add(closure.max_position_m);
  hand_lag_rad_.Add(hand_lag);
  row.Number("closure_residual_rad", closure.max_angle_rad);
  row.Number("closure_residual_m", closure.max_position_m);
  row.Number("hand_lag_rad", hand_lag);
}

void MechanismRecorder::Summarize(SummaryWriter& summary) const {
  summary.BeginObject("closure_residual");
  summary.Number("max_rad", closure_rad_.max());
  summary.Number("mean_rad", closure_rad_.mean());
  summary.Number("max_m", closure_m_.max());
  summary.EndObject();
  summary.Number("hand_lag_max_rad", hand_lag_rad_.max());
}

namespace {

void WrenchColumns(LogRow& row, const char* prefix, const SlaveWrench& w) {
  const std::string p(prefix);
  row.Number(p + "_fx_N", w.force_N.x());
  row.Number(p + "_fy_N", w.force_N.y());
  row.Number(p + "_fz_N", w.force_N.z());
  row.Number(p + "_mx_Nm", w.moment_rcm_Nm.x());
  row.Number(p + "_my_Nm", w.moment_rcm_Nm.y());
  row.Number(p + "_mz_Nm", w.moment_rcm_Nm.z());
}

}  // namespace

void SlaveForceRecorder::Record(const ControlTick& tick, LogRow& row) {
  (void)tick;
  const SlaveForceReadings& r = readings_;
  if (r.contacts > 0) {
    contact_force_N_.Add(r.contact.force_N.norm());
    sensor_error_N_.Add((r.sensor.force_N - r.contact.force_N).norm());
    if (r.servo_estimate_valid)
      servo_error_N_.Add((r.servo_estimate.force_N - r.contact.force_N).norm());
  }
  row.Integer("instrument_contacts", r.contacts);
  WrenchColumns(row, "contact", r.contact);
  WrenchColumns(row, "ft", r.sensor);
  WrenchColumns(row, "servo", r.servo_estimate);
  row.Integer("servo_valid", r.servo_estimate_valid);
  row.Number("tissue_indentation_m", r.tissue_indentation_m);
  row.Number("tissue_force_N", r.tissue_model_force_N);
}

void SlaveForceRecorder::Summarize(SummaryWriter& out) const {
  const double sensor_rms = sensor_error_N_.rms(), servo_rms = servo_error_N_.rms();
  const double peak_N = contact_force_N_.max();
  const double percent = peak_N > 0.0 ? 100.0 / peak_N : 0.0;
  out.BeginObject("slave_forces");
  out.Integer("contact_ticks", contact_force_N_.count());
  out.Number("contact_peak_N", peak_N);
  out.Number("ft_sensor_rms_error_N", sensor_rms);
  out.Number("ft_sensor_rms_error_percent_of_peak", sensor_rms * percent);
  out.Number("servo_estimate_rms_error_N", servo_rms);
  out.Number("servo_estimate_rms_error_percent_of_peak", servo_rms * percent);
  out.EndObject();
}

HandPortRecorder::HandPortRecorder(const mjModel* model, int grip_weld, int finger_actuator,
                                   const OperatorHand* operator_hand, int grip_body)
    : grip_weld_(grip_weld),
      finger_(finger_actuator),
      operator_hand_(operator_hand),
      grip_body_(grip_body),
      scratch_(static_cast<std::size_t>(model->nv)) {}

double HandPortRecorder::MechanicalEnergy(const mjModel* m, const mjData* d) {
  double potential = 0.0;
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_mocapid[b] >= 0) continue;  // moved by the scenario, not by the dynamics
    double mass = m->body_mass[b];
    if (b == grip_body_ && operator_hand_ != nullptr && operator_hand_->holding())
      mass -= operator_hand_->impedance().mass_kg;  // its weight carried by the operator
    for (int a = 0; a < 3; ++a) potential -= mass * m->opt.gravity[a] * d->xipos[3 * b + a];
  }
  double* M_qvel = scratch_.data();
  mj_mulM(m, d, M_qvel, d->qvel);
  double kinetic = 0.0;
  for (int i = 0; i < m->nv; ++i) kinetic += 0.5 * d->qvel[i] * M_qvel[i];
  return potential + kinetic;
}

void HandPortRecorder::Update(const mjModel* m, const mjData* d) {
  double power = operator_hand_ != nullptr ? operator_hand_->power_W() : 0.0;
  if (grip_weld_ >= 0 && m->eq_active[grip_weld_]) {
    for (int r = 0; r < d->nefc; ++r) {
      if (d->efc_type[r] == mjCNSTR_EQUALITY && d->efc_id[r] == grip_weld_)
        power += d->efc_force[r] * d->efc_vel[r];
    }
  }
  if (finger_ >= 0) power += d->actuator_force[finger_] * d->actuator_velocity[finger_];
  const double work = power * m->opt.timestep;
  power_W_ = power;
  work_J_ += work;
  (work >= 0.0 ? work_in_J_ : work_out_J_) += std::abs(work);
  received_max_J_ = std::max(received_max_J_, -work_J_);
  last_energy_J_ = MechanicalEnergy(m, d);
  if (std::isnan(first_energy_J_)) first_energy_J_ = last_energy_J_;
}

void HandPortRecorder::Record(const ControlTick& tick, LogRow& row) {
  (void)tick;
  row.Number("hand_power_W", power_W_);
  row.Number("hand_work_J", work_J_);
  if (operator_hand_ == nullptr) return;
  const kin::HandWrench& w = operator_hand_->wrench();
  static constexpr const char* kForce[] = {"hand_force_x_N", "hand_force_y_N", "hand_force_z_N"};
  static constexpr const char* kMoment[] = {"hand_moment_x_Nm", "hand_moment_y_Nm",
                                            "hand_moment_z_Nm"};
  for (int a = 0; a < 3; ++a) row.Number(kForce[a], w.force_N[a]);
  for (int a = 0; a < 3; ++a) row.Number(kMoment[a], w.moment_Nm[a]);
}

void HandPortRecorder::Summarize(SummaryWriter& out) const {
  out.BeginObject("hand_port");
  out.Number("work_J", work_J_);
  out.Number("work_in_J", work_in_J_);
  out.Number("work_out_J", work_out_J_);
  out.Number("received_max_J", received_max_J_);
  out.Number("model_energy_change_J", last_energy_J_ - first_energy_J_);
  if (operator_hand_ != nullptr) {
    const kin::OperatorImpedance& o = operator_hand_->impedance();
    out.BeginObject("operator");
    out.Text("preset", operator_hand_->name());
    out.Number("mass_kg", o.mass_kg);
    out.Number("stiffness_N_per_m", o.stiffness_N_per_m);
    out.Number("damping_Ns_per_m", o.damping_Ns_per_m);
    out.Number("inertia_kgm2", o.inertia_kgm2);
    out.Number("rotational_stiffness_Nm_per_rad", o.rotational_stiffness_Nm_per_rad);
    out.Number("rotational_damping_Nms_per_rad", o.rotational_damping_Nms_per_rad);
    out.EndObject();
  }
  out.EndObject();
}

}  // namespace spmtwin::sim
