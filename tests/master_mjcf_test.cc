// The MJCF model against the geometry it is generated from: the checked-in file is the
// generator's output, and the compiled joint axes and anchors are the kinematics' own.
#include "sim/mjcf/master_mjcf.h"

#include <fstream>
#include <map>
#include <regex>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "io/csv_table.h"
#include "sim/master_binding.h"
#include "sim/mjcf/mjcf_document.h"
#include "sim/mjcf/model_names.h"
#include "sim/mujoco_model.h"
#include "src/master/master_ikm.h"
#include "src/master/master_jacobian.h"
#include "src/master/workspace.h"
#include "src/math/rotation.h"
#include "tests/mujoco_fixture.h"
#include "tests/test_support.h"

namespace spmtwin::sim {
namespace {

class MasterMjcf : public testing::MujocoTest {};
class MasterMjcfGenerator : public testing::MujocoTest {};

using Eigen::Vector3d;
const std::string kModelFile = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";
const kin::MasterGeometry& kGeometry = kin::MasterGeometry::Default();

TEST_F(MasterMjcf, CheckedInModelIsTheGeneratorsOutput) {
  EXPECT_EQ(testing::ReadFile(kModelFile), mjcf::MasterMjcf(kGeometry))
      << "models/master.xml is stale: run `build/apps/spmtwin model master --out "
         "models/master.xml`";
  const std::string pinned =
      testing::ReadFile(std::string(SPMTWIN_SOURCE_DIR) + "/models/master_pinned.xml");
  mjcf::MasterModelOptions options;
  options.pin_theta5A = true;
  EXPECT_EQ(pinned, mjcf::MasterMjcf(kGeometry, options))
      << "models/master_pinned.xml is stale: run `build/apps/spmtwin model master --pin-theta5A "
         "--out "
         "models/master_pinned.xml`";
}

class CompiledMaster : public testing::MujocoTest {
 protected:
  CompiledMaster()
      : model_(LoadModelFile(kModelFile)),
        data_(mj_makeData(model_.get())),
        binding_(model_.get()) {}

  Vector3d Axis(const char* joint) const {
    return Eigen::Map<const Vector3d>(data_->xaxis +
                                      3 * RequireId(model_.get(), mjOBJ_JOINT, joint));
  }
  Vector3d Anchor(const char* joint) const {
    return Eigen::Map<const Vector3d>(data_->xanchor +
                                      3 * RequireId(model_.get(), mjOBJ_JOINT, joint)) -
           binding_.cor();
  }
  // The joint's axis line passes through the centre of rotation.
  ::testing::AssertionResult ThroughCor(const char* joint) const {
    const double distance = Anchor(joint).cross(Axis(joint)).norm();
    if (distance < 1e-9) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << joint << "'s axis misses the CoR by " << distance << " m";
  }

  ModelPtr model_;
  DataPtr data_;
  MasterBinding binding_;
};

TEST_F(CompiledMaster, JointAxesAndAnchorsAreTheGeometrysAtHomeAndElsewhere) {
  std::vector<Eigen::Matrix3d> poses = kin::SampleWorkspace(50, 12);
  poses.push_back(Eigen::Matrix3d::Identity());
  for (const Eigen::Matrix3d& R : kin::WorkspaceEdgePoses()) poses.push_back(R);
  for (const Eigen::Matrix3d& R_0E : poses) {
    ASSERT_TRUE(binding_.SetPose(model_.get(), data_.get(), kGeometry, R_0E));
    const kin::IkmResult ik = kin::InverseKinematics(kGeometry, R_0E);
    const kin::MasterAxes axes = kin::AxesOf(kGeometry, R_0E, kin::BaseAnglesOf(ik.q));
    const kin::UruJointCentres centres = kin::UruJointCentresOf(kGeometry, ik.q.leg_A);
    constexpr double kTol = 1e-9;
    // Legs B and C: the three axes of each, all through the CoR.
    EXPECT_TRUE(testing::MatrixNear(Axis("theta1B"), axes.Z1B, kTol));
    EXPECT_TRUE(testing::MatrixNear(Axis("theta2B"), axes.Z2B, kTol));
    EXPECT_TRUE(testing::MatrixNear(Axis("theta3B"), axes.Z3B, kTol));
    EXPECT_TRUE(testing::MatrixNear(Axis("theta1C"), axes.Z1C, kTol));
    EXPECT_TRUE(testing::MatrixNear(Axis("theta2C"), axes.Z2C, kTol));
    EXPECT_TRUE(testing::MatrixNear(Axis("theta3C"), axes.Z3C, kTol));
    for (const char* joint :
         {"theta1B", "theta2B", "theta3B", "theta1C", "theta2C", "theta3C", "theta1A", "theta5A"}) {
      EXPECT_TRUE(ThroughCor(joint));
    }
    // Leg A: Z1A vertical, Z2A..Z4A along Y1A at P2, P3, P4, Z5A at P4.
    EXPECT_TRUE(testing::MatrixNear(Axis("theta1A"), Vector3d::UnitZ(), kTol));
    for (const char* joint : {"theta2A", "theta3A", "theta4A"}) {
      EXPECT_TRUE(testing::MatrixNear(Axis(joint), axes.Y1A, kTol)) << joint;
    }
    EXPECT_TRUE(testing::MatrixNear(Anchor("theta2A"), centres.P2, kTol));
    EXPECT_TRUE(testing::MatrixNear(Anchor("theta3A"), centres.P3, kTol));
    EXPECT_TRUE(testing::MatrixNear(Anchor("theta4A"), centres.P4, kTol));
    EXPECT_TRUE(testing::MatrixNear(Anchor("theta5A"), centres.P4, kTol));
    EXPECT_TRUE(testing::MatrixNear(Axis("theta5A"), axes.Z5A, kTol));
    // Every hinge's qpos is its model angle, and the jointpos sensors read it.
    const kin::MasterJointAngles sensed = binding_.JointSensors(data_.get());
    EXPECT_TRUE(testing::AngleNear(sensed.leg_B.theta2, ik.q.leg_B.theta2, 1e-12));
    EXPECT_TRUE(testing::AngleNear(sensed.leg_A.theta5, ik.q.leg_A.theta5, 1e-12));
    // The ground-truth sensor is the platform's frame, and the loops are closed.
    EXPECT_TRUE(testing::RotationNear(binding_.PlatformQuaternion(data_.get()).toRotationMatrix(),
                                      R_0E, 1e-12));
    EXPECT_LT(binding_.Closure(data_.get()).max_angle_rad, 1e-9);
    EXPECT_LT(binding_.Closure(data_.get()).max_position_m, 1e-9);
  }
}

TEST_F(CompiledMaster, CompilesClosedAtHome) {
  mj_forward(model_.get(), data_.get());
  ASSERT_GT(data_->nefc, 0);
  // The welds' relative poses come from the kinematics, the bodies' from the chain of
  // frames: both are written with 12 significant digits, so a leg's five frames round to
  // a few 1e-13 each; anything above 5e-12 is a leg that does not close.
  for (int i = 0; i < data_->nefc; ++i)
    EXPECT_LT(std::abs(data_->efc_pos[i]), 5e-12) << "row " << i;
  EXPECT_TRUE(testing::RotationNear(binding_.PlatformQuaternion(data_.get()).toRotationMatrix(),
                                    Eigen::Matrix3d::Identity(), 1e-15));
}

// The joints' world frames against tests/data/master_joint_frames.csv (computed independently
// of this project from docs/CONVENTIONS.md, for the poses of master_poses.csv): the model's axes
// and leg A's joint centres as MuJoCo computes them from the MJCF, not as the generator meant them.
TEST_F(CompiledMaster, JointFramesAreTheIndependentReferenceFrames) {
  std::map<int, Eigen::Matrix3d> pose_of;
  for (const testing::ReferencePose& pose : testing::LoadReferencePoses())
    pose_of[pose.id] = pose.R_0E;
  const std::string path = std::string(SPMTWIN_TEST_DATA_DIR) + "/master_joint_frames.csv";
  std::ifstream file(path);
  ASSERT_TRUE(file) << path;
  io::CsvReader csv(file, path);
  const auto column_vector = [&](const std::string& name) {
    return Vector3d(csv.Number(csv.RequireColumn(name + "_x")),
                    csv.Number(csv.RequireColumn(name + "_y")),
                    csv.Number(csv.RequireColumn(name + "_z")));
  };
  // The file's names and the model's: Y1A is the axis of theta2A (and theta3A, theta4A).
  const std::pair<const char*, const char*> axes[] = {
      {"Z1A", "theta1A"}, {"Y1A", "theta2A"}, {"Z5A", "theta5A"},
      {"Z1B", "theta1B"}, {"Z2B", "theta2B"}, {"Z3B", "theta3B"},
      {"Z1C", "theta1C"}, {"Z2C", "theta2C"}, {"Z3C", "theta3C"}};
  const std::pair<const char*, const char*> centres[] = {
      {"P2A", "theta2A"}, {"P3A", "theta3A"}, {"P4A", "theta4A"}};
  int rows = 0;
  while (csv.Next()) {
    const int id = static_cast<int>(csv.Integer(csv.RequireColumn("id"), 0, 1000));
    ASSERT_TRUE(pose_of.count(id)) << "pose " << id << " is not in master_poses.csv";
    ASSERT_TRUE(binding_.SetPose(model_.get(), data_.get(), kGeometry, pose_of[id]))
        << "pose " << id;
    constexpr double kTol = 1e-9;  // the file's numbers have 12 decimals
    for (const auto& [name, joint] : axes) {
      EXPECT_TRUE(testing::MatrixNear(Axis(joint), column_vector(name), kTol))
          << name << ", pose " << id;
    }
    for (const auto& [name, joint] : centres) {
      EXPECT_TRUE(testing::MatrixNear(Anchor(joint), column_vector(name), kTol))
          << name << ", pose " << id;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 16);
}

// The three closures leave the platform exactly its three rotations (and the handle its slider
// and trigger): the rank of the welds' constraint Jacobian, as MuJoCo assembles it, is
// nv - 5, at home and away from it. Each spherical loop is overconstrained (18 rows for 14
// independent ones); a leg whose axes missed the centre would leave the platform stuck.
TEST_F(CompiledMaster, TheLoopsLeaveThreeDegreesOfFreedom) {
  ASSERT_EQ(mj_isSparse(model_.get()), 0) << "the test reads efc_J as a dense matrix";
  const std::vector<Eigen::Matrix3d> poses = {Eigen::Matrix3d::Identity(),
                                              kin::RotationFromTiltTorsion(0.4, 0.3, 0.2)};
  for (const Eigen::Matrix3d& R_0E : poses) {
    ASSERT_TRUE(binding_.SetPose(model_.get(), data_.get(), kGeometry, R_0E));
    std::vector<int> closure_rows;
    for (int i = 0; i < data_->nefc; ++i) {
      if (data_->efc_type[i] != mjCNSTR_EQUALITY) continue;
      const char* name = mj_id2name(model_.get(), mjOBJ_EQUALITY, data_->efc_id[i]);
      if (name != nullptr && std::string(name) != mjcf::names::kHandGripWeld)
        closure_rows.push_back(i);
    }
    ASSERT_EQ(closure_rows.size(), 18u);
    const int nv = model_->nv;
    Eigen::MatrixXd J(closure_rows.size(), nv);
    for (std::size_t r = 0; r < closure_rows.size(); ++r) {
      for (int c = 0; c < nv; ++c)
        J(static_cast<Eigen::Index>(r), c) = data_->efc_J[closure_rows[r] * nv + c];
    }
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
    // A clear gap: the 14 independent rows are of order one, the 4 redundant ones round-off.
    EXPECT_GT(sigma(13), 1e-3) << sigma.transpose();
    EXPECT_LT(sigma(14), 1e-9) << sigma.transpose();  // nv - 14 = 5: 3 rotations, slider, trigger
  }
}

// A model assembled wrong is seen: one link of leg B turned by 1 mrad in the MJCF text (the
// welds still the geometry's) and leg B's closure at home is off by that much, the others not.
TEST_F(CompiledMaster, AMisassembledLinkOpensItsLoopAtHome) {
  const std::string xml = testing::ReadFile(kModelFile);
  const std::regex link2_quat(R"re((<body name="leg_B_link2" quat=")([^"]+)("))re");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(xml, match, link2_quat));
  std::istringstream numbers(match[2].str());
  double w, x, y, z;
  numbers >> w >> x >> y >> z;
  const Eigen::Quaterniond turned = Eigen::Quaterniond(w, x, y, z) *
                                    Eigen::Quaterniond(Eigen::AngleAxisd(1e-3, Vector3d::UnitX()));
  const std::string perturbed = match.prefix().str() + match[1].str() + mjcf::Num(turned.w()) +
                                " " + mjcf::Num(turned.x()) + " " + mjcf::Num(turned.y()) + " " +
                                mjcf::Num(turned.z()) + match[3].str() + match.suffix().str();
  const ModelPtr model = LoadModelString(perturbed);
  DataPtr data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  const int weld_B = RequireId(model.get(), mjOBJ_EQUALITY, mjcf::names::ClosureWeld("B").c_str());
  double worst_B = 0.0, worst_others = 0.0;
  for (int i = 0; i < data->nefc; ++i) {
    if (data->efc_type[i] != mjCNSTR_EQUALITY) continue;
    double& worst = data->efc_id[i] == weld_B ? worst_B : worst_others;
    worst = std::max(worst, std::abs(data->efc_pos[i]));
  }
  EXPECT_GT(worst_B, 1e-4);
  EXPECT_LT(worst_others, 5e-12);
}

TEST_F(CompiledMaster, StructureOfTheModel) {
  // Free platform, 5 + 3 + 3 hinges, the handle's slider and trigger; 3 closure
  // welds + the hand's grip; 3 motors + the slider's force motor + the hand's finger.
  EXPECT_EQ(model_->nv, 6 + 11 + 2);
  EXPECT_EQ(model_->neq, 4);
  EXPECT_EQ(model_->nu, 3 + 1 + 1);
  for (int i = 0; i < model_->neq; ++i) EXPECT_EQ(model_->eq_type[i], mjEQ_WELD);
  // Nothing collides: contacts are disabled and no geom could collide anyway.
  EXPECT_TRUE(model_->opt.disableflags & mjDSBL_CONTACT);
  for (int g = 0; g < model_->ngeom; ++g) {
    EXPECT_EQ(model_->geom_contype[g] & model_->geom_conaffinity[g], 0) << "geom " << g;
  }
  // Plausible masses: tens of grams a link; damping and armature on every hinge.
  for (int b = 1; b < model_->nbody; ++b) {
    if (model_->body_mocapid[b] >= 0) continue;
    EXPECT_GT(model_->body_mass[b], 0.004) << mj_id2name(model_.get(), mjOBJ_BODY, b);
    EXPECT_LT(model_->body_mass[b], 0.15) << mj_id2name(model_.get(), mjOBJ_BODY, b);
  }
  for (const char* joint :
       {"theta1A", "theta2A", "theta3A", "theta4A", "theta5A", "theta1B", "theta2B", "theta3B",
        "theta1C", "theta2C", "theta3C", "handle_slider", "handle_trigger"}) {
    const int j = RequireId(model_.get(), mjOBJ_JOINT, joint);
    EXPECT_GT(model_->dof_damping[model_->jnt_dofadr[j]], 0.0) << joint;
    EXPECT_GT(model_->dof_armature[model_->jnt_dofadr[j]], 0.0) << joint;
  }
  for (const char* camera : mjcf::kMasterCameras) RequireId(model_.get(), mjOBJ_CAMERA, camera);
}

TEST_F(CompiledMaster, TheHandDrivesTheSliderAndTheTrigger) {
  ASSERT_TRUE(binding_.SetPose(model_.get(), data_.get(), kGeometry, Eigen::Matrix3d::Identity()));
  const Eigen::Quaterniond tilted(kin::RotationFromTiltTorsion(0.4, 0.2, 0.1));
  for (int step = 0; step < 1000; ++step) {  // 0.5 s
    binding_.SetHand(data_.get(), tilted, 0.015);
    binding_.SetFinger(data_.get(), 0.4);
    mj_step(model_.get(), data_.get());
  }
  EXPECT_NEAR(binding_.Slider(data_.get()), 0.015, 5e-4);
  EXPECT_NEAR(binding_.Trigger(data_.get()), 0.4, 0.02);
  EXPECT_TRUE(testing::RotationNear(binding_.PlatformQuaternion(data_.get()).toRotationMatrix(),
                                    tilted.toRotationMatrix(), 0.02));
  EXPECT_LT(binding_.Closure(data_.get()).max_angle_rad, 1e-5);
}

TEST_F(MasterMjcfGenerator, AnotherGeometryGivesAModelOfThatDevice) {
  kin::MasterGeometryParams params;
  params.alpha = 45.0 * kin::kDegToRad;
  params.beta = 80.0 * kin::kDegToRad;
  params.eta_C = 150.0 * kin::kDegToRad;
  const kin::MasterGeometry geometry(params);
  const ModelPtr model = LoadModelString(mjcf::MasterMjcf(geometry));
  DataPtr data(mj_makeData(model.get()));
  const MasterBinding binding(model.get());
  const Eigen::Matrix3d R_0E = kin::RotationFromTiltTorsion(0.7, 0.3, -0.4);
  ASSERT_TRUE(binding.SetPose(model.get(), data.get(), geometry, R_0E));
  EXPECT_LT(binding.Closure(data.get()).max_angle_rad, 1e-9);
}

}  // namespace
}  // namespace spmtwin::sim
