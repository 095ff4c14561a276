#include "src/master/master_ikm.h"

#include <cmath>
#include <limits>

#include "src/core/units.h"
#include "src/math/rotation.h"

namespace spmtwin::kin {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Below this, an axis is treated as parallel to another (leg singular).
constexpr double kParallelTolerance = 1e-12;

// Direction angle about +Y of an in-plane vector with components (x along X1A, z along Z):
// the `a` of Ry(a) X = (cos a, 0, -sin a).
double PlaneAngle(double x, double z) { return std::atan2(-z, x); }

MasterJointAngles NaNAngles() {
  MasterJointAngles q;
  q.leg_A = {kNaN, kNaN, kNaN, kNaN, kNaN};
  q.leg_B = {kNaN, kNaN, kNaN};
  q.leg_C = {kNaN, kNaN, kNaN};
  return q;
}

// Leg A: theta1A from the closure Z5A . Y1A = 0 on the fork side Z5A . X1A > 0, then the
// planar chain P2 -> P3 -> P4 with the elbow away from the CoR, then theta5A.

}  // namespace

SolveStatus UruLegInverse(const MasterGeometry& geometry, const Eigen::Matrix3d& R_0E,
                          UruLegAngles& angles) {
  const Eigen::Vector3d Z5A = R_0E * geometry.v_A_E();
  const double in_plane = std::hypot(Z5A.x(), Z5A.y());  // = Z5A . X1A on the fork side
  if (in_plane < kParallelTolerance) return SolveStatus::kUnreachable;
  const double theta1 = std::atan2(Z5A.y(), Z5A.x());

  const UruChainDimensions& dims = geometry.params().leg_A_chain;
  const Eigen::Vector2d P2(0.0, -dims.u_joint_depth_m);  // (x along X1A, z along Z)
  const Eigen::Vector2d P4 = dims.platform_joint_radius_m * Eigen::Vector2d(in_plane, Z5A.z());
  const Eigen::Vector2d d = P4 - P2;
  const double D = d.norm();
  const double l2 = dims.link2_length_m, l3 = dims.link3_length_m;
  if (D >= l2 + l3 || D <= std::abs(l2 - l3)) return SolveStatus::kUnreachable;
  const double along = (l2 * l2 - l3 * l3 + D * D) / (2.0 * D);
  const double across = std::sqrt(l2 * l2 - along * along);
  const Eigen::Vector2d d_hat = d / D;
  Eigen::Vector2d normal(-d_hat.y(), d_hat.x());
  // The elbow is on the side of line P2P4 away from the CoR (origin).
  if (normal.dot(-P2) > 0.0) normal = -normal;
  const Eigen::Vector2d P3 = P2 + along * d_hat + across * normal;

  const double link2_angle = PlaneAngle(P3.x() - P2.x(), P3.y() - P2.y());
  const double link3_angle = PlaneAngle(P4.x() - P3.x(), P4.y() - P3.y());
  const double z5_angle = PlaneAngle(in_plane, Z5A.z());
  const Eigen::Matrix3d R_04 = Rz(theta1) * Ry(z5_angle);
  const Eigen::Matrix3d R_x5 = R_04.transpose() * R_0E * UruPlatformOffset(geometry).transpose();

  angles.theta1 = WrapAngle(theta1);
  angles.theta2 = WrapAngle(link2_angle);
  angles.theta3 = WrapAngle(link3_angle - link2_angle);
  angles.theta4 = WrapAngle(z5_angle - link3_angle);
  angles.theta5 = std::atan2(R_x5(2, 1), R_x5(1, 1));
  return SolveStatus::kOk;
}

const char* LegName(Leg leg) {
  switch (leg) {
    case Leg::kA: return "A";
    case Leg::kB: return "B";
    case Leg::kC: return "C";
  }
  return "?";
}

Eigen::Matrix3d UruPlatformOffset(const MasterGeometry& geometry) {
  const MasterGeometryParams& p = geometry.params();
  return Ry(kPi / 2.0) * Rx(p.gamma) * Rz(kPi / 2.0 - p.zeta_A);
}

SolveStatus RrrLegInverse(const MasterGeometry& geometry, Leg k, const Eigen::Matrix3d& R_0E,
                          RrrLegAngles& angles) {
  const RrrLegConstants& leg = geometry.rrr_leg(k);
  const SphericalRrrSolutions solutions = SphericalRrrInverse(leg.chain, R_0E);
  if (!solutions.reachable) return SolveStatus::kUnreachable;
  // The working mode sign((Z1k x Z2k) . Z3k) is the chain's branch.
  angles = solutions.branch[leg.working_mode > 0 ? 0 : 1];
  return SolveStatus::kOk;
}

IkmResult InverseKinematicsPerLeg(const MasterGeometry& leg_A, const MasterGeometry& leg_B,
                                  const MasterGeometry& leg_C, const Eigen::Matrix3d& R_0E) {
  IkmResult result;
  result.q = NaNAngles();
  if (!R_0E.allFinite()) return result;  // kInvalidInput

  MasterJointAngles q;
  const struct {
    Leg leg;
    SolveStatus status;
  } legs[] = {
      {Leg::kA, UruLegInverse(leg_A, R_0E, q.leg_A)},
      {Leg::kB, RrrLegInverse(leg_B, Leg::kB, R_0E, q.leg_B)},
      {Leg::kC, RrrLegInverse(leg_C, Leg::kC, R_0E, q.leg_C)},
  };
  for (const auto& leg : legs) {
    if (leg.status != SolveStatus::kOk) {
      result.status = leg.status;
      result.failed_leg = leg.leg;
      return result;  // q stays NaN
    }
  }
  result.status = SolveStatus::kOk;
  result.q = q;
  return result;
}

IkmResult InverseKinematics(const MasterGeometry& geometry, const Eigen::Matrix3d& R_0E) {
  return InverseKinematicsPerLeg(geometry, geometry, geometry, R_0E);
}

UruJointCentres UruJointCentresOf(const MasterGeometry& geometry, const UruLegAngles& leg_A) {
  const UruChainDimensions& dims = geometry.params().leg_A_chain;
  const Eigen::Matrix3d R_1 = Rz(leg_A.theta1);
  UruJointCentres centres;
  centres.P2 = Eigen::Vector3d(0.0, 0.0, -dims.u_joint_depth_m);
  centres.P3 = centres.P2 + dims.link2_length_m * (R_1 * Ry(leg_A.theta2)).col(0);
  centres.P4 = centres.P3 + dims.link3_length_m * (R_1 * Ry(leg_A.theta2 + leg_A.theta3)).col(0);
  return centres;
}

}  // namespace spmtwin::kin
