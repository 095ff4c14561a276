// Kinematic identification: known zero offsets (and leg errors) recovered from noise-free
// simulated bench data of both procedures; with noise, the recovered offsets within 3
// reported sigmas in >= 95 % of 100 seeded trials; a parameter unobservable on purpose
// flagged, not invented; bad data refused with a message.
#include "src/calibration/identification.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "src/calibration/bench_procedure.h"
#include "src/fkm/fused_fkm.h"
#include "src/fkm/serial_fkm.h"
#include "src/master/workspace.h"
#include "src/math/rotation.h"
#include "tests/test_support.h"

namespace spmtwin::kin {
namespace {

using J = MasterJoint;
const MasterGeometry& Nominal() { return MasterGeometry::Default(); }

const std::vector<std::string> kOffsets = {"offset_t1A", "offset_t1B", "offset_t2B", "offset_t3B",
                                           "offset_t1C"};

// The five sensors of the default fused model.
MasterJointArray FiveSensors() { return FusedFkmOptions::DefaultFusedReadingStd(); }

// A device's readings at `count` workspace poses, with Gaussian noise of `noise` x each
// sensor's std (0: exact); the poses too (for a jig).
BenchData Simulate(const AsBuiltDevice& device, const MasterJointArray& offsets, int count,
                   std::uint32_t seed, double noise,
                   std::vector<Eigen::Matrix3d>* poses = nullptr) {
  BenchData data;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const MasterJointArray std_rad = FiveSensors();
  for (const Eigen::Matrix3d& R : SampleWorkspace(count, seed)) {
    const std::optional<MasterJointAngles> q = DeviceReadings(device, offsets, R);
    EXPECT_TRUE(q.has_value());
    MasterJointArray a = ToArray(*q);
    for (std::size_t j = 0; j < kMasterJointCount; ++j) a[j] += noise * std_rad[j] * normal(rng);
    data.readings.push_back(FromArray(a));
    if (poses != nullptr) poses->push_back(R);
  }
  return data;
}

MasterJointArray SomeOffsets() {
  MasterJointArray offsets{};
  offsets[Index(J::k1A)] = 0.004;
  offsets[Index(J::k1B)] = -0.003;
  offsets[Index(J::k2B)] = 0.006;
  offsets[Index(J::k3B)] = -0.005;
  offsets[Index(J::k1C)] = 0.002;
  return offsets;
}

TEST(Identification, RecoversKnownOffsetsFromNoiseFreeRedundancyData) {
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  const MasterJointArray offsets = SomeOffsets();
  const BenchData data = Simulate(device, offsets, 40, 1, 0.0);
  const IdentificationResult r =
      Identify(Nominal(), data, {.parameters = kOffsets, .reading_std_rad = FiveSensors()});
  ASSERT_EQ(r.status, SolveStatus::kOk) << r.message;
  double worst = 0.0;
  for (const IdentifiedParameter& p : r.parameters) {
    EXPECT_TRUE(p.observable) << p.name;
    const J joint = static_cast<J>(
        std::find(kMasterJointColumns.begin(), kMasterJointColumns.end(), p.name.substr(7)) -
        kMasterJointColumns.begin());
    worst = std::max(worst, std::abs(p.value - offsets[Index(joint)]));
  }
  EXPECT_LE(worst, 1e-9);
  RecordProperty("worst_offset_error_rad", testing::Scientific(worst));
}

TEST(Identification, RecoversOffsetsAndLegErrorsFromANoiseFreeJig) {
  AsBuiltErrors errors;
  errors.B.alpha_rad = 0.002;
  errors.C.beta_rad = -0.0015;
  const AsBuiltDevice device(Nominal(), errors);
  const MasterJointArray offsets = SomeOffsets();
  std::vector<Eigen::Matrix3d> poses;
  BenchData data = Simulate(device, offsets, 12, 2, 0.0, &poses);
  data.jig_poses = poses;
  data.jig_std_rad = 1e-5;
  std::vector<std::string> asked = kOffsets;
  asked.insert(asked.end(), {"B.alpha", "C.beta"});
  const IdentificationResult r =
      Identify(Nominal(), data, {.parameters = asked, .reading_std_rad = FiveSensors()});
  ASSERT_EQ(r.status, SolveStatus::kOk) << r.message;
  for (const IdentifiedParameter& p : r.parameters) EXPECT_TRUE(p.observable) << p.name;
  EXPECT_NEAR(r.errors.B.alpha_rad, 0.002, 1e-9);
  EXPECT_NEAR(r.errors.C.beta_rad, -0.0015, 1e-9);
  for (J joint : {J::k1A, J::k1B, J::k2B, J::k3B, J::k1C})
    EXPECT_NEAR(r.correction.offset_rad[Index(joint)], offsets[Index(joint)], 1e-9) << Index(joint);
}

TEST(Identification, RecoversAnEncodersHarmonicAndTheCorrectionInvertsIt) {
  JointCorrection truth;
  truth.offset_rad = SomeOffsets();
  truth.harmonic_cos_rad[Index(J::k2B)] = 0.012;
  truth.harmonic_sin_rad[Index(J::k2B)] = -0.018;
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  BenchData data;
  for (const Eigen::Matrix3d& R : SampleWorkspace(60, 8)) {
    MasterJointArray q = ToArray(device.InverseKinematics(R).q);
    for (std::size_t j = 0; j < kMasterJointCount; ++j) q[j] = truth.ReadingOf(j, q[j]);
    data.readings.push_back(FromArray(q));
  }
  std::vector<std::string> asked = kOffsets;
  asked.insert(asked.end(), {"harmonic_t2B.cos", "harmonic_t2B.sin"});
  const IdentificationResult r =
      Identify(Nominal(), data, {.parameters = asked, .reading_std_rad = FiveSensors()});
  ASSERT_EQ(r.status, SolveStatus::kOk) << r.message;
  EXPECT_NEAR(r.correction.harmonic_cos_rad[Index(J::k2B)], 0.012, 1e-9);
  EXPECT_NEAR(r.correction.harmonic_sin_rad[Index(J::k2B)], -0.018, 1e-9);
  for (J joint : {J::k1A, J::k1B, J::k2B, J::k3B, J::k1C})
    EXPECT_NEAR(r.correction.offset_rad[Index(joint)], truth.offset_rad[Index(joint)], 1e-9);
  for (double angle : {-3.0, -1.0, 0.0, 0.5, 2.9}) {
    const std::size_t j = Index(J::k2B);
    EXPECT_NEAR(r.correction.ShaftOf(j, truth.ReadingOf(j, angle)), angle, 1e-9);
  }
}

// The play on t2B from redundancy data alone: the poses' order gives each one's direction
// of push (the shaft lags the link by half the play), the width comes out with the offsets.
TEST(Identification, RecoversAPlayFromTheOrderOfThePoses) {
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  const MasterJointArray offsets = SomeOffsets();
  constexpr double kPlay = 0.0028;
  const std::size_t t2B = Index(J::k2B);
  BenchData data;
  double shaft = NAN;
  for (const Eigen::Matrix3d& R : SampleWorkspace(50, 12)) {
    MasterJointArray q = ToArray(*DeviceReadings(device, offsets, R));
    const double link = q[t2B];  // its reading, were there no play
    shaft = std::isfinite(shaft) ? std::clamp(shaft, link - kPlay / 2, link + kPlay / 2) : link;
    q[t2B] = shaft;
    data.readings.push_back(FromArray(q));
  }
  std::vector<std::string> asked = kOffsets;
  asked.push_back("backlash_t2B");
  const IdentificationResult r =
      Identify(Nominal(), data, {.parameters = asked, .reading_std_rad = FiveSensors()});
  ASSERT_EQ(r.status, SolveStatus::kOk) << r.message;
  EXPECT_NEAR(r.correction.backlash_rad[t2B], kPlay, 1e-9);
  for (J joint : {J::k1A, J::k1B, J::k2B, J::k3B, J::k1C})
    EXPECT_NEAR(r.correction.offset_rad[Index(joint)], offsets[Index(joint)], 1e-9) << Index(joint);
  // With the play the model fits the noise-free readings; without it, not within the noise.
  EXPECT_LT(r.rms_weighted_residual, 1e-6);
  const IdentificationResult without =
      Identify(Nominal(), data, {.parameters = kOffsets, .reading_std_rad = FiveSensors()});
  ASSERT_EQ(without.status, SolveStatus::kOk) << without.message;
  EXPECT_GT(without.rms_weighted_residual, 1.0);
}

TEST(Identification, WithNoiseTheOffsetsLieWithinThreeReportedSigmas) {
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  const MasterJointArray offsets = SomeOffsets();
  int inside = 0, inside_one = 0, total = 0;
  double rms_sum = 0.0;
  for (std::uint32_t seed = 1; seed <= 100; ++seed) {
    const BenchData data = Simulate(device, offsets, 30, 1000 + seed, 1.0);
    const IdentificationResult r =
        Identify(Nominal(), data, {.parameters = kOffsets, .reading_std_rad = FiveSensors()});
    ASSERT_EQ(r.status, SolveStatus::kOk) << r.message;
    rms_sum += r.rms_weighted_residual;
    for (const IdentifiedParameter& p : r.parameters) {
      const J joint = static_cast<J>(
          std::find(kMasterJointColumns.begin(), kMasterJointColumns.end(), p.name.substr(7)) -
          kMasterJointColumns.begin());
      inside += std::abs(p.value - offsets[Index(joint)]) <= 3.0 * p.std;
      inside_one += std::abs(p.value - offsets[Index(joint)]) <= p.std;
      ++total;
    }
  }
  const double fraction = static_cast<double>(inside) / total;
  EXPECT_GE(fraction, 0.95);
  // Not by sigmas too wide: about 68 % within one (500 values: 0.68 +- 0.06 at 3 sigmas).
  const double fraction_one = static_cast<double>(inside_one) / total;
  EXPECT_GT(fraction_one, 0.62);
  EXPECT_LT(fraction_one, 0.74);
  RecordProperty("fraction_within_1_sigma", testing::Scientific(fraction_one));
  EXPECT_NEAR(rms_sum / 100.0, 1.0, 0.1);  // the model fits the noise it was given
  RecordProperty("fraction_within_3_sigma", testing::Scientific(fraction));
}

TEST(Identification, AParameterTheDataCannotSeparateIsFlaggedNotInvented) {
  // Without a reference, turning the whole device about the base's Z changes B.eta, C.eta and
  // theta1A's zero together, and the fitted poses absorb it: the last of the three asked
  // cannot be told from the others.
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  const BenchData data = Simulate(device, SomeOffsets(), 40, 3, 0.0);
  const IdentificationResult r =
      Identify(Nominal(), data,
               {.parameters = {"offset_t1A", "B.eta", "C.eta", "offset_t2C"},
                .reading_std_rad = FiveSensors()});
  ASSERT_EQ(r.status, SolveStatus::kOk) << r.message;
  ASSERT_EQ(r.parameters.size(), 4u);
  EXPECT_TRUE(r.parameters[0].observable);
  EXPECT_TRUE(r.parameters[1].observable);
  EXPECT_FALSE(r.parameters[2].observable);  // C.eta: the rotation about Z
  EXPECT_FALSE(r.parameters[3].observable);  // t2C is not sensed
  EXPECT_TRUE(std::isinf(r.parameters[2].std));
  EXPECT_EQ(r.parameters[2].value, 0.0);
}

// Bench readings cannot tell a rotated handle (or a base turned about its vertical) from
// rotated axes: with every leg angle asked, four combinations are unseen, flagged and kept
// nominal. With the legs' tolerance as a prior they are solved all the same, still
// flagged (from_prior), to the least-error device: one that still fits the readings and
// has no larger leg errors than the device itself (the prior's objective at the truth).
TEST(Identification, TheLegsToleranceHoldsWhatTheDataCannotSee) {
  const double tolerance = 0.04 * kDegToRad;
  const AsBuiltErrors truth = DrawAsBuiltErrors({.angle_std_rad = tolerance}, 5);
  const AsBuiltDevice device(Nominal(), truth);
  const BenchData data = Simulate(device, SomeOffsets(), 150, 3, 0.0);
  std::vector<std::string> asked = kOffsets;
  for (const char* leg : {"B", "C"}) {
    for (const LegErrorAngle& angle : kLegErrorAngles)
      asked.push_back(std::string(leg) + "." + angle.name);
  }
  asked.insert(asked.end(), {"A.gamma", "A.zeta"});
  const IdentificationResult nominal_gauge =
      Identify(Nominal(), data, {.parameters = asked, .reading_std_rad = FiveSensors()});
  const IdentificationResult held = Identify(Nominal(), data,
                                             {.parameters = asked,
                                              .reading_std_rad = FiveSensors(),
                                              .leg_error_prior_std_rad = tolerance});
  ASSERT_EQ(nominal_gauge.status, SolveStatus::kOk) << nominal_gauge.message;
  ASSERT_EQ(held.status, SolveStatus::kOk) << held.message;
  int unseen = 0;
  for (std::size_t i = 0; i < asked.size(); ++i) {
    const IdentifiedParameter& a = nominal_gauge.parameters[i];
    const IdentifiedParameter& b = held.parameters[i];
    EXPECT_EQ(a.observable, b.observable) << a.name;
    EXPECT_FALSE(a.from_prior) << a.name;
    if (a.observable) continue;
    ++unseen;
    EXPECT_EQ(a.value, 0.0) << a.name;
    EXPECT_TRUE(b.from_prior) << b.name;
    EXPECT_TRUE(std::isfinite(b.std) && b.std <= 1.001 * tolerance) << b.name << " " << b.std;
  }
  EXPECT_EQ(unseen, 4);
  EXPECT_LT(held.rms_weighted_residual, 0.2);  // noise-free readings, still fitted
  const auto leg_norm = [](const AsBuiltErrors& e) {
    double sum = 0.0;
    for (Leg leg : {Leg::kA, Leg::kB, Leg::kC}) {
      for (const LegErrorAngle& angle : kLegErrorAngles) sum += std::pow(e[leg].*angle.field, 2);
    }
    return std::sqrt(sum);
  };
  EXPECT_LE(leg_norm(held.errors), leg_norm(truth) * (1.0 + 1e-6));
  RecordProperty("rms_weighted_residual", testing::Scientific(held.rms_weighted_residual));
}

// The redundancy procedure's bias on Table 2's phi is the gauge and nothing else: on a
// device whose four gauge parameters (those flagged: A.gamma, A.zeta, C.gamma, C.eta after
// the rest) happen to be exact, the identified device reads the pinned experiment's poses
// (phi = 0, tilt 5-30 deg) exactly through leg B; on one where they are not, it does not.
TEST(Identification, TheRedundancyProceduresPhiBiasIsTheGauge) {
  const double tolerance = 0.04 * kDegToRad;
  std::vector<std::string> asked = kOffsets;
  for (const char* leg : {"B", "C"}) {
    for (const LegErrorAngle& angle : kLegErrorAngles)
      asked.push_back(std::string(leg) + "." + angle.name);
  }
  asked.insert(asked.end(), {"A.gamma", "A.zeta"});
  const auto phi_bias_deg = [&](const AsBuiltErrors& truth) {
    const AsBuiltDevice device(Nominal(), truth);
    const IdentificationResult r =
        Identify(Nominal(), Simulate(device, SomeOffsets(), 150, 3, 0.0),
                 {.parameters = asked, .reading_std_rad = FiveSensors()});
    EXPECT_EQ(r.status, SolveStatus::kOk) << r.message;
    const AsBuiltDevice identified(Nominal(), r.errors);
    double sum = 0.0;
    int n = 0;
    for (int i = 0; i < 200; ++i) {
      const double psi = 2.0 * kPi * i / 200.0, theta = (5.0 + 25.0 * (i % 7) / 6.0) * kDegToRad;
      const MasterJointAngles q =
          *DeviceReadings(device, SomeOffsets(), RotationFromEuler({psi, theta, 0.0}));
      const std::size_t b = Index(J::k1B);
      const MasterJointArray a = ToArray(q);
      const RrrLegAngles leg_B{r.correction.ShaftOf(b, a[b]), r.correction.ShaftOf(b + 1, a[b + 1]),
                               r.correction.ShaftOf(b + 2, a[b + 2])};
      sum += EulerFromRotation(SerialFkm(identified.leg(Leg::kB), leg_B).R_0E).phi;
      ++n;
    }
    return std::abs(sum / n) / kDegToRad;
  };
  AsBuiltErrors errors = DrawAsBuiltErrors({.angle_std_rad = tolerance}, 2);
  const double with_gauge = phi_bias_deg(errors);
  errors.A.gamma_rad = errors.A.zeta_rad = errors.C.gamma_rad = errors.C.eta_rad = 0.0;
  const double gauge_exact = phi_bias_deg(errors);
  EXPECT_LT(gauge_exact, 1e-6);
  EXPECT_GT(with_gauge, 1e-3);
  RecordProperty("phi_bias_deg_gauge_unknown", testing::Scientific(with_gauge));
  RecordProperty("phi_bias_deg_gauge_exact", testing::Scientific(gauge_exact));
}

TEST(Identification, BadDataIsRefusedWithAMessage) {
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  BenchData data = Simulate(device, SomeOffsets(), 2, 4, 0.0);  // 10 readings, 11 unknowns
  const IdentificationOptions options{.parameters = kOffsets, .reading_std_rad = FiveSensors()};
  IdentificationResult r = Identify(Nominal(), data, options);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("more distinct poses are needed"), std::string::npos) << r.message;
  data = Simulate(device, SomeOffsets(), 20, 4, 0.0);
  data.readings[6].leg_B.theta2 = NAN;
  r = Identify(Nominal(), data, options);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("pose 7: t2B is not a finite reading"), std::string::npos) << r.message;
  data = Simulate(device, SomeOffsets(), 20, 4, 0.0);
  r = Identify(Nominal(), data, {.parameters = {"offset_t9Z"}, .reading_std_rad = FiveSensors()});
  EXPECT_NE(r.message.find("unknown parameter 'offset_t9Z'"), std::string::npos) << r.message;
  data.jig_poses.assign(3, Eigen::Matrix3d::Identity());
  data.jig_std_rad = 1e-4;
  r = Identify(Nominal(), data, options);
  EXPECT_NE(r.message.find("one jig pose per pose"), std::string::npos) << r.message;
  data.jig_poses.clear();
  for (double tolerance : {-1e-3, double(NAN)}) {
    r = Identify(Nominal(), data,
                 {.parameters = kOffsets,
                  .reading_std_rad = FiveSensors(),
                  .leg_error_prior_std_rad = tolerance});
    EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
    EXPECT_NE(r.message.find("tolerance must be a finite angle"), std::string::npos) << r.message;
  }
}

// Observability from the data's own Jacobian: a repeated pose, too few distinct poses, or
// poses too close together to tell the parameters apart are refused or flagged, never
// written as numbers; whatever is written is finite, each std <= the bound, each correlation
// in [-1, 1].
void ExpectOnlyDeterminedNumbers(const IdentificationResult& r) {
  const double bound = IdentificationOptions{}.max_observable_std_rad;
  for (const IdentifiedParameter& p : r.parameters) {
    if (!p.observable) continue;
    EXPECT_TRUE(std::isfinite(p.value)) << p.name;
    EXPECT_TRUE(std::isfinite(p.std) && p.std > 0.0) << p.name << " std " << p.std;
    EXPECT_LE(p.std, bound) << p.name;
  }
  EXPECT_TRUE(r.correlation.allFinite());
  EXPECT_LE(r.correlation.cwiseAbs().maxCoeff(), 1.0);
}

TEST(IdentificationObservability, OnePoseRepeatedIsRefusedAsOneDistinctPose) {
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  const BenchData one = Simulate(device, SomeOffsets(), 1, 5, 0.0);
  for (double noise : {0.0, 1.0}) {  // exact copies, then 30 noisy readings of one pose
    BenchData data;
    std::mt19937_64 rng(9);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int i = 0; i < 30; ++i) {
      MasterJointArray q = ToArray(one.readings[0]);
      for (std::size_t j = 0; j < kMasterJointCount; ++j)
        q[j] += noise * FiveSensors()[j] * normal(rng);
      data.readings.push_back(FromArray(q));
    }
    const IdentificationOptions options{.parameters = kOffsets, .reading_std_rad = FiveSensors()};
    EXPECT_EQ(DistinctPoseCount(data, options), 1) << "noise " << noise;
    const IdentificationResult r = Identify(Nominal(), data, options);
    EXPECT_EQ(r.status, SolveStatus::kInvalidInput) << "noise " << noise;
    EXPECT_NE(r.message.find("30 poses, 1 of them distinct"), std::string::npos) << r.message;
    EXPECT_TRUE(r.parameters.empty());
  }
}

TEST(IdentificationObservability, ThreePosesVisitedTenTimesCountAsThree) {
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  const BenchData three = Simulate(device, SomeOffsets(), 3, 6, 0.0);
  BenchData data;
  for (int visit = 0; visit < 10; ++visit)
    for (const MasterJointAngles& q : three.readings) data.readings.push_back(q);
  std::vector<std::string> asked = kOffsets;
  asked.insert(asked.end(), {"B.alpha", "C.beta"});  // 9 + 7 unknowns > 15 readings
  const IdentificationResult r =
      Identify(Nominal(), data, {.parameters = asked, .reading_std_rad = FiveSensors()});
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("3 of them distinct"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("15 readings for 16 unknowns"), std::string::npos) << r.message;
}

TEST(IdentificationObservability, PosesTooCloseTogetherFlagWhatTheyCannotSee) {
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  const Eigen::Matrix3d centre = SampleWorkspace(1, 7)[0];
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  BenchData data;
  for (int i = 0; i < 40; ++i) {  // 40 distinct poses within ~0.02 rad of one another
    const Eigen::Vector3d e(normal(rng), normal(rng), normal(rng));
    MasterJointArray q =
        ToArray(*DeviceReadings(device, SomeOffsets(), RotatedBy(0.01 * e, centre)));
    for (std::size_t j = 0; j < kMasterJointCount; ++j) q[j] += FiveSensors()[j] * normal(rng);
    data.readings.push_back(FromArray(q));
  }
  std::vector<std::string> asked = kOffsets;
  asked.insert(asked.end(), {"B.alpha", "B.beta", "C.alpha", "C.beta"});
  const IdentificationOptions options{.parameters = asked, .reading_std_rad = FiveSensors()};
  EXPECT_GT(DistinctPoseCount(data, options), 30);
  const IdentificationResult r = Identify(Nominal(), data, options);
  ASSERT_EQ(r.status, SolveStatus::kOk) << r.message;
  const auto seen = std::count_if(r.parameters.begin(), r.parameters.end(),
                                  [](const IdentifiedParameter& p) { return p.observable; });
  EXPECT_LT(seen, static_cast<long>(asked.size()));  // some flagged unobservable
  EXPECT_LT(r.data_rank, static_cast<int>(asked.size()));
  ExpectOnlyDeterminedNumbers(r);
  RecordProperty("observable", static_cast<int>(seen));
  RecordProperty("data_rank", r.data_rank);
  RecordProperty("condition_number", testing::Scientific(r.condition_number));
}

TEST(IdentificationObservability, WellSpreadPosesDetermineEveryOffset) {
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  const BenchData data = Simulate(device, SomeOffsets(), 40, 1, 1.0);
  const IdentificationResult r =
      Identify(Nominal(), data, {.parameters = kOffsets, .reading_std_rad = FiveSensors()});
  ASSERT_EQ(r.status, SolveStatus::kOk) << r.message;
  EXPECT_EQ(r.distinct_poses, 40);
  EXPECT_EQ(r.data_rank, 5);
  EXPECT_TRUE(std::isfinite(r.condition_number));
  EXPECT_GE(r.condition_number, 1.0);
  for (const IdentifiedParameter& p : r.parameters) EXPECT_TRUE(p.observable) << p.name;
  ExpectOnlyDeterminedNumbers(r);
}

// The bench averages samples_per_pose readings at each pose: the identification weighs each
// mean by its own std (the single reading's over sqrt(n)), so on a device whose readings have
// only their noise and quantisation the weighted residual is ~1 for any n (it read 1/sqrt(n)
// when the single reading's std was used, and every parameter's std came out sqrt(n) too wide).
TEST(IdentificationOnBench, TheMeanOfEachPoseIsWeighedByItsOwnStd) {
  const AsBuiltDevice device = AsBuiltDevice::Nominal(Nominal());
  for (int samples : {1, 10, 40}) {
    MasterSensorModel sensors(RealisticMasterSensors(3));
    BenchProcedure procedure;
    procedure.enabled = true;
    procedure.poses = 150;
    procedure.samples_per_pose = samples;
    procedure.parameters = kOffsets;
    const IdentificationResult r = IdentifyOnBench(sensors, device, procedure, 5);
    ASSERT_EQ(r.status, SolveStatus::kOk) << r.message;
    EXPECT_GT(r.rms_weighted_residual, 0.8) << samples << " samples per pose";
    EXPECT_LT(r.rms_weighted_residual, 1.25) << samples << " samples per pose";
  }
}

}  // namespace
}  // namespace spmtwin::kin
