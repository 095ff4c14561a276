// The operator's hand as a mechanical impedance on the handle's grip (issue 24): what the hand
// puts on the grip is a spring and a damper between where the operator means the grip to be
// (the hand's trajectory: the arm's motion) and where it is, translational (arm and hand
// endpoint, isotropic, so also along the slider) and rotational (wrist and fingers), and the
// hand's own mass and inertia ride with the grip. The hand carries its own weight.
//
// The presets' values are picked inside the ranges the literature reports for a hand holding
// a manipulandum, grip from loose to co-contracted: translational endpoint stiffness of a few
// hundred to ~1,000 N/m with damping ratios ~0.3-0.6 (Mussa-Ivaldi, Hogan & Bizzi 1985; Tsuji et
// al. 1995; Dolan, Friedman & Ebner 1993), the grasp's stiffness and damping rising with grip
// force (Hasser & Cutkosky 2002; Kuchenbecker, Park & Niemeyer 2003). They are representative
// operators, not a fit to one subject: a verdict is to hold for all three (docs/haptics.md).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace spmtwin::kin {

struct OperatorImpedance {
  double mass_kg = 0.0;            // the hand's mass on the grip
  double stiffness_N_per_m = 0.0;  // translational (arm and hand endpoint)
  double damping_Ns_per_m = 0.0;
  double inertia_kgm2 = 0.0;                     // the hand's, about the grip (each axis)
  double rotational_stiffness_Nm_per_rad = 0.0;  // wrist and fingers
  double rotational_damping_Nms_per_rad = 0.0;

  // relaxed, firm, tense; nullopt for another name.
  static std::optional<OperatorImpedance> Preset(std::string_view name);
  static constexpr const char* kPresetNames = "relaxed, firm, tense";
  // The translational damping ratio with the hand's mass alone (the grip's is negligible).
  double DampingRatio() const;
  bool operator==(const OperatorImpedance&) const = default;
};

// A grip's (or a target's) pose and velocity: its centre of mass in the base frame (m), its
// orientation, and their rates (m/s; rad/s, in the base frame).
struct GripState {
  Eigen::Vector3d p_0 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R_0 = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_0 = Eigen::Vector3d::Zero();
};

// The wrench the hand puts on the grip (base frame, about the grip's centre of mass; N, N m),
// without the hand's weight (carried by the operator) or its inertia (riding with the grip).
struct HandWrench {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_Nm = Eigen::Vector3d::Zero();
  // The power it delivers to the grip moving at `grip` (W; < 0: the operator receives).
  double PowerInto(const GripState& grip) const {
    return force_N.dot(grip.v_0) + moment_Nm.dot(grip.w_0);
  }
};

// K (target - grip) + B (target rate - grip rate), the rotation's error as the rotation vector
// taking the grip's orientation to the target's.
HandWrench OperatorWrench(const OperatorImpedance& hand, const GripState& target,
                          const GripState& grip);

}  // namespace spmtwin::kin
