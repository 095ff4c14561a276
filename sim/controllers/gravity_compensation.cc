#include "sim/controllers/gravity_compensation.h"

#include <algorithm>
#include <cmath>

namespace spmtwin::sim {
namespace {

std::unique_ptr<Controller> CreateGravityCompensation(const ControllerContext& context) {
  ControllerParams& params = *context.params;
  const double scale = params.Number("scale", 1.0);
  if (!(scale >= 0.0 && scale <= 2.0)) params.Fail("scale", "must be in [0, 2]");
  return std::make_unique<GravityCompensation>(context.model, scale, context.hand_mass_on_grip_kg);
}

// Clamps to [-limit, limit]; says whether it had to.
double Saturate(double value, double limit, bool& saturated) {
  if (std::abs(value) <= limit) return value;
  saturated = true;
  return std::copysign(limit, value);
}

}  // namespace

const ControllerPlugin kGravityCompensationPlugin = {
    kControllerAbiVersion, "gravity_compensation",
    "the master's motors hold it against gravity, from the model's masses",
    CreateGravityCompensation};

void GravityCompensation::Update(const ControlTick& tick, ActuatorCommands& commands) {
  MasterEfforts e = statics_.GravityCompensation(
      tick.model, tick.data, hand_mass_on_grip_kg_ != nullptr ? *hand_mass_on_grip_kg_ : 0.0);
  saturated_ = false;
  for (int k = 0; k < 3; ++k) {
    e.motor_torques_Nm(k) =
        Saturate(scale_ * e.motor_torques_Nm(k), statics_.motor_limit_Nm(), saturated_);
    commands.Add(statics_.motors()[static_cast<std::size_t>(k)], e.motor_torques_Nm(k));
  }
  e.slider_force_N = Saturate(scale_ * e.slider_force_N, statics_.slider_limit_N(), saturated_);
  commands.Add(statics_.slider_motor(), e.slider_force_N);
  last_ = e;
}

void GravityCompensation::Record(const ControlTick& tick, LogRow& row) {
  (void)tick;
  max_torque_Nm_ = std::max(max_torque_Nm_, last_.motor_torques_Nm.cwiseAbs().maxCoeff());
  max_slider_N_ = std::max(max_slider_N_, std::abs(last_.slider_force_N));
  saturated_ticks_ += saturated_;
  row.Number("gravity_tau_1A_Nm", last_.motor_torques_Nm(0));
  row.Number("gravity_tau_1B_Nm", last_.motor_torques_Nm(1));
  row.Number("gravity_tau_1C_Nm", last_.motor_torques_Nm(2));
  row.Number("gravity_slider_N", last_.slider_force_N);
  row.Integer("gravity_saturated", saturated_);
}

void GravityCompensation::Summarize(SummaryWriter& out) const {
  out.BeginObject("gravity_compensation");
  out.Number("scale", scale_);
  out.Number("motor_torque_max_Nm", max_torque_Nm_);
  out.Number("slider_force_max_N", max_slider_N_);
  out.Integer("saturated_ticks", saturated_ticks_);
  out.EndObject();
}

}  // namespace spmtwin::sim
