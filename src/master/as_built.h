// The device as built: the nominal geometry of docs/CONVENTIONS.md with the errors of manufacture
// and assembly, leg by leg. The twin simulates the device as built, so that the solvers' errors
// have the physical causes a real device's have; the solvers assume the nominal geometry
// (all an uncalibrated controller knows) or, after identification, a device of this kind with
// the identified leg errors (kin::FkmSolver's model constructor).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "src/master/master_geometry.h"
#include "src/master/master_ikm.h"

namespace spmtwin::kin {

// One leg's errors (rad, m), added to the nominal parameters of that leg. For legs B and C:
// the link angles alpha, beta, the platform cone gamma, the base cone beta1, the base and
// platform azimuths eta, zeta (together they give the directions of the three axes: any
// direction error of concurrent axes is one of these plus a zero offset of a joint angle).
// For leg A: gamma and zeta (its platform axis Z5A) and the planar chain's dimensions.
// `axis_offset_m`: how far each joint's axis is displaced from where the nominal device has
// it (through the centre of rotation; for theta2A..theta4A, through the joint's own centre),
// in the joint's own body frame (joints in the leg's order: theta1..theta3 for B and C,
// theta1A..theta5A for A; axes then no longer all meet).
struct LegErrors {
  double alpha_rad = 0.0, beta_rad = 0.0, gamma_rad = 0.0, beta1_rad = 0.0, eta_rad = 0.0,
         zeta_rad = 0.0;
  std::array<Eigen::Vector3d, 5> axis_offset_m{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero()};
};

// A leg's angle errors by the names files and the identification give them, in this order
// (leg A has only gamma and zeta).
struct LegErrorAngle {
  const char* name;
  double LegErrors::*field;
};
inline constexpr std::array<LegErrorAngle, 6> kLegErrorAngles = {{
    {"alpha", &LegErrors::alpha_rad},
    {"beta", &LegErrors::beta_rad},
    {"gamma", &LegErrors::gamma_rad},
    {"beta1", &LegErrors::beta1_rad},
    {"eta", &LegErrors::eta_rad},
    {"zeta", &LegErrors::zeta_rad},
}};

struct AsBuiltErrors {
  LegErrors A, B, C;
  UruChainDimensions leg_A_chain_error_m{0.0, 0.0, 0.0, 0.0};  // added to the nominal dimensions
  const LegErrors& operator[](Leg k) const { return k == Leg::kA ? A : k == Leg::kB ? B : C; }
  LegErrors& operator[](Leg k) { return k == Leg::kA ? A : k == Leg::kB ? B : C; }
  bool IsZero() const;
};

// Manufacturing tolerances for drawing a device (one standard deviation each, rad, m): the
// link and cone angles and azimuths of every leg; each axis's shift, per component across
// the axis (so its distance from where it should pass has an RMS of sqrt(2) times this).
struct AsBuiltTolerances {
  double angle_std_rad = 0.0;
  double axis_offset_std_m = 0.0;
  double leg_A_length_std_m = 0.0;
};

// A device drawn from the tolerances, the same for the same seed.
AsBuiltErrors DrawAsBuiltErrors(const AsBuiltTolerances& tolerances, std::uint32_t seed);

// The device: one geometry per leg (the nominal parameters with that leg's errors; only that
// leg's part of each is used), and the nominal geometry the solvers assume.
class AsBuiltDevice {
 public:
  // Throws GeometryError, the field named as "legs.B.alpha" etc., when a leg with its errors
  // is no leg of this kind or cannot assemble at home.
  AsBuiltDevice(const MasterGeometry& nominal, const AsBuiltErrors& errors);
  // The nominal device itself.
  static AsBuiltDevice Nominal(const MasterGeometry& nominal) {
    return AsBuiltDevice(nominal, AsBuiltErrors{});
  }

  const MasterGeometry& nominal() const { return nominal_; }
  const MasterGeometry& leg(Leg k) const {
    return k == Leg::kA ? leg_A_ : k == Leg::kB ? leg_B_ : leg_C_;
  }
  const AsBuiltErrors& errors() const { return errors_; }
  bool is_nominal() const { return errors_.IsZero(); }

  // The device's joint angles at R_0E, each leg through its own geometry (the axes' offsets
  // from the centre are left out: with them the loops close only through compliance).
  IkmResult InverseKinematics(const Eigen::Matrix3d& R_0E) const;
  // Every joint angle at home, R_0E = I.
  const MasterJointAngles& home_joint_angles() const { return home_; }

 private:
  MasterGeometry nominal_;
  AsBuiltErrors errors_;
  MasterGeometry leg_A_, leg_B_, leg_C_;
  MasterJointAngles home_;
};

// A digest of a geometry's parameters (12 significant digits each): a model generated from
// one geometry carries it, so that a scenario pairing it with another geometry is refused.
std::string GeometryFingerprint(const MasterGeometryParams& params);
// Whether two fingerprints name the same geometry: the same parameters, each within `tol`
// (the 12 digits of a number written in deg or in rad differ in the last one).
bool SameGeometry(const std::string& fingerprint_a, const std::string& fingerprint_b,
                  double tol = 1e-9);

}  // namespace spmtwin::kin
