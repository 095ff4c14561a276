#include "src/calibration/identification.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <unsupported/Eigen/NonLinearOptimization>

#include "src/fkm/fused_fkm.h"
#include "src/fkm/serial_fkm.h"
#include "src/math/rotation.h"

namespace spmtwin::kin {
namespace {

using J = MasterJoint;

std::vector<ParameterRef> AllParameters() {
  std::vector<ParameterRef> all;
  for (J joint : {J::k1A, J::k1B, J::k2B, J::k3B, J::k1C, J::k2C, J::k3C}) {
    all.push_back({std::string("offset_") + kMasterJointColumns[Index(joint)],
                   static_cast<int>(Index(joint))});
  }
  for (J joint : {J::k1A, J::k1B, J::k2B, J::k3B, J::k1C, J::k2C, J::k3C}) {
    const std::string column = kMasterJointColumns[Index(joint)];
    ParameterRef c{"harmonic_" + column + ".cos"}, s{"harmonic_" + column + ".sin"};
    c.harmonic_joint = s.harmonic_joint = static_cast<int>(Index(joint));
    s.sine = true;
    all.push_back(c);
    all.push_back(s);
  }
  for (J joint : {J::k1A, J::k1B, J::k2B, J::k3B, J::k1C, J::k2C, J::k3C}) {
    ParameterRef play{std::string("backlash_") + kMasterJointColumns[Index(joint)]};
    play.backlash_joint = static_cast<int>(Index(joint));
    all.push_back(play);
  }
  for (Leg leg : {Leg::kB, Leg::kC}) {
    for (const LegErrorAngle& angle : kLegErrorAngles) {
      all.push_back(
          {.name = std::string(LegName(leg)) + "." + angle.name, .leg = leg, .field = angle.field});
    }
  }
  all.push_back({.name = "A.gamma", .leg = Leg::kA, .field = &LegErrors::gamma_rad});
  all.push_back({.name = "A.zeta", .leg = Leg::kA, .field = &LegErrors::zeta_rad});
  return all;
}

// The weighted residuals of every pose for a parameter vector, each pose's orientation
// fitted on the way (variable projection).
class ReducedProblem {
 public:
  ReducedProblem(const MasterGeometry& nominal, const BenchData& data,
                 const IdentificationOptions& options, std::vector<ParameterRef> parameters)
      : nominal_(nominal), data_(data), options_(options), parameters_(std::move(parameters)) {
    for (std::size_t j = 0; j < kMasterJointCount; ++j) {
      const double s = options.reading_std_rad[j];
      if (std::isfinite(s) && s > 0.0) {
        used_.push_back(j);
        mask_[j] = 1.0;
      }
    }
    poses_.assign(data.readings.size(), Eigen::Matrix3d::Identity());
    seeded_.assign(data.readings.size(), false);
    // Each pose's direction of push through each joint's play, from the readings' order.
    directions_.resize(data.readings.size());
    std::array<PlayDirection, kMasterJointCount> direction;
    for (std::size_t j : used_)
      direction[j] = PlayDirection(PlayThreshold(options.reading_std_rad[j]));
    for (std::size_t i = 0; i < data.readings.size(); ++i) {
      const MasterJointArray q = ToArray(data.readings[i]);
      for (std::size_t j : used_) directions_[i][j] = direction[j].Update(q[j]);
    }
  }

  // The readings' (and jig's) residuals, then one prior residual per leg-error parameter
  // when the options give the tolerance.
  int data_residual_count() const {
    const int per_pose = static_cast<int>(used_.size()) + (data_.jig_poses.empty() ? 0 : 3);
    return per_pose * static_cast<int>(data_.readings.size());
  }
  int residual_count() const { return data_residual_count() + prior_count(); }
  int prior_count() const {
    if (!(options_.leg_error_prior_std_rad > 0.0)) return 0;
    return static_cast<int>(
        std::count_if(parameters_.begin(), parameters_.end(),
                      [](const ParameterRef& p) { return p.field != nullptr; }));
  }
  int parameter_count() const { return static_cast<int>(parameters_.size()); }
  const std::vector<Eigen::Matrix3d>& poses() const { return poses_; }
  // The sensed joints (a reading std > 0), in the order of MasterJoint.
  const std::vector<std::size_t>& used() const { return used_; }

  // The device and the joints' correction of x.
  void Apply(const Eigen::VectorXd& x, AsBuiltErrors& errors, JointCorrection& correction) const {
    errors = AsBuiltErrors{};
    correction = JointCorrection{};
    for (int k = 0; k < parameter_count(); ++k) {
      const ParameterRef& p = parameters_[static_cast<std::size_t>(k)];
      if (p.offset_joint >= 0) {
        correction.offset_rad[static_cast<std::size_t>(p.offset_joint)] = x(k);
      } else if (p.backlash_joint >= 0) {
        correction.backlash_rad[static_cast<std::size_t>(p.backlash_joint)] = x(k);
      } else if (p.harmonic_joint >= 0) {
        (p.sine ? correction.harmonic_sin_rad
                : correction.harmonic_cos_rad)[static_cast<std::size_t>(p.harmonic_joint)] = x(k);
      } else {
        errors[p.leg].*(p.field) = x(k);
      }
    }
  }

  // The residuals (in sigmas) at x; false when the device cannot be built or a pose not fitted.
  bool Residuals(const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    f.resize(residual_count());
    AsBuiltErrors errors;
    JointCorrection correction;
    Apply(x, errors, correction);
    std::optional<AsBuiltDevice> device;
    try {
      device.emplace(nominal_, errors);
    } catch (const GeometryError&) {
      return false;
    }
    int row = 0;
    for (std::size_t i = 0; i < data_.readings.size(); ++i) {
      if (!FitPose(*device, correction, i)) return false;
      FusedMeasurement at;
      if (!FusedMeasurementAt(*device, poses_[i], mask_, at)) return false;
      const MasterJointArray q = ToArray(data_.readings[i]);
      for (std::size_t j : used_)
        f(row++) = WrapAngle(q[j] - correction.ReadingOf(j, at.h[j], directions_[i][j])) /
                   options_.reading_std_rad[j];
      if (!data_.jig_poses.empty()) {
        const Eigen::Vector3d e = RotationVectorBetween(poses_[i], data_.jig_poses[i]);
        for (int a = 0; a < 3; ++a) f(row++) = e(a) / data_.jig_std_rad;
      }
    }
    if (prior_count() > 0) {
      for (int k = 0; k < parameter_count(); ++k) {
        if (parameters_[static_cast<std::size_t>(k)].field != nullptr)
          f(row++) = x(k) / options_.leg_error_prior_std_rad;
      }
    }
    return true;
  }

 private:
  // Gauss-Newton on pose i's orientation for this device and these offsets.
  bool FitPose(const AsBuiltDevice& device, const JointCorrection& correction, std::size_t i) {
    const MasterJointArray& offsets = correction.offset_rad;
    const MasterJointArray q = ToArray(data_.readings[i]);
    Eigen::Matrix3d& R = poses_[i];
    if (!seeded_[i]) {
      if (!data_.jig_poses.empty()) {
        R = data_.jig_poses[i];
      } else {
        const std::size_t b = Index(J::k1B);
        const FkmResult serial =
            SerialFkm(device.leg(Leg::kB),
                      {q[b] - offsets[b], q[b + 1] - offsets[b + 1], q[b + 2] - offsets[b + 2]});
        if (!HasValue(serial.status)) return false;
        R = serial.R_0E;
      }
      seeded_[i] = true;
    }
    for (int it = 0; it < 12; ++it) {
      FusedMeasurement at;
      if (!FusedMeasurementAt(device, R, mask_, at)) return false;
      Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      for (std::size_t j : used_) {
        const double w = 1.0 / (options_.reading_std_rad[j] * options_.reading_std_rad[j]);
        // d(reading)/d(angle) = 1 - c sin + s cos, at the shaft.
        const int direction = directions_[i][j];
        const double shaft = at.h[j] - 0.5 * direction * correction.backlash_rad[j];
        const double slope = 1.0 - correction.harmonic_cos_rad[j] * std::sin(shaft) +
                             correction.harmonic_sin_rad[j] * std::cos(shaft);
        const Eigen::Vector3d h = slope * at.H.row(static_cast<Eigen::Index>(j)).transpose();
        N += w * h * h.transpose();
        b += w * WrapAngle(q[j] - correction.ReadingOf(j, at.h[j], direction)) * h;
      }
      if (!data_.jig_poses.empty()) {  // the prior: R near the jig's pose
        const double w = 1.0 / (data_.jig_std_rad * data_.jig_std_rad);
        N += w * Eigen::Matrix3d::Identity();
        b += w * RotationVectorBetween(R, data_.jig_poses[i]);
      }
      const Eigen::Vector3d delta = N.inverse() * b;
      if (!delta.allFinite()) return false;
      R = RotatedBy(delta, R);
      if (delta.norm() < 1e-15) break;
    }
    // Keep R a rotation (products drift).
    R = Eigen::Quaterniond(R).normalized().toRotationMatrix();
    return true;
  }

  const MasterGeometry& nominal_;
  const BenchData& data_;
  const IdentificationOptions& options_;
  std::vector<ParameterRef> parameters_;
  std::vector<std::size_t> used_;
  MasterJointArray mask_{};  // 1 for the sensed joints
  std::vector<Eigen::Matrix3d> poses_;
  std::vector<bool> seeded_;
  std::vector<std::array<int, kMasterJointCount>> directions_;  // per pose and joint: -1, 0, +1
};

// The reduced Jacobian by central differences (step 1e-7 rad).
bool Jacobian(ReducedProblem& problem, const Eigen::VectorXd& x, Eigen::MatrixXd& jacobian) {
  constexpr double kStep = 1e-7;
  jacobian.resize(problem.residual_count(), problem.parameter_count());
  Eigen::VectorXd plus, minus;
  for (int k = 0; k < problem.parameter_count(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp(k) += kStep;
    xm(k) -= kStep;
    if (!problem.Residuals(xp, plus) || !problem.Residuals(xm, minus)) return false;
    jacobian.col(k) = (plus - minus) / (2.0 * kStep);
  }
  return true;
}

// Eigen's Levenberg-Marquardt on the reduced problem.
struct LmFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  ReducedProblem* problem;
  int* evaluations;
  int inputs() const { return problem->parameter_count(); }
  int values() const { return problem->residual_count(); }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    ++*evaluations;
    if (!problem->Residuals(x, f)) f.setConstant(1e6);  // no device there: far from a fit
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& jacobian) const {
    *evaluations += 2 * problem->parameter_count();
    return Jacobian(*problem, x, jacobian) ? 0 : -1;
  }
};

}  // namespace

std::optional<ParameterRef> FindIdentifiableParameter(const std::string& name) {
  for (const ParameterRef& p : AllParameters()) {
    if (p.name == name) return p;
  }
  return std::nullopt;
}

std::vector<std::string> IdentifiableParameterNames() {
  std::vector<std::string> names;
  for (const ParameterRef& p : AllParameters()) names.push_back(p.name);
  return names;
}

std::optional<MasterJointAngles> DeviceReadings(const AsBuiltDevice& device,
                                                const MasterJointArray& offsets_rad,
                                                const Eigen::Matrix3d& R_0E) {
  const IkmResult ik = device.InverseKinematics(R_0E);
  if (!HasValue(ik.status)) return std::nullopt;
  MasterJointArray q = ToArray(ik.q);
  for (std::size_t j = 0; j < kMasterJointCount; ++j) q[j] = WrapAngle(q[j] + offsets_rad[j]);
  return FromArray(q);
}

namespace {

// Identify's steps, each a function of what the one before found.

// The parameters asked, by name, each once.
std::string AskedParameters(const IdentificationOptions& options,
                            std::vector<ParameterRef>& asked) {
  for (const std::string& name : options.parameters) {
    const std::optional<ParameterRef> parameter = FindIdentifiableParameter(name);
    if (!parameter) return "unknown parameter '" + name + "'";
    if (std::any_of(asked.begin(), asked.end(),
                    [&](const ParameterRef& p) { return p.name == name; }))
      return "parameter '" + name + "' is asked twice";
    asked.push_back(*parameter);
  }
  if (asked.empty()) return "no parameter to identify";
  if (!std::isfinite(options.leg_error_prior_std_rad) || options.leg_error_prior_std_rad < 0.0)
    return "the legs' tolerance must be a finite angle >= 0";
  if (!(options.max_observable_std_rad > 0.0))
    return "the largest std of an observable parameter must be a positive angle";
  if (!(options.distinct_pose_sigmas > 0.0) || !std::isfinite(options.distinct_pose_sigmas))
    return "the distinct poses' separation must be a positive number of reading stds";
  return "";
}

// The bench data against the problem: sensors, jig, finite readings.
std::string DataProblem(const BenchData& data, const IdentificationOptions& options,
                        const std::vector<std::size_t>& used) {
  const std::size_t b = Index(J::k1B);
  if (options.reading_std_rad[b] <= 0.0 || options.reading_std_rad[b + 1] <= 0.0 ||
      options.reading_std_rad[b + 2] <= 0.0)
    return "leg B's three joints must be sensed (they seed each pose)";
  if (!data.jig_poses.empty()) {
    if (data.jig_poses.size() != data.readings.size())
      return "one jig pose per pose of readings is needed";
    if (!(data.jig_std_rad > 0.0) || !std::isfinite(data.jig_std_rad))
      return "the jig's accuracy must be a positive angle";
  }
  for (std::size_t i = 0; i < data.readings.size(); ++i) {
    const MasterJointArray q = ToArray(data.readings[i]);
    for (std::size_t j : used) {
      if (!IsJointReading(q[j])) {
        return "pose " + std::to_string(i + 1) + ": " + kMasterJointColumns[j] +
               " is not a finite reading";
      }
    }
  }
  return "";
}

}  // namespace

int DistinctPoseCount(const BenchData& data, const IdentificationOptions& options) {
  std::vector<MasterJointArray> distinct;
  for (const MasterJointAngles& reading : data.readings) {
    const MasterJointArray q = ToArray(reading);
    const bool repeats = std::any_of(distinct.begin(), distinct.end(), [&](const auto& seen) {
      for (std::size_t j = 0; j < kMasterJointCount; ++j) {
        const double s = options.reading_std_rad[j];
        if (!(s > 0.0)) continue;  // not sensed
        if (!(std::abs(WrapAngle(q[j] - seen[j])) <= options.distinct_pose_sigmas * s))
          return false;
      }
      return true;
    });
    if (!repeats) distinct.push_back(q);
  }
  return static_cast<int>(distinct.size());
}

namespace {

// Enough distinct poses for the unknowns: a repeated pose adds readings, not information.
std::string PoseCountProblem(const BenchData& data, const IdentificationOptions& options,
                             std::size_t sensed, std::size_t parameters, int& distinct) {
  distinct = DistinctPoseCount(data, options);
  const int poses = static_cast<int>(data.readings.size());
  const int per_pose = static_cast<int>(sensed) + (data.jig_poses.empty() ? 0 : 3);
  const int unknowns = 3 * distinct + static_cast<int>(parameters);
  if (per_pose * distinct >= unknowns) return "";
  std::string message = std::to_string(poses) + " poses";
  if (distinct < poses) {
    std::ostringstream sigmas;
    sigmas << options.distinct_pose_sigmas;
    message += ", " + std::to_string(distinct) +
               " of them distinct (the others repeat one within " + sigmas.str() +
               " reading stds),";
  }
  return message + " give " + std::to_string(per_pose * distinct) + " readings for " +
         std::to_string(unknowns) +
         " unknowns (3 per distinct pose and the parameters): more distinct poses are needed";
}

// What the data determine, from their own Jacobian at the nominal device.
struct Observability {
  std::vector<bool> observable;  // per parameter asked: by the data
  std::vector<bool> solved;      // observable, or held by the legs' tolerance
  std::vector<ParameterRef> to_solve;
  int rank = 0;  // parameter directions the data determine within max_observable_std_rad
  double condition_number = 0.0;  // of the observable columns, each scaled to unit norm
};

// The covariance (rad^2) of the columns `keep` of the data rows alone: a pseudo-inverse, so a
// direction the data do not see has an infinite std instead of a NaN.
Eigen::VectorXd DataOnlyStds(const Eigen::MatrixXd& data_rows, const std::vector<int>& keep) {
  Eigen::MatrixXd columns(data_rows.rows(), static_cast<Eigen::Index>(keep.size()));
  for (std::size_t c = 0; c < keep.size(); ++c)
    columns.col(static_cast<Eigen::Index>(c)) = data_rows.col(keep[c]);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(columns, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd variance = Eigen::VectorXd::Zero(columns.cols());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double inverse_square =
        s(i) > 0.0 ? 1.0 / (s(i) * s(i)) : std::numeric_limits<double>::infinity();
    variance += inverse_square * svd.matrixV().col(i).cwiseAbs2();
  }
  return variance.cwiseSqrt();
}

// Column by column in the order asked, a parameter is observable when its column keeps more
// than observability_tolerance of its norm outside the span of the observable ones before
// it; then, while an observable parameter's std from the data alone exceeds
// max_observable_std_rad, the last such one (in the order asked) is not.
Observability ObservabilityOf(const Eigen::MatrixXd& jacobian, Eigen::Index data_rows,
                              const IdentificationOptions& options,
                              const std::vector<ParameterRef>& asked, bool with_prior) {
  Observability o;
  const Eigen::MatrixXd data = jacobian.topRows(data_rows);
  const double largest_column = data.colwise().norm().maxCoeff();
  std::vector<Eigen::VectorXd> basis;
  for (Eigen::Index k = 0; k < data.cols(); ++k) {
    Eigen::VectorXd column = data.col(k);
    const double norm = column.norm();
    // A column at the level of the finite differences' noise moves no residual at all.
    bool keep = norm > options.observability_tolerance * largest_column;
    if (keep) {
      column /= norm;
      for (int pass = 0; pass < 2; ++pass) {  // Gram-Schmidt, twice for stability
        for (const Eigen::VectorXd& e : basis) column -= e.dot(column) * e;
      }
      keep = column.norm() > options.observability_tolerance;
    }
    o.observable.push_back(keep);
    if (keep) basis.push_back(column.normalized());
  }
  for (;;) {
    std::vector<int> kept;
    for (std::size_t k = 0; k < o.observable.size(); ++k)
      if (o.observable[k]) kept.push_back(static_cast<int>(k));
    if (kept.empty()) break;
    const Eigen::VectorXd std = DataOnlyStds(data, kept);
    int worst = -1;
    for (std::size_t c = 0; c < kept.size(); ++c)
      if (!(std(static_cast<Eigen::Index>(c)) <= options.max_observable_std_rad)) worst = kept[c];
    if (worst < 0) break;
    o.observable[static_cast<std::size_t>(worst)] = false;
  }
  // The data's own rank and the observable columns' conditioning.
  const Eigen::JacobiSVD<Eigen::MatrixXd> all(data);
  for (Eigen::Index i = 0; i < all.singularValues().size(); ++i)
    o.rank += all.singularValues()(i) * options.max_observable_std_rad >= 1.0 ? 1 : 0;
  Eigen::MatrixXd scaled(data.rows(), 0);
  for (std::size_t k = 0; k < o.observable.size(); ++k) {
    if (!o.observable[k]) continue;
    scaled.conservativeResize(Eigen::NoChange, scaled.cols() + 1);
    scaled.col(scaled.cols() - 1) = data.col(static_cast<Eigen::Index>(k)).normalized();
  }
  if (scaled.cols() > 0) {
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(scaled).singularValues();
    o.condition_number =
        s(s.size() - 1) > 0.0 ? s(0) / s(s.size() - 1) : std::numeric_limits<double>::infinity();
  }
  for (std::size_t k = 0; k < asked.size(); ++k) {
    // With the tolerance's prior, a leg error the data cannot see is solved all the same:
    // the prior holds it (and the gauge it shares with others) to the least-error device.
    const bool held_by_prior = with_prior && asked[k].field != nullptr;
    o.solved.push_back(o.observable[k] || held_by_prior);
    if (o.solved.back()) o.to_solve.push_back(asked[k]);
  }
  return o;
}

// Levenberg-Marquardt on the parameters to solve; the covariance at the solution (rad^2).
std::string Solve(ReducedProblem& problem, const IdentificationOptions& options, int seen,
                  IdentificationResult& result, Eigen::VectorXd& x, Eigen::MatrixXd& covariance) {
  LmFunctor functor{&problem, &result.evaluations};
  Eigen::LevenbergMarquardt<LmFunctor> lm(functor);
  lm.parameters.ftol = 1e-15;
  lm.parameters.xtol = 1e-15;
  lm.parameters.gtol = 0.0;
  lm.parameters.maxfev = options.max_evaluations;
  const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(x);
  if (status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters ||
      status == Eigen::LevenbergMarquardtSpace::UserAsked || !x.allFinite()) {
    return "the least-squares solve failed";
  }
  if (status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation) {
    return "the least-squares solve did not converge in " +
           std::to_string(options.max_evaluations) + " evaluations";
  }
  Eigen::VectorXd f;
  Eigen::MatrixXd jacobian;
  if (!problem.Residuals(x, f) || !Jacobian(problem, x, jacobian))
    return "the solution is no device";
  const Eigen::MatrixXd information = jacobian.transpose() * jacobian;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(information);
  covariance = ldlt.solve(Eigen::MatrixXd::Identity(information.rows(), information.cols()));
  if (ldlt.info() != Eigen::Success || !covariance.allFinite() ||
      (covariance.diagonal().array() <= 0.0).any())
    return "the parameters' covariance at the solution is not defined (the data do not "
           "determine them there)";
  const double dof = static_cast<double>(result.residuals - 3 * result.distinct_poses - seen);
  result.rms_weighted_residual =
      dof > 0 ? std::sqrt(f.head(problem.data_residual_count()).squaredNorm() / dof) : 0.0;
  // Residuals larger than the sigmas say (errors they do not describe: harmonics, play)
  // widen the parameters' uncertainty by as much (the a-posteriori variance factor).
  if (result.rms_weighted_residual > 1.0)
    covariance *= result.rms_weighted_residual * result.rms_weighted_residual;
  problem.Apply(x, result.errors, result.correction);
  // A play estimated below 0 (no play, within its std) is applied as none.
  for (double& play : result.correction.backlash_rad) play = std::max(play, 0.0);
  result.poses_R = problem.poses();
  return "";
}

// Each parameter asked, its value and std; the correlations of those solved, in [-1, 1].
void Report(const std::vector<ParameterRef>& asked, const Observability& o,
            const Eigen::VectorXd& x, const Eigen::MatrixXd& covariance,
            IdentificationResult& result) {
  int k = 0;
  for (std::size_t i = 0; i < asked.size(); ++i) {
    IdentifiedParameter p;
    p.name = asked[i].name;
    p.observable = o.observable[i];
    p.from_prior = !p.observable && o.solved[i];
    if (o.solved[i]) {
      p.value = x(k);
      p.std = std::sqrt(covariance(k, k));
      ++k;
    } else {
      p.std = std::numeric_limits<double>::infinity();
    }
    result.parameters.push_back(p);
  }
  const Eigen::Index n = static_cast<Eigen::Index>(o.to_solve.size());
  result.correlation.resize(n, n);
  for (Eigen::Index r = 0; r < n; ++r) {
    for (Eigen::Index c = 0; c < n; ++c) {
      const double rho = covariance(r, c) / std::sqrt(covariance(r, r) * covariance(c, c));
      result.correlation(r, c) = r == c ? 1.0 : std::clamp(rho, -1.0, 1.0);  // rounding only
    }
  }
}

}  // namespace

IdentificationResult Identify(const MasterGeometry& nominal, const BenchData& data,
                              const IdentificationOptions& options) {
  IdentificationResult result;
  const auto fail = [&](SolveStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    return result;
  };
  std::vector<ParameterRef> asked;
  if (std::string problem = AskedParameters(options, asked); !problem.empty())
    return fail(SolveStatus::kInvalidInput, std::move(problem));
  ReducedProblem full(nominal, data, options, asked);
  if (std::string problem = DataProblem(data, options, full.used()); !problem.empty())
    return fail(SolveStatus::kInvalidInput, std::move(problem));
  result.poses = static_cast<int>(data.readings.size());
  result.residuals = full.data_residual_count();
  if (std::string problem =
          PoseCountProblem(data, options, full.used().size(), asked.size(), result.distinct_poses);
      !problem.empty())
    return fail(SolveStatus::kInvalidInput, std::move(problem));

  Eigen::MatrixXd jacobian;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(asked.size()));
  Eigen::VectorXd f0;
  if (!full.Residuals(x0, f0)) {
    return fail(SolveStatus::kInvalidInput,
                "a pose of the data cannot be fitted by the nominal device (a reading far off, "
                "or a jig pose out of reach)");
  }
  if (!Jacobian(full, x0, jacobian))
    return fail(SolveStatus::kInvalidInput,
                "the Jacobian cannot be computed at the nominal device");
  const Observability o =
      ObservabilityOf(jacobian, full.data_residual_count(), options, asked, full.prior_count() > 0);
  result.data_rank = o.rank;
  result.condition_number = o.condition_number;

  Eigen::VectorXd x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(o.to_solve.size()));
  Eigen::MatrixXd covariance;
  if (!o.to_solve.empty()) {
    ReducedProblem problem(nominal, data, options, o.to_solve);
    const int seen = static_cast<int>(std::count(o.observable.begin(), o.observable.end(), true));
    if (std::string problem_found = Solve(problem, options, seen, result, x, covariance);
        !problem_found.empty())
      return fail(SolveStatus::kNoRealRoot, std::move(problem_found));
  }
  Report(asked, o, x, covariance, result);
  result.status = SolveStatus::kOk;
  return result;
}

}  // namespace spmtwin::kin
