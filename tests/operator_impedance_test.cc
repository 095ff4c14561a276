// The operator's hand as an impedance (src/teleop/operator_impedance.h): the spring and damper
// between the hand's target and the grip, its rotation the short way and in the base frame, its
// power, and the presets' ordering and damping ratios.
#include "src/teleop/operator_impedance.h"

#include <gtest/gtest.h>

namespace spmtwin::kin {
namespace {

TEST(OperatorImpedance, TheWrenchIsTheSpringAndTheDamperFromTheGripToTheTarget) {
  const OperatorImpedance hand{0.2, 400.0, 8.0, 2e-4, 0.5, 0.01};
  GripState grip, target;
  target.p_0 = Eigen::Vector3d(0.002, 0.0, -0.001);
  target.v_0 = Eigen::Vector3d(0.0, 0.1, 0.0);
  grip.v_0 = Eigen::Vector3d(0.0, 0.0, 0.05);
  target.R_0 = Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()));
  grip.w_0 = Eigen::Vector3d(0.3, 0.0, 0.0);
  const HandWrench w = OperatorWrench(hand, target, grip);
  EXPECT_TRUE(w.force_N.isApprox(Eigen::Vector3d(0.8, 0.8, -0.4 - 0.4), 1e-12)) << w.force_N;
  // The grip is turned towards the target: +z, by the stiffness times the angle.
  EXPECT_TRUE(w.moment_Nm.isApprox(Eigen::Vector3d(-0.003, 0.0, 0.01), 1e-9)) << w.moment_Nm;
  EXPECT_DOUBLE_EQ(w.PowerInto(grip), -0.8 * 0.05 + -0.003 * 0.3);
  // The same turn seen from a grip turned already: the error is taken in the base frame.
  GripState turned = grip;
  turned.R_0 = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  target.R_0 = Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY())) * turned.R_0;
  turned.w_0.setZero();
  EXPECT_TRUE(OperatorWrench(hand, target, turned)
                  .moment_Nm.isApprox(Eigen::Vector3d(0.0, 0.01, 0.0), 1e-9));
  // The short way round: a target 3.2 rad about z from the grip pulls the other way.
  target.R_0 = Eigen::Quaterniond(Eigen::AngleAxisd(3.2, Eigen::Vector3d::UnitZ()));
  GripState still;
  EXPECT_LT(OperatorWrench(hand, target, still).moment_Nm.z(), 0.0);
}

TEST(OperatorImpedance, ThePresetsGrowFromRelaxedToTenseAndAreUnderdamped) {
  const std::optional<OperatorImpedance> relaxed = OperatorImpedance::Preset("relaxed"),
                                         firm = OperatorImpedance::Preset("firm"),
                                         tense = OperatorImpedance::Preset("tense");
  ASSERT_TRUE(relaxed && firm && tense);
  EXPECT_FALSE(OperatorImpedance::Preset("Firm").has_value());
  EXPECT_LT(relaxed->stiffness_N_per_m, firm->stiffness_N_per_m);
  EXPECT_LT(firm->stiffness_N_per_m, tense->stiffness_N_per_m);
  EXPECT_LT(relaxed->rotational_stiffness_Nm_per_rad, firm->rotational_stiffness_Nm_per_rad);
  EXPECT_LT(firm->rotational_stiffness_Nm_per_rad, tense->rotational_stiffness_Nm_per_rad);
  EXPECT_LT(relaxed->damping_Ns_per_m, tense->damping_Ns_per_m);
  for (const OperatorImpedance& o : {*relaxed, *firm, *tense}) {
    EXPECT_GT(o.DampingRatio(), 0.3);
    EXPECT_LT(o.DampingRatio(), 0.7);
    EXPECT_GT(o.mass_kg, 0.0);
  }
}

}  // namespace
}  // namespace spmtwin::kin
