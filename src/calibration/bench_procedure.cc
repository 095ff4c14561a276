#include "src/calibration/bench_procedure.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "src/math/rotation.h"

namespace spmtwin::kin {

IdentificationResult IdentifyOnBench(MasterSensorModel& sensors, const AsBuiltDevice& device,
                                     const BenchProcedure& procedure, std::uint32_t seed) {
  BenchData data;
  IdentificationOptions options;
  // Each pose's reading is the mean of samples_per_pose readings: its std is the single
  // reading's over sqrt(samples_per_pose) (the noise dithers the quantisation: >= 0.3 of a step
  // on the realistic encoders, so the steps' errors average out as the noise does).
  const double per_mean =
      1.0 / std::sqrt(static_cast<double>(std::max(procedure.samples_per_pose, 1)));
  for (MasterJoint joint : procedure.joints) {
    options.reading_std_rad[Index(joint)] = ReadingStd(sensors.spec()[joint]) * per_mean;
    if (procedure.parameters.empty())
      options.parameters.push_back(std::string("offset_") + kMasterJointColumns[Index(joint)]);
  }
  if (!procedure.parameters.empty()) options.parameters = procedure.parameters;
  options.leg_error_prior_std_rad = procedure.leg_error_prior_std_rad;
  std::mt19937_64 rng(0x9e3779b97f4a7c15ULL ^ seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  int max_delay = 0;
  for (const JointSensorSpec& s : sensors.spec().joints)
    max_delay = std::max(max_delay, s.delay_ticks);
  for (const Eigen::Matrix3d& R :
       SampleWorkspace(procedure.poses, seed ^ 0x5bd1e995u, procedure.workspace)) {
    Eigen::Matrix3d actual = R;
    if (procedure.fixture) {  // the jig holds the platform off its nominal pose by its error
      const Eigen::Vector3d error(normal(rng), normal(rng), normal(rng));
      actual = RotatedBy(procedure.jig_std_rad * error, R);
      data.jig_poses.push_back(R);
    }
    const IkmResult truth = device.InverseKinematics(actual);
    if (!HasValue(truth.status)) {
      IdentificationResult failed;
      failed.message = "a pose of the bench procedure is out of the device's reach";
      return failed;
    }
    MasterJointArray sum{};
    for (int k = 0; k < max_delay + procedure.samples_per_pose; ++k) {
      const MasterJointArray reading = ToArray(sensors.Read(truth.q));
      if (k < max_delay) continue;  // the delayed readings of the move
      for (std::size_t j = 0; j < kMasterJointCount; ++j) sum[j] += reading[j];
    }
    for (double& value : sum) value /= procedure.samples_per_pose;
    data.readings.push_back(FromArray(sum));
  }
  data.jig_std_rad = procedure.jig_std_rad;
  return Identify(device.nominal(), data, options);
}

}  // namespace spmtwin::kin
