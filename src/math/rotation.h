// Rotation helpers shared by every model: elementary rotations, the paper's ZXZ Euler
// angles, canonical quaternions, the geodesic angle between two orientations and rotation
// vectors (the exponential map and its inverse, in the base frame).
// Conventions: docs/CONVENTIONS.md, section "Frames".
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace spmtwin::kin {

// Right-handed rotation about x, y or z by `angle` (rad).
Eigen::Matrix3d Rx(double angle);
Eigen::Matrix3d Ry(double angle);
Eigen::Matrix3d Rz(double angle);

// Post-multiplies in place by an elementary rotation given by its cosine and sine:
// M <- M * Rx, M <- M * Rz. Twelve multiplies instead of a full 3x3 product.
inline void MultiplyRx(Eigen::Matrix3d& M, double c, double s) {
  for (int row = 0; row < 3; ++row) {
    const double m1 = M(row, 1), m2 = M(row, 2);
    M(row, 1) = c * m1 + s * m2;
    M(row, 2) = c * m2 - s * m1;
  }
}
inline void MultiplyRz(Eigen::Matrix3d& M, double c, double s) {
  for (int row = 0; row < 3; ++row) {
    const double m0 = M(row, 0), m1 = M(row, 1);
    M(row, 0) = c * m0 + s * m1;
    M(row, 1) = c * m1 - s * m0;
  }
}

// Wraps an angle (rad) to (-pi, pi].
double WrapAngle(double angle);

// The paper's Euler angles: R_0E = Rz(psi) Rx(theta) Rz(phi), theta in [0, pi] (rad).
struct EulerZXZ {
  double psi = 0.0;    // precession
  double theta = 0.0;  // nutation
  double phi = 0.0;    // self-rotation
};

// Extracts (psi, theta, phi) as docs/CONVENTIONS.md defines it; at theta = 0 or pi, phi = 0.
EulerZXZ EulerFromRotation(const Eigen::Matrix3d& R_0E);
Eigen::Matrix3d RotationFromEuler(const EulerZXZ& euler);

// Tilt-and-torsion parametrisation of the workspace: R = Rz(a) Ry(t) Rz(s - a), with the
// azimuth `a` of the tilt, the tilt `t` = angle(Z_E, Z) and the torsion `s` (rad).
Eigen::Matrix3d RotationFromTiltTorsion(double azimuth, double tilt, double torsion);

// Tilt angle(Z_E, Z) of an orientation (rad, in [0, pi]).
double TiltOf(const Eigen::Matrix3d& R_0E);

// Unit quaternion (w, x, y, z) of a rotation with w >= 0, the form written to files.
Eigen::Quaterniond CanonicalQuaternion(const Eigen::Matrix3d& R);
Eigen::Quaterniond CanonicalQuaternion(const Eigen::Quaterniond& q);

// Angle of the rotation R_a^T R_b (rad, in [0, pi]), accurate for tiny and large angles.
double RotationAngleBetween(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);
// The same for unit quaternions (either sign of each).
double RotationAngleBetween(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b);

// The rotation vector e (rad, base frame, |e| <= pi) with R_to = Exp(e) R_from.
Eigen::Vector3d RotationVectorBetween(const Eigen::Matrix3d& R_from, const Eigen::Matrix3d& R_to);
Eigen::Vector3d RotationVectorBetween(const Eigen::Quaterniond& q_from,
                                      const Eigen::Quaterniond& q_to);

// Exp(e) R: R turned by the rotation vector e (rad, base frame). Rodrigues' formula, its
// coefficients by their series below 1e-2 rad (exact to rounding there); inline, for the
// Gauss-Newton loops that call it every step.
inline Eigen::Matrix3d RotatedBy(const Eigen::Vector3d& e, const Eigen::Matrix3d& R) {
  const double angle_squared = e.squaredNorm();
  double a, b;  // sin(t) / t and (1 - cos(t)) / t^2
  if (angle_squared < 1e-4) {
    const double t2 = angle_squared;
    a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0));
    b = 0.5 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0)));
  } else {
    const double t = std::sqrt(angle_squared);
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / angle_squared;
  }
  Eigen::Matrix3d K;
  K << 0.0, -e.z(), e.y(), e.z(), 0.0, -e.x(), -e.y(), e.x(), 0.0;
  return R + a * (K * R) + b * (K * (K * R));
}

}  // namespace spmtwin::kin
