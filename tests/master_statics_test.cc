// The master's statics in MuJoCo: the admissible motions of its closed loops against the
// paper's velocity model (omega = J thetadot, J = A^-1 B, eqs. 10-13), and the gravity
// compensation from the model's masses holding the released handle.
#include "sim/master_statics.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "sim/master_binding.h"
#include "sim/mjcf/model_names.h"
#include "sim/mujoco_model.h"
#include "src/master/master_ikm.h"
#include "src/master/master_jacobian.h"
#include "src/math/rotation.h"
#include "tests/mujoco_fixture.h"

namespace spmtwin::sim {
namespace {

const std::string kMasterModel = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";

class MasterStaticsTest : public testing::MujocoTest {
 protected:
  MasterStaticsTest()
      : model_(LoadModelFile(kMasterModel)),
        data_(mj_makeData(model_.get())),
        binding_(model_.get()),
        statics_(model_.get()) {}

  Eigen::Matrix3d Pose(double psi_deg, double theta_deg, double phi_deg) {
    const Eigen::Matrix3d R = kin::RotationFromEuler(
        {psi_deg * kin::kDegToRad, theta_deg * kin::kDegToRad, phi_deg * kin::kDegToRad});
    EXPECT_TRUE(binding_.SetPose(model_.get(), data_.get(), geometry_, R));
    return R;
  }

  const kin::MasterGeometry geometry_ = kin::MasterGeometry::Default();
  ModelPtr model_;
  DataPtr data_;
  MasterBinding binding_;
  MasterStatics statics_;
};

TEST_F(MasterStaticsTest, TheLoopsMoveThePlatformAsThePapersJacobianSays) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> psi(-180, 180), theta(5, 30), phi(-45, 45);
  double worst = 0.0;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Matrix3d R_0E = Pose(psi(rng), theta(rng), phi(rng));
    const Eigen::MatrixXd N = statics_.AdmissibleVelocities(model_.get(), data_.get());
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacr(3, model_->nv);
    const int platform = RequireId(model_.get(), mjOBJ_BODY, mjcf::names::kPlatformBody);
    mj_jacBody(model_.get(), data_.get(), nullptr, jacr.data(), platform);
    const Eigen::Matrix3d simulated = jacr * N.leftCols<3>();  // omega per unit thetadot
    const kin::MasterJointAngles q = binding_.JointSensors(data_.get());
    const kin::MasterJacobian paper = kin::ComputeJacobian(geometry_, R_0E, kin::BaseAnglesOf(q));
    ASSERT_EQ(paper.status, kin::SolveStatus::kOk);
    worst = std::max(worst, (simulated - paper.J).cwiseAbs().maxCoeff());
    EXPECT_LT((simulated - paper.J).cwiseAbs().maxCoeff(), 1e-6) << simulated << "\nvs\n"
                                                                 << paper.J;
    // The slider and the trigger do not turn the platform.
    EXPECT_LT((jacr * N.rightCols<2>()).norm(), 1e-9);
  }
  std::printf("J = A^-1 B against the simulated loops, 20 poses: worst entry difference %.2e\n",
              worst);
}

// Hands off at a tilted pose: the platform's rotation after `seconds`, with or without the
// compensation applied at every step.
double DriftAfter(mjModel* m, mjData* d, const MasterStatics& statics, const MasterBinding& binding,
                  double seconds, bool compensate) {
  m->eq_active[RequireId(m, mjOBJ_EQUALITY, mjcf::names::kHandGripWeld)] = 0;
  const Eigen::Quaterniond start = binding.PlatformQuaternion(d);
  const int steps = static_cast<int>(seconds / m->opt.timestep);
  for (int step = 0; step < steps; ++step) {
    mj_step1(m, d);
    mju_zero(d->ctrl, m->nu);
    if (compensate) {
      const MasterEfforts e = statics.GravityCompensation(m, d);
      for (int k = 0; k < 3; ++k)
        d->ctrl[statics.motors()[static_cast<std::size_t>(k)]] = e.motor_torques_Nm(k);
      d->ctrl[statics.slider_motor()] = e.slider_force_N;
    }
    mj_step2(m, d);
  }
  return kin::RotationAngleBetween(start, binding.PlatformQuaternion(d));
}

TEST_F(MasterStaticsTest, GravityCompensationHoldsTheReleasedHandle) {
  double worst_deg = 0.0;
  for (const auto& pose : {std::array<double, 3>{30, 20, 10}, {-120, 28, -30}, {90, 10, 40}}) {
    Pose(pose[0], pose[1], pose[2]);
    const double held_deg =
        DriftAfter(model_.get(), data_.get(), statics_, binding_, 5.0, true) * kin::kRadToDeg;
    worst_deg = std::max(worst_deg, held_deg);
    EXPECT_LT(held_deg, 0.1) << "pose " << pose[0] << " " << pose[1] << " " << pose[2];
    // Without it the handle falls: the test can tell.
    model_->eq_active[RequireId(model_.get(), mjOBJ_EQUALITY, mjcf::names::kHandGripWeld)] = 1;
    Pose(pose[0], pose[1], pose[2]);
    const double fallen_deg =
        DriftAfter(model_.get(), data_.get(), statics_, binding_, 1.0, false) * kin::kRadToDeg;
    EXPECT_GT(fallen_deg, 1.0);
    model_->eq_active[RequireId(model_.get(), mjOBJ_EQUALITY, mjcf::names::kHandGripWeld)] = 1;
  }
  std::printf("gravity-compensated master, hands off 5 s at 3 poses: worst drift %.4f deg\n",
              worst_deg);
}

}  // namespace
}  // namespace spmtwin::sim
