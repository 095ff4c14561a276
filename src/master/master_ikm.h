// Inverse kinematic model of the master: platform orientation R_0E to every joint angle,
// in the device's working modes (docs/CONVENTIONS.md).
#pragma once

#include <Eigen/Core>

#include "src/core/joint_angles.h"
#include "src/core/status.h"
#include "src/master/master_geometry.h"

namespace spmtwin::kin {

// "A", "B" or "C".
const char* LegName(Leg leg);

// Joint angles of one pose. `q` holds NaN unless HasValue(status).
struct IkmResult {
  SolveStatus status = SolveStatus::kInvalidInput;
  MasterJointAngles q;
  Leg failed_leg = Leg::kA;  // the leg that cannot reach the pose, when kUnreachable
};

// Every joint angle for the orientation R_0E (a rotation matrix). Angles are wrapped to
// (-pi, pi]. Leg A's inner angles follow these references, in the leg plane spanned by
// X1A = Rz(theta1A) X and Z, with all four rotations about +Y1A or +Z5A:
//   direction(P2 -> P3) = Rz(theta1A) Ry(theta2A) X,
//   direction(P3 -> P4) = Rz(theta1A) Ry(theta2A + theta3A) X,
//   Z5A                 = Rz(theta1A) Ry(theta2A + theta3A + theta4A) X,
//   R_0E = Rz(theta1A) Ry(theta2A + theta3A + theta4A) Rx(theta5A) C_A,
// with the constant C_A = Ry(pi/2) Rx(gamma) Rz(pi/2 - zeta_A), which maps v_A to X.
// Fails with kUnreachable (and failed_leg) when an RRR leg cannot reach its platform axis,
// when Z5A is vertical (theta1A undefined) or when leg A's planar chain cannot close;
// with kInvalidInput when R_0E is not finite.
IkmResult InverseKinematics(const MasterGeometry& geometry, const Eigen::Matrix3d& R_0E);
// The same with each leg solved through its own geometry (a device as built: leg k's
// angles from `leg_k` alone); InverseKinematics(g, R) is this with g for every leg.
IkmResult InverseKinematicsPerLeg(const MasterGeometry& leg_A, const MasterGeometry& leg_B,
                                  const MasterGeometry& leg_C, const Eigen::Matrix3d& R_0E);

// Inverse kinematics of one RRR leg (k = B or C) in the device's working mode.
// Returns kOk or kUnreachable; `angles` is written only on kOk.
SolveStatus RrrLegInverse(const MasterGeometry& geometry, Leg k, const Eigen::Matrix3d& R_0E,
                          RrrLegAngles& angles);

// Inverse kinematics of leg A alone (every angle of its URU chain). Returns kOk or
// kUnreachable (Z5A vertical, or the planar chain cannot close); `angles` written on kOk.
SolveStatus UruLegInverse(const MasterGeometry& geometry, const Eigen::Matrix3d& R_0E,
                          UruLegAngles& angles);

// The constant C_A of leg A's platform joint (see InverseKinematics).
Eigen::Matrix3d UruPlatformOffset(const MasterGeometry& geometry);

// Leg A's joint centres in the base frame (m): P2 (U-joint), P3 (elbow), P4 (platform).
struct UruJointCentres {
  Eigen::Vector3d P2, P3, P4;
};
UruJointCentres UruJointCentresOf(const MasterGeometry& geometry, const UruLegAngles& leg_A);

}  // namespace spmtwin::kin
