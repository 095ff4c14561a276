// Kinematic identification of the master (beyond the paper's one-pose calibration, its
// section 5 "future work"): the joints' zero offsets and, where the data makes them
// observable, the legs' angle errors, from bench data, by nonlinear least squares on the
// measurement model the fused forward model uses:
//   q_ij = h_j(R_i; device(p)) + o_j + e_ij,   e_ij ~ N(0, sigma_j^2)
// for pose i's reading of joint j, h_j the device's inverse kinematics (each leg through its
// own geometry), o_j the joint's zero offset, R_i the pose's orientation. Two procedures:
//   (a) redundancy: the poses are unknown, the mechanism's redundancy (more sensed joints
//       than 3 rotations) is the only reference;
//   (b) fixture: the platform blocked in K known poses R_jig,k by a jig of accuracy
//       sigma_jig (a prior |Log(R_i R_jig^T)| / sigma_jig on each pose).
// Solved by variable projection: for the parameters p, each pose is fitted by Gauss-Newton
// (its own 3 unknowns), and Eigen's Levenberg-Marquardt (unsupported/Eigen/
// NonLinearOptimization, forward-difference Jacobian through the pose fits) minimises the
// poses' weighted residuals over p alone. The parameters' covariance is (J^T J)^-1 of that
// reduced Jacobian at the solution (the poses marginalised), times the weighted residuals'
// mean square when it exceeds 1 (errors the sigmas do not describe). Parameters the data cannot
// separate are found before the solve (column by column, in the order asked, a parameter
// whose Jacobian column is within `observability_tolerance` of the span of those before it,
// then, while one's std from the data alone exceeds `max_observable_std_rad`, the last such)
// and reported as unobservable, kept at their nominal value, never invented. With the legs'
// tolerance as a prior (IdentificationOptions::leg_error_prior_std_rad) those leg errors are
// solved under it and flagged from_prior; the a-posteriori factor then widens the prior's
// share of the covariance too (a from_prior std can exceed the tolerance when the fit's
// weighted RMS exceeds 1).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/calibration/joint_correction.h"
#include "src/core/joint_angles.h"
#include "src/core/status.h"
#include "src/master/as_built.h"
#include "src/master/master_geometry.h"

namespace spmtwin::kin {

// The parameters that can be asked for, by name:
//   offset_t1A, offset_t1B, offset_t2B, offset_t3B, offset_t1C, offset_t2C, offset_t3C
//     (a sensed joint's zero offset: the reading minus the joint's angle, rad);
//   harmonic_t1A, ... (a sensed joint's encoder harmonic: its two coefficients c, s);
//   backlash_t1A, ... (the play between a sensed joint's link and its sensor, full width:
//     each pose's direction of push from the readings' order, PlayDirection; an estimate
//     below 0 is reported as found and applied as no play);
//   B.alpha, B.beta, B.gamma, B.beta1, B.eta, B.zeta (and C.*), A.gamma, A.zeta
//     (a leg's angle errors, rad: LegErrors).
std::vector<std::string> IdentifiableParameterNames();

// Where a named parameter lives: a sensed joint's zero offset, harmonic coefficient or play
// (the joint's index in the order of MasterJoint), else a leg's angle error (its field).
struct ParameterRef {
  std::string name;
  int offset_joint = -1;    // a zero offset: the joint's index
  int harmonic_joint = -1;  // a harmonic coefficient: the joint's index
  int backlash_joint = -1;  // a play's width: the joint's index
  bool sine = false;        //   its sin (else cos) coefficient
  Leg leg = Leg::kB;        // else a leg's angle error
  double LegErrors::*field = nullptr;
};
// The parameter of that name (IdentifiableParameterNames), or none.
std::optional<ParameterRef> FindIdentifiableParameter(const std::string& name);

struct BenchData {
  // One per pose, in the order the poses were visited (a play's direction is read from it);
  // the sensed joints' columns read.
  std::vector<MasterJointAngles> readings;
  // Procedure (b): each pose's jig orientation (empty for procedure a; else one per pose).
  std::vector<Eigen::Matrix3d> jig_poses;
  double jig_std_rad = 0.0;  // the jig's accuracy, per axis (procedure b), > 0
};

struct IdentificationOptions {
  std::vector<std::string> parameters;  // names of IdentifiableParameterNames()
  // The sensed joints' reading std (rad; 0: not sensed), as for FusedFkmOptions.
  MasterJointArray reading_std_rad{};
  // A parameter whose scaled Jacobian column keeps less than this fraction of its norm
  // outside the span of the parameters before it is unobservable.
  double observability_tolerance = 1e-6;
  // A parameter whose std from the data alone (the weighted data Jacobian at the nominal
  // device, the other observable parameters free) exceeds this is not determined by them:
  // unobservable (rad; 0.01 rad = 0.57 deg, ten times a large offset's size).
  double max_observable_std_rad = 0.01;
  // Two poses whose sensed readings all lie within this many reading stds of each other are
  // one pose visited twice: they add readings, not information, and count once against the
  // unknowns.
  double distinct_pose_sigmas = 5.0;
  // The legs' manufacturing tolerance (rad, one std of every leg angle error; 0: none).
  // With it each leg-error parameter has a prior N(0, tolerance^2): what the data cannot see
  // (the frames' gauge: bench readings cannot tell a rotated handle from rotated axes) is
  // the least-error device instead of the nominal value of whichever parameters came last,
  // and what they see poorly is held within the tolerance. Parameters the data cannot see
  // are still reported unobservable (from_prior: their value is the prior's).
  double leg_error_prior_std_rad = 0.0;
  int max_evaluations = 4000;
};

struct IdentifiedParameter {
  std::string name;
  bool observable = false;  // by the data
  bool from_prior = false;  // unobservable, but solved under the tolerance's prior
  double value = 0.0;       // rad (0, the nominal, when unobservable and not from the prior)
  double std = 0.0;         // rad (infinite when unobservable and not from the prior)
};

struct IdentificationResult {
  SolveStatus status = SolveStatus::kInvalidInput;  // kOk, or why it failed (message)
  std::string message;
  std::vector<IdentifiedParameter> parameters;  // in the order asked
  // Correlations of the parameters solved (observable or from the prior), in their order
  // in `parameters`.
  Eigen::MatrixXd correlation;
  AsBuiltErrors errors;        // the identified leg errors (0 where not asked)
  JointCorrection correction;  // offsets, harmonics, plays (0 where not asked): ReadingCorrector
  double rms_weighted_residual = 0.0;  // sqrt(chi^2 / (residuals - unknowns)): ~1 if the model fits
  int poses = 0, residuals = 0, evaluations = 0;
  int distinct_poses = 0;  // poses that do not repeat an earlier one (distinct_pose_sigmas)
  // The data's own Jacobian at the nominal device (weighted residuals per rad, every
  // parameter asked): how many parameter directions it determines within
  // max_observable_std_rad, and the condition number of the observable parameters' columns,
  // each scaled to unit norm (infinite when they are dependent).
  int data_rank = 0;
  double condition_number = 0.0;
  std::vector<Eigen::Matrix3d> poses_R;  // the fitted orientations
};

// The poses of `data` that do not repeat an earlier one: some sensed reading farther than
// options.distinct_pose_sigmas of its std from that pose's.
int DistinctPoseCount(const BenchData& data, const IdentificationOptions& options);

// Identifies `options.parameters` from `data`, around the `nominal` device. Never throws for
// bad data: status kInvalidInput with a message naming the pose and joint (a NaN reading,
// fewer distinct poses than the problem needs (a pose repeated counts once), an unknown parameter,
// a jig pose the device cannot reach); kNoRealRoot when the solve did not converge.
IdentificationResult Identify(const MasterGeometry& nominal, const BenchData& data,
                              const IdentificationOptions& options);

// The readings a device gives at R_0E: its inverse kinematics (each leg through its own
// geometry) plus the zero offsets. For simulated bench procedures and tests.
std::optional<MasterJointAngles> DeviceReadings(const AsBuiltDevice& device,
                                                const MasterJointArray& offsets_rad,
                                                const Eigen::Matrix3d& R_0E);

}  // namespace spmtwin::kin
