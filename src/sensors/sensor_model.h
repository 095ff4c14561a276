// The master's joint sensors as a real device has them, and the joint between link and
// sensor: a deadband (the play of a drive, for the capstan-driven base joints), encoder
// non-linearity (a once-per-revolution harmonic), quantisation, Gaussian noise, a fixed
// bias (the sensor's unknown zero), sampling at the control rate, a delay of whole ticks,
// calibration on the bench (paper section 5: the platform blocked at a reference pose and
// every sensor zeroed) and the zero offset that calibration leaves on each joint:
//   shaft   = play(theta(t - delay)),  within +-backlash/2 of theta, moved only when pushed
//   raw     = Q(shaft + bias + A sin(shaft + phase) + noise)
//   reading = raw - zero + theta_reference_nominal + residual_offset
//   (zero = the mean raw reading at the fixture; the reading is then the model angle).
// Seeded: the same seed gives the same readings, bit for bit. The draws of each device (the
// harmonics' phases, the residual offsets, where each drive sits in its play at the
// fixture) come from their own generator, so that adding one leaves the noise unchanged.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>

#include <Eigen/Core>

#include "src/core/joint_angles.h"
#include "src/master/as_built.h"
#include "src/master/master_geometry.h"

namespace spmtwin::kin {

// One joint's sensor (rad).
struct JointSensorSpec {
  double counts_per_rev = 0.0;  // encoder counts per revolution after decoding; 0: no quantisation
  double noise_std_rad = 0.0;   // Gaussian, independent per sample
  double bias_rad = 0.0;        // the sensor's own zero offset (calibration removes it)
  int delay_ticks = 0;          // readings are this many control ticks old
  // The encoder's integral non-linearity: A sin(shaft + phase), once per revolution (a code
  // disc or magnet off its shaft's centre); the phase is drawn per seed, uniform.
  double harmonic_amplitude_rad = 0.0;
  // The play between link and sensor (full width): the sensor's shaft follows the link only
  // when the link pushes it, from either end of the play. Where it sits at the fixture is
  // drawn per seed, uniform in the play.
  double backlash_rad = 0.0;
  // The zero offset calibration leaves on this joint (each joint's own, not the fixture's
  // error common to all): residual_offset_rad plus a draw per seed of this std.
  double residual_offset_rad = 0.0;
  double residual_offset_std_rad = 0.0;
};

// What one device's sensors have once built, per joint in the order of MasterJoint: each
// encoder's harmonic phase, the zero offset calibration leaves on it (residual_offset_rad plus
// its draw), where its shaft sits in its play at the fixture (shaft - link, in [-b/2, b/2]).
struct SensorDeviceDraws {
  MasterJointArray harmonic_phase_rad{};
  MasterJointArray residual_offset_rad{};
  MasterJointArray play_at_fixture_rad{};
};

// The sensors of the master's joints, in the order of MasterJoint.
struct MasterSensorSpec {
  std::array<JointSensorSpec, kMasterJointCount> joints{};
  // The trial's seed: the readings' noise.
  std::uint32_t seed = 1;
  // The device's seed, when it is held apart from the trial's: what a device of this kind
  // has once built (each sensor's residual offset, harmonic phase, play at the fixture) and
  // the noise of its bench procedures (calibration, identification). Unset: `seed` draws it
  // all, one stream as before.
  std::optional<std::uint32_t> device_seed;
  std::uint32_t DeviceSeed() const { return device_seed.value_or(seed); }
  // A device's draws given (a device file reloaded, io/device_file.h): used instead of the
  // draws of the device's seed, which then draws only its bench procedures' noise.
  std::optional<SensorDeviceDraws> device_draws;
  JointSensorSpec& operator[](MasterJoint joint) { return joints[Index(joint)]; }
  const JointSensorSpec& operator[](MasterJoint joint) const { return joints[Index(joint)]; }
};

// The device's draws: `spec.device_draws` when given, else drawn from its DeviceSeed(), the
// same for the same seed whatever the joints' specs (three draws per joint).
SensorDeviceDraws DrawSensorDevice(const MasterSensorSpec& spec);

// The std (rad) of one reading's random error: Gaussian noise and the quantisation's
// uniform error, sqrt(noise^2 + step^2 / 12). Not the systematic errors (bias left by the
// calibration, harmonic, play, delay).
double ReadingStd(const JointSensorSpec& spec);

// The sensors a device of this kind would have (docs/calibration.md, "The sensors section"):
// 17-bit-class optical encoders behind the base motors (theta1A, theta1B, theta1C: 2^17
// counts/rev after the capstan, noise 0.002 deg); small 12-bit magnetic encoders on the
// passive joints (4096 counts/rev, noise 0.03 deg), no delay. Biases are set by the
// calibration scenario.
MasterSensorSpec RealisticMasterSensors(std::uint32_t seed);

// Every joint's ReadingStd, in the order of MasterJoint (RealisticReadingStds: of
// RealisticMasterSensors, whose stds do not depend on the seed).
MasterJointArray ReadingStds(const MasterSensorSpec& spec);
MasterJointArray RealisticReadingStds();

class MasterSensorModel {
 public:
  explicit MasterSensorModel(const MasterSensorSpec& spec);

  // Calibration: the platform blocked at the fixture, the true angles there `at_fixture`;
  // each sensor is zeroed on the mean of `samples` readings, so that afterwards a reading
  // plus `nominal_reference` (the model angles of the pose the fixture is meant to hold)
  // is the model angle. Without noise, fixture error or quantisation it is exact.
  void Calibrate(const MasterJointAngles& at_fixture, const MasterJointAngles& nominal_reference,
                 int samples);

  // One control tick's readings as model angles, from the true angles of this tick.
  MasterJointAngles Read(const MasterJointAngles& truth);
  // The same tick's raw readings: each encoder's output (rad from its own zero mark, with
  // its errors, quantised, delayed like the reading), before the calibration maps it to a
  // model angle.
  const MasterJointArray& last_raw() const { return last_raw_; }

  const MasterSensorSpec& spec() const { return spec_; }
  const SensorDeviceDraws& device_draws() const { return draws_; }
  bool calibrated() const { return calibrated_; }

  // After the bench procedures: the readings' noise from here on is the trial's (`seed`)
  // when the device's seed is another; with one seed for both, the stream goes on.
  void StartTrial();

 private:
  // Q(shaft + bias + harmonic + noise) for sensor i, its shaft at `shaft`.
  double RawReading(std::size_t i, double shaft);
  // Moves sensor i's shaft within its play of the link angle `theta`; returns it.
  double Shaft(std::size_t i, double theta);

  MasterSensorSpec spec_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  SensorDeviceDraws draws_;  // per device: DrawSensorDevice
  MasterJointArray shaft_{};
  bool shaft_set_ = false;
  MasterJointArray zero_{};       // raw reading at the fixture
  MasterJointArray reference_{};  // nominal model angles of the reference pose
  bool calibrated_ = false;
  std::deque<MasterJointArray> history_, raw_history_;  // for the delay
  MasterJointArray last_raw_{};
};

// Calibration on the bench (paper section 5): the platform blocked at `R_reference` by a
// fixture that is off by a rotation (its error), every sensor zeroed on `samples` readings.
struct BenchCalibration {
  bool enabled = false;
  Eigen::Matrix3d R_reference = Eigen::Matrix3d::Identity();
  Eigen::Vector3d fixture_error_rad = Eigen::Vector3d::Zero();  // rotation vector, base frame
  double fixture_error_std_rad = 0.0;  // > 0: a random error per seed, this std per axis
  // What is known of such fixtures, for the fused covariance (CalibrationPriorOf): < 0, the
  // std above (and a fixed error's size); a device file keeps its scenario's std here when it
  // fixes the error.
  double fixture_prior_std_rad = -1.0;
  int samples = 200;
};

// The fixture's error for a run: `calibration.fixture_error_rad`, or, when its std is
// positive, a draw from it seeded by `seed` (rotation vector, rad).
Eigen::Vector3d FixtureErrorFor(const BenchCalibration& calibration, std::uint32_t seed);

// Zeroes `model`'s sensors with the platform blocked at the reference pose rotated by
// `fixture_error_rad`. Returns false (and calibrates nothing) when either pose is not an
// assembly of `geometry`.
bool CalibrateOnBench(MasterSensorModel& model, const MasterGeometry& geometry,
                      const BenchCalibration& calibration,
                      const Eigen::Vector3d& fixture_error_rad);
// The same on a device as built: its joints at the fixture are the device's own (each leg
// through its geometry), the reference angles the nominal geometry's (all a calibration
// knows of the device).
bool CalibrateOnBench(MasterSensorModel& model, const AsBuiltDevice& device,
                      const BenchCalibration& calibration,
                      const Eigen::Vector3d& fixture_error_rad);

}  // namespace spmtwin::kin
