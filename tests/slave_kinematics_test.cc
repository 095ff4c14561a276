// The slave's kinematics: home as docs/CONVENTIONS.md gives it, round trips on seeded random
// configurations and near the singularities, the branch rule, limits and statuses.
#include "src/slave/slave_kinematics.h"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "src/math/rotation.h"
#include "tests/test_support.h"

namespace spmtwin::kin {
namespace {

using testing::RotationNear;
const SlaveKinematics kSlave;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(SlaveKinematics, HomeIsTheSpecsHome) {
  const SlaveJoints& home = kSlave.home();
  EXPECT_NEAR(home.q1, 1.230959417341, 1e-11);
  EXPECT_NEAR(home.q2, -1.910633236249, 1e-11);
  EXPECT_NEAR(home.q3, 1.230959417341, 1e-11);
  EXPECT_TRUE(RotationNear(kSlave.Forward(home).R_ST, Rx(std::numbers::pi), 1e-12));
  // Elbow sign -1 and a singularity margin of 60 deg at home.
  const SphericalRrrAxes axes = SphericalRrrAxesOf(kSlave.chain(), {home.q1, home.q2, home.q3});
  EXPECT_LT(axes.u1.cross(axes.u2).dot(axes.u3), 0.0);
  EXPECT_NEAR(kSlave.SingularityMargin(axes.u3), 60.0 * kDeg, 1e-12);
}

TEST(SlaveKinematics, TipIsInsertionAlongTheInstrumentAxis) {
  SlaveJoints q = kSlave.home();
  q.insertion_m = 0.12;
  EXPECT_TRUE(testing::MatrixNear(kSlave.Forward(q).Tip(), Eigen::Vector3d(0, 0, -0.12), 1e-15));
}

// Random joints in range (the home elbow branch).
std::vector<SlaveJoints> RandomJoints(int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const SlaveParams& p = kSlave.params();
  std::uniform_real_distribution<double> q1(p.q1.min, p.q1.max),
      q2(p.q2.min + 0.05, p.q2.max - 0.05), q3(p.q3.min, p.q3.max),
      d(p.insertion_m.min, p.insertion_m.max), g(p.grip_rad.min, p.grip_rad.max);
  std::vector<SlaveJoints> joints;
  for (int i = 0; i < count; ++i) joints.push_back({q1(rng), q2(rng), q3(rng), d(rng), g(rng)});
  return joints;
}

TEST(SlaveKinematics, RoundTripOnRandomConfigurations) {
  for (const SlaveJoints& q : RandomJoints(5000, 51)) {
    const SlavePose pose = kSlave.Forward(q);
    // Seeded near the answer (a tick away), the inverse finds the same joints.
    const SlaveJoints near{q.q1 + 0.01, q.q2 - 0.01, q.q3 + 0.01, 0, 0};
    const SlaveIkResult ik = SlaveInverse(kSlave, pose, near);
    ASSERT_EQ(ik.status, SolveStatus::kOk);
    EXPECT_NEAR(ik.q.q1, q.q1, 1e-9);
    EXPECT_NEAR(ik.q.q2, q.q2, 1e-9);
    EXPECT_NEAR(ik.q.q3, q.q3, 1e-9);
    EXPECT_EQ(ik.q.insertion_m, q.insertion_m);
    EXPECT_TRUE(RotationNear(kSlave.Forward(ik.q).R_ST, pose.R_ST, 1e-12));
  }
}

TEST(SlaveKinematics, BothElbowBranchesAndTheNearestWins) {
  const SlavePose pose = kSlave.Forward({0.5, -1.2, 0.3, 0.05, 0.2});
  const SphericalRrrSolutions both = SphericalRrrInverse(kSlave.chain(), pose.R_ST);
  ASSERT_TRUE(both.reachable);
  for (const RrrLegAngles& branch : both.branch) {
    EXPECT_TRUE(RotationNear(SphericalRrrForward(kSlave.chain(), branch), pose.R_ST, 1e-12));
  }
  // Starting next to the other branch, the inverse stays on it (nearest configuration).
  const RrrLegAngles& other = both.branch[0];  // elbow +1
  SlaveParams wide = kSlave.params();
  wide.q2 = {-3.1, 3.1};
  const SlaveKinematics slave(wide);
  const SlaveIkResult ik =
      SlaveInverse(slave, pose, {other.theta1, other.theta2, other.theta3, 0, 0});
  EXPECT_NEAR(ik.q.q2, other.theta2, 1e-9);
  EXPECT_GT(ik.q.q2, 0.0);
}

TEST(SlaveKinematics, NearTheSingularities) {
  // Z_T 1e-4 rad from u1 and from the 120 deg boundary: still exact.
  const Eigen::Vector3d u1 = kSlave.FirstAxis();
  for (double angle : {1e-4, 1e-3, 0.3, 2.0 * std::numbers::pi / 3.0 - 1e-3,
                       2.0 * std::numbers::pi / 3.0 - 1e-5}) {
    const Eigen::Vector3d Z_T =
        Eigen::AngleAxisd(angle, u1.unitOrthogonal()).toRotationMatrix() * u1;
    Eigen::Matrix3d R;
    R.col(2) = Z_T;
    R.col(0) = Z_T.unitOrthogonal();
    R.col(1) = R.col(2).cross(R.col(0));
    const SlaveIkResult ik = SlaveInverse(kSlave, {R, 0.0, 0.0}, kSlave.home());
    ASSERT_TRUE(HasValue(ik.status)) << angle;
    EXPECT_NEAR(ik.singularity_margin_rad, std::min(angle, 2.0 * std::numbers::pi / 3.0 - angle),
                1e-9);
    SlaveParams wide = kSlave.params();
    wide.q1 = wide.q2 = wide.q3 = {-10.0, 10.0};
    const SlaveIkResult unlimited =
        SlaveInverse(SlaveKinematics(wide), {R, 0.0, 0.0}, kSlave.home());
    EXPECT_TRUE(RotationNear(kSlave.Forward(unlimited.q).R_ST, R, 1e-8)) << angle;
  }
}

TEST(SlaveKinematics, OutOfReachAndInvalidTargets) {
  // Z_T at 150 deg from u1: beyond a1 + a2 = 120 deg.
  const Eigen::Vector3d u1 = kSlave.FirstAxis();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(150.0 * kDeg, u1.unitOrthogonal()).toRotationMatrix();
  Eigen::Matrix3d R_far = R * Eigen::Matrix3d::Identity();
  R_far.col(2) = R * u1;
  R_far.col(0) = R_far.col(2).unitOrthogonal();
  R_far.col(1) = R_far.col(2).cross(R_far.col(0));
  const SlaveIkResult far = SlaveInverse(kSlave, {R_far, 0.0, 0.0}, kSlave.home());
  EXPECT_EQ(far.status, SolveStatus::kUnreachable);
  EXPECT_TRUE(std::isnan(far.q.q1));
  EXPECT_LT(far.singularity_margin_rad, 0.0);
  // The nearest reachable orientation keeps the margin.
  const Eigen::Matrix3d near = NearestReachable(kSlave, R_far, 5.0 * kDeg);
  EXPECT_NEAR(kSlave.SingularityMargin(near.col(2)), 5.0 * kDeg, 1e-12);
  EXPECT_TRUE(HasValue(SlaveInverse(kSlave, {near, 0.0, 0.0}, kSlave.home()).status));
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(0, 0) = NAN;
  EXPECT_EQ(SlaveInverse(kSlave, {bad, 0.0, 0.0}, kSlave.home()).status,
            SolveStatus::kInvalidInput);
}

TEST(SlaveKinematics, JointRangesClampAndSaySo) {
  SlavePose pose = kSlave.Forward(kSlave.home());
  pose.insertion_m = 0.35;  // beyond the 0.20 m stroke
  pose.grip_rad = -0.2;
  const SlaveIkResult ik = SlaveInverse(kSlave, pose, kSlave.home());
  EXPECT_EQ(ik.status, SolveStatus::kLimited);
  EXPECT_EQ(ik.q.insertion_m, 0.20);
  EXPECT_EQ(ik.q.grip_rad, 0.0);
  EXPECT_TRUE(ik.limited[3]);
  EXPECT_TRUE(ik.limited[4]);
  EXPECT_FALSE(ik.limited[0]);
  SlaveParams bad;
  bad.q2 = {0.5, 0.1};
  EXPECT_THROW(SlaveKinematics{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace spmtwin::kin
