#include "src/math/rotation.h"

#include <algorithm>
#include <cmath>

#include "src/core/units.h"

namespace spmtwin::kin {

Eigen::Matrix3d Rx(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

Eigen::Matrix3d Ry(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Eigen::Matrix3d Rz(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

double WrapAngle(double angle) {
  if (angle > -kPi && angle <= kPi) return angle;
  constexpr double kTwoPi = 2.0 * kPi;
  double wrapped = std::remainder(angle, kTwoPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += kTwoPi;
  return wrapped;
}

EulerZXZ EulerFromRotation(const Eigen::Matrix3d& R) {
  EulerZXZ e;
  // theta from atan2 rather than acos(R22): accurate near 0 and pi too.
  const double sin_theta = std::hypot(R(0, 2), R(1, 2));
  e.theta = std::atan2(sin_theta, R(2, 2));
  if (sin_theta < 1e-12) {
    e.phi = 0.0;
    e.psi = std::atan2(R(1, 0), R(0, 0));
  } else {
    e.psi = std::atan2(R(0, 2), -R(1, 2));
    e.phi = std::atan2(R(2, 0), R(2, 1));
  }
  return e;
}

Eigen::Matrix3d RotationFromEuler(const EulerZXZ& e) { return Rz(e.psi) * Rx(e.theta) * Rz(e.phi); }

Eigen::Matrix3d RotationFromTiltTorsion(double azimuth, double tilt, double torsion) {
  return Rz(azimuth) * Ry(tilt) * Rz(torsion - azimuth);
}

double TiltOf(const Eigen::Matrix3d& R) {
  return std::atan2(std::hypot(R(0, 2), R(1, 2)), R(2, 2));
}

Eigen::Quaterniond CanonicalQuaternion(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

Eigen::Quaterniond CanonicalQuaternion(const Eigen::Matrix3d& R) {
  return CanonicalQuaternion(Eigen::Quaterniond(R));
}

double RotationAngleBetween(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const Eigen::Matrix3d R_ab = R_a.transpose() * R_b;
  // sin from the skew part, cos from the trace: atan2 keeps full accuracy everywhere.
  const Eigen::Vector3d axis_times_sin(R_ab(2, 1) - R_ab(1, 2), R_ab(0, 2) - R_ab(2, 0),
                                       R_ab(1, 0) - R_ab(0, 1));
  const double sin_angle = 0.5 * axis_times_sin.norm();
  const double cos_angle = 0.5 * (R_ab.trace() - 1.0);
  return std::atan2(sin_angle, std::clamp(cos_angle, -1.0, 1.0));
}

Eigen::Vector3d RotationVectorBetween(const Eigen::Matrix3d& R_from, const Eigen::Matrix3d& R_to) {
  const Eigen::AngleAxisd e(R_to * R_from.transpose());
  return e.angle() * e.axis();
}

Eigen::Vector3d RotationVectorBetween(const Eigen::Quaterniond& q_from,
                                      const Eigen::Quaterniond& q_to) {
  const Eigen::AngleAxisd e(q_to * q_from.conjugate());
  return e.angle() * e.axis();
}

double RotationAngleBetween(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b) {
  const Eigen::Quaterniond d = q_a.conjugate() * q_b;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

}  // namespace spmtwin::kin
