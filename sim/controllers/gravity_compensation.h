// The built-in controller `gravity_compensation`: the master's motors hold the platform,
// the legs and the handle against gravity, from the model's own masses (MasterStatics), so
// that the handle stays where the hand leaves it. It adds its efforts to the motors (other
// controllers, e.g. teleop's force feedback, add theirs), saturated at the motors' limits.
//
// Its params, log columns and summary: docs/haptics.md (its section on gravity compensation).
#pragma once

#include "sim/controller.h"
#include "sim/master_statics.h"

namespace spmtwin::sim {

class GravityCompensation : public Controller {
 public:
  // `hand_mass_on_grip_kg` (may be null): ControllerContext's, left out of the masses.
  GravityCompensation(const mjModel* model, double scale, const double* hand_mass_on_grip_kg)
      : statics_(model), scale_(scale), hand_mass_on_grip_kg_(hand_mass_on_grip_kg) {}
  void Update(const ControlTick& tick, ActuatorCommands& commands) override;
  void Record(const ControlTick& tick, LogRow& row) override;
  void Summarize(SummaryWriter& summary) const override;

 private:
  MasterStatics statics_;
  double scale_;
  const double* hand_mass_on_grip_kg_;
  MasterEfforts last_;
  bool saturated_ = false;
  double max_torque_Nm_ = 0.0, max_slider_N_ = 0.0;
  long saturated_ticks_ = 0;
};

extern const ControllerPlugin kGravityCompensationPlugin;

}  // namespace spmtwin::sim
