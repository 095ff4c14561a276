#include "src/sensors/sensor_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "src/core/units.h"
#include "src/master/master_ikm.h"

namespace spmtwin::kin {

double ReadingStd(const JointSensorSpec& spec) {
  const double step = spec.counts_per_rev > 0.0 ? 2.0 * kPi / spec.counts_per_rev : 0.0;
  return std::sqrt(spec.noise_std_rad * spec.noise_std_rad + step * step / 12.0);
}

MasterJointArray ReadingStds(const MasterSensorSpec& spec) {
  MasterJointArray std_rad{};
  for (std::size_t j = 0; j < kMasterJointCount; ++j) std_rad[j] = ReadingStd(spec.joints[j]);
  return std_rad;
}

MasterJointArray RealisticReadingStds() { return ReadingStds(RealisticMasterSensors(1)); }

MasterSensorSpec RealisticMasterSensors(std::uint32_t seed) {
  MasterSensorSpec spec;
  spec.seed = seed;
  for (JointSensorSpec& joint : spec.joints) joint = {4096.0, 0.03 * kDegToRad, 0.0, 0};
  for (MasterJoint base : kBaseJoints) spec[base] = {131072.0, 0.002 * kDegToRad, 0.0, 0};
  return spec;
}

SensorDeviceDraws DrawSensorDevice(const MasterSensorSpec& spec) {
  if (spec.device_draws) return *spec.device_draws;
  SensorDeviceDraws draws;
  std::mt19937_64 device(0x2545f4914f6cdd1dULL ^ spec.DeviceSeed());
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t i = 0; i < kMasterJointCount; ++i) {
    const JointSensorSpec& s = spec.joints[i];
    // Three draws per joint whatever the spec, so that one joint's draws do not depend on
    // what the others have.
    const double phase = 2.0 * kPi * uniform(device);
    const double offset = normal(device);
    const double play = uniform(device) - 0.5;
    draws.harmonic_phase_rad[i] = phase;
    draws.residual_offset_rad[i] = s.residual_offset_rad + s.residual_offset_std_rad * offset;
    draws.play_at_fixture_rad[i] = s.backlash_rad * play;
  }
  return draws;
}

MasterSensorModel::MasterSensorModel(const MasterSensorSpec& spec)
    : spec_(spec), rng_(spec.DeviceSeed()), draws_(DrawSensorDevice(spec)) {}

void MasterSensorModel::StartTrial() {
  if (spec_.DeviceSeed() == spec_.seed) return;
  rng_.seed(spec_.seed);
  normal_.reset();
}

double MasterSensorModel::Shaft(std::size_t i, double theta) {
  const double half = 0.5 * spec_.joints[i].backlash_rad;
  if (half <= 0.0) return theta;
  // A non-finite angle reads as itself (the solvers then fail) and leaves the play as it
  // was; a play that lost its place (calibrated on a non-finite angle) starts again here.
  if (!std::isfinite(theta)) return theta;
  if (!std::isfinite(shaft_[i])) shaft_[i] = theta + draws_.play_at_fixture_rad[i];
  shaft_[i] = std::clamp(shaft_[i], theta - half, theta + half);
  return shaft_[i];
}

double MasterSensorModel::RawReading(std::size_t i, double shaft) {
  const JointSensorSpec& s = spec_.joints[i];
  double value = shaft + s.bias_rad;
  if (s.harmonic_amplitude_rad > 0.0)
    value += s.harmonic_amplitude_rad * std::sin(shaft + draws_.harmonic_phase_rad[i]);
  if (s.noise_std_rad > 0.0) value += s.noise_std_rad * normal_(rng_);
  if (s.counts_per_rev > 0.0) {
    const double count = 2.0 * kPi / s.counts_per_rev;
    value = count * std::round(value / count);
  }
  return value;
}

void MasterSensorModel::Calibrate(const MasterJointAngles& at_fixture,
                                  const MasterJointAngles& nominal_reference, int samples) {
  const MasterJointArray truth = ToArray(at_fixture);
  reference_ = ToArray(nominal_reference);
  samples = std::max(samples, 1);
  for (std::size_t i = 0; i < kMasterJointCount; ++i) {
    shaft_[i] = truth[i] + draws_.play_at_fixture_rad[i];  // the drive rests somewhere in its play
    double sum = 0.0;
    for (int k = 0; k < samples; ++k) sum += RawReading(i, shaft_[i]);
    zero_[i] = sum / samples;
  }
  shaft_set_ = true;
  calibrated_ = true;
  history_.clear();
}

MasterJointAngles MasterSensorModel::Read(const MasterJointAngles& truth_angles) {
  const MasterJointArray truth = ToArray(truth_angles);
  if (!shaft_set_) {
    for (std::size_t i = 0; i < kMasterJointCount; ++i)
      shaft_[i] = truth[i] + draws_.play_at_fixture_rad[i];
    shaft_set_ = true;
  }
  MasterJointArray reading, raw_now;
  for (std::size_t i = 0; i < kMasterJointCount; ++i) {
    const double raw = RawReading(i, Shaft(i, truth[i]));
    raw_now[i] = raw;
    // Uncalibrated: the raw reading is taken as the model angle (zero = 0, reference = 0),
    // and nothing is left over from a calibration.
    reading[i] = calibrated_ ? raw - zero_[i] + reference_[i] + draws_.residual_offset_rad[i] : raw;
  }
  // The delay: readings queue up; each sensor reads its own age.
  history_.push_front(reading);
  raw_history_.push_front(raw_now);
  int max_delay = 0;
  for (const JointSensorSpec& s : spec_.joints) max_delay = std::max(max_delay, s.delay_ticks);
  while (static_cast<int>(history_.size()) > max_delay + 1) {
    history_.pop_back();
    raw_history_.pop_back();
  }
  MasterJointArray delayed;
  for (std::size_t i = 0; i < kMasterJointCount; ++i) {
    const std::size_t age = std::min<std::size_t>(
        static_cast<std::size_t>(spec_.joints[i].delay_ticks), history_.size() - 1);
    delayed[i] = history_[age][i];
    last_raw_[i] = raw_history_[age][i];
  }
  return FromArray(delayed);
}

Eigen::Vector3d FixtureErrorFor(const BenchCalibration& calibration, std::uint32_t seed) {
  if (calibration.fixture_error_std_rad <= 0.0) return calibration.fixture_error_rad;
  std::mt19937_64 rng(0x5bd1e995ULL ^ seed);
  std::normal_distribution<double> normal(0.0, calibration.fixture_error_std_rad);
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
}

namespace {

Eigen::Matrix3d FixturePose(const BenchCalibration& calibration,
                            const Eigen::Vector3d& fixture_error_rad) {
  const double angle = fixture_error_rad.norm();
  const Eigen::Vector3d axis =
      angle > 0 ? fixture_error_rad.normalized() : Eigen::Vector3d::UnitZ();
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix() * calibration.R_reference;
}

}  // namespace

bool CalibrateOnBench(MasterSensorModel& model, const MasterGeometry& geometry,
                      const BenchCalibration& calibration,
                      const Eigen::Vector3d& fixture_error_rad) {
  return CalibrateOnBench(model, AsBuiltDevice::Nominal(geometry), calibration, fixture_error_rad);
}

bool CalibrateOnBench(MasterSensorModel& model, const AsBuiltDevice& device,
                      const BenchCalibration& calibration,
                      const Eigen::Vector3d& fixture_error_rad) {
  const IkmResult at_fixture =
      device.InverseKinematics(FixturePose(calibration, fixture_error_rad));
  const IkmResult nominal = InverseKinematics(device.nominal(), calibration.R_reference);
  if (at_fixture.status != SolveStatus::kOk || nominal.status != SolveStatus::kOk) return false;
  model.Calibrate(at_fixture.q, nominal.q, calibration.samples);
  return true;
}

}  // namespace spmtwin::kin
