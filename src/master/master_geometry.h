// The special SPM master's geometry: the parameters of docs/CONVENTIONS.md, validated, and the
// constants every solver derives from them, computed once. Immutable after construction.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "src/core/joint_angles.h"
#include "src/core/units.h"
#include "src/math/spherical_rrr.h"

namespace spmtwin::kin {

// The three legs of the master: A is the URU leg, B and C the RRR legs.
enum class Leg { kA, kB, kC };

// Dimensions of leg A's planar 3R chain (m). Only the MJCF model and the inverse
// kinematics of leg A's inner joints use them; no forward model needs them.
struct UruChainDimensions {
  double u_joint_depth_m = 0.08;          // U-joint centre P2 = (0, 0, -depth) on Z1A
  double platform_joint_radius_m = 0.10;  // platform joint centre P4 = radius * Z5A
  double link2_length_m = 0.09;           // |P2 P3|
  double link3_length_m = 0.09;           // |P3 P4|
};

// User-facing parameters (rad, m). The defaults are the device of docs/CONVENTIONS.md.
struct MasterGeometryParams {
  double alpha = 40.0 * kDegToRad;   // legs B, C first link: angle(Z1k, Z2k)
  double beta = 85.0 * kDegToRad;    // legs B, C second link: angle(Z2k, Z3k)
  double gamma = 90.0 * kDegToRad;   // platform cone: angle(platform axis, Z_E)
  double beta1 = 10.0 * kDegToRad;   // base cone: angle(Z1k, -Z), k = B, C
  double eta_B = 25.0 * kDegToRad;   // azimuth of Z1B
  double eta_C = 155.0 * kDegToRad;  // azimuth of Z1C
  double zeta_A = 90.0 * kDegToRad;  // azimuths of the platform axes in E
  double zeta_B = -30.0 * kDegToRad;
  double zeta_C = 210.0 * kDegToRad;
  int working_mode_B = -1;  // sign((Z1B x Z2B) . Z3B)
  int working_mode_C = +1;  // sign((Z1C x Z2C) . Z3C)
  UruChainDimensions leg_A_chain;
};

// What is wrong with a set of parameters: the field (a MasterGeometryParams member, leg A's
// chain as "leg_A.<member>"; "" for the device as a whole) and why.
struct GeometryProblem {
  std::string field;
  std::string what;
  std::string Message() const;  // "field: what"
};

// The error MasterGeometry throws, carrying the problem as data (a file reader points at
// the field's key without parsing the message).
class GeometryError : public std::invalid_argument {
 public:
  explicit GeometryError(GeometryProblem problem);
  const GeometryProblem& problem() const { return problem_; }

 private:
  GeometryProblem problem_;
};

// Nothing when `params` describe a device, else the first problem found (range checks
// only; see MasterGeometry for the home check).
std::optional<GeometryProblem> ValidateMasterGeometryParams(const MasterGeometryParams& params);

// Constants of one RRR leg, k = B or C.
struct RrrLegConstants {
  Eigen::Matrix3d R_0k;     // leg base frame: Rz(eta_k + pi/2) Rx(pi - beta1)
  Eigen::Vector3d Z1k;      // actuated axis, R_0k Z
  Eigen::Vector3d v_k_E;    // platform axis of the leg, in E
  Eigen::Matrix3d R_3E;     // Rx(gamma) Rz(c_k), so R_0E = R_0k Rz Rx(alpha) Rz Rx(beta) Rz R_3E
  double c_k = 0.0;         // pi/2 - zeta_k (eq. 23: +2pi/3 for B, -2pi/3 for C)
  int working_mode = 1;     // sign((Z1k x Z2k) . Z3k) of the device
  SphericalRrrChain chain;  // the leg as a spherical RRR chain (eq. 23)
};

// The validated geometry and its derived constants.
class MasterGeometry {
 public:
  // Builds the geometry; throws GeometryError naming the faulty field when the parameters are out
  // of range or the home pose R_0E = I is unreachable.
  explicit MasterGeometry(const MasterGeometryParams& params);

  // The default device of docs/CONVENTIONS.md.
  static const MasterGeometry& Default();

  const MasterGeometryParams& params() const { return params_; }
  const RrrLegConstants& leg_B() const { return leg_B_; }
  const RrrLegConstants& leg_C() const { return leg_C_; }
  const RrrLegConstants& rrr_leg(Leg k) const { return k == Leg::kC ? leg_C_ : leg_B_; }
  const Eigen::Vector3d& v_A_E() const { return v_A_E_; }

  double cos_alpha() const { return cos_alpha_; }
  double sin_alpha() const { return sin_alpha_; }
  double cos_beta() const { return cos_beta_; }
  double sin_beta() const { return sin_beta_; }

  // Closure constants of the classic and improved methods (closure_equations.h): columns
  // j = 0, 1, 2 are Rx(beta) E_j w, with w the platform axis of leg C (U_C) or leg A (U_A)
  // expressed in leg B's joint-3 frame, and E_j the parts of Rz (1, cos, sin).
  const Eigen::Matrix3d& closure_U_C() const { return closure_U_C_; }
  const Eigen::Matrix3d& closure_U_A() const { return closure_U_A_; }

  // Every joint angle at the home pose R_0E = I (computed by the inverse kinematics).
  const MasterJointAngles& home_joint_angles() const { return home_; }

 private:
  MasterGeometryParams params_;
  RrrLegConstants leg_B_, leg_C_;
  Eigen::Vector3d v_A_E_;
  double cos_alpha_, sin_alpha_, cos_beta_, sin_beta_;
  Eigen::Matrix3d closure_U_C_, closure_U_A_;
  MasterJointAngles home_;
};

// Platform axis of a leg in E: Rz(zeta - pi/2) Rx(-gamma) Z.
Eigen::Vector3d PlatformAxisInE(double zeta, double gamma);

}  // namespace spmtwin::kin
