#include "src/fkm/fused_fkm.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "src/fkm/classic_fkm.h"
#include "src/fkm/serial_fkm.h"
#include "src/math/fast_trig.h"
#include "src/math/rotation.h"
#include "src/math/spherical_rrr.h"

namespace spmtwin::kin {
namespace {

using J = MasterJoint;
constexpr double kDeg = M_PI / 180.0;

// Each leg's geometry (only that leg's part of each is read) and the nominal device's.
struct LegGeometries {
  const MasterGeometry& A;
  const MasterGeometry& B;
  const MasterGeometry& C;
  const MasterGeometry& nominal;
};

bool LegUsed(const MasterJointArray& used, J first) {
  const std::size_t i = Index(first);
  return used[i] > 0.0 || used[i + 1] > 0.0 || used[i + 2] > 0.0;
}

bool LegFullyUsed(const MasterJointArray& used, J first) {
  const std::size_t i = Index(first);
  return used[i] > 0.0 && used[i + 1] > 0.0 && used[i + 2] > 0.0;
}

// Whether `options` fuses joint j: a finite, positive std, and not one of leg A's passive
// joints (no sensor of this device reads them).
bool IsFused(const FusedFkmOptions& options, std::size_t j) {
  const J joint = static_cast<J>(j);
  const bool leg_A_passive =
      joint == J::k2A || joint == J::k3A || joint == J::k4A || joint == J::k5A;
  const double s = options.reading_std_rad[j];
  return !leg_A_passive && std::isfinite(s) && s > 0.0;
}

// atan2(s, c), for a residual: exact to rounding, with a polynomial when |s| << c (the
// usual case near the answer) instead of the library's atan2 (~40 ns).
double ResidualAngle(double s, double c) {
  if (c > 0.0 && std::abs(s) < 0.1 * c) {
    const double t = s / c, t2 = t * t;
    // atan(t) to t^15 (truncation < 0.1^17 / 17 relative)
    return t * (1.0 +
                t2 * (-1.0 / 3 +
                      t2 * (1.0 / 5 +
                            t2 * (-1.0 / 7 +
                                  t2 * (1.0 / 9 +
                                        t2 * (-1.0 / 11 + t2 * (1.0 / 13 + t2 * (-1.0 / 15))))))));
  }
  return std::atan2(s, c);
}

// The rows of [u1 u2 u3]^-1: d(theta1, theta2, theta3)/d(omega) of a spherical RRR chain.
void RrrRateRows(const Eigen::Vector3d& u1, const Eigen::Vector3d& u2, const Eigen::Vector3d& u3,
                 Eigen::Ref<Eigen::Matrix<double, 3, 3>> rows) {
  const Eigen::Vector3d c23 = u2.cross(u3), c31 = u3.cross(u1), c12 = u1.cross(u2);
  const double inverse_det = 1.0 / u1.dot(c23);
  rows.row(0) = c23.transpose() * inverse_det;
  rows.row(1) = c31.transpose() * inverse_det;
  rows.row(2) = c12.transpose() * inverse_det;
}

// The measurement model at R as the cosine and sine of each used joint's angle (no
// trigonometry) and H. False when a leg cannot reach R.
struct Measurement {
  MasterJointArray cos_h{}, sin_h{};
  Eigen::Matrix<double, kMasterJointCount, 3> H;
};

bool MeasureAt(const MasterGeometry& leg_A, const MasterGeometry& leg_B,
               const MasterGeometry& leg_C, const Eigen::Matrix3d& R_0E,
               const MasterJointArray& used, Measurement& out) {
  if (used[Index(J::k1A)] > 0.0) {
    const Eigen::Vector3d Z5A = R_0E * leg_A.v_A_E();
    const double in_plane_squared = Z5A.x() * Z5A.x() + Z5A.y() * Z5A.y();
    if (in_plane_squared < 1e-18) return false;  // Z5A vertical: theta1A undefined
    const double in_plane = std::sqrt(in_plane_squared);
    // theta1A = atan2(y, x) of Z5A (the fork side), which moves as omega x Z5A.
    out.cos_h[Index(J::k1A)] = Z5A.x() / in_plane;
    out.sin_h[Index(J::k1A)] = Z5A.y() / in_plane;
    out.H.row(Index(J::k1A)) << -Z5A.z() * Z5A.x() / in_plane_squared,
        -Z5A.z() * Z5A.y() / in_plane_squared, 1.0;
  }
  for (Leg leg : {Leg::kB, Leg::kC}) {
    const J first = leg == Leg::kB ? J::k1B : J::k1C;
    if (!LegUsed(used, first)) continue;
    // Leg k's inverse on its working mode's branch alone (SphericalRrrInverse solves both),
    // theta1's cosine and sine by the angle sum.
    const RrrLegConstants& constants = (leg == Leg::kB ? leg_B : leg_C).rrr_leg(leg);
    const SphericalRrrChain& chain = constants.chain;
    const Eigen::Matrix3d R_before_tail = R_0E * chain.R_tail.transpose();
    const Eigen::Vector3d u3 = R_before_tail.col(2);
    const Eigen::Vector3d w = chain.R_base.transpose() * u3;
    const double radius = std::sqrt(w.x() * w.x() + w.y() * w.y());  // |w| = 1: no overflow
    if (radius < 1e-12) return false;
    double ratio = (chain.cos_b - chain.cos_a * w.z()) / (chain.sin_a * radius);
    if (std::abs(ratio) > 1.0 + 1e-12) return false;
    ratio = std::clamp(ratio, -1.0, 1.0);
    // t1 = phase + offset (branch +1) or phase + pi - offset (branch -1), with
    // (cos, sin)(phase) = (w_x, w_y) / radius and sin(offset) = ratio.
    const double cos_phase = w.x() / radius, sin_phase = w.y() / radius;
    const double cos_offset =
        std::sqrt(1.0 - ratio * ratio) * (constants.working_mode > 0 ? 1.0 : -1.0);
    const double cos_t1 = cos_phase * cos_offset - sin_phase * ratio;
    const double sin_t1 = sin_phase * cos_offset + cos_phase * ratio;
    const std::size_t i = Index(first);
    out.cos_h[i] = cos_t1;
    out.sin_h[i] = sin_t1;
    Eigen::Matrix3d R_1 = chain.R_base;
    MultiplyRz(R_1, cos_t1, sin_t1);
    MultiplyRx(R_1, chain.cos_a, chain.sin_a);
    if (used[i + 1] > 0.0 || used[i + 2] > 0.0) {
      // Rz(t2) Rx(b) Rz(t3) = R_1^T R R_tail^T: its third column and row give t2 and t3.
      const Eigen::Matrix3d M = R_1.transpose() * R_before_tail;
      out.sin_h[i + 1] = M(0, 2) / chain.sin_b;
      out.cos_h[i + 1] = -M(1, 2) / chain.sin_b;
      out.sin_h[i + 2] = M(2, 0) / chain.sin_b;
      out.cos_h[i + 2] = M(2, 1) / chain.sin_b;
    }
    RrrRateRows(chain.R_base.col(2), R_1.col(2), u3,
                out.H.block<3, 3>(static_cast<Eigen::Index>(i), 0));
  }
  return true;
}

// The used joints, their weights and the readings' sines and cosines.
struct Readings {
  std::array<std::size_t, kMasterJointCount> index{};
  int count = 0;
  MasterJointArray value{}, weight{}, cos_q{}, sin_q{};
};

struct Solve {
  bool converged = false;
  double travel = 0.0;  // the steps' sum: a bound on the angle from the seed
  Eigen::Matrix3d R;
  Eigen::Matrix3d information;                           // H^T W H
  Eigen::Matrix3d covariance;                            // its inverse
  Eigen::Matrix3d systematic = Eigen::Matrix3d::Zero();  // H^T W diag(var e) W H (the prior's)
  MasterJointArray residual{};  // q - h(R) at the answer (predicted from the last step)
  int iterations = 0;
};

// H^T W diag(var e_j) W H over the used joints: the prior's errors seen through the weights.
Eigen::Matrix3d SystematicInformation(const LegGeometries& legs, const Readings& r,
                                      const Measurement& at, const Eigen::Matrix3d& R,
                                      const FusedCalibrationPrior& prior) {
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (int k = 0; k < r.count; ++k) {
    const std::size_t j = r.index[static_cast<std::size_t>(k)];
    const double variance = prior.ReadingVariance(j, r.cos_q[j], r.sin_q[j]);
    if (!(variance > 0.0)) continue;
    const Eigen::Vector3d h = at.H.row(static_cast<Eigen::Index>(j)).transpose();
    S.noalias() += (r.weight[j] * r.weight[j] * variance * h) * h.transpose();
  }
  const std::size_t coefficients = prior.joint_coefficients.size();
  const std::size_t n = coefficients + prior.leg_errors.size();
  if (n == 0 || prior.joint_coefficients_rad2.size() != n * n) return S;
  // M C M^T, column a of M the parameter's sum_j w_j (de_j / dp_a) h_j: for a coefficient
  // g(q_j) (g: 1, cos q, sin q), for a leg error its readings' change across its step.
  Eigen::Matrix<double, 3, Eigen::Dynamic> M(3, static_cast<Eigen::Index>(n));
  for (std::size_t a = 0; a < coefficients; ++a) {
    const FusedCalibrationPrior::Coefficient& c = prior.joint_coefficients[a];
    const std::size_t j = c.joint;
    const double g = c.component == 0 ? 1.0 : c.component == 1 ? r.cos_q[j] : r.sin_q[j];
    M.col(static_cast<Eigen::Index>(a)) =
        (r.weight[j] * g) * at.H.row(static_cast<Eigen::Index>(j)).transpose();
  }
  Measurement stepped;
  for (std::size_t e = 0; e < prior.leg_errors.size(); ++e) {
    const FusedCalibrationPrior::LegErrorStep& step = prior.leg_errors[e];
    const auto column = static_cast<Eigen::Index>(coefficients + e);
    M.col(column).setZero();
    const bool measured = MeasureAt(
        step.leg == Leg::kA ? step.stepped : legs.A, step.leg == Leg::kB ? step.stepped : legs.B,
        step.leg == Leg::kC ? step.stepped : legs.C, R, r.weight, stepped);
    if (!measured) continue;
    for (int k = 0; k < r.count; ++k) {
      const std::size_t j = r.index[static_cast<std::size_t>(k)];
      const double dh =
          ResidualAngle(stepped.sin_h[j] * at.cos_h[j] - stepped.cos_h[j] * at.sin_h[j],
                        stepped.cos_h[j] * at.cos_h[j] + stepped.sin_h[j] * at.sin_h[j]);
      if (dh == 0.0) continue;
      M.col(column) +=
          (r.weight[j] * dh / step.step_rad) * at.H.row(static_cast<Eigen::Index>(j)).transpose();
    }
  }
  const Eigen::Map<const Eigen::MatrixXd> C(prior.joint_coefficients_rad2.data(),
                                            static_cast<Eigen::Index>(n),
                                            static_cast<Eigen::Index>(n));  // symmetric
  S.noalias() += M * C * M.transpose();
  return S;
}

// Gauss-Newton from R0. Converged when the error left after a step is predicted below
// options.step_tolerance_rad: after the first step d_0, from its square (convergence is
// quadratic on consistent readings; on noisy ones the error left is a fraction of the step
// of the order of the residuals, ~1e-4 with these sensors); after step d_k, from the last
// two as if convergence were only linear, |d_k|^2 / |d_(k-1)| (an upper bound of the
// quadratic |d_k|^3 / |d_(k-1)|^2).
Solve GaussNewton(const LegGeometries& legs, const Readings& r, const Eigen::Matrix3d& R0,
                  const FusedFkmOptions& options) {
  Solve s;
  s.R = R0;
  Measurement at;
  double previous_step = 0.0;
  const bool with_prior = !options.calibration_prior.empty();
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::Matrix3d R_measured = s.R;
    if (!MeasureAt(legs.A, legs.B, legs.C, R_measured, r.weight, at)) return s;
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int k = 0; k < r.count; ++k) {
      const std::size_t j = r.index[static_cast<std::size_t>(k)];
      // q - h from their sines and cosines: sin(q - h), cos(q - h).
      s.residual[j] = ResidualAngle(r.sin_q[j] * at.cos_h[j] - r.cos_q[j] * at.sin_h[j],
                                    r.cos_q[j] * at.cos_h[j] + r.sin_q[j] * at.sin_h[j]);
      const Eigen::Vector3d h = at.H.row(static_cast<Eigen::Index>(j)).transpose();
      N.noalias() += (r.weight[j] * h) * h.transpose();
      b.noalias() += (r.weight[j] * s.residual[j]) * h;
    }
    // N is 3 x 3 and its inverse is the covariance: invert it once (cofactors).
    bool invertible = false;
    double det = 0.0;
    N.computeInverseAndDetWithCheck(s.covariance, det, invertible, 0.0);
    if (!invertible || !(det > 0.0)) return s;
    const Eigen::Vector3d delta = s.covariance * b;
    if (!delta.allFinite()) return s;
    s.R = RotatedBy(delta, s.R);
    const double step = delta.norm();
    s.travel += step;
    s.information = N;
    s.iterations = it + 1;
    for (int k = 0; k < r.count; ++k) {
      const std::size_t j = r.index[static_cast<std::size_t>(k)];
      s.residual[j] -= at.H.row(static_cast<Eigen::Index>(j)).dot(delta);
    }
    const bool converged =
        it == 0 ? step * step < options.step_tolerance_rad
                : step < 1e-4 && step * step < options.step_tolerance_rad * previous_step;
    if (converged) {
      s.converged = true;
      // The prior's share at this iteration's H (the answer's, to the step just taken).
      if (with_prior) {
        s.systematic = SystematicInformation(legs, r, at, R_measured, options.calibration_prior);
      }
      return s;
    }
    previous_step = step;
  }
  return s;
}

}  // namespace

std::array<Eigen::Matrix3d, kMasterJointCount> FusedCalibrationPrior::ZeroCovariances() {
  std::array<Eigen::Matrix3d, kMasterJointCount> zero;
  for (Eigen::Matrix3d& m : zero) m.setZero();
  return zero;
}

bool FusedCalibrationPrior::empty() const {
  return std::all_of(offset_harmonic_rad2.begin(), offset_harmonic_rad2.end(),
                     [](const Eigen::Matrix3d& m) { return m.isZero(0.0); }) &&
         std::all_of(play_var_rad2.begin(), play_var_rad2.end(),
                     [](double v) { return !(v > 0.0); }) &&
         rotation_rad2.isZero(0.0) && joint_coefficients.empty() && leg_errors.empty();
}

double FusedCalibrationPrior::ReadingVariance(std::size_t joint, double cos_q, double sin_q) const {
  Eigen::Vector3d g(1.0, cos_q, sin_q);
  if (zeroed[joint]) {
    const SinCosValue at_zero = SinCos(zeroed_at_rad[joint]);
    g(1) -= at_zero.cos;
    g(2) -= at_zero.sin;
  }
  return g.dot(offset_harmonic_rad2[joint] * g) + play_var_rad2[joint];
}

MasterJointArray FusedFkmOptions::DefaultFusedReadingStd() {
  // RealisticMasterSensors: sqrt(noise^2 + step^2 / 12) (tests check it against ReadingStd).
  const auto reading_std = [](double noise_deg, double counts_per_rev) {
    const double step = 2.0 * M_PI / counts_per_rev;
    return std::sqrt(noise_deg * kDeg * noise_deg * kDeg + step * step / 12.0);
  };
  MasterJointArray std_rad{};
  for (J joint : kBaseJoints) std_rad[Index(joint)] = reading_std(0.002, 131072.0);
  std_rad[Index(J::k2B)] = std_rad[Index(J::k3B)] = reading_std(0.03, 4096.0);
  return std_rad;
}

std::vector<MasterJoint> FusedInputs(const FusedFkmOptions& options) {
  std::vector<MasterJoint> joints;
  for (std::size_t j = 0; j < kMasterJointCount; ++j) {
    if (IsFused(options, j)) joints.push_back(static_cast<J>(j));
  }
  return joints;
}

namespace {

// FusedMeasurementAt with leg k's joints from geometry k.
bool MeasurementAt(const MasterGeometry& leg_A, const MasterGeometry& leg_B,
                   const MasterGeometry& leg_C, const Eigen::Matrix3d& R_0E,
                   const MasterJointArray& used, FusedMeasurement& out) {
  Measurement at;
  if (!MeasureAt(leg_A, leg_B, leg_C, R_0E, used, at)) return false;
  for (std::size_t j = 0; j < kMasterJointCount; ++j) {
    const auto row = static_cast<Eigen::Index>(j);
    if (used[j] > 0.0) {
      out.h[j] = std::atan2(at.sin_h[j], at.cos_h[j]);
      out.H.row(row) = at.H.row(row);
    } else {
      out.h[j] = 0.0;
      out.H.row(row).setZero();
    }
  }
  return true;
}

}  // namespace

bool FusedMeasurementAt(const MasterGeometry& geometry, const Eigen::Matrix3d& R_0E,
                        const MasterJointArray& used, FusedMeasurement& out) {
  return MeasurementAt(geometry, geometry, geometry, R_0E, used, out);
}

bool FusedMeasurementAt(const AsBuiltDevice& model, const Eigen::Matrix3d& R_0E,
                        const MasterJointArray& used, FusedMeasurement& out) {
  return MeasurementAt(model.leg(Leg::kA), model.leg(Leg::kB), model.leg(Leg::kC), R_0E, used, out);
}

namespace {

// The fused joints' readings with their weights; false when one of them is not a joint
// reading (a NaN, an infinity).
bool ReadFused(const MasterJointAngles& q, const FusedFkmOptions& options, Readings& readings) {
  readings.value = ToArray(q);
  for (std::size_t j = 0; j < kMasterJointCount; ++j) {
    if (!IsFused(options, j)) continue;
    if (!IsJointReading(readings.value[j])) return false;
    const double s = options.reading_std_rad[j];
    readings.weight[j] = 1.0 / (s * s);
    const SinCosValue trig = SinCos(readings.value[j]);
    readings.sin_q[j] = trig.sin;
    readings.cos_q[j] = trig.cos;
    readings.index[static_cast<std::size_t>(readings.count++)] = j;
  }
  return true;
}

// Seed 1: leg B's (else C's) serial chain, when all of its joints are read.
bool SerialSeed(const LegGeometries& legs, const Readings& readings, Eigen::Matrix3d& R0) {
  for (Leg leg : {Leg::kB, Leg::kC}) {
    const J first = leg == Leg::kB ? J::k1B : J::k1C;
    if (!LegFullyUsed(readings.weight, first)) continue;
    const std::size_t i = Index(first);
    const FkmResult serial =
        SerialFkm(leg == Leg::kB ? legs.B : legs.C,
                  {readings.value[i], readings.value[i + 1], readings.value[i + 2]}, leg);
    if (!HasValue(serial.status)) return false;
    R0 = serial.R_0E;
    return true;
  }
  return false;
}

// Seed 2: the classic model on the base encoders (the nominal device's: close enough to seed
// the model's fit).
bool ClassicSeed(const LegGeometries& legs, const Readings& readings, const MasterJointAngles& q,
                 const FkmOptions& fkm_options, Eigen::Matrix3d& R0) {
  const MasterJointArray& weight = readings.weight;
  if (weight[Index(J::k1A)] <= 0.0 || weight[Index(J::k1B)] <= 0.0 || weight[Index(J::k1C)] <= 0.0)
    return false;
  const ClassicFkmResult classic =
      ClassicFkm(legs.nominal, BaseAnglesOf(q), std::nullopt, fkm_options);
  if (!HasValue(classic.status)) return false;
  R0 = classic.R_0E;
  return true;
}

// The largest residual and the weighted sum of squares of a converged fit, and whether every
// residual is within its bound.
struct Fit {
  bool fits = true;
  double largest = 0.0, chi_square = 0.0;
};
Fit FitOf(const Solve& s, const Readings& readings, const FusedFkmOptions& options) {
  Fit fit;
  for (int n = 0; n < readings.count; ++n) {
    const std::size_t j = readings.index[static_cast<std::size_t>(n)];
    const double r = std::abs(s.residual[j]);
    fit.largest = std::max(fit.largest, r);
    fit.chi_square += readings.weight[j] * r * r;
    if (r > std::max(options.max_residual_sigmas * options.reading_std_rad[j], 1e-3))
      fit.fits = false;
  }
  return fit;
}

// `result` filled from an accepted fit `s` (from seed `k`).
void Accept(const Solve& s, const Fit& fit, const Readings& readings, int k,
            const FkmOptions& fkm_options, const FusedFkmOptions& options, FusedFkmResult& result) {
  // The information's eigenvalues: their product over the cube of their mean.
  const double det = s.information.determinant(), mean = s.information.trace() / 3.0;
  result.conditioning = det > 0.0 && mean > 0.0 ? det / (mean * mean * mean) : 0.0;
  result.status = result.conditioning < fkm_options.near_singular_threshold
                      ? SolveStatus::kNearSingular
                      : SolveStatus::kOk;
  result.R_0E = s.R;
  result.covariance_rad2 = s.covariance;
  if (!options.calibration_prior.empty()) {
    result.covariance_rad2 += s.covariance * s.systematic * s.covariance;
    bool fixture_reaches = false;
    for (std::size_t j = 0; j < kMasterJointCount; ++j)
      fixture_reaches |=
          readings.weight[j] > 0.0 && options.calibration_prior.rotation_via_offset[j];
    if (fixture_reaches) result.covariance_rad2 += options.calibration_prior.rotation_rad2;
  }
  // Leg B's angles at the answer: the readings less their residuals, where read.
  const std::size_t b = Index(J::k1B);
  const auto at_answer = [&](std::size_t j) {
    return readings.weight[j] > 0.0 ? WrapAngle(readings.value[j] - s.residual[j]) : NAN;
  };
  result.chain_angles = {at_answer(b), at_answer(b + 1), at_answer(b + 2)};
  result.residual = fit.largest;
  result.chi_square = fit.chi_square;
  result.roots = 1;
  result.iterations = s.iterations;
  result.fell_back = k != 0;
}

// FusedFkm with each leg read through its own geometry.
FusedFkmResult FusedFkmOn(const LegGeometries& legs, const MasterJointAngles& q,
                          const FkmResult* seed, const FkmOptions& fkm_options,
                          const FusedFkmOptions& options) {
  FusedFkmResult result;
  static_cast<FkmResult&>(result) = FailedFkmResult(SolveStatus::kInvalidInput);
  Readings readings;
  if (!ReadFused(q, options, readings)) return result;  // kInvalidInput
  result.readings_used = readings.count;
  if (readings.count < 3) return result;

  // The seeds, in order: the caller's, then closed forms on the device's branch (each made
  // only when the one before was rejected).
  const bool tracked = seed != nullptr && HasValue(seed->status);
  const auto make_seed = [&](int k, Eigen::Matrix3d& R0) {
    if (k == 0) {
      if (!tracked) return false;
      // Made a rotation again: a product of answers (an extrapolated seed) drifts from
      // orthonormal, and Gauss-Newton keeps what it is given.
      R0 = Eigen::Quaterniond(seed->R_0E).normalized().toRotationMatrix();
      return true;
    }
    if (k == 1) return SerialSeed(legs, readings, R0);
    return ClassicSeed(legs, readings, q, fkm_options, R0);
  };

  Eigen::Matrix3d seed_R;
  for (int k = 0; k < 3; ++k) {
    if (!make_seed(k, seed_R)) continue;
    const Solve s = GaussNewton(legs, readings, seed_R, options);
    if (!s.converged) continue;
    const Fit fit = FitOf(s, readings, options);
    // From the caller's seed, a long way means another branch (as classic tracking does).
    if (!fit.fits || (k == 0 && s.travel > fkm_options.tracking_max_step)) continue;
    Accept(s, fit, readings, k, fkm_options, options, result);
    return result;
  }
  static_cast<FkmResult&>(result) = FailedFkmResult(SolveStatus::kNoRealRoot);
  result.fell_back = true;
  return result;
}

}  // namespace

FusedFkmResult FusedFkm(const MasterGeometry& geometry, const MasterJointAngles& q,
                        const FkmResult* seed, const FkmOptions& fkm_options,
                        const FusedFkmOptions& options) {
  return FusedFkmOn(LegGeometries{geometry, geometry, geometry, geometry}, q, seed, fkm_options,
                    options);
}

FusedFkmResult FusedFkm(const AsBuiltDevice& model, const MasterJointAngles& q,
                        const FkmResult* seed, const FkmOptions& fkm_options,
                        const FusedFkmOptions& options) {
  return FusedFkmOn(
      LegGeometries{model.leg(Leg::kA), model.leg(Leg::kB), model.leg(Leg::kC), model.nominal()}, q,
      seed, fkm_options, options);
}

}  // namespace spmtwin::kin
