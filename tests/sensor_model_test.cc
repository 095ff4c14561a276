// The sensor model: quantisation and noise statistics, calibration, seeding and delay; the
// joint and encoder errors of the device as built (harmonic, play, residual offsets).
#include "src/sensors/sensor_model.h"

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "src/master/master_ikm.h"
#include "src/master/workspace.h"
#include "src/math/rotation.h"
#include "tests/test_support.h"

namespace spmtwin::kin {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

kin::MasterJointAngles AllAt(double value) {
  return FromArray({value, value, value, value, value, value, value, value, value, value, value});
}

TEST(SensorModel, QuantisationSnapsToCountsWithUniformError) {
  MasterSensorSpec spec;
  for (JointSensorSpec& j : spec.joints) j.counts_per_rev = 4096.0;
  MasterSensorModel model(spec);
  const double step = 2.0 * std::numbers::pi / 4096.0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  double sum_squares = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double theta = angle(rng);
    const double reading = model.Read(AllAt(theta)).leg_B.theta2;  // uncalibrated: the raw reading
    EXPECT_NEAR(std::remainder(reading, step), 0.0, 1e-12);
    EXPECT_LE(std::abs(reading - theta), step / 2.0 + 1e-15);
    sum_squares += (reading - theta) * (reading - theta);
  }
  // Variance of a uniform error over one count: step^2 / 12 (within 5 %).
  EXPECT_NEAR(sum_squares / n, step * step / 12.0, 0.05 * step * step / 12.0);
}

TEST(SensorModel, NoiseMeanAndVarianceWithinTheirConfidenceBounds) {
  MasterSensorSpec spec;
  const double sigma = 0.05 * kDeg, bias = 0.7 * kDeg;
  spec.joints[7] = {0.0, sigma, bias, 0};  // theta3B
  spec.seed = 99;
  MasterSensorModel model(spec);
  const int n = 100000;
  double sum = 0.0, sum_squares = 0.0;
  for (int i = 0; i < n; ++i) {
    const double error = model.Read(AllAt(0.4)).leg_B.theta3 - (0.4 + bias);
    sum += error;
    sum_squares += error * error;
  }
  const double mean = sum / n, variance = (sum_squares - n * mean * mean) / (n - 1);
  // 99.99 % bounds: mean within 4 sigma / sqrt(n); variance within 4 sigma^2 sqrt(2 / (n - 1)).
  EXPECT_LT(std::abs(mean), 4.0 * sigma / std::sqrt(n));
  EXPECT_LT(std::abs(variance - sigma * sigma), 4.0 * sigma * sigma * std::sqrt(2.0 / (n - 1)));
}

TEST(SensorModel, CalibrationRecoversAKnownBiasExactly) {
  MasterSensorSpec spec;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> bias(-3.0 * kDeg, 3.0 * kDeg);
  for (JointSensorSpec& j : spec.joints) j.bias_rad = bias(rng);
  MasterSensorModel model(spec);
  const kin::MasterGeometry& g = kin::MasterGeometry::Default();
  model.Calibrate(g.home_joint_angles(), g.home_joint_angles(), 10);
  for (const Eigen::Matrix3d& R : kin::SampleWorkspace(200, 6)) {
    const kin::MasterJointAngles truth = kin::InverseKinematics(g, R).q;
    const kin::MasterJointArray read = ToArray(model.Read(truth)), expected = ToArray(truth);
    for (std::size_t i = 0; i < 11; ++i) EXPECT_NEAR(read[i], expected[i], 1e-14) << "joint " << i;
  }
}

TEST(SensorModel, AFixtureErrorShiftsEveryReadingByTheCalibrationError) {
  MasterSensorModel model(MasterSensorSpec{});
  const kin::MasterGeometry& g = kin::MasterGeometry::Default();
  const Eigen::Matrix3d R_fixture =
      Eigen::AngleAxisd(0.002, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const kin::MasterJointAngles at_fixture = kin::InverseKinematics(g, R_fixture).q;
  model.Calibrate(at_fixture, g.home_joint_angles(), 1);
  const kin::MasterJointAngles truth = kin::InverseKinematics(g, kin::Rx(0.3)).q;
  const kin::MasterJointArray read = ToArray(model.Read(truth)), t = ToArray(truth),
                              fixture = ToArray(at_fixture), home = ToArray(g.home_joint_angles());
  for (std::size_t i = 0; i < 11; ++i) EXPECT_NEAR(read[i], t[i] - fixture[i] + home[i], 1e-14);
}

TEST(SensorModel, SameSeedSameReadingsBitForBit) {
  const auto readings = [](std::uint32_t seed) {
    MasterSensorModel model(RealisticMasterSensors(seed));
    std::vector<double> values;
    for (int i = 0; i < 1000; ++i) {
      for (double v : ToArray(model.Read(AllAt(0.01 * i)))) values.push_back(v);
    }
    return values;
  };
  EXPECT_EQ(readings(4), readings(4));
  EXPECT_NE(readings(4), readings(5));
}

TEST(SensorModel, DelayOfWholeTicks) {
  MasterSensorSpec spec;
  spec.joints[5].delay_ticks = 3;  // theta1B
  MasterSensorModel model(spec);
  std::vector<double> read;
  for (int k = 0; k < 10; ++k) read.push_back(model.Read(AllAt(0.1 * k)).leg_B.theta1);
  for (int k = 3; k < 10; ++k) EXPECT_DOUBLE_EQ(read[static_cast<std::size_t>(k)], 0.1 * (k - 3));
  // The other sensors are not delayed.
  EXPECT_DOUBLE_EQ(model.Read(AllAt(2.0)).leg_B.theta2, 2.0);
}

TEST(SensorModel, RealisticPresetHasFinerEncodersOnTheBase) {
  const MasterSensorSpec spec = RealisticMasterSensors(1);
  for (int base : {0, 5, 8})
    EXPECT_GT(spec.joints[static_cast<std::size_t>(base)].counts_per_rev, 1e5);
  EXPECT_LT(spec.joints[6].counts_per_rev, 1e4);  // theta2B
  EXPECT_GT(spec.joints[7].noise_std_rad, spec.joints[5].noise_std_rad);
  EXPECT_EQ(kin::ParseMasterJoint("theta3B"), kin::MasterJoint::k3B);
  EXPECT_EQ(kin::ParseMasterJoint("theta9Z"), std::nullopt);
}

TEST(SensorModel, TheHarmonicIsOncePerRevolutionWithItsAmplitude) {
  MasterSensorSpec spec;
  const double amplitude = 0.2 * kDeg;
  spec[MasterJoint::k2B].harmonic_amplitude_rad = amplitude;
  MasterSensorModel model(spec);
  double lo = 1.0, hi = -1.0, at_zero = 0.0, at_pi = 0.0;
  for (int i = 0; i < 3600; ++i) {
    const double theta = -std::numbers::pi + 2.0 * std::numbers::pi * i / 3600.0;
    const double error = model.Read(AllAt(theta)).leg_B.theta2 - theta;  // uncalibrated
    lo = std::min(lo, error), hi = std::max(hi, error);
    if (i == 1800) at_zero = error;
    if (i == 0) at_pi = error;
  }
  EXPECT_NEAR(hi, amplitude, 1e-3 * amplitude);
  EXPECT_NEAR(lo, -amplitude, 1e-3 * amplitude);
  EXPECT_NEAR(at_zero, -at_pi, 1e-12);  // A sin(theta + phase): odd about a half turn
  // The other joints have none.
  EXPECT_EQ(model.Read(AllAt(0.3)).leg_B.theta3, 0.3);
}

TEST(SensorModel, ThePlayIsADeadbandThatFollowsWhenPushed) {
  MasterSensorSpec spec;
  const double play = 0.4 * kDeg;
  spec[MasterJoint::k1B].backlash_rad = play;
  MasterSensorModel model(spec);
  // Calibrated at 0: the shaft rests somewhere in its play.
  model.Calibrate(AllAt(0.0), AllAt(0.0), 1);
  double reading = model.Read(AllAt(0.0)).leg_B.theta1;
  EXPECT_EQ(reading, 0.0);
  // Forward by 1 deg: the shaft is dragged at the back end of the play...
  for (int step = 0; step <= 100; ++step)
    reading = model.Read(AllAt(0.01 * kDeg * step)).leg_B.theta1;
  const double forward_error = reading - 1.0 * kDeg;
  // ... back by 0.2 deg (half the play): the shaft does not move.
  const double before = reading;
  reading = model.Read(AllAt(0.8 * kDeg)).leg_B.theta1;
  EXPECT_NEAR(reading, before, 1e-15);
  // ... and further back: dragged at the other end, the error changed by the whole play.
  double last = 0.0;
  for (int step = 0; step <= 180; ++step) {
    last = 0.8 * kDeg - 0.01 * kDeg * step;  // down to -1 deg
    reading = model.Read(AllAt(last)).leg_B.theta1;
  }
  const double backward_error = reading - last;
  EXPECT_NEAR(backward_error - forward_error, play, 1e-12);
  EXPECT_LE(std::abs(forward_error), play);
}

TEST(SensorModel, ANonFiniteAngleReadsAsSuchAndThePlayRecovers) {
  MasterSensorSpec spec;
  spec[MasterJoint::k1A].backlash_rad = 0.2 * kDeg;
  MasterSensorModel model(spec);
  model.Calibrate(AllAt(NAN), AllAt(0.0), 1);                    // calibrated on a broken reading
  EXPECT_TRUE(std::isnan(model.Read(AllAt(0.1)).leg_A.theta1));  // the zero itself is NaN
  MasterSensorModel fresh(spec);
  fresh.Calibrate(AllAt(0.1), AllAt(0.1), 1);
  EXPECT_TRUE(std::isnan(fresh.Read(AllAt(NAN)).leg_A.theta1));
  const double after = fresh.Read(AllAt(0.1)).leg_A.theta1;
  EXPECT_TRUE(std::isfinite(after));
  EXPECT_NEAR(after, 0.1, 0.2 * kDeg);
}

TEST(SensorModel, ResidualOffsetsAreEachJointsOwnAndHaveTheirStd) {
  MasterSensorSpec spec;
  const double sigma = 0.05 * kDeg;
  for (JointSensorSpec& j : spec.joints) j.residual_offset_std_rad = sigma;
  double sum = 0.0, sum_squares = 0.0, cross = 0.0;
  const int seeds = 400;
  for (int seed = 1; seed <= seeds; ++seed) {
    spec.seed = static_cast<std::uint32_t>(seed);
    MasterSensorModel model(spec);
    model.Calibrate(AllAt(0.2), AllAt(0.2), 1);
    const MasterJointAngles q = model.Read(AllAt(0.2));
    const double a = q.leg_B.theta2 - 0.2, b = q.leg_C.theta3 - 0.2;
    sum += a, sum_squares += a * a, cross += a * b;
  }
  EXPECT_NEAR(sum / seeds, 0.0, 3.0 * sigma / std::sqrt(seeds));
  EXPECT_NEAR(std::sqrt(sum_squares / seeds), sigma, 0.1 * sigma);
  EXPECT_LT(std::abs(cross / seeds), 0.2 * sigma * sigma);  // independent from joint to joint
  // Without a calibration nothing is left over from one.
  spec.seed = 3;
  MasterSensorModel uncalibrated(spec);
  EXPECT_EQ(uncalibrated.Read(AllAt(0.2)).leg_B.theta2, 0.2);
}

TEST(SensorModel, TheDevicesDrawsLeaveTheNoiseUnchanged) {
  MasterSensorSpec plain;
  for (JointSensorSpec& j : plain.joints) j.noise_std_rad = 0.03 * kDeg;
  plain.seed = 5;
  MasterSensorSpec with_errors = plain;
  for (JointSensorSpec& j : with_errors.joints) j.residual_offset_std_rad = 0.05 * kDeg;
  MasterSensorModel a(plain), b(with_errors);
  a.Calibrate(AllAt(0.1), AllAt(0.1), 10);
  b.Calibrate(AllAt(0.1), AllAt(0.1), 10);
  // The same noise tick after tick: b differs from a by its constant offset alone.
  double first_difference = 0.0;
  for (int tick = 0; tick < 50; ++tick) {
    const double difference = b.Read(AllAt(0.1)).leg_B.theta2 - a.Read(AllAt(0.1)).leg_B.theta2;
    if (tick == 0) first_difference = difference;
    EXPECT_NEAR(difference, first_difference, 1e-15) << "tick " << tick;
  }
  EXPECT_GT(std::abs(first_difference), 1e-6);
}

// Device and trial apart: a held device seed keeps the device (its offsets, its calibration
// on the bench) whatever the trial's seed, which draws the noise alone; without one, one
// seed draws both, as before (StartTrial changes nothing).
TEST(SensorModel, AHeldDeviceSeedKeepsTheDeviceAndTheTrialDrawsTheNoise) {
  MasterSensorSpec spec;
  for (JointSensorSpec& j : spec.joints) {
    j.noise_std_rad = 0.03 * kDeg;
    j.residual_offset_std_rad = 0.05 * kDeg;
  }
  const auto model_of = [&](std::uint32_t trial, std::optional<std::uint32_t> device) {
    MasterSensorSpec s = spec;
    s.seed = trial;
    s.device_seed = device;
    auto model = std::make_unique<MasterSensorModel>(s);
    model->Calibrate(AllAt(0.1), AllAt(0.1), 10);  // the bench: the device's noise
    model->StartTrial();
    return model;
  };
  const auto mean_reading = [](MasterSensorModel& model) {
    double sum = 0.0;
    for (int tick = 0; tick < 4000; ++tick) sum += model.Read(AllAt(0.1)).leg_B.theta2;
    return sum / 4000.0;
  };
  const auto a = model_of(1, 7), b = model_of(2, 7), other = model_of(1, 8);
  // The same device: the same calibrated offset; another trial: other noise.
  EXPECT_NE(a->Read(AllAt(0.1)).leg_B.theta2, b->Read(AllAt(0.1)).leg_B.theta2);
  const double noise_of_mean = 0.03 * kDeg / std::sqrt(4000.0);
  EXPECT_NEAR(mean_reading(*a), mean_reading(*b), 6.0 * noise_of_mean);
  // Another device: another offset, far beyond the noise of the mean.
  EXPECT_GT(std::abs(mean_reading(*other) - mean_reading(*a)), 20.0 * noise_of_mean);
  // No device seed: the trial's seed draws it all, one stream (StartTrial a no-op), the
  // same readings as a device seed equal to it.
  const auto plain = model_of(3, std::nullopt), same = model_of(3, 3);
  for (int tick = 0; tick < 20; ++tick)
    EXPECT_EQ(plain->Read(AllAt(0.1)).leg_B.theta2, same->Read(AllAt(0.1)).leg_B.theta2);
}

}  // namespace
}  // namespace spmtwin::kin
