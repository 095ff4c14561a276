// Fused forward kinematic model (a fourth method, beyond the paper's three): the platform
// orientation that best fits every sensed joint in the weighted least-squares sense,
//   R* = argmin_R  sum_j ((q_j - h_j(R)) / sigma_j)^2,
// h_j the inverse kinematics of joint j (leg A's theta1A; legs B and C's three angles each),
// sigma_j its reading's standard deviation. Gauss-Newton on the rotation (R <- Exp(delta) R, delta
// a rotation vector in the base frame) from a seed, with the joint rates as the Jacobian: omega =
// sum_i thetadot_ik Z_ik along each RRR leg, so d(theta_k)/d(omega) = [Z1k Z2k Z3k]^-1, and
// d(theta1A)/d(omega) from Z5A = R v_A. It returns the orientation's covariance (H^T W H)^-1 with
// the pose: honest when the readings' errors are independent, zero-mean and of the stated sigmas
// (noise and quantisation); what calibration leaves (offsets, harmonics, plays, a fixture's
// rotation) is in it when FusedFkmOptions::calibration_prior says how much.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "src/core/joint_angles.h"
#include "src/fkm/fkm_result.h"
#include "src/master/as_built.h"
#include "src/master/master_geometry.h"

namespace spmtwin::kin {

// What calibration leaves on the readings, as a prior over the devices it could have left:
// propagated into the fused answer's covariance, not into its weights (the answer is the
// same). Each used joint's reading is off by
//   e_j(q) = o_j + c_j (cos q - z_j cos q0_j) + s_j (sin q - z_j sin q0_j) + p_j,
// zero-mean: a zero offset and an encoder harmonic's residual coefficients (o, c, s), of
// covariance C_j (z_j = 1 where a one-pose calibration zeroed the reading at q0_j: the
// harmonic's error there is in the offset), and a play's p_j, independent of them and across
// joints (but for joint_coefficients); errors of the legs' angles the solver's geometry has,
// through each reading's derivative (leg_errors); and the whole answer by a common rotation
// (a fixture's error), which reaches it through the zero offsets the fixture set: added when
// the answer reads a joint whose offset is still the zeroing's (rotation_via_offset; an
// identification that solved the offset took it out). rad^2; the rotation's in the base frame.
struct FusedCalibrationPrior {
  std::array<Eigen::Matrix3d, kMasterJointCount> offset_harmonic_rad2 = ZeroCovariances();
  MasterJointArray play_var_rad2{};
  MasterJointArray zeroed_at_rad{};
  std::array<bool, kMasterJointCount> zeroed{};
  Eigen::Matrix3d rotation_rad2 = Eigen::Matrix3d::Zero();
  std::array<bool, kMasterJointCount> rotation_via_offset{};
  // Coefficients known jointly (an identification's, correlated across joints), in place of
  // their joints' entries in offset_harmonic_rad2: each a joint and a component (0: o, 1: c,
  // 2: s; not zeroed), and their covariance (rad^2, n x n row by row).
  struct Coefficient {
    std::size_t joint = 0;
    int component = 0;
  };
  std::vector<Coefficient> joint_coefficients;
  // Leg errors known jointly with them, after them in the covariance: each the leg it moves
  // and that leg's geometry with the error moved by `step_rad` (its reading errors'
  // derivative is taken across the step at every answer).
  struct LegErrorStep {
    Leg leg = Leg::kB;
    double step_rad = 0.0;
    MasterGeometry stepped;
  };
  std::vector<LegErrorStep> leg_errors;
  // The covariance (rad^2) of the coefficients, then the leg errors: n x n, row by row.
  std::vector<double> joint_coefficients_rad2;

  bool empty() const;
  // var e_j at the reading q (rad^2).
  double ReadingVariance(std::size_t joint, double cos_q, double sin_q) const;
  static std::array<Eigen::Matrix3d, kMasterJointCount> ZeroCovariances();
};

struct FusedFkmOptions {
  // Each joint's reading std (rad), in the order of MasterJoint; a joint with 0 (or a
  // non-finite value) is not used; leg A's passive joints t2A..t5A are never used (no
  // sensor of this device reads them). Default: the base encoders and leg B's passive
  // encoders of RealisticMasterSensors (their noise and quantisation, ReadingStd).
  MasterJointArray reading_std_rad = DefaultFusedReadingStd();
  int max_iterations = 6;
  // Converged when the error predicted after a step is below this (rad; see fused_fkm.cc).
  double step_tolerance_rad = 1e-12;
  // A solution whose largest reading residual |q_j - h_j(R)| exceeds this many sigmas (and
  // 1e-3 rad) is on the wrong branch or the readings are inconsistent: the seed is dropped
  // and the solve restarts from leg B's (else C's) serial chain, else the classic model.
  double max_residual_sigmas = 50.0;
  // Empty: the covariance is the readings' noise alone, (H^T W H)^-1. Else that plus the
  // prior's share, P H^T W diag(var e_j) W H P + rotation (P = (H^T W H)^-1).
  FusedCalibrationPrior calibration_prior;

  static MasterJointArray DefaultFusedReadingStd();
};

// The joints `options` uses, in the order of MasterJoint.
std::vector<MasterJoint> FusedInputs(const FusedFkmOptions& options);

struct FusedFkmResult : FkmResult {
  int iterations = 0;       // Gauss-Newton steps taken in the solve that was kept
  bool fell_back = false;   // the seed was dropped (none, or its solve was rejected)
  double chi_square = 0.0;  // sum of the squared weighted residuals at the answer
  int readings_used = 0;    // m: the joints fused (chi_square has m - 3 degrees of freedom)
};

// The fused orientation from the readings `q` (only the joints with a std are read), from
// `seed` when it has a value (e.g. the previous tick's answer), else from a serial chain.
// Status: kInvalidInput for a used reading that is not finite or fewer than 3 readings;
// kUnreachable when no orientation of the device fits (every restart rejected);
// kNearSingular when the information matrix is ill-conditioned; else kOk. `conditioning`
// is the product of H^T W H's eigenvalues over the cube of their mean, det / (trace/3)^3
// (1 isotropic, 0 singular); `residual` the largest |q_j - h_j(R)| (rad).
FusedFkmResult FusedFkm(const MasterGeometry& geometry, const MasterJointAngles& q,
                        const FkmResult* seed, const FkmOptions& fkm_options,
                        const FusedFkmOptions& options);

// The same through a device model with one geometry per leg (an identified device,
// src/calibration/identification.h): each leg's joints from that leg's geometry, the
// fallback's classic seed from the nominal one.
FusedFkmResult FusedFkm(const AsBuiltDevice& model, const MasterJointAngles& q,
                        const FkmResult* seed, const FkmOptions& fkm_options,
                        const FusedFkmOptions& options);

// The measurement model at R: every used joint's angle h_j(R) and its row dh_j/d(omega) of
// H (base frame). False when a leg cannot reach R. Exposed for tests and identification.
struct FusedMeasurement {
  MasterJointArray h{};
  Eigen::Matrix<double, kMasterJointCount, 3> H;
};
bool FusedMeasurementAt(const MasterGeometry& geometry, const Eigen::Matrix3d& R_0E,
                        const MasterJointArray& used, FusedMeasurement& out);
// The same with each leg's joints from its own geometry (a device as built, or identified).
bool FusedMeasurementAt(const AsBuiltDevice& model, const Eigen::Matrix3d& R_0E,
                        const MasterJointArray& used, FusedMeasurement& out);

}  // namespace spmtwin::kin
