// The slave's model and the tele-operation world against the kinematics they are
// generated from.
#include "sim/mjcf/slave_mjcf.h"

#include <fstream>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "sim/master_binding.h"
#include "sim/mjcf/model_names.h"
#include "sim/mujoco_model.h"
#include "sim/slave_binding.h"
#include "src/math/rotation.h"
#include "tests/mujoco_fixture.h"
#include "tests/test_support.h"

namespace spmtwin::sim {
namespace {

class SlaveMjcf : public testing::MujocoTest {};
class TeleopWorld : public testing::MujocoTest {};

const std::string kModels = std::string(SPMTWIN_SOURCE_DIR) + "/models/";
const kin::SlaveKinematics kSlave;

TEST_F(SlaveMjcf, CheckedInModelsAreTheGeneratorsOutput) {
  EXPECT_EQ(testing::ReadFile(kModels + "slave.xml"), mjcf::SlaveMjcf(kSlave))
      << "models/slave.xml is stale: run `build/apps/spmtwin model slave --out models/slave.xml`";
  EXPECT_EQ(testing::ReadFile(kModels + "teleop.xml"),
            mjcf::TeleopMjcf(kin::MasterGeometry::Default(), kSlave))
      << "models/teleop.xml is stale: run `build/apps/spmtwin model teleop --out "
         "models/teleop.xml`";
}

class CompiledSlave : public testing::MujocoTest {
 protected:
  CompiledSlave()
      : model_(LoadModelFile(kModels + "slave.xml")),
        data_(mj_makeData(model_.get())),
        binding_(model_.get()) {}
  ModelPtr model_;
  DataPtr data_;
  SlaveBinding binding_;
};

TEST_F(CompiledSlave, AxesMeetAtTheRcmAndTheInstrumentIsTheKinematicsOwn) {
  std::mt19937 rng(71);
  const kin::SlaveParams& p = kSlave.params();
  std::uniform_real_distribution<double> q1(p.q1.min, p.q1.max), q2(p.q2.min, p.q2.max),
      q3(p.q3.min, p.q3.max), d(p.insertion_m.min, p.insertion_m.max),
      g(p.grip_rad.min, p.grip_rad.max);
  std::vector<kin::SlaveJoints> configurations{kSlave.home()};
  for (int i = 0; i < 50; ++i)
    configurations.push_back({q1(rng), q2(rng), q3(rng), d(rng), g(rng)});
  for (const kin::SlaveJoints& q : configurations) {
    binding_.SetJoints(data_.get(), q);
    mj_forward(model_.get(), data_.get());
    // The three revolute axes pass through the RCM.
    for (const char* joint : {"slave_q1", "slave_q2", "slave_q3"}) {
      const int j = RequireId(model_.get(), mjOBJ_JOINT, joint);
      const Eigen::Vector3d axis = Eigen::Map<const Eigen::Vector3d>(data_->xaxis + 3 * j);
      const Eigen::Vector3d anchor = Eigen::Map<const Eigen::Vector3d>(data_->xanchor + 3 * j);
      EXPECT_LT((anchor - binding_.rcm()).cross(axis).norm(), 1e-9) << joint;
    }
    const kin::SlavePose expected = kSlave.Forward(q);
    const kin::SlavePose sensed = binding_.InstrumentPose(data_.get());
    EXPECT_TRUE(testing::RotationNear(sensed.R_ST, expected.R_ST, 1e-9));
    EXPECT_TRUE(
        testing::MatrixNear(binding_.ToolTip(data_.get()), binding_.rcm() + expected.Tip(), 1e-9));
    const kin::SlaveJoints joints = binding_.JointSensors(data_.get());
    EXPECT_NEAR(joints.q2, q.q2, 1e-12);
    EXPECT_NEAR(joints.insertion_m, q.insertion_m, 1e-12);
    EXPECT_NEAR(joints.grip_rad, q.grip_rad, 1e-12);
  }
}

TEST_F(CompiledSlave, ServosSensorsAndTissue) {
  // Six joints, each with a position and a velocity actuator and a jointpos sensor; and
  // the tissue's indentation slide.
  EXPECT_EQ(model_->njnt, 6 + 1);
  EXPECT_EQ(model_->nu, 12);
  for (const char* joint : mjcf::names::kSlaveJoints) {
    RequireId(model_.get(), mjOBJ_SENSOR, std::string("jointpos_") + joint);
    const int pos = RequireId(model_.get(), mjOBJ_ACTUATOR, std::string(joint) + "_pos");
    EXPECT_GT(model_->actuator_gainprm[mjNGAIN * pos], 0.0) << joint;
  }
  // The tissue is below the RCM, and only the instrument can touch it.
  const int tissue = RequireId(model_.get(), mjOBJ_GEOM, mjcf::names::kTissueGeom);
  mj_forward(model_.get(), data_.get());
  EXPECT_LT(data_->geom_xpos[3 * tissue + 2], binding_.rcm().z() - 0.1);
  for (int g = 0; g < model_->ngeom; ++g) {
    if (g == tissue) continue;
    EXPECT_EQ(model_->geom_conaffinity[g], 0) << "geom " << g;  // nothing else is a contact target
  }
  EXPECT_FALSE(model_->opt.disableflags & mjDSBL_CONTACT);
  // The tissue's spring and damper are the options', and under gravity alone its surface
  // rests at tissue_depth_m below the RCM.
  const mjcf::SlaveModelOptions options;
  const int joint = RequireId(model_.get(), mjOBJ_JOINT, mjcf::names::kTissueJoint);
  EXPECT_EQ(model_->jnt_stiffness[joint], options.tissue_stiffness_N_per_m);
  EXPECT_EQ(model_->dof_damping[model_->jnt_dofadr[joint]], options.tissue_damping_Ns_per_m);
  for (int step = 0; step < 4000; ++step) mj_step(model_.get(), data_.get());
  const double top_z = data_->geom_xpos[3 * tissue + 2] + model_->geom_size[3 * tissue + 2];
  EXPECT_NEAR(top_z, binding_.rcm().z() - options.tissue_depth_m, 1e-6);
}

TEST_F(CompiledSlave, ServosTrackACommand) {
  // Hold a pose 0.3 rad from home for 0.5 s: the PD servos get there under gravity.
  kin::SlaveJoints target = kSlave.home();
  target.q1 += 0.3;
  target.q2 += 0.2;
  target.insertion_m = 0.06;
  binding_.SetJoints(data_.get(), kSlave.home());
  for (int step = 0; step < 1000; ++step) {
    mju_zero(data_->ctrl, model_->nu);
    ActuatorCommands commands(model_.get(), data_.get());
    binding_.Command(commands, target, {});
    mj_step(model_.get(), data_.get());
  }
  const kin::SlaveJoints reached = binding_.JointSensors(data_.get());
  EXPECT_NEAR(reached.q1, target.q1, 2e-3);
  EXPECT_NEAR(reached.q2, target.q2, 2e-3);
  EXPECT_NEAR(reached.insertion_m, target.insertion_m, 1e-3);
}

TEST_F(TeleopWorld, BothRobotsInOneWorld) {
  const ModelPtr model = LoadModelFile(kModels + "teleop.xml");
  const MasterBinding master(model.get());
  const SlaveBinding slave(model.get());
  EXPECT_GT((master.cor() - slave.rcm()).norm(), 0.5);  // side by side
  for (const char* camera : {"both", "instrument", "master_oblique", "slave_oblique"}) {
    RequireId(model.get(), mjOBJ_CAMERA, camera);
  }
  DataPtr data(mj_makeData(model.get()));
  ASSERT_TRUE(
      master.SetPose(model.get(), data.get(), kin::MasterGeometry::Default(), kin::Rx(0.2)));
  EXPECT_LT(master.Closure(data.get()).max_angle_rad, 1e-9);
}

}  // namespace
}  // namespace spmtwin::sim
