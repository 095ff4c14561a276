// A, B and J (paper eqs. 10-13) against central finite differences, the dexterity
// bounds of docs/CONVENTIONS.md, and the singular status.
#include "src/master/master_jacobian.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "src/fkm/classic_fkm.h"
#include "src/master/master_ikm.h"
#include "src/master/workspace.h"
#include "src/math/rotation.h"
#include "tests/test_support.h"

namespace spmtwin::kin {
namespace {

const MasterGeometry& kGeometry = MasterGeometry::Default();
constexpr double kStep = 1e-6;  // rad
constexpr double kFiniteDiffTol = 1e-8;

// The closure functions whose gradients A and -B are: f_A = Z5A . Y1A and
// f_k = Z2k . Z3k - cos(beta), for a platform R and base angles theta.
Eigen::Vector3d Constraints(const Eigen::Matrix3d& R, const BaseAngles& theta) {
  const MasterAxes axes = AxesOf(kGeometry, R, theta);
  const double cb = std::cos(kGeometry.params().beta);
  return {axes.Z5A.dot(axes.Y1A), axes.Z2B.dot(axes.Z3B) - cb, axes.Z2C.dot(axes.Z3C) - cb};
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& omega) {
  return Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
}

TEST(Jacobian, AAndBAreTheConstraintGradients) {
  for (const Eigen::Matrix3d& R : SampleWorkspace(100, 8)) {
    const BaseAngles theta = BaseAnglesOf(InverseKinematics(kGeometry, R).q);
    const MasterJacobian jac = ComputeJacobian(kGeometry, R, theta);
    ASSERT_EQ(jac.status, SolveStatus::kOk);
    Eigen::Matrix3d A_fd, B_fd;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d w = kStep * Eigen::Vector3d::Unit(j);
      // A omega = d f / dt for a platform turning at omega (base frame): R(t) = exp(w t) R.
      A_fd.col(j) =
          (Constraints(Exp(w) * R, theta) - Constraints(Exp(-w) * R, theta)) / (2 * kStep);
      BaseAngles plus = theta, minus = theta;
      double* p[3] = {&plus.theta1A, &plus.theta1B, &plus.theta1C};
      double* m[3] = {&minus.theta1A, &minus.theta1B, &minus.theta1C};
      *p[j] += kStep;
      *m[j] -= kStep;
      B_fd.col(j) = -(Constraints(R, plus) - Constraints(R, minus)) / (2 * kStep);
    }
    EXPECT_TRUE(testing::MatrixNear(jac.A, A_fd, kFiniteDiffTol));
    EXPECT_TRUE(testing::MatrixNear(jac.B, B_fd, kFiniteDiffTol));
  }
}

TEST(Jacobian, JMapsBaseRatesToThePlatformAngularVelocity) {
  for (const Eigen::Matrix3d& R : SampleWorkspace(100, 9)) {
    const BaseAngles theta = BaseAnglesOf(InverseKinematics(kGeometry, R).q);
    const MasterJacobian jac = ComputeJacobian(kGeometry, R, theta);
    Eigen::Matrix3d J_fd;
    for (int j = 0; j < 3; ++j) {
      BaseAngles plus = theta, minus = theta;
      double* p[3] = {&plus.theta1A, &plus.theta1B, &plus.theta1C};
      double* m[3] = {&minus.theta1A, &minus.theta1B, &minus.theta1C};
      *p[j] += kStep;
      *m[j] -= kStep;
      // The forward model moved by one base angle; omega from R_minus to R_plus.
      const Eigen::Matrix3d R_plus = ClassicFkm(kGeometry, plus, R).R_0E;
      const Eigen::Matrix3d R_minus = ClassicFkm(kGeometry, minus, R).R_0E;
      const Eigen::AngleAxisd delta(R_plus * R_minus.transpose());
      J_fd.col(j) = delta.angle() * delta.axis() / (2 * kStep);
    }
    EXPECT_TRUE(testing::MatrixNear(jac.J, J_fd, kFiniteDiffTol));
  }
}

TEST(Jacobian, DexterityOverTheWorkspaceStaysAboveTheSpecBound) {
  // docs/CONVENTIONS.md: above 0.17 over the workspace, 0.369 at home.
  std::vector<Eigen::Matrix3d> poses = SampleWorkspace(20000, 10);
  for (const Eigen::Matrix3d& R : WorkspaceEdgePoses()) poses.push_back(R);
  double lowest = 1.0;
  for (const Eigen::Matrix3d& R : poses) {
    const MasterJacobian jac =
        ComputeJacobian(kGeometry, R, BaseAnglesOf(InverseKinematics(kGeometry, R).q));
    ASSERT_EQ(jac.status, SolveStatus::kOk);
    lowest = std::min(lowest, jac.dexterity);
  }
  RecordProperty("lowest_dexterity", testing::Scientific(lowest));
  EXPECT_GT(lowest, 0.17);
  const MasterJacobian home = ComputeJacobian(kGeometry, Eigen::Matrix3d::Identity(),
                                              BaseAnglesOf(kGeometry.home_joint_angles()));
  EXPECT_NEAR(home.dexterity, 0.369403904819, 1e-9);
}

// A pose on the parallel singularity det A = 0, found by bisection along a tilt ray
// (outside the workspace: tilt ~82 deg at azimuth 1.4 rad).
Eigen::Matrix3d SingularPose() {
  const auto det_at = [](double tilt) {
    const Eigen::Matrix3d R = RotationFromTiltTorsion(1.4, tilt, 0.0);
    return ComputeJacobian(kGeometry, R, BaseAnglesOf(InverseKinematics(kGeometry, R).q)).det_A;
  };
  double lo = 1.40, hi = 1.46;
  EXPECT_LT(det_at(lo) * det_at(hi), 0.0) << "no sign change of det A on the ray";
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((det_at(mid) > 0) == (det_at(lo) > 0) ? lo : hi) = mid;
  }
  return RotationFromTiltTorsion(1.4, 0.5 * (lo + hi), 0.0);
}

TEST(Jacobian, NearSingularAtTheParallelSingularity) {
  const Eigen::Matrix3d R = SingularPose();
  const IkmResult ik = InverseKinematics(kGeometry, R);
  ASSERT_EQ(ik.status, SolveStatus::kOk);
  const MasterJacobian jac = ComputeJacobian(kGeometry, R, BaseAnglesOf(ik.q));
  EXPECT_EQ(jac.status, SolveStatus::kNearSingular);
  EXPECT_LT(std::abs(jac.det_A), 1e-12);
  EXPECT_LT(jac.dexterity, 1e-6);
  // The classic model flags it too (conditioning = normalised det A).
  const ClassicFkmResult fk = ClassicFkm(kGeometry, BaseAnglesOf(ik.q), R);
  EXPECT_EQ(fk.status, SolveStatus::kNearSingular);
  EXPECT_LT(fk.conditioning, 1e-3);
  EXPECT_TRUE(testing::RotationNear(fk.R_0E, R, 1e-5));  // a double root: ~sqrt(eps)
}

TEST(Jacobian, NonFiniteInputIsInvalid) {
  const MasterJacobian jac = ComputeJacobian(kGeometry, Eigen::Matrix3d::Identity(), {NAN, 0, 0});
  EXPECT_EQ(jac.status, SolveStatus::kInvalidInput);
  EXPECT_TRUE(std::isnan(jac.dexterity));
}

}  // namespace
}  // namespace spmtwin::kin
