#include "src/calibration/calibration_prior.h"

#include <cmath>
#include <optional>
#include <vector>

namespace spmtwin::kin {
namespace {

// The identified parameters' covariance (their stds and correlations, across joints) in place
// of their priors: each joint's (o, c, s) coefficients solved go to joint_coefficients; a
// play's corrected width; a solved offset no longer carries the fixture's rotation.
void ApplyIdentified(const IdentificationResult& identified, const MasterSensorSpec& sensors,
                     const MasterGeometry& geometry, FusedCalibrationPrior& prior) {
  std::vector<int> solved_index(identified.parameters.size(), -1);
  int solved = 0;
  for (std::size_t i = 0; i < identified.parameters.size(); ++i) {
    const IdentifiedParameter& p = identified.parameters[i];
    if (p.observable || p.from_prior) solved_index[i] = solved++;
  }
  std::vector<std::size_t> chosen;  // the parameters that go to joint_coefficients
  std::vector<std::size_t> legs;    // the leg errors, after them
  for (std::size_t i = 0; i < identified.parameters.size(); ++i) {
    const IdentifiedParameter& p = identified.parameters[i];
    const std::optional<ParameterRef> where = FindIdentifiableParameter(p.name);
    if (!where || solved_index[i] < 0 || !std::isfinite(p.std) ||
        solved_index[i] >= identified.correlation.rows())
      continue;
    if (where->offset_joint >= 0 || where->harmonic_joint >= 0) {
      const bool offset = where->offset_joint >= 0;
      const auto j = static_cast<std::size_t>(offset ? where->offset_joint : where->harmonic_joint);
      const int component = offset ? 0 : where->sine ? 2 : 1;  // (o, c, s)
      Eigen::Matrix3d& C = prior.offset_harmonic_rad2[j];
      C.row(component).setZero();  // the prior's share goes; the data's comes
      C.col(component).setZero();
      if (offset) prior.rotation_via_offset[j] = false;
      prior.zeroed[j] = false;
      prior.joint_coefficients.push_back({j, component});
      chosen.push_back(i);
    } else if (where->backlash_joint >= 0) {
      const auto j = static_cast<std::size_t>(where->backlash_joint);
      if (sensors.joints[j].backlash_rad > 0.0) prior.play_var_rad2[j] = p.std * p.std / 4.0;
    } else if (where->field != nullptr && p.std > 0.0) {
      legs.push_back(i);
    }
  }
  // Each leg error's step: the identified device with that error moved by its std (throws
  // GeometryError when that makes no device).
  for (std::size_t i : legs) {
    const IdentifiedParameter& p = identified.parameters[i];
    const ParameterRef where = *FindIdentifiableParameter(p.name);
    AsBuiltErrors errors = identified.errors;
    errors[where.leg].*where.field += p.std;
    prior.leg_errors.push_back({where.leg, p.std, AsBuiltDevice(geometry, errors).leg(where.leg)});
    chosen.push_back(i);
  }
  prior.joint_coefficients_rad2.clear();
  for (std::size_t i : chosen) {
    for (std::size_t k : chosen) {
      prior.joint_coefficients_rad2.push_back(
          identified.parameters[i].std * identified.parameters[k].std *
          identified.correlation(solved_index[i], solved_index[k]));
    }
  }
}

}  // namespace

FusedCalibrationPrior CalibrationPriorOf(const MasterSensorSpec& sensors,
                                         const BenchCalibration& calibration,
                                         const MasterGeometry& geometry,
                                         const IdentificationResult* identified) {
  FusedCalibrationPrior prior;
  if (!calibration.enabled) return prior;
  MasterJointArray used{};
  used.fill(1.0);
  for (MasterJoint joint : {MasterJoint::k2A, MasterJoint::k3A, MasterJoint::k4A, MasterJoint::k5A})
    used[Index(joint)] = 0.0;
  FusedMeasurement at_reference;
  const bool reference_known =
      FusedMeasurementAt(geometry, calibration.R_reference, used, at_reference);
  for (std::size_t j = 0; j < kMasterJointCount; ++j) {
    const JointSensorSpec& spec = sensors.joints[j];
    const double half_square = spec.harmonic_amplitude_rad * spec.harmonic_amplitude_rad / 2.0;
    prior.offset_harmonic_rad2[j].diagonal()
        << spec.residual_offset_std_rad * spec.residual_offset_std_rad,
        half_square, half_square;
    prior.zeroed[j] = reference_known && used[j] > 0.0;
    prior.zeroed_at_rad[j] = prior.zeroed[j] ? at_reference.h[j] : 0.0;
    prior.rotation_via_offset[j] = used[j] > 0.0;
    prior.play_var_rad2[j] = spec.backlash_rad * spec.backlash_rad / 3.0;
  }
  const double fixture_var =
      calibration.fixture_prior_std_rad >= 0.0
          ? calibration.fixture_prior_std_rad * calibration.fixture_prior_std_rad
          : calibration.fixture_error_std_rad * calibration.fixture_error_std_rad +
                calibration.fixture_error_rad.squaredNorm() / 3.0;
  prior.rotation_rad2 = fixture_var * Eigen::Matrix3d::Identity();
  if (identified != nullptr) {
    ApplyIdentified(*identified, sensors, geometry, prior);
  }
  return prior;
}

}  // namespace spmtwin::kin
