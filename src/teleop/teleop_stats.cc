#include "src/teleop/teleop_stats.h"

#include <cmath>

#include "src/math/rotation.h"

namespace spmtwin::kin {

double TrackingError(const TeleopTick& tick, const TeleopObservation& seen) {
  return RotationAngleBetween(tick.commanded.R_ST, seen.instrument.R_ST);
}

void TeleopStats::Add(const TeleopTick& tick, const TeleopObservation& seen) {
  AddTracking(tick, seen);
  AddEvents(tick, seen);
  if (force_feedback_) AddFeedback(tick, seen);
  if (window_s_.second > window_s_.first && seen.time_s >= window_s_.first &&
      seen.time_s < window_s_.second)
    AddWindow(tick, seen);
}

void TeleopStats::AddTracking(const TeleopTick& tick, const TeleopObservation& seen) {
  TeleopSummary& s = summary_;
  const double tracking = TrackingError(tick, seen);
  const double tip_error = (seen.tip_m - seen.commanded_tip_m).norm();
  s.tracking_rad.Add(tracking);
  s.tip_error_m.Add(tip_error);
  (seen.contact ? s.contact_tracking_rad : s.free_tracking_rad).Add(tracking);
  (seen.contact ? s.contact_tip_error_m : s.free_tip_error_m).Add(tip_error);
  s.command_step_rad.Add(tick.command_step_rad);
  s.singularity_margin_rad.Add(tick.command.singularity_margin_rad);
  if (tick.engaged_now) s.engage_jump_rad.Add(tick.command_step_rad);
  if (tick.clutch_offset_change_rad) s.clutch_offset_change_rad.Add(*tick.clutch_offset_change_rad);
}

void TeleopStats::AddEvents(const TeleopTick& tick, const TeleopObservation& seen) {
  TeleopEventCounts& n = summary_.ticks;
  n.clutched += tick.clutched;
  n.fkm_hold += tick.fkm_hold;
  n.limited += tick.command.limited;
  n.rate_limited += tick.command.rate_limited;
  n.unreachable += tick.command.unreachable;
  n.margin_held += tick.command.margin_held;
  n.tissue_contact += seen.contact;
  n.fault += tick.fault;
  n.alignment_refused += tick.alignment_refused;
  n.insertion_floored += tick.insertion_floored;
  if (tick.fault && summary_.fault_time_s < 0.0) summary_.fault_time_s = seen.time_s;
}

void TeleopStats::AddFeedback(const TeleopTick& tick, const TeleopObservation& seen) {
  TeleopSummary& s = summary_;
  s.environment_moment_Nm.Add(tick.environment_moment_S_Nm.norm());
  s.environment_axial_N.Add(std::abs(tick.environment_axial_N));
  if (seen.contact) {  // in contact: where there is a force to render
    s.moment_error_Nm.Add((tick.rendered_moment_S_Nm - tick.environment_moment_S_Nm).norm());
    s.axial_error_N.Add(tick.rendered_axial_N - tick.environment_axial_N);
  }
  s.ticks.feedback_saturated += tick.feedback_saturated;
  s.ticks.master_pc += tick.master_port.gain > 0.0;
  s.ticks.slave_pc += tick.slave_port.gain > 0.0;
  s.wave_compliance_rad.Add(tick.wave_compliance.rotation().norm());
  s.wave_compliance_m.Add(std::abs(tick.wave_compliance.insertion()));
}

void TeleopStats::AddWindow(const TeleopTick& tick, const TeleopObservation& seen) {
  TeleopSummary& s = summary_;
  s.window_contact_force_N.Add(tick.environment_axial_N);
  s.window_contact_hold.Add(seen.time_s, tick.environment_axial_N);
  s.window_contact_lost_ticks += !seen.contact;
  if (seen.tissue_force_N) {
    s.window_tissue_force_N.Add(*seen.tissue_force_N);
    s.window_tissue_hold.Add(seen.time_s, *seen.tissue_force_N);
  }
  if (seen.tissue_indentation_m)
    s.window_left_tissue_ticks += *seen.tissue_indentation_m < kTissueAtRest_m;
}

}  // namespace spmtwin::kin
