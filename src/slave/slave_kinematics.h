// The slave: a PROMIS-like RCM robot (docs/CONVENTIONS.md, "Slave"). A spherical RRR chain whose
// axes meet at the remote centre of motion (the incision), an insertion along the
// instrument axis and a two-jaw gripper:
//   R_ST = R_S0 Rz(q1) Rx(a1) Rz(q2) Rx(a2) Rz(q3),  Z_T = R_ST Z,  p_tip = d Z_T.
#pragma once

#include <Eigen/Core>

#include "src/core/status.h"
#include "src/core/units.h"
#include "src/math/spherical_rrr.h"

namespace spmtwin::kin {

struct JointRange {
  double min = 0.0, max = 0.0;
  bool Contains(double value) const { return value >= min && value <= max; }
  double Clamp(double value) const { return value < min ? min : (value > max ? max : value); }
};

// Parameters of the slave (rad, m). Defaults: docs/CONVENTIONS.md; the joint ranges are this
// project's choice (q2 stays in the elbow branch of home, clear of both singularities).
struct SlaveParams {
  double a1 = 60.0 * kDegToRad;          // angle(u1, u2)
  double a2 = 60.0 * kDegToRad;          // angle(u2, Z_T)
  double base_tilt = 120.0 * kDegToRad;  // R_S0 = Rx(base_tilt)
  int elbow = -1;                        // sign((u1 x u2) . Z_T) of the home configuration
  JointRange q1{-1.9, 4.4};              // home 1.231 rad +- 3.1
  JointRange q2{-2.97, -0.17};           // (-170, -10) deg: q2 = 0 and -pi are the singularities
  JointRange q3{-3.3, 5.8};              // instrument roll, home 1.231 +- 4.5 (about +-260 deg)
  JointRange insertion_m{0.0, 0.20};
  JointRange grip_rad{0.0, 1.0};
};

// Joint values of the slave: the three revolutes (q3 = instrument roll), the insertion
// and the jaw opening.
struct SlaveJoints {
  double q1 = 0.0, q2 = 0.0, q3 = 0.0;
  double insertion_m = 0.0;
  double grip_rad = 0.0;
};

// A Cartesian target (or state) of the instrument.
struct SlavePose {
  Eigen::Matrix3d R_ST = Eigen::Matrix3d::Identity();  // instrument frame in the slave base S
  double insertion_m = 0.0;
  double grip_rad = 0.0;
  Eigen::Vector3d Tip() const { return insertion_m * R_ST.col(2); }  // m, from the RCM
};

class SlaveKinematics {
 public:
  // Throws std::invalid_argument naming the field when a parameter is out of range.
  explicit SlaveKinematics(const SlaveParams& params = {});

  const SlaveParams& params() const { return params_; }
  const SphericalRrrChain& chain() const { return chain_; }
  // The joints of the home pose R_ST = Rx(pi) (instrument straight down), d = 0, g = 0.
  const SlaveJoints& home() const { return home_; }

  SlavePose Forward(const SlaveJoints& q) const;
  // u1 (the fixed first axis) and the instrument axis for the joints.
  Eigen::Vector3d FirstAxis() const { return chain_.R_base.col(2); }

  // Distance to the singularities (rad): min(angle(u1, Z_T), a1 + a2 - angle(u1, Z_T)),
  // negative when Z_T is out of reach.
  double SingularityMargin(const Eigen::Vector3d& Z_T) const;

 private:
  SlaveParams params_;
  SphericalRrrChain chain_;
  SlaveJoints home_;
};

struct SlaveIkResult {
  // kOk; kLimited (a joint was clamped to its range, `limited` says which); kUnreachable
  // (Z_T out of reach or on u1: q holds NaN); kInvalidInput.
  SolveStatus status = SolveStatus::kInvalidInput;
  SlaveJoints q;
  bool limited[5] = {false, false, false, false, false};  // q1, q2, q3, insertion, grip
  double singularity_margin_rad = 0.0;
};

// Joints for `target`: of the two elbow branches, the one nearest `current` (largest
// joint difference, angles taken modulo 2 pi to the nearest of `current`), then each
// joint clamped to its range.
SlaveIkResult SlaveInverse(const SlaveKinematics& slave, const SlavePose& target,
                           const SlaveJoints& current);

// The reachable orientation nearest `R_ST`: when Z_T is within `margin` (rad) of a
// singularity or beyond reach, the smallest rotation (about u1 x Z_T) that brings it back
// to the margin; unchanged otherwise.
Eigen::Matrix3d NearestReachable(const SlaveKinematics& slave, const Eigen::Matrix3d& R_ST,
                                 double margin);

}  // namespace spmtwin::kin
