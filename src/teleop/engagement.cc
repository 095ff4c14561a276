#include "src/teleop/engagement.h"

#include "src/math/rotation.h"

namespace spmtwin::kin {

EngagementStep Engagement::Step(const MasterState& master, const SlavePose& held,
                                double follow_error_rad) {
  EngagementStep step;
  step.target = held;
  step.clutched = master.clutched;
  if (follow_error_rad > params_.follow_error_tolerance_rad) fault_ = true;
  step.fault = fault_;
  // The holding cases are separate branches, each saying why it holds.
  if (fault_) {  // NOLINT(bugprone-branch-clone)
    // The slave holds where it was last sent; nothing re-engages.
  } else if (!master.valid) {
    step.fkm_hold = true;  // hold, and re-engage once the forward model answers again
  } else if (master.clutched) {
    // The slave holds; the mapping re-engages on release.
  } else {
    if (!mapping_.engaged()) TryEngage(master, held, step);
    if (mapping_.engaged()) {
      step.target = mapping_.Map(master.command);
      step.mapped = true;
    }
  }
  // The press of the clutch: the handle-to-instrument offset then.
  if (master.clutched && !clutch_was_pressed_ && master.valid)
    offset_at_press_ = Offset(master.command, held);
  clutch_was_pressed_ = master.clutched;
  if ((step.clutched || step.fkm_hold || fault_) && mapping_.engaged())
    mapping_ = TeleopMapping(params_.mapping);
  return step;
}

void Engagement::TryEngage(const MasterState& master, const SlavePose& held, EngagementStep& step) {
  const Eigen::Matrix3d expected = params_.mapping.R_SM * master.command.R_0E * params_.R_ET_home;
  step.misalignment_rad = RotationAngleBetween(expected, held.R_ST);
  if (step.misalignment_rad > params_.alignment_tolerance_rad) {
    step.alignment_refused = true;  // hold until the surgeon aligns the handle
    return;
  }
  mapping_.Engage(master.command, held);
  step.engaged_now = true;
  if (offset_at_press_) {
    step.clutch_offset_change_rad =
        RotationAngleBetween(Offset(master.command, held), *offset_at_press_);
    offset_at_press_.reset();
  }
}

Eigen::Matrix3d Engagement::Offset(const MasterCommand& master, const SlavePose& slave) const {
  return slave.R_ST.transpose() * params_.mapping.R_SM * master.R_0E;
}

}  // namespace spmtwin::kin
