// The built-in controller `teleop`: the tele-operation chain of the paper's Figure 12.
// Master sensors, forward model, master-to-slave mapping (with clutch), slave inverse
// model, safety, slave joint commands; one tick at a time, everything it decided kept for
// the log (the slider and trigger, clutch and engage flags, commanded and simulated
// instrument, tip, safety flags, singularity margin, tissue contact) and summarised under
// `teleop` in summary.json. Needs a model with both robots (models/teleop.xml).
//
// params: method (default serial, the paper's choice), rotation_scale, insertion_scale,
// grip_scale, grip_offset_deg, registration {psi_deg, theta_deg, phi_deg} (the master's
// base in the slave's), max_joint_speed_rad_s, max_insertion_speed_m_s,
// max_grip_speed_rad_s, singularity_margin_deg, clutch_s ([start, end] intervals, s),
// start_insertion_m (the slave's insertion at t = 0); the haptic side (README, "Haptic
// tele-operation"): force_feedback {source: sensor | servo_estimate | contact, scale},
// delay_s (one way, 0-1 s), passivity {enabled, method: tdpn | wave, max_damping,
// max_admittance, margin_J, wave_impedance {rotation_Nms_per_rad, axial_Ns_per_m},
// wave_force_filter_hz}, follow_error_deg;
// command_filter_hz, stability_window_s [start, end]; dVRK's behaviours: alignment_deg,
// clutch_hold {stiffness_Nm_per_rad, damping_Nms_per_rad}, insertion_floor_m.
#pragma once

#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "sim/controller.h"
#include "sim/master_binding.h"
#include "sim/master_statics.h"
#include "sim/slave_binding.h"
#include "src/fkm/fkm_solver.h"
#include "src/slave/slave_kinematics.h"
#include "src/teleop/delay_line.h"
#include "src/teleop/passivity.h"
#include "src/teleop/teleop_mapping.h"
#include "src/teleop/wave_variables.h"

namespace spmtwin::sim {

// Where the force fed back to the master comes from (sim/slave_forces.h).
enum class FeedbackSource { kSensor, kServoEstimate, kContact };

// The stability verdict: the instrument has left the tissue when the tissue is back within
// this of its rest (m; at rest the indentation reads 1e-20 m, pressed 0.2-2 mm).
inline constexpr double kTissueAtRest_m = 1e-6;

// The haptic side of the chain.
struct HapticOptions {
  // The environment's moment about the RCM and its force along the instrument, mapped into
  // the master (the registration's and the motion scaling's transpose, times `scale`: 1
  // renders what the slave feels, power for power) and turned into motor torques through
  // J^T (J = A^-1 B, paper eqs. 10-13), saturated at the motors' limits.
  bool force_feedback = false;
  FeedbackSource source = FeedbackSource::kSensor;
  double feedback_scale = 1.0;
  double delay_s = 0.0;  // one-way communication delay, both ways (s)
  // The passivity layer, switched by `passivity`: the time-domain passivity controllers at
  // both ports (kTdpn, src/teleop/passivity.h) or wave variables with a matched slave
  // (kWave, src/teleop/wave_variables.h). The TDPN's observers always run (in kWave they
  // only observe: the passivity of the channel as the ports measure it).
  enum class PassivityMethod { kTdpn, kWave };
  bool passivity = false;
  PassivityMethod passivity_method = PassivityMethod::kTdpn;
  // kWave: the channel's impedance, 3 rotations about the RCM (N m s/rad) and the insertion
  // (N s/m), in the slave's units with the efforts scaled by `feedback_scale`.
  Eigen::Vector4d wave_impedance{1.0, 1.0, 1.0, 20.0};
  // kWave: a first-order low-pass (Hz, 0: off) on the slave's force before its wave and its
  // compliance. Part of the slave's end: without it the compliance chatters against the
  // tissue's friction (the tangential contact is stiffer than 2b per tick can follow).
  double wave_force_filter_hz = 10.0;
  bool wave() const { return passivity && passivity_method == PassivityMethod::kWave; }
  bool tdpn() const { return passivity && passivity_method == PassivityMethod::kTdpn; }
  double passivity_max_damping = 50.0;     // alpha at the master: N m s/rad (and N s/m)
  double passivity_max_admittance = 50.0;  // beta at the slave: rad/(N m s) (and m/(N s))
  double passivity_margin_J = 1e-3;        // the controllers act beyond this excess (J)
  // Follow-error fault: the instrument farther than this from its command puts the chain
  // in a fault (the slave holds, the feedback stops) until the end of the run.
  double follow_error_tolerance_rad = std::numeric_limits<double>::infinity();
  // dVRK's behaviours. Engage only while the handle and the instrument agree in orientation
  // within this tolerance: the instrument expected at R_SM R_0E R_ET, R_ET the handle-to-
  // instrument offset of the two home poses. Infinity: relative mode (no check: whatever
  // offset there is at engage is kept).
  double alignment_tolerance_rad = std::numeric_limits<double>::infinity();
  // While the clutch is pressed the master's motors hold the handle's orientation where it
  // was when the clutch went down (a rotational spring and damper, N m/rad, N m s/rad);
  // 0: off.
  double clutch_hold_stiffness_Nm_per_rad = 0.0, clutch_hold_damping_Nms_per_rad = 0.0;
  bool clutch_hold() const {
    return clutch_hold_stiffness_Nm_per_rad > 0.0 || clutch_hold_damping_Nms_per_rad > 0.0;
  }
  // The insertion never goes below this (m): the instrument stays out past the cannula.
  double insertion_floor_m = 0.0;
  // The stability verdict's window (s): the hand holds still pressing the tissue; the
  // tissue's force (its spring and damper, k d + c d') must stay within 10 % of its mean
  // (std) and the instrument never leave it (the indentation never back within 1 um of 0). MuJoCo's
  // contact force on the instrument is reported beside it (at light loads it drops to 0 for
  // single physics steps while the tissue stays pressed to micrometres). Empty: no verdict.
  std::pair<double, double> stability_window_s{0.0, 0.0};
  bool has_stability_window() const { return stability_window_s.second > stability_window_s.first; }
};

struct TeleopOptions {
  kin::FkmMethod method = kin::FkmMethod::kSerial;  // the paper's choice
  kin::TeleopMappingParams mapping;
  // Per-second limits; the controller turns them into per-tick steps.
  double max_joint_speed_rad_s = 10.0, max_insertion_speed_m_s = 0.2, max_grip_speed_rad_s = 10.0;
  double singularity_margin_rad = 5.0 * kin::kDegToRad;
  std::vector<std::pair<double, double>> clutch_s;  // pressed intervals [start, end) (s)
  double start_insertion_m = 0.05;                  // the slave's insertion at t = 0
  // A first-order low-pass on the master's pose (orientation, slider, trigger) before it is
  // sent, cut-off in Hz (0: off). Realistic sensors make the forward model's orientation
  // jitter by their noise from tick to tick; unfiltered, the slave's servos (with their
  // velocity feed-forward) shake the instrument with it.
  double command_filter_hz = 0.0;
  HapticOptions haptics;
  bool ClutchPressed(double t) const;
};

// Reads the options from the controller's params; errors name the key. Clutch intervals
// must lie within [0, duration_s].
TeleopOptions ParseTeleopParams(ControllerParams& params, double duration_s);

// What the controller decided at its last tick.
struct TeleopTick {
  bool clutched = false;     // the clutch was pressed: the slave held
  bool engaged_now = false;  // (re-)engaged at this tick
  bool fkm_hold = false;     // the forward model failed: the last command held
  kin::SolveStatus fkm_status = kin::SolveStatus::kOk;
  kin::SlaveCommand command;       // joints sent to the slave, with the safety flags
  kin::SlavePose commanded;        // the command's instrument pose (forward model of the slave)
  double command_step_rad = 0.0;   // rotation of the commanded instrument since the last tick
  bool fault = false;              // the follow-error fault (latched)
  bool alignment_refused = false;  // an engage refused: handle and instrument misaligned
  double misalignment_rad = 0.0;   // at the engage attempt
  bool insertion_floored = false;  // the target's insertion was raised to the floor
  Eigen::Vector3d clutch_hold_moment_Nm = Eigen::Vector3d::Zero();
  double follow_error_rad = 0.0;  // instrument vs its last command, at this tick
  // The feedback rendered on the master (after the passivity controller and saturation).
  Eigen::Vector3d feedback_moment_M_Nm = Eigen::Vector3d::Zero();  // asked of the motors
  Eigen::Vector3d motor_torques_Nm = Eigen::Vector3d::Zero();
  double slider_force_N = 0.0;
  bool feedback_saturated = false;
  kin::PassivityStep master_port, slave_port;  // the passivity controllers at this tick
  // Wave variables: the slave's compliance applied to the mapped target (rotation vector in
  // the slave's base, rad; insertion, m).
  Eigen::Vector4d wave_compliance = Eigen::Vector4d::Zero();
  // The rendered wrench scaled back to the slave (S frame), and the environment's now.
  Eigen::Vector3d rendered_moment_S_Nm = Eigen::Vector3d::Zero();
  double rendered_axial_N = 0.0;
  Eigen::Vector3d environment_moment_S_Nm = Eigen::Vector3d::Zero();
  double environment_axial_N = 0.0;
};

// The run's tele-operation figures.
struct TeleopSummary {
  double tracking_rms_rad = 0.0, tracking_max_rad = 0.0;  // commanded vs simulated instrument
  long engagements = 0;
  double engage_jump_max_rad = 0.0;   // command step at (re-)engage ticks
  double command_step_max_rad = 0.0;  // largest command step at any tick
  long clutched_ticks = 0, fkm_hold_ticks = 0, limited_ticks = 0, rate_limited_ticks = 0,
       unreachable_ticks = 0;
  long margin_held_ticks = 0;  // ticks whose step was shortened to keep the singularity margin
  double singularity_margin_min_rad = 0.0;
  double tip_tracking_rms_m = 0.0;  // commanded vs simulated tool tip
  long tissue_contact_ticks = 0;
  // Split by contact (the instrument touching the tissue or not).
  double free_tracking_rms_rad = 0.0, contact_tracking_rms_rad = 0.0;
  double free_tip_rms_m = 0.0, contact_tip_rms_m = 0.0;
  long fault_ticks = 0;
  long alignment_refused_ticks = 0, insertion_floored_ticks = 0;
  // How much the handle-to-instrument offset changed from the clutch's press to the
  // re-engage (the largest over the clutches): 0 when the master held its orientation.
  double clutch_offset_change_max_rad = 0.0;
  double fault_time_s = -1.0;  // when the fault was raised (-1: never)
  // Force feedback: the rendered wrench (scaled back) against the environment's.
  double environment_moment_peak_Nm = 0.0, moment_rms_error_Nm = 0.0;
  double environment_axial_peak_N = 0.0, axial_rms_error_N = 0.0;
  long feedback_saturated_ticks = 0;
  double passivity_dissipated_J =
      0.0;  // by the layer: the TDPN's controllers or the waves' dampers
  double master_observer_min_J = 0.0, slave_observer_min_J = 0.0;  // < 0: the channel was active
  long master_pc_ticks = 0, slave_pc_ticks = 0;                    // ticks a controller acted
  // Wave variables: the largest compliance of the slave (rotation, rad; insertion, m).
  double wave_compliance_max_rad = 0.0, wave_compliance_max_m = 0.0;
  // Over the stability window: the tissue's force and the ticks the instrument had left it
  // (the tissue back within kTissueAtRest_m of its rest); the contact force along the
  // instrument and the ticks without contact.
  double window_tissue_force_mean_N = 0.0, window_tissue_force_std_N = 0.0;
  double window_contact_force_mean_N = 0.0, window_contact_force_std_N = 0.0;
  long window_ticks = 0, window_left_tissue_ticks = 0, window_contact_lost_ticks = 0;
};

class TeleopController : public Controller {
 public:
  // The chain on a model with both robots, reading the master's joints from
  // `*joint_readings` (updated before every tick), at `control_rate_hz`. Puts the slave at
  // its start joints in `data` (then mj_forward). Throws MujocoError when the model lacks a
  // part of either robot.
  // With force feedback the model needs the master's motors (and `slave_forces`, the
  // readings of the slave's force sensing); throws MujocoError naming what is missing.
  // The master's forward model reads the joints through `master_model` (kept by reference).
  TeleopController(const kin::AsBuiltDevice& master_model, const mjModel* model, mjData* data,
                   const kin::MasterJointAngles* joint_readings, double control_rate_hz,
                   TeleopOptions options, const SlaveForceReadings* slave_forces = nullptr);

  void Update(const ControlTick& tick, ActuatorCommands& commands) override;
  void Record(const ControlTick& tick, LogRow& row) override;
  void Summarize(SummaryWriter& summary) const override;

  const TeleopTick& last() const { return last_; }
  // The figures so far (RMS over the ticks recorded).
  TeleopSummary summary() const;

 private:
  MasterBinding master_binding_;
  SlaveBinding slave_binding_;
  const kin::SlaveKinematics slave_;
  const kin::MasterJointAngles* joint_readings_;
  TeleopOptions options_;
  kin::SlaveCommandLimits limits_;
  kin::FkmSolver forward_model_;  // the master's orientation (classic: tracking)
  kin::TeleopMapping mapping_;
  bool started_ = false;
  double previous_time_s_ = 0.0;
  kin::SlaveJoints previous_command_;
  TeleopTick last_;
  // The master's state as sent to the slave, and the slave's wrench as sent back.
  struct MasterSample {
    bool valid = false;  // the forward model answered
    bool clutched = false;
    kin::MasterCommand command;
    double in_J = 0.0;                                    // the master port's IN energy
    Eigen::Vector4d wave_echo = Eigen::Vector4d::Zero();  // wave variables: the v_m received
  };
  struct SlaveSample {
    Eigen::Vector3d moment_S_Nm = Eigen::Vector3d::Zero();
    double axial_N = 0.0;                            // along the instrument, + into the patient
    double in_J = 0.0;                               // the slave port's IN energy
    Eigen::Vector4d wave = Eigen::Vector4d::Zero();  // wave variables: v_s
  };
  // The slave's passivity controller on the motion about to be sent (the target, unchanged
  // when the port is passive).
  kin::SlavePose SlavePassivity(const kin::SlavePose& previous, const kin::SlavePose& target,
                                const MasterSample& arrived, TeleopTick& now);
  Eigen::Vector4d SlaveFlow(const kin::SlavePose& from, const kin::SlavePose& to) const;
  // The environment's effort on the instrument from the feedback's source: its moment about
  // the RCM and its force along the instrument axis of `pose`.
  Eigen::Vector4d MeasuredEffort(const kin::SlavePose& pose) const;
  // Wave variables: the mapped target moved by the slave's compliance since the engage.
  kin::SlavePose WithCompliance(const kin::SlavePose& target) const;
  void RenderFeedback(const ControlTick& tick, const kin::FkmResult& fkm, bool master_clutched,
                      ActuatorCommands& commands, TeleopTick& now);
  kin::MasterGeometry geometry_;
  double control_period_s_;
  Eigen::Matrix3d R_ET_home_ = Eigen::Matrix3d::Identity();  // handle to instrument at home
  bool clutch_was_pressed_ = false, clutch_offset_pending_ = false;
  bool master_clutch_was_pressed_ = false;
  Eigen::Matrix3d R_clutch_hold_ = Eigen::Matrix3d::Identity();    // the handle at the press
  Eigen::Matrix3d offset_at_press_ = Eigen::Matrix3d::Identity();  // R_ST^T R_SM R_0E then
  kin::DelayLine<MasterSample> to_slave_;
  kin::DelayLine<SlaveSample> to_master_;
  const SlaveForceReadings* slave_forces_;  // nullptr without force sensing
  std::unique_ptr<MasterStatics> motors_;   // with force feedback
  kin::PassivityPort master_port_, slave_port_;
  // Wave variables: the slave's compliance (rotation vector in the slave's base, rad;
  // insertion, m) and its value at the last engage; whether the slave has sent anything.
  bool sent_to_master_ = false;
  Eigen::Vector4d wave_force_ = Eigen::Vector4d::Zero();
  double wave_dissipated_J_ = 0.0;  // by the slave's matched damper b
  Eigen::Vector4d wave_compliance_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d wave_compliance_at_engage_ = Eigen::Vector4d::Zero();
  bool fault_ = false;
  bool have_previous_master_ = false;
  bool have_filtered_ = false;
  kin::MasterCommand filtered_;
  Eigen::Vector3d previous_base_ = Eigen::Vector3d::Zero();    // theta1A, theta1B, theta1C
  Eigen::Vector4d master_velocity_ = Eigen::Vector4d::Zero();  // filtered, for the observer
  double previous_slider_m_ = 0.0;
  double moment_error_sum_squares_ = 0.0, axial_error_sum_squares_ = 0.0;
  double free_sum_squares_ = 0.0, contact_sum_squares_ = 0.0, free_tip_sum_squares_ = 0.0,
         contact_tip_sum_squares_ = 0.0;
  long free_ticks_ = 0, contact_ticks_ = 0;
  double window_tissue_sum_ = 0.0, window_tissue_sum_squares_ = 0.0;
  double window_contact_sum_ = 0.0, window_contact_sum_squares_ = 0.0;
  // Sums over the recorded ticks.
  TeleopSummary summary_;
  double tracking_sum_squares_ = 0.0, tip_sum_squares_ = 0.0;
  long ticks_ = 0;
};

// The table entry of `teleop`.
extern const ControllerPlugin kTeleopPlugin;

}  // namespace spmtwin::sim
