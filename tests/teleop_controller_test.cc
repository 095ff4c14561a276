// The tele-operation chain in simulation: a short run within the tracking bound, no
// jump at engage or re-engage, the clutch holding the slave, and the fallback when the
// forward model fails.
#include "sim/controllers/teleop_controller.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "io/input_error.h"
#include "sim/control_loop.h"
#include "sim/master_binding.h"
#include "sim/mujoco_model.h"
#include "sim/runner/scenario_runner.h"
#include "sim/slave_binding.h"
#include "src/math/rotation.h"
#include "tests/mujoco_fixture.h"
#include "tests/test_support.h"

namespace spmtwin::sim {
namespace {

namespace fs = std::filesystem;
const std::string kTeleopModel = std::string(SPMTWIN_SOURCE_DIR) + "/models/teleop.xml";

class TeleopScenario : public testing::MujocoTest {};

TEST_F(TeleopScenario, TracksWithoutJumps) {
  const fs::path dir = testing::FreshTestDir();
  std::ofstream(dir / "teleop.yaml")
      << "duration_s: 3\nmodel: " << kTeleopModel << "\n"
      << "hand: {kind: random, seed: 8, segment_s: 1.0, max_tilt_deg: 25,\n"
         "       slider_m: [[0, 0], [2, 0.01]], trigger_rad: [[0, 0], [2.5, 0.3]]}\n"
         "controllers:\n"
         "  - {builtin: fkm_monitor, params: {methods: [serial]}}\n"
         "  - {builtin: teleop, params: {method: serial, clutch_s: [[1.2, 1.6]]}}\n";
  const io::Scenario scenario = LoadScenario((dir / "teleop.yaml").string());
  const RunSummary summary = RunScenario(scenario, (dir / "out").string(), nullptr);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  ASSERT_TRUE(summary.json.contains("teleop"));
  const nlohmann::ordered_json& t = summary.json["teleop"];
  EXPECT_LE(t["tracking_rms_rad"].get<double>(), 0.5 * M_PI / 180.0);
  EXPECT_EQ(t["engagements"], 2);  // at start and after the clutch
  EXPECT_LE(t["engage_jump_max_rad"].get<double>(), 0.1 * M_PI / 180.0);
  EXPECT_EQ(t["clutched_ticks"], 400);
  EXPECT_EQ(t["fkm_hold_ticks"], 0);
  EXPECT_GT(t["singularity_margin_min_rad"].get<double>(), 0.0);
}

TEST_F(TeleopScenario, BadTeleopParamsAreRefused) {
  const fs::path dir = testing::FreshTestDir();
  const std::string master_only = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";
  const auto error_of = [&](const std::string& model, const std::string& teleop) {
    std::ofstream(dir / "bad.yaml")
        << "duration_s: 1\nmodel: " << model << "\nhand: {kind: random, seed: 1, segment_s: 1}\n"
        << "controllers: [{builtin: teleop, params: " << teleop << "}]\n";
    try {
      LoadScenario((dir / "bad.yaml").string());
      return std::string("accepted");
    } catch (const io::InputError& error) {
      return std::string(error.what());
    }
  };
  const std::string where = "controllers[0].params";
  EXPECT_NE(
      error_of(kTeleopModel, "{clutch_s: [[0.5, 0.2]]}").find(where + ".clutch_s: each interval"),
      std::string::npos);
  EXPECT_NE(error_of(kTeleopModel, "{clutch_s: [0.5]}")
                .find(where + ".clutch_s: row 1: expected 2 finite numbers"),
            std::string::npos);
  EXPECT_NE(
      error_of(kTeleopModel, "{method: fastest}").find(where + ".method: unknown method 'fastest'"),
      std::string::npos);
  EXPECT_NE(error_of(kTeleopModel, "{scale: 2}").find(where + ".scale: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(kTeleopModel, "{registration: {psi_deg: 10, tilt_deg: 3}}")
                .find(where + ".registration.tilt_deg: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(kTeleopModel, "{rotation_scale: -1}")
                .find(where + ".rotation_scale: must be a number in (0, 100]"),
            std::string::npos);
  EXPECT_NE(error_of(master_only, "{method: serial}")
                .find("the model has no slave (use models/teleop.xml)"),
            std::string::npos);
  EXPECT_EQ(error_of(kTeleopModel, "{method: classic, registration: {psi_deg: 90}}"), "accepted");
  // The unknown-key hint lists every key, the optional ones read only when present too.
  const std::string hint = error_of(kTeleopModel, "{scale: 2}");
  for (const char* key : {"alignment_deg", "clutch_hold", "registration", "start_insertion_m",
                          "insertion_scale", "force_feedback", "passivity", "stability_window_s"})
    EXPECT_NE(hint.find(key), std::string::npos) << key << " missing from: " << hint;
  EXPECT_NE(error_of(kTeleopModel, "{start_insertion_m: -1}")
                .find(where + ".start_insertion_m: must be a number in [0, 0.2] m"),
            std::string::npos);
  EXPECT_NE(error_of(kTeleopModel, "{insertion_scale: 1e6}")
                .find(where + ".insertion_scale: must be a number in (0, 100]"),
            std::string::npos);
}

class TeleopTicks : public testing::MujocoTest {
 protected:
  TeleopTicks()
      : model_(LoadModelFile(kTeleopModel)),
        data_(mj_makeData(model_.get())),
        master_(model_.get()) {
    EXPECT_TRUE(master_.SetPose(model_.get(), data_.get(), kin::MasterGeometry::Default(),
                                Eigen::Matrix3d::Identity()));
  }
  TeleopController Make(const TeleopOptions& options) {
    static const kin::AsBuiltDevice nominal =
        kin::AsBuiltDevice::Nominal(kin::MasterGeometry::Default());
    return TeleopController(nominal, model_.get(), data_.get(), &readings_, 1000.0, options);
  }
  // One tick of `controller` at time t with the master's platform at R (readings refreshed).
  const TeleopTick& TickAt(TeleopController& controller, double t, const Eigen::Matrix3d& R,
                           bool poison = false) {
    master_.SetPose(model_.get(), data_.get(), kin::MasterGeometry::Default(), R);
    readings_ = master_.JointSensors(data_.get());
    if (poison) readings_.leg_B.theta2 = NAN;
    ActuatorCommands commands(model_.get(), data_.get());
    controller.Update({0, t, model_.get(), data_.get()}, commands);
    return controller.last();
  }

  ModelPtr model_;
  DataPtr data_;
  MasterBinding master_;
  kin::MasterJointAngles readings_;
};

TEST_F(TeleopTicks, ClutchHoldsAndReEngagesWithoutAJump) {
  TeleopOptions options;
  options.clutch_s = {{0.01, 0.02}};
  TeleopController controller = Make(options);
  EXPECT_TRUE(TickAt(controller, 0.000, Eigen::Matrix3d::Identity()).engaged_now);
  const kin::SlavePose before = TickAt(controller, 0.005, kin::Rx(0.002)).commanded;
  // Clutched: the master moves a lot, the slave holds its command.
  for (double t = 0.010; t < 0.020; t += 0.001) {
    const TeleopTick& tick = TickAt(controller, t, kin::Rx(0.002) * kin::Rz(30.0 * (t - 0.009)));
    EXPECT_TRUE(tick.clutched);
    EXPECT_LT(kin::RotationAngleBetween(tick.commanded.R_ST, before.R_ST), 1e-12);
  }
  // Released: re-engaged where the hand is now, the command does not jump.
  const Eigen::Matrix3d after_clutch = kin::Rx(0.002) * kin::Rz(30.0 * 0.011);
  const TeleopTick& released = TickAt(controller, 0.020, after_clutch);
  EXPECT_TRUE(released.engaged_now);
  EXPECT_LT(released.command_step_rad, 1e-12);
  // And follows the master's motion from there.
  const TeleopTick& next = TickAt(controller, 0.021, kin::Ry(0.003) * after_clutch);
  EXPECT_NEAR(next.command_step_rad, 0.003, 1e-9);
}

TEST_F(TeleopTicks, ForwardModelFailureHoldsTheLastCommand) {
  TeleopController controller = Make({});
  TickAt(controller, 0.000, Eigen::Matrix3d::Identity());
  const kin::SlavePose before = TickAt(controller, 0.001, kin::Rx(0.003)).commanded;
  const TeleopTick& failed = TickAt(controller, 0.002, kin::Rx(0.006), /*poison=*/true);
  EXPECT_TRUE(failed.fkm_hold);
  EXPECT_EQ(failed.fkm_status, kin::SolveStatus::kInvalidInput);
  EXPECT_LT(kin::RotationAngleBetween(failed.commanded.R_ST, before.R_ST), 1e-12);
  EXPECT_TRUE(std::isfinite(failed.command.q.q1));
  // When the model answers again, the mapping re-engages: no jump.
  const TeleopTick& recovered = TickAt(controller, 0.003, kin::Rx(0.009));
  EXPECT_TRUE(recovered.engaged_now);
  EXPECT_LT(recovered.command_step_rad, 1e-12);
}

TEST_F(TeleopTicks, RateLimitAndUnreachableAreFlagged) {
  TeleopOptions options;
  options.mapping.rotation_scale = 6.0;  // a small hand motion asks for a big one
  TeleopController controller = Make(options);
  TickAt(controller, 0.000, Eigen::Matrix3d::Identity());
  const TeleopTick& fast = TickAt(controller, 0.001, kin::Rx(0.05));
  EXPECT_TRUE(fast.command.rate_limited);
  // Keep asking for 6 x 0.5 rad about X: beyond the slave's reach, held at its margin.
  bool unreachable = false;
  for (int k = 2; k < 400; ++k)
    unreachable |= TickAt(controller, 0.001 * k, kin::Rx(0.5)).command.unreachable;
  EXPECT_TRUE(unreachable);
  EXPECT_GE(controller.last().command.singularity_margin_rad,
            options.singularity_margin_rad - 1e-9);
}

}  // namespace
}  // namespace spmtwin::sim
