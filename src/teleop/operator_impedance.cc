#include "src/teleop/operator_impedance.h"

#include <cmath>

#include "src/math/rotation.h"

namespace spmtwin::kin {

std::optional<OperatorImpedance> OperatorImpedance::Preset(std::string_view name) {
  // Translational damping ratios with the hand's mass: 0.37, 0.45, 0.61 (loose to tense).
  if (name == "relaxed") return OperatorImpedance{0.15, 200.0, 4.0, 1.5e-4, 0.2, 0.004};
  if (name == "firm") return OperatorImpedance{0.25, 500.0, 10.0, 2.5e-4, 0.6, 0.010};
  if (name == "tense") return OperatorImpedance{0.35, 1200.0, 25.0, 3.5e-4, 1.5, 0.025};
  return std::nullopt;
}

double OperatorImpedance::DampingRatio() const {
  return mass_kg > 0.0 && stiffness_N_per_m > 0.0
             ? damping_Ns_per_m / (2.0 * std::sqrt(stiffness_N_per_m * mass_kg))
             : 0.0;
}

HandWrench OperatorWrench(const OperatorImpedance& hand, const GripState& target,
                          const GripState& grip) {
  HandWrench wrench;
  wrench.force_N = hand.stiffness_N_per_m * (target.p_0 - grip.p_0) +
                   hand.damping_Ns_per_m * (target.v_0 - grip.v_0);
  const Eigen::Vector3d turn_0 = RotationVectorBetween(grip.R_0, target.R_0);
  wrench.moment_Nm = hand.rotational_stiffness_Nm_per_rad * turn_0 +
                     hand.rotational_damping_Nms_per_rad * (target.w_0 - grip.w_0);
  return wrench;
}

}  // namespace spmtwin::kin
