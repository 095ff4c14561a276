// The built-in controller `fkm_monitor`: runs the chosen forward models on the master's
// joint readings at every tick, compares each answer with the simulated ground truth (the
// platform's framequat), and records it: per method, log columns `<m>_status`,
// `<m>_q{w,x,y,z}`, `<m>_phi_rad`, `<m>_error_rad` (geodesic angle to the truth),
// `<m>_solve_ns` (wall clock) and `classic_fell_back`; in summary.json, `methods` with
// the error statistics and Table 2's phi figures.
//
// Its params (methods, classic_tracking, phi_reference, phi_min_theta_deg, fused_joints),
// their defaults and ranges: docs/twin.md, "fkm_monitor"; its log columns and summary keys:
// docs/outputs.md.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sim/controller.h"
#include "sim/master_binding.h"
#include "src/fkm/fkm_solver.h"
#include "src/math/statistics.h"

namespace spmtwin::sim {

// Phi (the self-rotation) is undefined at theta = 0: by default its statistics leave out the
// ticks whose true nutation is below this (rad).
inline constexpr double kPhiMinNutationRad = 5.0 * kin::kDegToRad;

// What a method's phi is compared with.
enum class PhiReference { kTruth, kZero };

struct FkmMonitorOptions {
  std::vector<kin::FkmMethod> methods{kin::AllFkmMethods().begin(), kin::AllFkmMethods().end()};
  bool classic_tracking = true;
  PhiReference phi_reference = PhiReference::kTruth;
  double phi_min_theta_rad = kPhiMinNutationRad;
  bool log_solve_time = true;  // the `<m>_solve_ns` columns
  kin::FusedFkmOptions fused;  // the fused method's joints and their readings' std
  // `fused_covariance: calibration` (default): the fused covariance also carries what the
  // scenario's calibration leaves (ControllerContext::calibration_prior); `noise`: not.
  bool fused_covariance_with_calibration = true;
};

// Reads the options from the controller's params; errors name the key. `reading_std_rad`:
// the sensors' random error per joint (nullptr: exact sensors).
FkmMonitorOptions ParseFkmMonitorParams(ControllerParams& params,
                                        const kin::MasterJointArray* reading_std_rad = nullptr);

// One method's answer at one tick.
struct FkmSample {
  kin::SolveStatus status = kin::SolveStatus::kInvalidInput;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // R_0E (valid if HasValue)
  double solve_ns =
      0.0;  // wall time of the call, by std::chrono::steady_clock (includes ~20 ns of timer)
  double residual = 0.0;
  bool fell_back = false;  // classic tracking: the polynomial was solved
  Eigen::Matrix3d covariance_rad2 = Eigen::Matrix3d::Zero();  // fused: the answer's covariance
};

class FkmMonitor : public Controller {
 public:
  // Runs options.methods (in this order) on `*joint_readings`, which the caller updates
  // before every tick, read through `master_model` (kept by reference); the ground truth
  // comes from `model`'s platform sensor.
  FkmMonitor(const kin::AsBuiltDevice& master_model, const mjModel* model,
             const kin::MasterJointAngles* joint_readings, FkmMonitorOptions options);

  void Update(const ControlTick& tick, ActuatorCommands& commands) override;
  void Record(const ControlTick& tick, LogRow& row) override;
  void Summarize(SummaryWriter& summary) const override;

  const std::vector<kin::FkmMethod>& methods() const { return options_.methods; }
  // The answers of the last tick, one per method, in the order of methods().
  const std::vector<FkmSample>& latest() const { return latest_; }

 private:
  // The cuts on theta (deg) phi's figures are also given for (summary.json
  // methods.<m>.phi_error_by_min_theta_deg): phi is undefined at theta = 0 and its error grows
  // as cot(theta) towards it, so the figures depend on the cut.
  static constexpr std::array<double, 7> kPhiCutsDeg = {0.0, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0};

  // Error statistics of one method over the run.
  struct Stats {
    kin::RunningStats error_rad;      // the ticks it answered
    kin::RunningStats phi_error_rad;  // the ticks phi counts (theta >= phi_min_theta)
    // The same for each cut of kPhiCutsDeg, so that no one cut is a hidden choice.
    std::array<kin::RunningStats, 7> phi_error_by_cut_rad;
    kin::RunningStats nees;  // fused: its error against its own covariance
    long failures = 0, near_singular = 0, ambiguous = 0, fallbacks = 0;
    std::vector<double> solve_ns;
  };

  // A method's log columns, "<method>_<column>".
  struct ColumnNames {
    std::string status, qw, qx, qy, qz, phi, error, solve_ns;
  };

  MasterBinding binding_;
  const kin::MasterJointAngles* joint_readings_;
  FkmMonitorOptions options_;
  std::vector<kin::FkmSolver> solvers_;  // one per method
  std::vector<FkmSample> latest_;
  std::vector<Stats> stats_;
  std::vector<ColumnNames> columns_;
  // The platform's own phi over the ticks phi's statistics count.
  kin::RunningStats truth_phi_rad_;
};

// The table entry of `fkm_monitor`.
extern const ControllerPlugin kFkmMonitorPlugin;

}  // namespace spmtwin::sim
