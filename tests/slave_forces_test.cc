// Palpation: the slave pushes its instrument into the tissue to known depths; the contact
// force must be the tissue's law (k d) and the instrument's two force measurements (the
// distal F/T sensor, the servos' estimate) must agree with MuJoCo's contact force.
#include "sim/slave_forces.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "sim/mjcf/model_names.h"
#include "sim/mujoco_model.h"
#include "sim/slave_binding.h"
#include "src/slave/slave_kinematics.h"
#include "tests/mujoco_fixture.h"

namespace spmtwin::sim {
namespace {

const std::string kSlaveModel = std::string(SPMTWIN_SOURCE_DIR) + "/models/slave.xml";

// The lowest point of the instrument (its geoms are capsules): how deep it reaches.
double LowestInstrumentZ(const mjModel* m, const mjData* d) {
  const int instrument = RequireId(m, mjOBJ_BODY, "slave_instrument");
  double lowest = 1e9;
  for (int g = 0; g < m->ngeom; ++g) {
    bool on_instrument = false;
    for (int b = m->geom_bodyid[g]; b > 0; b = m->body_parentid[b])
      on_instrument |= b == instrument;
    if (!on_instrument || m->geom_type[g] != mjGEOM_CAPSULE) continue;
    const double half = m->geom_size[3 * g + 1], radius = m->geom_size[3 * g];
    const double axis_z = d->geom_xmat[9 * g + 8];  // z of the capsule's axis
    lowest = std::min(lowest, d->geom_xpos[3 * g + 2] - std::abs(axis_z) * half - radius);
  }
  return lowest;
}

struct Palpation {
  double depth_m;  // of the instrument's lowest point below the rest surface
  SlaveForceReadings readings;
};

class SlaveForces : public testing::MujocoTest {
 protected:
  SlaveForces()
      : model_(LoadModelFile(kSlaveModel)),
        data_(mj_makeData(model_.get())),
        binding_(model_.get()),
        sensing_(model_.get()) {}

  void SetTissue(double k, double c) {
    const int joint = RequireId(model_.get(), mjOBJ_JOINT, mjcf::names::kTissueJoint);
    model_->jnt_stiffness[joint] = k;
    model_->dof_damping[model_->jnt_dofadr[joint]] = c;
    const double weight = model_->body_subtreemass[model_->jnt_bodyid[joint]] * 9.81;
    model_->qpos_spring[model_->jnt_qposadr[joint]] = weight / k;
    mj_resetData(model_.get(), data_.get());
  }

  // The instrument pointing straight down (home), the insertion commanded `commanded_m`;
  // 1.5 s to settle, then the readings after the last step.
  Palpation Press(double commanded_m) {
    kin::SlaveJoints q = slave_.home();
    q.insertion_m = commanded_m;
    binding_.SetJoints(data_.get(), q);
    mj_forward(model_.get(), data_.get());
    SlaveForceReadings readings;
    for (int step = 0; step < 3000; ++step) {
      mju_zero(data_->ctrl, model_->nu);
      ActuatorCommands commands(model_.get(), data_.get());
      binding_.Command(commands, q, {});
      mj_step(model_.get(), data_.get());
      readings = sensing_.Read(model_.get(), data_.get());
    }
    const int tissue = RequireId(model_.get(), mjOBJ_GEOM, mjcf::names::kTissueGeom);
    const double rest_top =
        model_->body_pos[3 * model_->geom_bodyid[tissue] + 2] + model_->geom_size[3 * tissue + 2];
    mj_forward(model_.get(), data_.get());
    return {rest_top - LowestInstrumentZ(model_.get(), data_.get()), readings};
  }

  const kin::SlaveKinematics slave_;
  ModelPtr model_;
  DataPtr data_;
  SlaveBinding binding_;
  SlaveForceSensing sensing_;
};

TEST_F(SlaveForces, TheInstrumentHangsOffTheTissueAtHome) {
  // The instrument straight down, as the palpation below assumes.
  binding_.SetJoints(data_.get(), slave_.home());
  mj_forward(model_.get(), data_.get());
  const kin::SlavePose pose = binding_.InstrumentPose(data_.get());
  EXPECT_LT((pose.R_ST.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-6) << pose.R_ST;
}

TEST_F(SlaveForces, PalpationFollowsTheTissueLawAndBothMeasurementsAgree) {
  // The insertion at which the instrument's lowest point touches the rest surface.
  const Palpation free = Press(0.08);
  ASSERT_LT(free.depth_m, 0.0) << "the instrument touches the tissue at 8 cm already";
  const double touch_m = 0.08 - free.depth_m;
  EXPECT_EQ(free.readings.contacts, 0);
  EXPECT_LT(free.readings.sensor.force_N.norm(), 1e-3);  // the wrist's weight removed

  double worst_law = 0.0, worst_sensor = 0.0, worst_servo = 0.0;
  for (const double k : {200.0, 500.0, 2000.0}) {
    SetTissue(k, 2.0);
    for (const double depth : {0.002, 0.005, 0.01}) {
      // The insertion servo is a spring of 2000 N/m: command past the depth to reach it.
      const double kp = 2000.0;
      const Palpation p = Press(touch_m + depth * (1.0 + k / kp));
      const SlaveForceReadings& r = p.readings;
      SCOPED_TRACE(::testing::Message() << "k " << k << " N/m, depth " << p.depth_m << " m");
      ASSERT_GT(r.contacts, 0);
      ASSERT_GT(p.depth_m, 0.5 * depth);
      const double law_N = k * p.depth_m;
      const double pushed_N = r.contact.force_N.z();  // the tissue pushes the instrument up
      EXPECT_NEAR(pushed_N, law_N, 0.05 * law_N) << "contact force vs k d";
      worst_law = std::max(worst_law, std::abs(pushed_N - law_N) / law_N);
      worst_sensor = std::max(worst_sensor, (r.sensor.force_N - r.contact.force_N).norm() / law_N);
      worst_servo =
          std::max(worst_servo, (r.servo_estimate.force_N - r.contact.force_N).norm() / law_N);
      EXPECT_NEAR(r.tissue_model_force_N, pushed_N, 0.01 * law_N);
      // The indentation is the tip's depth, but for the stiff contact's own penetration.
      EXPECT_NEAR(r.tissue_indentation_m, p.depth_m, 0.05 * p.depth_m);
      // The F/T sensor and the servos' estimate against the truth (static: within 5 %).
      EXPECT_LT((r.sensor.force_N - r.contact.force_N).norm(), 0.05 * law_N)
          << r.sensor.force_N.transpose() << " vs " << r.contact.force_N.transpose();
      EXPECT_LT((r.servo_estimate.force_N - r.contact.force_N).norm(), 0.05 * law_N)
          << r.servo_estimate.force_N.transpose() << " vs " << r.contact.force_N.transpose();
      EXPECT_LT((r.sensor.moment_rcm_Nm - r.contact.moment_rcm_Nm).norm(),
                0.05 * law_N * 0.13 + 1e-6);
    }
  }
  std::printf(
      "palpation, worst of 9 presses: contact force vs k d %.2f %%, F/T sensor vs contact "
      "%.2f %%, servo estimate vs contact %.2f %%\n",
      100 * worst_law, 100 * worst_sensor, 100 * worst_servo);
}

}  // namespace
}  // namespace spmtwin::sim
