#include "src/master/master_jacobian.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace spmtwin::kin {

MasterAxes AxesOf(const MasterGeometry& geometry, const Eigen::Matrix3d& R_0E,
                  const BaseAngles& base) {
  MasterAxes axes;
  const double ca = geometry.cos_alpha(), sa = geometry.sin_alpha();
  axes.Z5A = R_0E * geometry.v_A_E();
  axes.X1A << std::cos(base.theta1A), std::sin(base.theta1A), 0.0;
  axes.Y1A << -axes.X1A.y(), axes.X1A.x(), 0.0;
  const auto second_axis = [&](const RrrLegConstants& leg, double theta1) {
    // Z2k = R_0k Rz(theta1) Rx(alpha) Z
    return Eigen::Vector3d(leg.R_0k *
                           Eigen::Vector3d(sa * std::sin(theta1), -sa * std::cos(theta1), ca));
  };
  axes.Z1B = geometry.leg_B().Z1k;
  axes.Z2B = second_axis(geometry.leg_B(), base.theta1B);
  axes.Z3B = R_0E * geometry.leg_B().v_k_E;
  axes.Z1C = geometry.leg_C().Z1k;
  axes.Z2C = second_axis(geometry.leg_C(), base.theta1C);
  axes.Z3C = R_0E * geometry.leg_C().v_k_E;
  return axes;
}

double NormalisedDetA(const MasterAxes& axes) {
  const Eigen::Vector3d a0 = axes.Z5A.cross(axes.Y1A);
  const Eigen::Vector3d a1 = axes.Z3B.cross(axes.Z2B);
  const Eigen::Vector3d a2 = axes.Z3C.cross(axes.Z2C);
  const double scale = a0.norm() * a1.norm() * a2.norm();
  if (scale == 0.0) return 0.0;
  return std::abs(a0.dot(a1.cross(a2))) / scale;
}

MasterJacobian ComputeJacobian(const MasterGeometry& geometry, const Eigen::Matrix3d& R_0E,
                               const BaseAngles& base, double near_singular_det) {
  MasterJacobian jac;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  jac.A.setConstant(kNaN);
  jac.B.setConstant(kNaN);
  jac.J.setConstant(kNaN);
  jac.det_A = kNaN;
  jac.dexterity = kNaN;
  if (!R_0E.allFinite() || !std::isfinite(base.theta1A) || !std::isfinite(base.theta1B) ||
      !std::isfinite(base.theta1C)) {
    return jac;  // kInvalidInput
  }
  const MasterAxes axes = AxesOf(geometry, R_0E, base);
  jac.A.row(0) = axes.Z5A.cross(axes.Y1A).transpose();
  jac.A.row(1) = axes.Z3B.cross(axes.Z2B).transpose();
  jac.A.row(2) = axes.Z3C.cross(axes.Z2C).transpose();
  jac.B.setZero();
  jac.B(0, 0) = jac.A.row(0).dot(Eigen::Vector3d::UnitZ());
  jac.B(1, 1) = jac.A.row(1).dot(axes.Z1B);
  jac.B(2, 2) = jac.A.row(2).dot(axes.Z1C);
  jac.det_A = jac.A.determinant();

  const Eigen::FullPivLU<Eigen::Matrix3d> lu(jac.A);
  if (lu.isInvertible()) {
    jac.J = lu.solve(jac.B);
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(jac.J);
    const Eigen::Vector3d& sigma = svd.singularValues();  // descending
    jac.dexterity = sigma(0) > 0.0 ? sigma(2) / sigma(0) : 0.0;
  } else {
    jac.dexterity = 0.0;
  }
  jac.status = std::abs(jac.det_A) < near_singular_det || !lu.isInvertible()
                   ? SolveStatus::kNearSingular
                   : SolveStatus::kOk;
  return jac;
}

}  // namespace spmtwin::kin
