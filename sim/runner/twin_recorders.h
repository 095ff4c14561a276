// The twin's own recorders: the ground truth, and the health of the simulated mechanism.
#pragma once

#include <cmath>
#include <vector>

#include <mujoco/mujoco.h>

#include "sim/controller.h"
#include "sim/master_binding.h"
#include "sim/operator_hand.h"
#include "sim/slave_forces.h"
#include "src/math/statistics.h"
#include "src/trajectory/hand_trajectory.h"

namespace spmtwin::sim {

// Log columns time_s, gt_q{w,x,y,z} (the platform's orientation R_0E, w >= 0) and
// gt_{psi,theta,phi}_rad (its ZXZ angles).
class GroundTruthRecorder final : public Recorder {
 public:
  explicit GroundTruthRecorder(const MasterBinding& binding) : binding_(binding) {}
  void Record(const ControlTick& tick, LogRow& row) override;

 private:
  const MasterBinding& binding_;
};

// Log columns closure_residual_rad, closure_residual_m (the closure welds' largest
// misalignment) and hand_lag_rad (hand target vs platform: the grip's compliance); their
// maxima and mean in summary.json (`closure_residual`, `hand_lag_max_rad`).
class MechanismRecorder final : public Recorder {
 public:
  MechanismRecorder(const MasterBinding& binding, const kin::HandTrajectory& hand)
      : binding_(binding), hand_(hand) {}
  void Record(const ControlTick& tick, LogRow& row) override;
  void Summarize(SummaryWriter& summary) const override;

 private:
  const MasterBinding& binding_;
  const kin::HandTrajectory& hand_;
  kin::RunningStats closure_rad_, closure_m_, hand_lag_rad_;
};

// The energy that crossed the hand's port (issue 24), from physical quantities only: after
// every physics step, the power the hand puts into the device, the grip weld's constraint
// force times its constraint-space velocity (sum over its rows of efc_force * efc_vel: the
// generalized force J^T f against qvel) plus the finger's actuator force times its velocity,
// integrated over the step. Log columns hand_power_W and hand_work_J (the work the hand has
// done so far, net); summary.json `hand_port`: work_J (net), work_in_J and work_out_J (the
// steps the hand put energy in, and took it out: what the operator received), received_max_J
// (the most the operator had received net at any time), and the model's mechanical energy
// change (kinetic + gravity's potential of every body but the mocap ones, first step to last;
// for a passive device the hand's work minus it is what damping and friction dissipated).
// With the operator's hand as an impedance (hand.operator), the power is its wrench's on the
// grip (force . velocity + moment . angular velocity), and the log has the wrench:
// hand_force_{x,y,z}_N, hand_moment_{x,y,z}_Nm (base frame, about the grip's centre of mass).
class HandPortRecorder final : public Recorder {
 public:
  // With `operator_hand` (may be null; it outlives the recorder), the power is its wrench's on
  // the grip (body `grip_body`), whose centre carries the hand's mass: the mechanical energy
  // leaves out that mass's weight, which the operator carries.
  HandPortRecorder(const mjModel* model, int grip_weld, int finger_actuator,
                   const OperatorHand* operator_hand = nullptr, int grip_body = -1);
  void Update(const mjModel* m, const mjData* d);
  void Record(const ControlTick& tick, LogRow& row) override;
  void Summarize(SummaryWriter& summary) const override;

 private:
  double MechanicalEnergy(const mjModel* m, const mjData* d);

  int grip_weld_, finger_;
  const OperatorHand* operator_hand_;
  int grip_body_;
  std::vector<double> scratch_;  // M qvel
  double power_W_ = 0.0, work_J_ = 0.0, work_in_J_ = 0.0, work_out_J_ = 0.0;
  double received_max_J_ = 0.0;
  double first_energy_J_ = NAN, last_energy_J_ = NAN;
};

// The forces on the slave's instrument (sim/slave_forces.h), read after every physics step
// and logged at each tick: contact_*, ft_*, servo_* (force_N x/y/z, moment about the RCM
// x/y/z Nm), tissue_indentation_m, tissue_force_N, instrument_contacts. summary.json
// `slave_forces`: the peak contact force and each measurement's RMS error against the
// contact force over the ticks in contact (N, and % of the peak).
class SlaveForceRecorder final : public Recorder {
 public:
  explicit SlaveForceRecorder(const mjModel* model) : sensing_(model) {}
  void Update(const mjModel* m, const mjData* d) { readings_ = sensing_.Read(m, d); }
  const SlaveForceReadings& readings() const { return readings_; }
  void Record(const ControlTick& tick, LogRow& row) override;
  void Summarize(SummaryWriter& summary) const override;

 private:
  SlaveForceSensing sensing_;
  SlaveForceReadings readings_;
  // Over the ticks in contact: the contact force's norm, and each measurement's error
  // against it (the servo's over the ticks it has an estimate).
  kin::RunningStats contact_force_N_, sensor_error_N_, servo_error_N_;
};

}  // namespace spmtwin::sim
