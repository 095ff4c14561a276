#include "sim/control_loop.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "sim/mujoco_model.h"

namespace spmtwin::sim {

std::string_view ToString(Divergence divergence) {
  switch (divergence) {
    case Divergence::kNone: return "none";
    case Divergence::kMujocoWarning: return "mujoco_warning";
    case Divergence::kNonFiniteState: return "non_finite_state";
    case Divergence::kTimeReset: return "time_reset";
  }
  return "unknown";
}

ControlLoop::ControlLoop(const mjModel* model, mjData* data, double control_rate_hz)
    : model_(model), data_(data) {
  if (!(control_rate_hz > 0.0) || !std::isfinite(control_rate_hz)) {
    throw std::invalid_argument(
        fmt::format("control rate must be positive, got {} Hz", control_rate_hz));
  }
  control_period_s_ = 1.0 / control_rate_hz;
  if (control_period_s_ < model->opt.timestep * (1.0 - 1e-9)) {
    throw std::invalid_argument(
        fmt::format("control rate {} Hz is faster than the physics ({} s timestep): at most {} Hz",
                    control_rate_hz, model->opt.timestep, 1.0 / model->opt.timestep));
  }
  InstallMujocoHandlers();
  warnings_seen_ = WarningCount(data);
}

void ControlLoop::Add(Controller* controller, std::string label) {
  controllers_.push_back({controller, std::move(label)});
}

bool ControlLoop::BeginStep() {
  step_time_s_ = data_->time;
  if (before_step_) before_step_(step_time_s_, data_);
  mj_step1(model_, data_);
  if (after_positions_) after_positions_(data_);
  // Tick k is due from time k * period (the tolerance absorbs the rounding of summed steps).
  const double next_tick_time = static_cast<double>(ticks_) * control_period_s_;
  if (step_time_s_ < next_tick_time - 1e-6 * model_->opt.timestep) return false;
  Tick(step_time_s_);
  return true;
}

StepResult ControlLoop::EndStep() {
  mj_step2(model_, data_);
  if (after_step_) after_step_(data_);
  ++steps_;
  return Check(step_time_s_);
}

void ControlLoop::Tick(double time_s) {
  // Controllers start each tick from zero (the environment's actuators keep theirs).
  std::vector<double> kept;
  for (int actuator : environment_actuators_) kept.push_back(data_->ctrl[actuator]);
  mju_zero(data_->ctrl, model_->nu);
  for (std::size_t i = 0; i < kept.size(); ++i) data_->ctrl[environment_actuators_[i]] = kept[i];
  ActuatorCommands commands(model_, data_);
  const ControlTick tick{ticks_, time_s, model_, data_};
  for (const Entry& entry : controllers_) {
    try {
      entry.controller->Update(tick, commands);
    } catch (const std::exception& error) {
      throw ControllerFailure(
          fmt::format("{} failed at t = {:.4f} s: {}", entry.label, time_s, error.what()));
    }
  }
  if (after_tick_) after_tick_(tick);
  ++ticks_;
}

StepResult ControlLoop::Check(double time_before_s) {
  // MuJoCo warns (and resets the state) on bad accelerations; a reset shows as time going
  // back. Check the state itself too.
  const int warnings = WarningCount(data_);
  if (warnings != warnings_seen_) {
    warnings_seen_ = warnings;
    const std::string text = TakeLastWarning();
    return {Divergence::kMujocoWarning,
            fmt::format("MuJoCo warning at t = {:.4f} s: {}{}", time_before_s,
                        WarningSummary(data_), text.empty() ? "" : " (" + text + ")")};
  }
  if (!(data_->time > time_before_s)) {
    return {Divergence::kTimeReset,
            fmt::format("simulation time went from {:.6f} s to {:.6f} s (MuJoCo reset the state)",
                        time_before_s, data_->time)};
  }
  for (int i = 0; i < model_->nq; ++i) {
    if (!std::isfinite(data_->qpos[i])) {
      return {Divergence::kNonFiniteState,
              fmt::format("qpos[{}] is not finite at t = {:.4f} s", i, time_before_s)};
    }
  }
  for (int i = 0; i < model_->nv; ++i) {
    if (!std::isfinite(data_->qvel[i])) {
      return {Divergence::kNonFiniteState,
              fmt::format("qvel[{}] is not finite at t = {:.4f} s", i, time_before_s)};
    }
  }
  return {};
}

}  // namespace spmtwin::sim
