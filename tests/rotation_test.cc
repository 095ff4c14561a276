// Euler angles, quaternions, wrapping and the geodesic angle (docs/CONVENTIONS.md, "Frames").
#include "src/math/rotation.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace spmtwin::kin {
namespace {

using testing::RotationNear;
constexpr double kPi = std::numbers::pi;

TEST(WrapAngle, MapsToHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.5), 0.5);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2.0 * kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(1001.0), std::remainder(1001.0, 2.0 * kPi), 1e-12);
  EXPECT_TRUE(std::isnan(WrapAngle(NAN)));
}

TEST(Euler, RoundTripOnRandomRotations) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi), nutation(1e-6, kPi - 1e-6);
  for (int i = 0; i < 2000; ++i) {
    const EulerZXZ e{angle(rng), nutation(rng), angle(rng)};
    const Eigen::Matrix3d R = RotationFromEuler(e);
    const EulerZXZ back = EulerFromRotation(R);
    EXPECT_NEAR(back.theta, e.theta, 1e-12);
    EXPECT_TRUE(testing::AngleNear(back.psi, e.psi, 1e-9));
    EXPECT_TRUE(testing::AngleNear(back.phi, e.phi, 1e-9));
  }
}

TEST(Euler, DegenerateNutationPutsEverythingInPsi) {
  // theta = 0: only psi + phi is defined; docs/CONVENTIONS.md sets phi = 0.
  const EulerZXZ e = EulerFromRotation(Rz(0.7) * Rz(0.2));
  EXPECT_EQ(e.theta, 0.0);
  EXPECT_EQ(e.phi, 0.0);
  EXPECT_NEAR(e.psi, 0.9, 1e-15);
  const EulerZXZ flipped = EulerFromRotation(Rz(0.3) * Rx(kPi));
  EXPECT_NEAR(flipped.theta, kPi, 1e-15);
  EXPECT_EQ(flipped.phi, 0.0);
  EXPECT_TRUE(RotationNear(RotationFromEuler(flipped), Rz(0.3) * Rx(kPi), 1e-15));
}

TEST(Euler, PhiIsZeroExactlyWhenXEIsHorizontal) {
  // The pinned self-rotation experiment relies on this (docs/CONVENTIONS.md).
  const Eigen::Matrix3d R = Rz(1.1) * Rx(0.4);
  EXPECT_NEAR(R.col(0).z(), 0.0, 1e-16);
  EXPECT_NEAR(EulerFromRotation(R).phi, 0.0, 1e-15);
  EXPECT_GT(std::abs(EulerFromRotation(R * Rz(0.01)).phi), 0.009);
}

TEST(TiltTorsion, TiltIsTheAngleOfZE) {
  for (double tilt : {0.0, 0.1, 0.5, 1.2}) {
    const Eigen::Matrix3d R = RotationFromTiltTorsion(0.8, tilt, -0.3);
    EXPECT_NEAR(TiltOf(R), tilt, 1e-14);
    EXPECT_NEAR(std::acos(std::clamp(R(2, 2), -1.0, 1.0)), tilt, 1e-7);
  }
}

TEST(Quaternion, CanonicalFormHasNonNegativeW) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(3.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Quaterniond q = CanonicalQuaternion(R);
  EXPECT_GE(q.w(), 0.0);
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  EXPECT_TRUE(RotationNear(q.toRotationMatrix(), R, 1e-14));
  const Eigen::Quaterniond negated(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_GE(CanonicalQuaternion(negated).w(), 0.0);
}

TEST(RotationAngleBetween, AccurateForTinyAndLargeAngles) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (double angle : {1e-14, 1e-10, 1e-6, 0.5, 2.0, kPi - 1e-6, kPi}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    const Eigen::Matrix3d R_a = Rz(0.4) * Rx(1.2);
    EXPECT_NEAR(RotationAngleBetween(R_a, R_a * R), angle, 1e-15 + 1e-9 * angle) << angle;
  }
}

// Exp and its inverse in the base frame: RotatedBy(e, R) is Eigen's AngleAxis(e) R, on both
// sides of the series' 1e-2 rad switch, and RotationVectorBetween undoes it.
TEST(RotationVector, ExpAndItsInverseRoundTrip) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const Eigen::Matrix3d R = Rz(0.4) * Rx(1.2) * Rz(-0.7);
  for (double angle : {0.0, 1e-12, 1e-6, 9.9e-3, 1.01e-2, 0.5, 2.0, kPi - 1e-6}) {
    const Eigen::Vector3d e = angle * axis;
    const Eigen::Matrix3d turned = RotatedBy(e, R);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * R;
    EXPECT_LE((turned - expected).cwiseAbs().maxCoeff(), 4e-16) << angle;
    EXPECT_LE((RotationVectorBetween(R, turned) - e).norm(), 1e-14 + 1e-9 * angle) << angle;
    const Eigen::Quaterniond q(R), q_turned(turned);
    EXPECT_LE((RotationVectorBetween(q, q_turned) - e).norm(), 1e-14 + 1e-9 * angle) << angle;
  }
}

}  // namespace
}  // namespace spmtwin::kin
