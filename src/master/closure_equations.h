// The loop-closure equations shared by the classic and improved models (paper section 4.1,
// eqs. 14-17). With theta1A, theta1B, theta1C known, the platform is leg B's chain
//   R_0E = R_0B Rz(theta1B) Rx(alpha) Rz(xi) Rx(beta) Rz(sigma) R_3E_B,
// with xi = theta2B and sigma = theta3B (the paper's offsets xi' = mu = 0), and must close
//   f_C = Z2C . Z3C - cos(beta) = 0   (the spherical four-bar's input/output, eq. 14)
//   f_A = Z5A . Y1A = 0               (leg A, eq. 15).
// Each f is bilinear in (1, cos xi, sin xi) and (1, cos sigma, sin sigma):
//   f = [1 cos(xi) sin(xi)] G [1 cos(sigma) sin(sigma)]^T,
// so eq. (14) and (17) read L(xi) cos(sigma) + M(xi) sin(sigma) + N(xi) = 0 with
// N, L, M the columns 0, 1, 2 of G dotted with (1, cos xi, sin xi).
#pragma once

#include <Eigen/Core>

#include "src/core/joint_angles.h"
#include "src/master/master_geometry.h"
#include "src/master/master_jacobian.h"
#include "src/math/fast_trig.h"

namespace spmtwin::kin {

struct ClosureEquations {
  Eigen::Matrix3d G_C;       // leg C's four-bar equation
  Eigen::Matrix3d G_A;       // leg A's equation
  Eigen::Matrix3d R_0_B1;    // R_0B Rz(theta1B) Rx(alpha): leg B's link-1 frame
  Eigen::Vector3d X1A, Y1A;  // leg A's plane, from theta1A
  Eigen::Vector3d Z2C;       // from theta1C
  double theta1B = 0.0;
};

// The equations for the given base angles (finite, unchecked).
ClosureEquations MakeClosureEquations(const MasterGeometry& geometry, const BaseAngles& base);

// Values (f_C, f_A) at (xi, sigma), given by cosines and sines.
Eigen::Vector2d ClosureValues(const ClosureEquations& closure, double cos_xi, double sin_xi,
                              double cos_sigma, double sin_sigma);

// Values and their 2x2 Jacobian d(f_C, f_A)/d(xi, sigma).
void ClosureValuesAndJacobian(const ClosureEquations& closure, double xi, double sigma,
                              Eigen::Vector2d& values, Eigen::Matrix2d& jacobian);
void ClosureValuesAndJacobian(const ClosureEquations& closure, double cos_xi, double sin_xi,
                              double cos_sigma, double sin_sigma, Eigen::Vector2d& values,
                              Eigen::Matrix2d& jacobian);

// Platform orientation of leg B's chain at (xi, sigma).
Eigen::Matrix3d ClosureRotation(const MasterGeometry& geometry, const ClosureEquations& closure,
                                double xi, double sigma);
Eigen::Matrix3d ClosureRotation(const MasterGeometry& geometry, const ClosureEquations& closure,
                                double cos_xi, double sin_xi, double cos_sigma, double sin_sigma);

// The joint axes at a closed pose, from the closure's base data (no trigonometry).
MasterAxes ClosureAxes(const MasterGeometry& geometry, const ClosureEquations& closure,
                       const Eigen::Matrix3d& R_0E);

// True when the pose is an assembly of this device: leg A on its fork side
// (Z5A . X1A > 0) and legs B and C in the device's working modes (docs/CONVENTIONS.md).
bool IsPhysicalAssembly(const MasterGeometry& geometry, const MasterAxes& axes);

// The tests of IsPhysicalAssembly as forms in (xi, sigma), to check many candidate roots
// without building their poses:
//   fork   = Z5A . X1A         = [1 cos xi sin xi] G_fork [1 cos sigma sin sigma]^T
//   mode_B = (Z1B x Z2B) . Z3B = [1 cos xi sin xi] . h_mode_B   (Z3B ignores sigma)
//   mode_C = (Z1C x Z2C) . Z3C = [1 cos xi sin xi] G_mode_C [1 cos sigma sin sigma]^T
struct AssemblyForms {
  Eigen::Matrix3d G_fork, G_mode_C;
  Eigen::Vector3d h_mode_B;
};
AssemblyForms MakeAssemblyForms(const MasterGeometry& geometry, const ClosureEquations& closure);

// IsPhysicalAssembly at (xi, sigma), given by cosines and sines.
bool IsPhysicalAssembly(const MasterGeometry& geometry, const AssemblyForms& forms, double cos_xi,
                        double sin_xi, double cos_sigma, double sin_sigma);

// A point (xi, sigma) with its sines and cosines and the closure values there.
struct ClosurePoint {
  double xi = 0.0;
  double sigma = 0.0;
  SinCosValue trig_xi{0.0, 1.0};
  SinCosValue trig_sigma{0.0, 1.0};
  Eigen::Vector2d values = Eigen::Vector2d::Zero();  // (f_C, f_A)
};

// Newton's method on (f_C, f_A) = 0 from point.xi, point.sigma. Stops when a step is
// below `step_tolerance` (rad), or when quadratic convergence predicts the error left
// after the last step, |d_k|^3 / |d_(k-1)|^2, below 1e-16 rad (with |d_k| <= 1e-6);
// `point` then holds the answer, its sines and cosines and its closure values. Returns
// the number of iterations, or -1 when it failed (singular Jacobian, or no convergence
// within `max_iterations`).
int NewtonSolveClosure(const ClosureEquations& closure, ClosurePoint& point, int max_iterations,
                       double step_tolerance = 1e-11);

}  // namespace spmtwin::kin
