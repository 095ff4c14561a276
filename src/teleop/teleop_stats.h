// The tele-operation run's figures, fed one tick at a time: tracking (the commanded
// instrument against the simulated one), the chain's events, the force feedback's fidelity
// and the stability verdict's window. Pure data in, so that the figures can be tested
// without a simulator.
#pragma once

#include <optional>
#include <utility>

#include <Eigen/Core>

#include "src/math/statistics.h"
#include "src/slave/slave_kinematics.h"
#include "src/teleop/hold_steadiness.h"
#include "src/teleop/teleop_tick.h"

namespace spmtwin::kin {

// The stability verdict: the instrument has left the tissue when the tissue is back within
// this of its rest (m; at rest the indentation reads 1e-20 m, pressed 0.2-2 mm).
inline constexpr double kTissueAtRest_m = 1e-6;

// What the twin saw at the tick, beside what the chain decided (the simulation's truth).
struct TeleopObservation {
  double time_s = 0.0;
  SlavePose instrument;  // as simulated
  Eigen::Vector3d tip_m = Eigen::Vector3d::Zero(), commanded_tip_m = Eigen::Vector3d::Zero();
  bool contact = false;  // the instrument touches the tissue
  // With the slave's force sensing: the tissue's own force (its spring and damper, k d + c d')
  // and indentation.
  std::optional<double> tissue_force_N, tissue_indentation_m;
};

// The commanded instrument's orientation against the simulated one (rad).
double TrackingError(const TeleopTick& tick, const TeleopObservation& seen);

struct TeleopEventCounts {  // ticks
  long clutched = 0, fkm_hold = 0, limited = 0, rate_limited = 0, unreachable = 0, margin_held = 0,
       tissue_contact = 0, fault = 0, alignment_refused = 0, insertion_floored = 0;
  // With force feedback: the motors saturated, the passivity controllers acting.
  long feedback_saturated = 0, master_pc = 0, slave_pc = 0;
};

struct TeleopSummary {
  RunningStats tracking_rad, tip_error_m;  // every tick
  RunningStats free_tracking_rad, free_tip_error_m, contact_tracking_rad, contact_tip_error_m;
  RunningStats command_step_rad, singularity_margin_rad;
  RunningStats engage_jump_rad;           // the command step at each (re-)engage: count() of them
  RunningStats clutch_offset_change_rad;  // at each re-engage after a clutch
  TeleopEventCounts ticks;
  double fault_time_s = -1.0;  // when the fault was raised (-1: never)
  // Force feedback: the environment's wrench (norm of the moment, |axial force|) and, in
  // contact, the rendered wrench's error against it; the wave layer's compliance.
  RunningStats environment_moment_Nm, environment_axial_N, moment_error_Nm, axial_error_N;
  RunningStats wave_compliance_rad, wave_compliance_m;
  // Over the stability window: the tissue's force, the contact force along the instrument,
  // the ticks the instrument had left the tissue and the ticks without contact.
  RunningStats window_tissue_force_N, window_contact_force_N;
  long window_left_tissue_ticks = 0, window_contact_lost_ticks = 0;
  // The same two forces' samples, judged by their drift, amplitude and envelope growth.
  HoldSteadiness window_tissue_hold, window_contact_hold;
};

class TeleopStats {
 public:
  // `force_feedback`: the haptic figures are kept; `stability_window_s` [start, end) (empty:
  // none).
  TeleopStats(bool force_feedback, std::pair<double, double> stability_window_s)
      : force_feedback_(force_feedback), window_s_(stability_window_s) {}

  void Add(const TeleopTick& tick, const TeleopObservation& seen);
  const TeleopSummary& summary() const { return summary_; }

 private:
  void AddTracking(const TeleopTick& tick, const TeleopObservation& seen);
  void AddEvents(const TeleopTick& tick, const TeleopObservation& seen);
  void AddFeedback(const TeleopTick& tick, const TeleopObservation& seen);
  void AddWindow(const TeleopTick& tick, const TeleopObservation& seen);

  bool force_feedback_;
  std::pair<double, double> window_s_;
  TeleopSummary summary_;
};

}  // namespace spmtwin::kin
