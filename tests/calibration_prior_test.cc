// The fused covariance with what calibration leaves (FusedCalibrationPrior,
// CalibrationPriorOf): the same answer, the covariance P + P S P + rotation computed apart,
// and honest: over devices drawn from the prior, the NEES averages 3.
#include "src/calibration/calibration_prior.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "src/calibration/identification.h"
#include "src/fkm/fused_fkm.h"
#include "src/master/workspace.h"
#include "src/math/rotation.h"

namespace spmtwin::kin {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A one-pose calibration's prior on the default fused joints: residual offsets, the base
// encoders' harmonic, leg B's passive ones' harmonic and theta2B's play, zeroed at home.
FusedCalibrationPrior OnePosePrior(const MasterGeometry& geometry) {
  MasterSensorSpec sensors;
  for (MasterJoint j : {MasterJoint::k1A, MasterJoint::k1B, MasterJoint::k1C}) {
    sensors[j].residual_offset_std_rad = 0.03 * kDeg;
    sensors[j].harmonic_amplitude_rad = 0.2 * kDeg;
  }
  for (MasterJoint j : {MasterJoint::k2B, MasterJoint::k3B}) {
    sensors[j].residual_offset_std_rad = 0.03 * kDeg;
    sensors[j].harmonic_amplitude_rad = 0.5 * kDeg;
  }
  sensors[MasterJoint::k2B].backlash_rad = 0.2 * kDeg;
  BenchCalibration calibration;
  calibration.enabled = true;
  calibration.fixture_error_std_rad = 0.05 * kDeg;
  return CalibrationPriorOf(sensors, calibration, geometry, nullptr);
}

TEST(CalibrationPrior, OnePoseCalibrationGivesEachSourceItsVariance) {
  const MasterGeometry geometry = MasterGeometry::Default();
  const FusedCalibrationPrior prior = OnePosePrior(geometry);
  const std::size_t b1 = Index(MasterJoint::k1B), b2 = Index(MasterJoint::k2B);
  EXPECT_DOUBLE_EQ(prior.offset_harmonic_rad2[b1](0, 0), std::pow(0.03 * kDeg, 2));
  EXPECT_DOUBLE_EQ(prior.offset_harmonic_rad2[b1](1, 1), std::pow(0.2 * kDeg, 2) / 2);
  EXPECT_DOUBLE_EQ(prior.offset_harmonic_rad2[b2](2, 2), std::pow(0.5 * kDeg, 2) / 2);
  EXPECT_DOUBLE_EQ(prior.play_var_rad2[b2], std::pow(0.2 * kDeg, 2) / 3);
  EXPECT_DOUBLE_EQ(prior.rotation_rad2(1, 1), std::pow(0.05 * kDeg, 2));
  EXPECT_TRUE(prior.zeroed[b1]);
  // Zeroed at home: the harmonic's share vanishes there and grows away from it.
  const double home = prior.zeroed_at_rad[b1];
  const double at_home = prior.ReadingVariance(b1, std::cos(home), std::sin(home));
  EXPECT_NEAR(at_home, std::pow(0.03 * kDeg, 2), 1e-18);
  const double away = prior.ReadingVariance(b1, std::cos(home + 0.5), std::sin(home + 0.5));
  EXPECT_NEAR(away - at_home, std::pow(0.2 * kDeg, 2) * (1 - std::cos(0.5)), 1e-15);
  // No calibration: nothing is known to be left.
  EXPECT_TRUE(CalibrationPriorOf({}, BenchCalibration{}, geometry, nullptr).empty());
}

TEST(CalibrationPrior, AnIdentifiedParameterReplacesItsPrior) {
  const MasterGeometry geometry = MasterGeometry::Default();
  MasterSensorSpec sensors;
  sensors[MasterJoint::k1A].residual_offset_std_rad = 1e-3;
  sensors[MasterJoint::k1A].harmonic_amplitude_rad = 2e-3;
  BenchCalibration calibration;
  calibration.enabled = true;
  calibration.fixture_error_std_rad = 1e-3;
  IdentificationResult identified;
  identified.parameters = {{"offset_t1A", true, false, 0.0, 1e-4},
                           {"B.alpha", true, false, 0.0, 1e-4},
                           {"harmonic_t1A.cos", true, false, 0.0, 2e-4},
                           {"offset_t1C", false, false, 0.0, INFINITY}};  // unobservable
  identified.correlation = Eigen::Matrix3d::Identity();
  identified.correlation(0, 2) = identified.correlation(2, 0) = 0.5;
  const FusedCalibrationPrior fixture =
      CalibrationPriorOf(sensors, calibration, geometry, &identified);
  const std::size_t a1 = Index(MasterJoint::k1A);
  ASSERT_EQ(fixture.joint_coefficients.size(), 2u);
  EXPECT_EQ(fixture.joint_coefficients[1].component, 1);
  EXPECT_DOUBLE_EQ(fixture.joint_coefficients_rad2[1], 0.5 * 1e-4 * 2e-4);  // (o, c)
  EXPECT_DOUBLE_EQ(fixture.offset_harmonic_rad2[a1](0, 0), 0.0);  // the prior's offset gone
  EXPECT_DOUBLE_EQ(fixture.offset_harmonic_rad2[a1](2, 2), std::pow(2e-3, 2) / 2);  // sin kept
  EXPECT_FALSE(fixture.zeroed[a1]);
  // The leg error, after the coefficients in the covariance, stepped by its std.
  ASSERT_EQ(fixture.leg_errors.size(), 1u);
  EXPECT_EQ(fixture.leg_errors[0].leg, Leg::kB);
  EXPECT_DOUBLE_EQ(fixture.leg_errors[0].step_rad, 1e-4);
  EXPECT_NEAR(fixture.leg_errors[0].stepped.params().alpha - geometry.params().alpha, 1e-4, 1e-15);
  ASSERT_EQ(fixture.joint_coefficients_rad2.size(), 9u);
  EXPECT_DOUBLE_EQ(fixture.joint_coefficients_rad2[8], 1e-8);  // B.alpha's variance
  // t1B, t2B, t3B and t1C keep the zeroing's offsets: the fixture's rotation is still in them.
  EXPECT_TRUE(fixture.rotation_rad2.isApprox(1e-6 * Eigen::Matrix3d::Identity()));
}

// The fixture's rotation reaches the answer through the offsets the zeroing set: an offset the
// identification solved carries none of it, and an answer that reads only such joints gets none.
TEST(CalibrationPrior, TheFixtureRotationLeavesWithTheOffsetsItWasIn) {
  const MasterGeometry geometry = MasterGeometry::Default();
  const AsBuiltDevice device = AsBuiltDevice::Nominal(geometry);
  BenchCalibration calibration;
  calibration.enabled = true;
  calibration.fixture_error_std_rad = 1e-3;
  IdentificationResult identified;
  for (const char* joint : {"t1A", "t1B", "t2B", "t3B", "t1C"})
    identified.parameters.push_back({std::string("offset_") + joint, true, false, 0.0, 1e-4});
  identified.correlation = Eigen::MatrixXd::Identity(5, 5);
  FusedFkmOptions solved, one_left, zeroed_only;
  solved.calibration_prior = CalibrationPriorOf({}, calibration, geometry, &identified);
  identified.parameters[3].observable = false;  // t3B's offset not solved: still the zeroing's
  identified.parameters[3].std = INFINITY;
  one_left.calibration_prior = CalibrationPriorOf({}, calibration, geometry, &identified);
  zeroed_only.calibration_prior = CalibrationPriorOf({}, calibration, geometry, nullptr);
  // t2C and t3C were zeroed and not identified (the fused model reads neither by default).
  const auto kept = [](std::size_t j, bool t3B) {
    return j == Index(MasterJoint::k2C) || j == Index(MasterJoint::k3C) ||
           (t3B && j == Index(MasterJoint::k3B));
  };
  for (std::size_t j = 0; j < kMasterJointCount; ++j) {
    EXPECT_EQ(solved.calibration_prior.rotation_via_offset[j], kept(j, false))
        << kMasterJointColumns[j];
    EXPECT_EQ(one_left.calibration_prior.rotation_via_offset[j], kept(j, true))
        << kMasterJointColumns[j];
  }
  const Eigen::Matrix3d R = RotatedBy(Eigen::Vector3d(0.2, -0.1, 0.3), Eigen::Matrix3d::Identity());
  const MasterJointAngles q = *DeviceReadings(device, {}, R);
  const FusedFkmResult a = FusedFkm(geometry, q, nullptr, {}, solved);
  const FusedFkmResult b = FusedFkm(geometry, q, nullptr, {}, one_left);
  ASSERT_EQ(a.status, SolveStatus::kOk);
  ASSERT_EQ(b.status, SolveStatus::kOk);
  // t3B is read: the whole rotation (1e-6 rad^2 per axis) on top of what the offsets leave.
  EXPECT_NEAR((b.covariance_rad2 - a.covariance_rad2).trace(), 3e-6, 3e-7);
  EXPECT_GT(FusedFkm(geometry, q, nullptr, {}, zeroed_only).covariance_rad2.trace(),
            a.covariance_rad2.trace() + 2.9e-6);
}

TEST(CalibrationPrior, TheAnswerIsTheSameAndTheCovarianceIsTheSandwich) {
  const MasterGeometry geometry = MasterGeometry::Default();
  const AsBuiltDevice device = AsBuiltDevice::Nominal(geometry);
  FusedFkmOptions noise_only, with_prior;
  with_prior.calibration_prior = OnePosePrior(geometry);
  for (const Eigen::Matrix3d& R : SampleWorkspace(50, 7)) {
    const MasterJointAngles q = *DeviceReadings(device, {}, R);
    const FusedFkmResult a = FusedFkm(geometry, q, nullptr, {}, noise_only);
    const FusedFkmResult b = FusedFkm(geometry, q, nullptr, {}, with_prior);
    ASSERT_EQ(a.status, SolveStatus::kOk);
    ASSERT_EQ(b.status, SolveStatus::kOk);
    EXPECT_TRUE(a.R_0E.isApprox(b.R_0E, 0.0));
    // P S P + rotation, computed apart from the solver at the answer.
    FusedMeasurement m;
    ASSERT_TRUE(FusedMeasurementAt(geometry, a.R_0E, noise_only.reading_std_rad, m));
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    const MasterJointArray angles = ToArray(q);
    for (std::size_t j = 0; j < kMasterJointCount; ++j) {
      const double s = noise_only.reading_std_rad[j];
      if (!(s > 0.0)) continue;
      const double w = 1.0 / (s * s);
      const double v =
          with_prior.calibration_prior.ReadingVariance(j, std::cos(angles[j]), std::sin(angles[j]));
      const Eigen::Vector3d h = m.H.row(static_cast<Eigen::Index>(j)).transpose();
      S += w * w * v * h * h.transpose();
    }
    const Eigen::Matrix3d P = a.covariance_rad2;
    const Eigen::Matrix3d expected = P + P * S * P + with_prior.calibration_prior.rotation_rad2;
    EXPECT_LT((b.covariance_rad2 - expected).norm(), 1e-9 * expected.norm());
  }
}

// Devices drawn from the prior (offsets, harmonic phases, a fixture rotation), readings with
// noise: the mean NEES of the fused answer with the prior is 3, without it far above.
TEST(CalibrationPrior, OverDevicesDrawnFromThePriorTheNeesAveragesThree) {
  const MasterGeometry geometry = MasterGeometry::Default();
  const AsBuiltDevice device = AsBuiltDevice::Nominal(geometry);
  FusedFkmOptions noise_only, with_prior;
  with_prior.calibration_prior = OnePosePrior(geometry);
  const FusedCalibrationPrior& prior = with_prior.calibration_prior;
  std::mt19937 random(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-M_PI, M_PI), unit(-0.5, 0.5);
  const std::vector<Eigen::Matrix3d> poses = SampleWorkspace(4000, 3);
  double nees_prior = 0.0, nees_noise = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    // A device per pose: each joint's residual offset, harmonic phase and play position.
    const Eigen::Vector3d fixture = std::sqrt(prior.rotation_rad2(0, 0)) *
                                    Eigen::Vector3d(normal(random), normal(random), normal(random));
    const Eigen::Matrix3d R_true = poses[i];
    // The zeroing at a fixture off by `fixture` reads as the platform rotated by it.
    MasterJointAngles q = *DeviceReadings(device, {}, RotatedBy(fixture, R_true));
    MasterJointArray angles = ToArray(q);
    for (std::size_t j = 0; j < kMasterJointCount; ++j) {
      const double s = noise_only.reading_std_rad[j];
      if (!(s > 0.0)) continue;
      const double o = std::sqrt(prior.offset_harmonic_rad2[j](0, 0)) * normal(random);
      const double amplitude = std::sqrt(2.0 * prior.offset_harmonic_rad2[j](1, 1));
      const double phase = uniform(random);
      const double harmonic =
          amplitude * (std::sin(angles[j] + phase) - std::sin(prior.zeroed_at_rad[j] + phase));
      const double play = std::sqrt(3.0 * prior.play_var_rad2[j]) * 2.0 * unit(random);
      angles[j] += o + harmonic + play + s * normal(random);
    }
    q = FromArray(angles);
    const FusedFkmResult a = FusedFkm(geometry, q, nullptr, {}, noise_only);
    const FusedFkmResult b = FusedFkm(geometry, q, nullptr, {}, with_prior);
    if (a.status != SolveStatus::kOk || b.status != SolveStatus::kOk) continue;
    const Eigen::Vector3d e = RotationVectorBetween(b.R_0E, R_true);
    nees_prior += e.dot(b.covariance_rad2.ldlt().solve(e));
    nees_noise += e.dot(a.covariance_rad2.ldlt().solve(e));
    ++count;
  }
  ASSERT_GT(count, 3900);
  EXPECT_NEAR(nees_prior / count, 3.0, 0.3);  // the mean of 4000 chi^2(3) is within +-0.15
  EXPECT_GT(nees_noise / count, 100.0);
}

}  // namespace
}  // namespace spmtwin::kin
