#include "sim/controllers/teleop_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "sim/mjcf/model_names.h"
#include "sim/mujoco_model.h"
#include "src/core/units.h"
#include "src/master/master_jacobian.h"
#include "src/math/rotation.h"

namespace spmtwin::sim {
namespace {

// The gain of a first-order low-pass of cut-off `hz` sampled every `dt_s` (0 Hz: 1, no filter).
double LowPassGain(double hz, double dt_s) {
  return hz > 0.0 ? 1.0 - std::exp(-2.0 * M_PI * hz * dt_s) : 1.0;
}

// The largest share in [0, 1] of `add` that keeps `existing + share * add` within
// [-limit, limit] (0 when `existing` is already at or past the limit in that direction).
double Headroom(double existing, double add, double limit) {
  if (add == 0.0 || std::abs(existing + add) <= limit) return 1.0;
  const double room = std::copysign(limit, add) - existing;
  return std::clamp(room / add, 0.0, 1.0);
}

// A positive number, or the fallback when the key is absent.
double PositiveNumber(ControllerParams& params, std::string_view key, double fallback) {
  const double value = params.Number(key, fallback);
  if (!(value > 0.0)) params.Fail(key, "must be a positive number");
  return value;
}

std::unique_ptr<Controller> CreateTeleop(const ControllerContext& context) {
  const TeleopOptions options = ParseTeleopParams(*context.params, context.duration_s);
  if (mj_name2id(context.model, mjOBJ_BODY, mjcf::names::kSlaveFirstLink) < 0) {
    context.params->Fail("", "the model has no slave (use models/teleop.xml)");
  }
  if (options.haptics.clutch_hold() && !options.haptics.force_feedback) {
    try {
      MasterStatics check(context.model);
    } catch (const MujocoError& error) {
      context.params->Fail("clutch_hold",
                           std::string("the model lacks the master's motors: ") + error.what());
    }
  }
  if (options.haptics.has_stability_window() && context.slave_forces == nullptr)
    context.params->Fail("stability_window_s",
                         "the verdict reads the tissue: the model has no slave with force sensing");
  if (options.haptics.force_feedback) {
    if (context.slave_forces == nullptr)
      context.params->Fail("force_feedback", "the model's slave has no force sensing");
    try {
      MasterStatics check(context.model);
    } catch (const MujocoError& error) {
      context.params->Fail("force_feedback", std::string("the model lacks the master's motors: ") +
                                                 error.what() +
                                                 " (regenerate it: spmtwin model teleop)");
    }
  }
  return std::make_unique<TeleopController>(*context.master_model, context.model, context.data,
                                            context.joint_readings, context.control_rate_hz,
                                            options, context.slave_forces);
}

}  // namespace

const ControllerPlugin kTeleopPlugin = {kControllerAbiVersion, "teleop",
                                        "the tele-operation chain: master forward model, mapping "
                                        "with clutch, slave inverse model and safety",
                                        CreateTeleop};

bool TeleopOptions::ClutchPressed(double t) const {
  return std::any_of(clutch_s.begin(), clutch_s.end(),
                     [t](const std::pair<double, double>& pressed) {
                       return t >= pressed.first && t < pressed.second;
                     });
}

TeleopOptions ParseTeleopParams(ControllerParams& p, double duration_s) {
  TeleopOptions o;
  const std::string method = p.String("method", "serial");
  const std::optional<kin::FkmMethod> parsed = kin::ParseFkmMethod(method);
  if (!parsed) p.Fail("method", "unknown method '" + method + "' (" + kin::FkmMethodNames() + ")");
  o.method = *parsed;
  o.mapping.rotation_scale = PositiveNumber(p, "rotation_scale", 1.0);
  o.mapping.insertion_scale = PositiveNumber(p, "insertion_scale", o.mapping.insertion_scale);
  o.mapping.grip_scale = PositiveNumber(p, "grip_scale", o.mapping.grip_scale);
  o.mapping.grip_offset_rad = p.Angle("grip_offset", o.mapping.grip_offset_rad);
  if (p.Has("registration")) {
    const std::unique_ptr<ControllerParams> r = p.Map("registration");  // ZXZ angles of M in S
    o.mapping.R_SM = kin::RotationFromEuler(
        {r->Angle("psi", 0.0), r->Angle("theta", 0.0), r->Angle("phi", 0.0)});
  }
  o.max_joint_speed_rad_s = PositiveNumber(p, "max_joint_speed_rad_s", o.max_joint_speed_rad_s);
  o.max_insertion_speed_m_s =
      PositiveNumber(p, "max_insertion_speed_m_s", o.max_insertion_speed_m_s);
  o.max_grip_speed_rad_s = PositiveNumber(p, "max_grip_speed_rad_s", o.max_grip_speed_rad_s);
  o.singularity_margin_rad = p.Angle("singularity_margin", o.singularity_margin_rad);
  o.start_insertion_m = p.Number("start_insertion_m", o.start_insertion_m);
  HapticOptions& h = o.haptics;
  if (p.Has("force_feedback")) {
    const std::unique_ptr<ControllerParams> f = p.Map("force_feedback");
    h.force_feedback = f->Boolean("enabled", true);
    const std::string source = f->String("source", "sensor");
    if (source == "sensor")
      h.source = FeedbackSource::kSensor;
    else if (source == "servo_estimate")
      h.source = FeedbackSource::kServoEstimate;
    else if (source == "contact")
      h.source = FeedbackSource::kContact;
    else
      f->Fail("source", "unknown source '" + source + "' (sensor, servo_estimate or contact)");
    h.feedback_scale = f->Number("scale", h.feedback_scale);
    if (!(h.feedback_scale >= 0.0 && h.feedback_scale <= 100.0))
      f->Fail("scale", "must be a number in [0, 100]");
  }
  o.command_filter_hz = p.Number("command_filter_hz", 0.0);
  if (!(o.command_filter_hz >= 0.0 && o.command_filter_hz < 1e5))
    p.Fail("command_filter_hz", "must be a non-negative number of Hz (0: off)");
  h.delay_s = p.Number("delay_s", 0.0);
  if (!(h.delay_s >= 0.0 && h.delay_s <= 1.0)) p.Fail("delay_s", "must be in [0, 1] s");
  if (p.Has("passivity")) {
    const std::unique_ptr<ControllerParams> pc = p.Map("passivity");
    h.passivity = pc->Boolean("enabled", true);
    h.passivity_max_damping = pc->Number("max_damping", h.passivity_max_damping);
    if (!(h.passivity_max_damping > 0.0 && h.passivity_max_damping < 1e6))
      pc->Fail("max_damping", "must be a positive number (N m s/rad)");
    h.passivity_max_admittance = pc->Number("max_admittance", h.passivity_max_admittance);
    if (!(h.passivity_max_admittance > 0.0 && h.passivity_max_admittance < 1e6))
      pc->Fail("max_admittance", "must be a positive number (rad/(N m s))");
    h.passivity_margin_J = pc->Number("margin_J", h.passivity_margin_J);
    if (!(h.passivity_margin_J >= 0.0 && h.passivity_margin_J <= 1.0))
      pc->Fail("margin_J", "must be in [0, 1] J");
    const std::string method_name = pc->String("method", "tdpn");
    if (method_name == "tdpn")
      h.passivity_method = HapticOptions::PassivityMethod::kTdpn;
    else if (method_name == "wave")
      h.passivity_method = HapticOptions::PassivityMethod::kWave;
    else
      pc->Fail("method", "unknown method '" + method_name + "' (tdpn or wave)");
    if (pc->Has("wave_impedance")) {
      const std::unique_ptr<ControllerParams> w = pc->Map("wave_impedance");
      const double rotation = w->Number("rotation_Nms_per_rad", h.wave_impedance(0));
      const double axial = w->Number("axial_Ns_per_m", h.wave_impedance(3));
      if (!(rotation > 0.0 && rotation < 1e4))
        w->Fail("rotation_Nms_per_rad", "must be a positive number below 1e4 (N m s/rad)");
      if (!(axial > 0.0 && axial < 1e5))
        w->Fail("axial_Ns_per_m", "must be a positive number below 1e5 (N s/m)");
      h.wave_impedance << rotation, rotation, rotation, axial;
    }
    h.wave_force_filter_hz = pc->Number("wave_force_filter_hz", h.wave_force_filter_hz);
    if (!(h.wave_force_filter_hz >= 0.0 && h.wave_force_filter_hz < 1e4))
      pc->Fail("wave_force_filter_hz", "must be a non-negative number of Hz below 1e4 (0: off)");
  }
  if (h.passivity && !h.force_feedback)
    p.Fail("passivity", "guards the force feedback's channel: give force_feedback too");
  if (h.passivity && !(h.feedback_scale > 0.0))
    p.Fail("passivity", "needs a force_feedback scale above 0");
  if (p.HasAngle("follow_error")) {
    h.follow_error_tolerance_rad = p.Angle("follow_error", 0.0);
    if (!(h.follow_error_tolerance_rad > 0.0)) p.Fail("follow_error_deg", "must be positive");
  }
  if (p.HasAngle("alignment")) {
    h.alignment_tolerance_rad = p.Angle("alignment", 0.0);
    if (!(h.alignment_tolerance_rad > 0.0)) p.Fail("alignment_deg", "must be positive");
  }
  if (p.Has("clutch_hold")) {
    const std::unique_ptr<ControllerParams> c = p.Map("clutch_hold");
    h.clutch_hold_stiffness_Nm_per_rad = c->Number("stiffness_Nm_per_rad", 2.0);
    h.clutch_hold_damping_Nms_per_rad = c->Number("damping_Nms_per_rad", 0.05);
    if (!(h.clutch_hold_stiffness_Nm_per_rad >= 0.0 && h.clutch_hold_stiffness_Nm_per_rad < 1e4))
      c->Fail("stiffness_Nm_per_rad", "must be a non-negative number below 1e4");
    if (!(h.clutch_hold_damping_Nms_per_rad >= 0.0 && h.clutch_hold_damping_Nms_per_rad < 1e3))
      c->Fail("damping_Nms_per_rad", "must be a non-negative number below 1e3");
  }
  h.insertion_floor_m = p.Number("insertion_floor_m", 0.0);
  if (!(h.insertion_floor_m >= 0.0 && h.insertion_floor_m < 0.2))
    p.Fail("insertion_floor_m", "must be in [0, 0.2) m");
  if (p.Has("stability_window_s")) {
    const std::vector<std::vector<double>> window = p.NumberRows("stability_window_s", 2);
    if (window.size() != 1 || !(window[0][1] > window[0][0]) || window[0][0] < 0.0 ||
        window[0][1] > duration_s)
      p.Fail("stability_window_s", "expected [[start, end]] with 0 <= start < end <= duration_s");
    h.stability_window_s = {window[0][0], window[0][1]};
  }
  for (const std::vector<double>& interval : p.NumberRows("clutch_s", 2)) {
    const double start = interval[0], end = interval[1];
    if (!(end > start) || start < 0.0 || end > duration_s) {
      p.Fail("clutch_s", "each interval must be [start, end] with 0 <= start < end <= duration_s");
    }
    o.clutch_s.emplace_back(start, end);
  }
  return o;
}

TeleopController::TeleopController(const kin::AsBuiltDevice& master_model, const mjModel* model,
                                   mjData* data, const kin::MasterJointAngles* joint_readings,
                                   double control_rate_hz, TeleopOptions options,
                                   const SlaveForceReadings* slave_forces)
    : master_binding_(model),
      slave_binding_(model),
      joint_readings_(joint_readings),
      options_(std::move(options)),
      forward_model_(master_model, options_.method),
      mapping_(options_.mapping),
      geometry_(master_model.nominal()),
      control_period_s_(1.0 / control_rate_hz),
      to_slave_(options_.haptics.delay_s),
      to_master_(options_.haptics.delay_s),
      slave_forces_(slave_forces),
      master_port_(kin::PassivityPort::Side::kMaster, options_.haptics.tdpn(),
                   options_.haptics.passivity_max_damping, options_.haptics.passivity_margin_J),
      slave_port_(kin::PassivityPort::Side::kSlave, options_.haptics.tdpn(),
                  options_.haptics.passivity_max_admittance, options_.haptics.passivity_margin_J) {
  if (options_.haptics.force_feedback && slave_forces_ == nullptr)
    throw MujocoError("force feedback needs the slave's force sensing");
  if (options_.haptics.force_feedback || options_.haptics.clutch_hold())
    motors_ = std::make_unique<MasterStatics>(model);
  // The handle-to-instrument offset of the two home poses (the alignment check's reference).
  R_ET_home_ = options_.mapping.R_SM.transpose() * slave_.Forward(slave_.home()).R_ST;
  limits_.max_joint_step_rad = options_.max_joint_speed_rad_s / control_rate_hz;
  limits_.max_insertion_step_m = options_.max_insertion_speed_m_s / control_rate_hz;
  limits_.max_grip_step_rad = options_.max_grip_speed_rad_s / control_rate_hz;
  limits_.singularity_margin_rad = options_.singularity_margin_rad;
  summary_.singularity_margin_min_rad = std::numeric_limits<double>::infinity();
  kin::SlaveJoints start = slave_.home();
  start.insertion_m = options_.start_insertion_m;
  slave_binding_.SetJoints(data, start);
  mj_forward(model, data);
}

void TeleopController::Update(const ControlTick& tick, ActuatorCommands& commands) {
  TeleopTick now;
  if (!started_) {
    // Start from where the slave is: its sensed joints are the first command.
    previous_command_ = slave_binding_.JointSensors(tick.data);
    previous_time_s_ = tick.time_s;
    started_ = true;
  }
  const kin::SlavePose previous_pose = slave_.Forward(previous_command_);

  // The master's side: its forward model and buttons, sent to the slave.
  const kin::FkmResult fkm = forward_model_.Solve(*joint_readings_);
  const bool master_clutched = options_.ClutchPressed(tick.time_s);
  MasterSample sent;
  sent.valid = kin::HasValue(fkm.status);
  sent.clutched = master_clutched;
  if (sent.valid) {
    const kin::MasterCommand raw{fkm.R_0E, master_binding_.Slider(tick.data),
                                 master_binding_.Trigger(tick.data)};
    if (options_.command_filter_hz <= 0.0 || !have_filtered_) {
      filtered_ = raw;
      have_filtered_ = true;
    } else {
      const double a = LowPassGain(options_.command_filter_hz, control_period_s_);
      const Eigen::Quaterniond from(filtered_.R_0E), to(raw.R_0E);
      filtered_.R_0E = from.slerp(a, to).normalized().toRotationMatrix();
      filtered_.slider_m += a * (raw.slider_m - filtered_.slider_m);
      filtered_.trigger_rad += a * (raw.trigger_rad - filtered_.trigger_rad);
    }
    sent.command = filtered_;
  }
  // In the slave's energies (see RenderFeedback): the master's IN over the feedback scale.
  sent.in_J = options_.haptics.feedback_scale > 0.0
                  ? master_port_.in_J() / options_.haptics.feedback_scale
                  : 0.0;
  // Wave variables: the wave the master has now from the slave, v_m(t) (what it renders from
  // below), echoed: the slave gets v_m(t - T) = v_s(t - 2T) with this sample.
  if (options_.haptics.wave() && sent_to_master_)
    sent.wave_echo = to_master_.Received(tick.time_s).wave;
  to_slave_.Push(tick.time_s, sent);

  // The slave's side, on what has arrived.
  const MasterSample& arrived = to_slave_.Received(tick.time_s);
  now.fkm_status = fkm.status;
  now.clutched = arrived.clutched;
  const kin::SlavePose simulated = slave_binding_.InstrumentPose(tick.data);
  now.follow_error_rad = kin::RotationAngleBetween(simulated.R_ST, previous_pose.R_ST);
  if (now.follow_error_rad > options_.haptics.follow_error_tolerance_rad && !fault_) {
    fault_ = true;
    summary_.fault_time_s = tick.time_s;
  }
  now.fault = fault_;
  kin::SlavePose target = previous_pose;  // hold, unless the mapping says otherwise
  if (fault_) {
    // The slave holds where it was last sent; nothing re-engages.
  } else if (!arrived.valid) {
    now.fkm_hold = true;  // hold, and re-engage once the forward model answers again
  } else if (now.clutched) {
    // The slave holds; the mapping re-engages on release.
  } else {
    if (!mapping_.engaged()) {
      const Eigen::Matrix3d expected = options_.mapping.R_SM * arrived.command.R_0E * R_ET_home_;
      now.misalignment_rad = kin::RotationAngleBetween(expected, previous_pose.R_ST);
      if (now.misalignment_rad > options_.haptics.alignment_tolerance_rad) {
        now.alignment_refused = true;  // hold until the surgeon aligns the handle
      } else {
        mapping_.Engage(arrived.command, previous_pose);
        now.engaged_now = true;
        wave_compliance_at_engage_ = wave_compliance_;
        if (clutch_offset_pending_) {
          const Eigen::Matrix3d offset =
              previous_pose.R_ST.transpose() * options_.mapping.R_SM * arrived.command.R_0E;
          summary_.clutch_offset_change_max_rad =
              std::max(summary_.clutch_offset_change_max_rad,
                       kin::RotationAngleBetween(offset, offset_at_press_));
          clutch_offset_pending_ = false;
        }
      }
    }
    if (mapping_.engaged()) {
      target = mapping_.Map(arrived.command);
      if (options_.haptics.wave()) {
        now.wave_compliance = wave_compliance_ - wave_compliance_at_engage_;
        target = WithCompliance(target);
      }
    }
  }
  // The press of the clutch: where the handle is (held there while pressed), and the
  // handle-to-instrument offset then.
  if (now.clutched && !clutch_was_pressed_ && arrived.valid) {
    offset_at_press_ =
        previous_pose.R_ST.transpose() * options_.mapping.R_SM * arrived.command.R_0E;
    clutch_offset_pending_ = true;
  }
  clutch_was_pressed_ = now.clutched;
  if (target.insertion_m < options_.haptics.insertion_floor_m) {
    target.insertion_m = options_.haptics.insertion_floor_m;
    now.insertion_floored = true;
  }
  if ((now.clutched || now.fkm_hold || fault_) && mapping_.engaged())
    mapping_ = kin::TeleopMapping(options_.mapping);

  // The environment's effort on the instrument now (the readings of the last physics step).
  const Eigen::Vector4d measured =
      slave_forces_ != nullptr ? MeasuredEffort(simulated) : Eigen::Vector4d::Zero();
  if (slave_forces_ != nullptr && options_.haptics.wave()) {
    // The force the slave puts on the environment, in the channel's units (-scale times the
    // measured effort), through its low-pass: the wave carries it back and the compliance
    // yields to it.
    wave_force_ += LowPassGain(options_.haptics.wave_force_filter_hz, control_period_s_) *
                   (-options_.haptics.feedback_scale * measured - wave_force_);
    // The matched slave's compliance, integrated at every tick (applied to the mapped target
    // above, from its value at the engage).
    wave_compliance_ +=
        control_period_s_ * kin::WaveSlaveComplianceRate(arrived.wave_echo, wave_force_,
                                                         options_.haptics.wave_impedance);
  }
  if (slave_forces_ != nullptr) target = SlavePassivity(previous_pose, target, arrived, now);
  now.command = kin::ComputeSlaveCommand(slave_, target, previous_command_, limits_);
  const double dt = tick.time_s - previous_time_s_;
  kin::SlaveJoints velocity;
  if (dt > 0.0) {
    const kin::SlaveJoints& q = now.command.q;
    const kin::SlaveJoints& p = previous_command_;
    velocity = {(q.q1 - p.q1) / dt, (q.q2 - p.q2) / dt, (q.q3 - p.q3) / dt,
                (q.insertion_m - p.insertion_m) / dt, (q.grip_rad - p.grip_rad) / dt};
  }
  slave_binding_.Command(commands, now.command.q, velocity);
  now.commanded = slave_.Forward(now.command.q);
  now.command_step_rad = kin::RotationAngleBetween(now.commanded.R_ST, previous_pose.R_ST);

  // The slave's wrench, sent back; the master renders what has arrived.
  if (slave_forces_ != nullptr) {
    const SlaveForceReadings& f = *slave_forces_;
    const Eigen::Vector3d axis = simulated.R_ST.col(2);  // the instrument, into the patient
    // The slave port books the motion the servos were sent, against the measured effort.
    const Eigen::Vector4d flow = SlaveFlow(previous_pose, now.commanded);
    slave_port_.Account(measured, flow, arrived.in_J, control_period_s_);
    if (options_.haptics.wave())  // the matched end's damper, the layer's one dissipator
      wave_dissipated_J_ +=
          flow.dot(options_.haptics.wave_impedance.cwiseProduct(flow)) * control_period_s_;
    to_master_.Push(tick.time_s,
                    {measured.head<3>(), measured(3), slave_port_.in_J(),
                     kin::WaveFromSlave(wave_force_, options_.haptics.wave_impedance)});
    sent_to_master_ = true;
    now.environment_moment_S_Nm = f.contact.moment_rcm_Nm;
    now.environment_axial_N = f.contact.force_N.dot(axis);
  }
  if (motors_) RenderFeedback(tick, fkm, master_clutched, commands, now);

  previous_command_ = now.command.q;
  previous_time_s_ = tick.time_s;
  last_ = now;
}

Eigen::Vector4d TeleopController::SlaveFlow(const kin::SlavePose& from,
                                            const kin::SlavePose& to) const {
  Eigen::Vector4d flow;
  flow << kin::RotationVectorBetween(from.R_ST, to.R_ST) / control_period_s_,
      (to.insertion_m - from.insertion_m) / control_period_s_;
  return flow;
}

kin::SlavePose TeleopController::WithCompliance(const kin::SlavePose& target) const {
  const Eigen::Vector4d c = wave_compliance_ - wave_compliance_at_engage_;
  kin::SlavePose pose = target;
  pose.R_ST = kin::RotatedBy(c.head<3>(), target.R_ST);
  pose.insertion_m += c(3);
  return pose;
}

Eigen::Vector4d TeleopController::MeasuredEffort(const kin::SlavePose& pose) const {
  const SlaveForceReadings& f = *slave_forces_;
  const SlaveWrench& w = options_.haptics.source == FeedbackSource::kSensor ? f.sensor
                         : options_.haptics.source == FeedbackSource::kServoEstimate
                             ? f.servo_estimate
                             : f.contact;
  Eigen::Vector4d effort;
  effort << w.moment_rcm_Nm, w.force_N.dot(pose.R_ST.col(2));
  return effort;
}

kin::SlavePose TeleopController::SlavePassivity(const kin::SlavePose& previous,
                                                const kin::SlavePose& target,
                                                const MasterSample& arrived, TeleopTick& now) {
  const Eigen::Vector4d flow = SlaveFlow(previous, target);
  now.slave_port =
      slave_port_.Step(MeasuredEffort(previous), flow, arrived.in_J, control_period_s_);
  if (now.slave_port.gain <= 0.0) return target;
  // The motion the controller allows, from the previous command.
  const Eigen::Vector4d& allowed = now.slave_port.value;
  kin::SlavePose pose = target;
  pose.R_ST = kin::RotatedBy(allowed.head<3>() * control_period_s_, previous.R_ST);
  pose.insertion_m = previous.insertion_m + allowed(3) * control_period_s_;
  return pose;
}

void TeleopController::RenderFeedback(const ControlTick& tick, const kin::FkmResult& fkm,
                                      bool master_clutched, ActuatorCommands& commands,
                                      TeleopTick& now) {
  const SlaveSample arrived =
      slave_forces_ != nullptr ? to_master_.Received(tick.time_s) : SlaveSample{};
  const kin::TeleopMappingParams& map = options_.mapping;
  const double scale = options_.haptics.feedback_scale;
  const bool valid = kin::HasValue(fkm.status);
  const double slider_m = master_binding_.Slider(tick.data);
  // The paper's J = A^-1 B of the nominal device at the orientation read (through the
  // identified legs when calibrated: leg errors of 1e-3 rad change J by as much, relatively).
  const kin::MasterJacobian jacobian =
      valid ? kin::ComputeJacobian(geometry_, fkm.R_0E, kin::BaseAnglesOf(*joint_readings_))
            : kin::MasterJacobian{};
  const bool have_jacobian = valid && kin::HasValue(jacobian.status) && jacobian.J.allFinite();
  // The handle's velocity as the device knows it: omega = J thetadot from the base encoders
  // (backward differences: no lag beyond the tick, and the encoders' fine resolution), the
  // slider's rate from its sensor. The power the observer books is then the motors' own.
  Eigen::Vector4d velocity = Eigen::Vector4d::Zero();
  const double dt = control_period_s_;
  const kin::BaseAngles base = kin::BaseAnglesOf(*joint_readings_);
  const Eigen::Vector3d theta(base.theta1A, base.theta1B, base.theta1C);
  if (have_jacobian && have_previous_master_) {
    Eigen::Vector4d raw;
    raw << jacobian.J * (theta - previous_base_) / dt, (slider_m - previous_slider_m_) / dt;
    // The encoders' counts make the differences noisy; the observer rectifies noise into
    // energy, so it sees the velocity through a 50 Hz low-pass (3 ms of lag).
    constexpr double kVelocityFilterHz = 50.0;
    master_velocity_ += LowPassGain(kVelocityFilterHz, dt) * (raw - master_velocity_);
    velocity = master_velocity_;
  }
  previous_base_ = theta;
  previous_slider_m_ = slider_m;
  have_previous_master_ = true;
  // Power for power through the motion mapping: omega_S = k R_SM omega_M, so m_M = k R_SM^T m_S;
  // insertion = s slider, so F_slider = s F_axial.
  Eigen::Vector4d effort = Eigen::Vector4d::Zero();
  const bool render = valid && !master_clutched && !fault_ && mapping_.engaged();
  if (render && options_.haptics.wave()) {
    // The master's end of the wave channel, in the slave's units: the handle's motion
    // mapped (omega_S = k R_SM omega_M, insertion rate = s slider rate), the force back.
    Eigen::Vector4d velocity_S;
    velocity_S << map.rotation_scale * (map.R_SM * velocity.head<3>()),
        map.insertion_scale * velocity(3);
    const Eigen::Vector4d on_master_S =
        -kin::WaveMasterForce(velocity_S, arrived.wave, options_.haptics.wave_impedance);
    effort.head<3>() = map.rotation_scale * (map.R_SM.transpose() * on_master_S.head<3>());
    effort(3) = map.insertion_scale * on_master_S(3);
  } else if (render && options_.haptics.force_feedback) {
    effort.head<3>() = scale * map.rotation_scale * (map.R_SM.transpose() * arrived.moment_S_Nm);
    effort(3) = scale * map.insertion_scale * arrived.axial_N;
  }
  // While clutched, the motors hold the handle's orientation where it was when the clutch
  // went down (on the master's side: no delay).
  const HapticOptions& h = options_.haptics;
  const bool hold = h.clutch_hold();
  if (master_clutched && !master_clutch_was_pressed_ && valid) R_clutch_hold_ = fkm.R_0E;
  if (!master_clutched || valid) master_clutch_was_pressed_ = master_clutched;
  if (valid && master_clutched && hold) {
    const Eigen::AngleAxisd error(R_clutch_hold_ * fkm.R_0E.transpose());
    now.clutch_hold_moment_Nm = h.clutch_hold_stiffness_Nm_per_rad * error.angle() * error.axis() -
                                h.clutch_hold_damping_Nms_per_rad * velocity.head<3>();
  }
  // The channel's energies are the slave's: the master's efforts are `scale` times the
  // slave's for the same power, so its budget (the slave's IN) is scaled up by `scale`.
  const double budget_J = arrived.in_J * scale;
  now.master_port = master_port_.Step(effort, velocity, budget_J, dt);
  effort = now.master_port.value;
  if (!have_jacobian) {
    // No orientation or no Jacobian: nothing rendered.
    master_port_.Account(Eigen::Vector4d::Zero(), velocity, budget_J, dt);
    return;
  }
  // Saturation against what is left of each motor's range after the controllers before
  // this one (e.g. gravity compensation): the feedback and the hold are scaled down
  // together, keeping their direction, until every motor's total fits.
  const Eigen::Vector3d asked =
      jacobian.J.transpose() * (effort.head<3>() + now.clutch_hold_moment_Nm);
  double kept = 1.0;
  for (int k = 0; k < 3; ++k) {
    const int motor = motors_->motors()[static_cast<std::size_t>(k)];
    kept = std::min(kept, Headroom(commands.Get(motor), asked(k), motors_->motor_limit_Nm()));
  }
  const int slider = motors_->slider_motor();
  const double kept_slider = Headroom(commands.Get(slider), effort(3), motors_->slider_limit_N());
  now.feedback_saturated = kept < 1.0 || kept_slider < 1.0;
  const Eigen::Vector3d torques = kept * asked;
  const double slider_force = kept_slider * effort(3);
  for (int k = 0; k < 3; ++k)
    commands.Add(motors_->motors()[static_cast<std::size_t>(k)], torques(k));
  commands.Add(slider, slider_force);
  now.feedback_moment_M_Nm = effort.head<3>();
  now.motor_torques_Nm = torques;
  now.slider_force_N = slider_force;
  // What the motors render on the handle for the channel (J^-T tau without the local hold):
  // exactly kept times the asked effort, since tau = kept J^T (effort + hold).
  Eigen::Vector4d rendered;
  rendered << kept * effort.head<3>(), slider_force;
  master_port_.Account(rendered, velocity, budget_J, dt);
  if (scale > 0.0) {
    now.rendered_moment_S_Nm = map.R_SM * rendered.head<3>() / (scale * map.rotation_scale);
    now.rendered_axial_N = slider_force / (scale * map.insertion_scale);
  }
}

void TeleopController::Record(const ControlTick& tick, LogRow& row) {
  const TeleopTick& t = last_;
  TeleopSummary& ts = summary_;
  const kin::SlavePose simulated = slave_binding_.InstrumentPose(tick.data);
  const double tracking = kin::RotationAngleBetween(t.commanded.R_ST, simulated.R_ST);
  const Eigen::Vector3d tip_cmd = slave_binding_.rcm() + t.commanded.Tip();
  const Eigen::Vector3d tip = slave_binding_.ToolTip(tick.data);
  const bool contact = slave_forces_ != nullptr ? slave_forces_->contacts > 0 : tick.data->ncon > 0;
  ++ticks_;
  tracking_sum_squares_ += tracking * tracking;
  tip_sum_squares_ += (tip - tip_cmd).squaredNorm();
  if (contact) {
    ++contact_ticks_;
    contact_sum_squares_ += tracking * tracking;
    contact_tip_sum_squares_ += (tip - tip_cmd).squaredNorm();
  } else {
    ++free_ticks_;
    free_sum_squares_ += tracking * tracking;
    free_tip_sum_squares_ += (tip - tip_cmd).squaredNorm();
  }
  ts.fault_ticks += t.fault;
  ts.alignment_refused_ticks += t.alignment_refused;
  ts.insertion_floored_ticks += t.insertion_floored;
  const HapticOptions& h = options_.haptics;
  if (h.has_stability_window() && tick.time_s >= h.stability_window_s.first &&
      tick.time_s < h.stability_window_s.second) {
    ++ts.window_ticks;
    ts.window_contact_lost_ticks += !contact;
    window_contact_sum_ += t.environment_axial_N;
    window_contact_sum_squares_ += t.environment_axial_N * t.environment_axial_N;
    if (slave_forces_ != nullptr) {
      const double tissue_N = slave_forces_->tissue_model_force_N;
      ts.window_left_tissue_ticks += slave_forces_->tissue_indentation_m < kTissueAtRest_m;
      window_tissue_sum_ += tissue_N;
      window_tissue_sum_squares_ += tissue_N * tissue_N;
    }
  }
  if (motors_) {
    ts.environment_moment_peak_Nm =
        std::max(ts.environment_moment_peak_Nm, t.environment_moment_S_Nm.norm());
    ts.environment_axial_peak_N =
        std::max(ts.environment_axial_peak_N, std::abs(t.environment_axial_N));
    if (contact)  // in contact: where there is a force to render
      moment_error_sum_squares_ +=
          (t.rendered_moment_S_Nm - t.environment_moment_S_Nm).squaredNorm();
    const double axial_error = t.rendered_axial_N - t.environment_axial_N;
    if (contact) axial_error_sum_squares_ += axial_error * axial_error;
    ts.feedback_saturated_ticks += t.feedback_saturated;
    ts.master_pc_ticks += t.master_port.gain > 0.0;
    ts.slave_pc_ticks += t.slave_port.gain > 0.0;
    ts.wave_compliance_max_rad =
        std::max(ts.wave_compliance_max_rad, t.wave_compliance.head<3>().norm());
    ts.wave_compliance_max_m = std::max(ts.wave_compliance_max_m, std::abs(t.wave_compliance(3)));
  }
  ts.tracking_max_rad = std::max(ts.tracking_max_rad, tracking);
  ts.engagements += t.engaged_now;
  if (t.engaged_now) ts.engage_jump_max_rad = std::max(ts.engage_jump_max_rad, t.command_step_rad);
  ts.command_step_max_rad = std::max(ts.command_step_max_rad, t.command_step_rad);
  ts.clutched_ticks += t.clutched;
  ts.fkm_hold_ticks += t.fkm_hold;
  ts.limited_ticks += t.command.limited;
  ts.rate_limited_ticks += t.command.rate_limited;
  ts.unreachable_ticks += t.command.unreachable;
  ts.margin_held_ticks += t.command.margin_held;
  ts.singularity_margin_min_rad =
      std::min(ts.singularity_margin_min_rad, t.command.singularity_margin_rad);
  ts.tissue_contact_ticks += contact;

  const Eigen::Quaterniond q_cmd = kin::CanonicalQuaternion(t.commanded.R_ST);
  const Eigen::Quaterniond q_sim = kin::CanonicalQuaternion(simulated.R_ST);
  row.Number("slider_m", master_binding_.Slider(tick.data));
  row.Number("trigger_rad", master_binding_.Trigger(tick.data));
  row.Integer("clutch", t.clutched);
  row.Integer("engaged_now", t.engaged_now);
  row.Integer("fkm_hold", t.fkm_hold);
  row.Number("slave_cmd_qw", q_cmd.w());
  row.Number("slave_cmd_qx", q_cmd.x());
  row.Number("slave_cmd_qy", q_cmd.y());
  row.Number("slave_cmd_qz", q_cmd.z());
  row.Number("slave_qw", q_sim.w());
  row.Number("slave_qx", q_sim.x());
  row.Number("slave_qy", q_sim.y());
  row.Number("slave_qz", q_sim.z());
  row.Number("slave_tracking_error_rad", tracking);
  row.Number("insertion_cmd_m", t.commanded.insertion_m);
  row.Number("insertion_m", simulated.insertion_m);
  row.Number("grip_cmd_rad", t.commanded.grip_rad);
  row.Number("grip_rad", simulated.grip_rad);
  row.Number("tip_cmd_x", tip_cmd.x());
  row.Number("tip_cmd_y", tip_cmd.y());
  row.Number("tip_cmd_z", tip_cmd.z());
  row.Number("tip_x", tip.x());
  row.Number("tip_y", tip.y());
  row.Number("tip_z", tip.z());
  row.Integer("limited", t.command.limited);
  row.Integer("rate_limited", t.command.rate_limited);
  row.Integer("unreachable", t.command.unreachable);
  row.Integer("margin_held", t.command.margin_held);
  row.Number("singularity_margin_rad", t.command.singularity_margin_rad);
  row.Number("command_step_rad", t.command_step_rad);
  row.Integer("tissue_contact", contact);
  row.Integer("fault", t.fault);
  row.Integer("alignment_refused", t.alignment_refused);
  row.Integer("insertion_floored", t.insertion_floored);
  row.Number("follow_error_rad", t.follow_error_rad);
  if (motors_) {
    row.Number("fb_mx_Nm", t.feedback_moment_M_Nm.x());  // asked of the motors, master frame
    row.Number("fb_my_Nm", t.feedback_moment_M_Nm.y());
    row.Number("fb_mz_Nm", t.feedback_moment_M_Nm.z());
    row.Number("fb_tau_1A_Nm", t.motor_torques_Nm(0));
    row.Number("fb_tau_1B_Nm", t.motor_torques_Nm(1));
    row.Number("fb_tau_1C_Nm", t.motor_torques_Nm(2));
    row.Number("fb_slider_N", t.slider_force_N);
    row.Integer("fb_saturated", t.feedback_saturated);
    row.Number("rendered_mx_Nm", t.rendered_moment_S_Nm.x());  // scaled back, slave frame
    row.Number("rendered_my_Nm", t.rendered_moment_S_Nm.y());
    row.Number("rendered_mz_Nm", t.rendered_moment_S_Nm.z());
    row.Number("rendered_axial_N", t.rendered_axial_N);
    row.Number("environment_mx_Nm", t.environment_moment_S_Nm.x());
    row.Number("environment_my_Nm", t.environment_moment_S_Nm.y());
    row.Number("environment_mz_Nm", t.environment_moment_S_Nm.z());
    row.Number("environment_axial_N", t.environment_axial_N);
    row.Number("pc_master_observer_J", t.master_port.observer_J);
    row.Number("pc_master_alpha", t.master_port.gain);
    row.Number("pc_slave_observer_J", t.slave_port.observer_J);
    row.Number("pc_slave_beta", t.slave_port.gain);
    if (options_.haptics.wave()) {
      row.Number("wave_compliance_rad", t.wave_compliance.head<3>().norm());
      row.Number("wave_compliance_axial_m", t.wave_compliance(3));
    }
  }
}

TeleopSummary TeleopController::summary() const {
  TeleopSummary s = summary_;
  if (ticks_ > 0) {
    s.tracking_rms_rad = std::sqrt(tracking_sum_squares_ / static_cast<double>(ticks_));
    s.tip_tracking_rms_m = std::sqrt(tip_sum_squares_ / static_cast<double>(ticks_));
    const auto rms = [](double sum, long n) {
      return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
    };
    s.free_tracking_rms_rad = rms(free_sum_squares_, free_ticks_);
    s.contact_tracking_rms_rad = rms(contact_sum_squares_, contact_ticks_);
    s.free_tip_rms_m = rms(free_tip_sum_squares_, free_ticks_);
    s.contact_tip_rms_m = rms(contact_tip_sum_squares_, contact_ticks_);
    s.moment_rms_error_Nm = rms(moment_error_sum_squares_, contact_ticks_);
    s.axial_rms_error_N = rms(axial_error_sum_squares_, contact_ticks_);
  }
  if (s.window_ticks > 0) {
    const double n = static_cast<double>(s.window_ticks);
    const auto std_of = [n](double sum, double sum_squares) {
      const double mean = sum / n;
      return std::sqrt(std::max(0.0, sum_squares / n - mean * mean));
    };
    s.window_tissue_force_mean_N = window_tissue_sum_ / n;
    s.window_tissue_force_std_N = std_of(window_tissue_sum_, window_tissue_sum_squares_);
    s.window_contact_force_mean_N = window_contact_sum_ / n;
    s.window_contact_force_std_N = std_of(window_contact_sum_, window_contact_sum_squares_);
  }
  s.passivity_dissipated_J =
      master_port_.dissipated_J() + slave_port_.dissipated_J() + wave_dissipated_J_;
  s.master_observer_min_J = master_port_.min_observer_J();
  s.slave_observer_min_J = slave_port_.min_observer_J();
  return s;
}

void TeleopController::Summarize(SummaryWriter& out) const {
  const TeleopSummary t = summary();
  constexpr double kDeg = kin::kRadToDeg;
  out.BeginObject("teleop");
  out.Text("method", kin::MethodName(options_.method));
  out.Number("tracking_rms_rad", t.tracking_rms_rad);
  out.Number("tracking_rms_deg", t.tracking_rms_rad * kDeg);
  out.Number("tracking_max_rad", t.tracking_max_rad);
  out.Number("tracking_max_deg", t.tracking_max_rad * kDeg);
  out.Number("tip_tracking_rms_m", t.tip_tracking_rms_m);
  out.Integer("engagements", t.engagements);
  out.Number("engage_jump_max_rad", t.engage_jump_max_rad);
  out.Number("engage_jump_max_deg", t.engage_jump_max_rad * kDeg);
  out.Number("command_step_max_rad", t.command_step_max_rad);
  out.Integer("clutched_ticks", t.clutched_ticks);
  out.Integer("fkm_hold_ticks", t.fkm_hold_ticks);
  out.Integer("limited_ticks", t.limited_ticks);
  out.Integer("rate_limited_ticks", t.rate_limited_ticks);
  out.Integer("unreachable_ticks", t.unreachable_ticks);
  out.Integer("margin_held_ticks", t.margin_held_ticks);
  out.Number("singularity_margin_min_rad", t.singularity_margin_min_rad);
  out.Number("singularity_margin_min_deg", t.singularity_margin_min_rad * kDeg);
  out.Integer("tissue_contact_ticks", t.tissue_contact_ticks);
  out.Number("free_tracking_rms_deg", t.free_tracking_rms_rad * kDeg);
  out.Number("contact_tracking_rms_deg", t.contact_tracking_rms_rad * kDeg);
  out.Number("free_tip_rms_m", t.free_tip_rms_m);
  out.Number("contact_tip_rms_m", t.contact_tip_rms_m);
  out.Integer("fault_ticks", t.fault_ticks);
  out.Number("fault_time_s", t.fault_time_s);
  out.Number("delay_s", options_.haptics.delay_s);
  out.Integer("alignment_refused_ticks", t.alignment_refused_ticks);
  out.Integer("insertion_floored_ticks", t.insertion_floored_ticks);
  out.Number("clutch_offset_change_max_deg", t.clutch_offset_change_max_rad * kDeg);
  if (motors_) {
    const auto percent = [](double error, double peak) {
      return peak > 0.0 ? 100.0 * error / peak : 0.0;
    };
    out.BeginObject("force_feedback");
    out.Number("scale", options_.haptics.feedback_scale);
    out.Number("environment_moment_peak_Nm", t.environment_moment_peak_Nm);
    out.Number("moment_rms_error_Nm", t.moment_rms_error_Nm);
    out.Number("moment_rms_error_percent_of_peak",
               percent(t.moment_rms_error_Nm, t.environment_moment_peak_Nm));
    out.Number("environment_axial_peak_N", t.environment_axial_peak_N);
    out.Number("axial_rms_error_N", t.axial_rms_error_N);
    out.Number("axial_rms_error_percent_of_peak",
               percent(t.axial_rms_error_N, t.environment_axial_peak_N));
    out.Integer("saturated_ticks", t.feedback_saturated_ticks);
    out.Integer("passivity_controller", options_.haptics.passivity);
    out.Text("passivity_method", !options_.haptics.passivity ? "off"
                                 : options_.haptics.wave()   ? "wave"
                                                             : "tdpn");
    out.Number("passivity_dissipated_J", t.passivity_dissipated_J);
    out.Number("master_observer_min_J", t.master_observer_min_J);
    out.Number("slave_observer_min_J", t.slave_observer_min_J);
    out.Integer("master_pc_ticks", t.master_pc_ticks);
    out.Integer("slave_pc_ticks", t.slave_pc_ticks);
    if (options_.haptics.wave()) {
      out.Number("wave_compliance_max_deg", t.wave_compliance_max_rad * kDeg);
      out.Number("wave_compliance_max_m", t.wave_compliance_max_m);
    }
    out.EndObject();
  }
  if (options_.haptics.has_stability_window()) {
    const auto percent_of = [](double std, double mean) {
      return std::abs(mean) > 0.0 ? 100.0 * std / std::abs(mean) : 100.0;
    };
    const double oscillation_percent =
        percent_of(t.window_tissue_force_std_N, t.window_tissue_force_mean_N);
    out.BeginObject("stability");
    out.Number("window_start_s", options_.haptics.stability_window_s.first);
    out.Number("window_end_s", options_.haptics.stability_window_s.second);
    out.Number("tissue_force_mean_N", t.window_tissue_force_mean_N);
    out.Number("tissue_force_std_N", t.window_tissue_force_std_N);
    out.Number("oscillation_percent", oscillation_percent);
    out.Integer("left_tissue_ticks", t.window_left_tissue_ticks);
    out.Number("contact_force_mean_N", t.window_contact_force_mean_N);
    out.Number("contact_force_std_N", t.window_contact_force_std_N);
    out.Number("contact_oscillation_percent",
               percent_of(t.window_contact_force_std_N, t.window_contact_force_mean_N));
    out.Integer("contact_lost_ticks", t.window_contact_lost_ticks);
    out.Integer("stable", oscillation_percent < 10.0 && t.window_left_tissue_ticks == 0);
    out.EndObject();
  }
  out.EndObject();
}

}  // namespace spmtwin::sim
