// The operator's hand on the master's grip as a mechanical impedance (kin::OperatorImpedance),
// in place of the model's weld: after each step's positions and velocities (mj_step1), the
// wrench of the hand's spring and damper between the hand's trajectory (the mocap body: where
// the operator means the grip to be) and the grip goes on the grip's centre of mass through
// xfrc_applied, with the hand's weight carried; the hand's mass and inertia ride on the grip.
#pragma once

#include <string>

#include <mujoco/mujoco.h>

#include "src/teleop/operator_impedance.h"

namespace spmtwin::sim {

class OperatorHand {
 public:
  // On `model` (its grip body, the hand's mocap body and the weld between them, by id): the
  // weld turned off, the hand's mass and inertia added to the grip. Throws MujocoError when
  // the model has no grip, hand or weld.
  OperatorHand(mjModel* model, const kin::OperatorImpedance& hand, std::string name);

  // After mj_step1: the wrench for this step, from the hand's target (the mocap pose) and its
  // rate since the last step (zero at the first).
  void Apply(const mjModel* model, mjData* data);
  // Hands off: no wrench from here on, the hand's mass and inertia taken off the grip.
  void Release(mjModel* model, mjData* data);

  bool holding() const { return holding_; }
  // The last step's wrench on the grip (base frame, about its centre of mass) and the power
  // it delivered to the grip (W; < 0: to the operator).
  const kin::HandWrench& wrench() const { return wrench_; }
  double power_W() const { return power_W_; }
  // The hand's mass the grip carries now (kg: the impedance's while holding, then 0).
  const double& carried_mass_kg() const { return carried_mass_kg_; }
  const kin::OperatorImpedance& impedance() const { return hand_; }
  const std::string& name() const { return name_; }  // the preset's, or "custom"

 private:
  kin::OperatorImpedance hand_;
  std::string name_;
  int grip_body_ = -1, hand_body_ = -1;
  kin::GripState last_target_;
  double last_time_s_ = 0.0;
  bool has_last_ = false, holding_ = true;
  kin::HandWrench wrench_;
  double power_W_ = 0.0;
  double carried_mass_kg_ = 0.0;
};

}  // namespace spmtwin::sim
