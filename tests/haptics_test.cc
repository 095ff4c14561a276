// The haptic chain: the communication delay, the passivity observers and controllers, the
// palpation scenario's figures against the targets, gravity compensation hands off
// in the twin, and bad haptic input refused.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "io/csv_table.h"
#include "io/input_error.h"
#include "sim/runner/scenario_runner.h"
#include "src/teleop/delay_line.h"
#include "src/teleop/passivity.h"
#include "src/teleop/wave_variables.h"
#include "tests/mujoco_fixture.h"
#include "tests/test_support.h"

namespace spmtwin::sim {
namespace {

namespace fs = std::filesystem;
const std::string kScenarios = std::string(SPMTWIN_SOURCE_DIR) + "/sim/scenarios/";
const std::string kTeleopModel = std::string(SPMTWIN_SOURCE_DIR) + "/models/teleop.xml";

TEST(DelayLine, DeliversEachValueExactlyTheDelayLater) {
  kin::DelayLine<int> line(0.005);
  for (int tick = 0; tick < 20; ++tick) {
    line.Push(tick * 0.001, tick);
    // Before anything arrives the receiver holds the first value.
    EXPECT_EQ(line.Received(tick * 0.001), std::max(0, tick - 5)) << "tick " << tick;
  }
  kin::DelayLine<int> none(0.0);
  none.Push(0.0, 7);
  EXPECT_EQ(none.Received(0.0), 7);
  EXPECT_THROW(kin::DelayLine<int>(-1.0), std::invalid_argument);
  EXPECT_THROW(none.Push(-1.0, 1), std::invalid_argument);
}

// A channel that gives energy out with nothing put in at the other side: the observer goes
// negative; with the controller it stays within the margin, and the effort's work is
// damped away.
TEST(PassivityPort, TheControllerKeepsTheMasterPortWithinItsBudget) {
  const Eigen::Vector4d effort(0.0, 0.0, 0.0, 2.0);  // pushes the slider along its motion
  const Eigen::Vector4d flow(0.0, 0.0, 0.0, 0.05);
  const double dt = 0.001;
  kin::PassivityPort observer(kin::PassivityPort::Side::kMaster, false, 1e3);
  kin::PassivityPort controlled(kin::PassivityPort::Side::kMaster, true, 1e3, 1e-4);
  for (int tick = 0; tick < 1000; ++tick) {
    observer.Account(effort, flow, 0.0, dt);
    const kin::PassivityStep step = controlled.Step(effort, flow, 0.0, dt);
    controlled.Account(step.value, flow, 0.0, dt);
  }
  EXPECT_NEAR(observer.min_observer_J(), -2.0 * 0.05 * 1.0, 1e-9);  // 0.1 J given out
  EXPECT_GE(controlled.min_observer_J(), -1e-4 - 1e-12);
  EXPECT_GT(controlled.dissipated_J(), 0.09);
  // Energy put in at the other side is a budget the port may give out.
  kin::PassivityPort budgeted(kin::PassivityPort::Side::kMaster, true, 1e3);
  const kin::PassivityStep step = budgeted.Step(effort, flow, 1.0, dt);
  EXPECT_EQ(step.gain, 0.0);
  EXPECT_EQ(step.value, effort);
}

TEST(PassivityPort, TheSlaveControllerSlowsTheMotionTheChannelCannotPayFor) {
  // The environment pushes back (-2 N) while the slave is sent into it (+0.05 m/s): energy
  // out of the channel at the slave, nothing in at the master.
  const Eigen::Vector4d effort(0.0, 0.0, 0.0, -2.0), flow(0.0, 0.0, 0.0, 0.05);
  kin::PassivityPort port(kin::PassivityPort::Side::kSlave, true, 1e3);
  const kin::PassivityStep step = port.Step(effort, flow, 0.0, 0.001);
  EXPECT_GT(step.gain, 0.0);
  EXPECT_NEAR(step.value(3), 0.0, 1e-12);  // exactly the motion that costs nothing
}

// The wave channel with a matched slave, tick by tick over a delay of 40 ticks, the
// master's velocity and the slave's force random. At each end the power is the waves'
// (u^2 - v^2) / 2 (the slave's end with its damper b), so the channel holds exactly the
// waves in flight (>= 0); the slave's velocity from its wave is the master's delayed one
// plus the compliance; and the environment never gets more energy than the hand put in.
TEST(WaveVariables, TheEnvironmentNeverGetsMoreEnergyThanTheHandPutIn) {
  const kin::WaveImpedance b(1.0, 2.0, 0.5, 20.0);
  const Eigen::Vector4d root_2b = (2.0 * b).cwiseSqrt();
  constexpr int kDelayTicks = 40;
  const double dt = 0.001;
  kin::DelayLine<Eigen::Vector4d> u_line(kDelayTicks * dt), v_line(kDelayTicks * dt),
      velocity_line(kDelayTicks * dt), echo_line(kDelayTicks * dt);
  // The lines start empty (nothing in flight): what arrives before the first delay is zero.
  for (kin::DelayLine<Eigen::Vector4d>* line : {&u_line, &v_line, &velocity_line, &echo_line})
    line->Push(-1.0, Eigen::Vector4d::Zero());
  std::srand(3);
  const auto random4 = [](double amplitude) {
    return Eigen::Vector4d(Eigen::Vector4d::Random() * amplitude);
  };
  double hand_J = 0.0, environment_J = 0.0, channel_J = 0.0, min_margin_J = 0.0;
  Eigen::Vector4d v_m = Eigen::Vector4d::Zero();
  for (int tick = 0; tick < 5000; ++tick) {
    const double t = tick * dt;
    // Master: its velocity now, the wave that has come back.
    const Eigen::Vector4d velocity_m = random4(0.2);
    const Eigen::Vector4d force_m = kin::WaveMasterForce(velocity_m, v_m, b);
    const Eigen::Vector4d u_m = root_2b.cwiseProduct(velocity_m) + v_m;
    ASSERT_NEAR(force_m.dot(velocity_m), (u_m.squaredNorm() - v_m.squaredNorm()) / 2.0, 1e-12);
    u_line.Push(t, u_m);
    velocity_line.Push(t, velocity_m);
    echo_line.Push(t, v_m);
    hand_J += force_m.dot(velocity_m) * dt;
    // Slave: the wave arrived, the environment's force now.
    const Eigen::Vector4d u_s = u_line.Received(t);
    const Eigen::Vector4d force_s = random4(3.0);
    const Eigen::Vector4d velocity_s = (root_2b.cwiseProduct(u_s) - force_s).cwiseQuotient(2.0 * b);
    const Eigen::Vector4d split =
        velocity_line.Received(t) + kin::WaveSlaveComplianceRate(echo_line.Received(t), force_s, b);
    ASSERT_LT((velocity_s - split).norm(), 1e-12) << "tick " << tick;
    const Eigen::Vector4d v_s = kin::WaveFromSlave(force_s, b);
    const Eigen::Vector4d with_damper = force_s + b.cwiseProduct(velocity_s);
    ASSERT_NEAR(with_damper.dot(velocity_s), (u_s.squaredNorm() - v_s.squaredNorm()) / 2.0, 1e-12);
    environment_J += force_s.dot(velocity_s) * dt;
    channel_J += force_m.dot(velocity_m) * dt - with_damper.dot(velocity_s) * dt;
    ASSERT_GE(channel_J, -1e-12) << "tick " << tick;
    min_margin_J = std::min(min_margin_J, hand_J - environment_J);
    v_line.Push(t, v_s);
    v_m = v_line.Received(t);
  }
  EXPECT_GE(min_margin_J, -1e-12);
}

// Free space: the matched slave sends nothing back (no reflection), the slave moves as the
// master did a delay ago and the hand feels the damper b. Held contact: the master feels
// the slave's force a delay ago and the compliance stops once the force is steady for 2T.
TEST(WaveVariables, FreeSpaceReflectsNothingAndHeldContactRendersTheForce) {
  const kin::WaveImpedance b(1.0, 1.0, 1.0, 20.0);
  const Eigen::Vector4d velocity(0.1, -0.2, 0.05, 0.01), force(0.2, 0.0, -0.1, 3.0);
  EXPECT_EQ(kin::WaveFromSlave(Eigen::Vector4d::Zero(), b), Eigen::Vector4d::Zero());
  EXPECT_LT((kin::WaveMasterForce(velocity, Eigen::Vector4d::Zero(), b) - b.cwiseProduct(velocity))
                .norm(),
            1e-15);
  EXPECT_LT(
      kin::WaveSlaveComplianceRate(Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(), b).norm(),
      1e-15);
  const Eigen::Vector4d v = kin::WaveFromSlave(force, b);
  EXPECT_LT((kin::WaveMasterForce(Eigen::Vector4d::Zero(), v, b) - force).norm(), 1e-14);
  EXPECT_LT(kin::WaveSlaveComplianceRate(v, force, b).norm(), 1e-14);
  // The force rising: the slave yields (moves against it) at (F(t - 2T) - F) / 2b.
  EXPECT_NEAR(kin::WaveSlaveComplianceRate(Eigen::Vector4d::Zero(), force, b)(3), -3.0 / 40.0,
              1e-15);
}

class Haptics : public testing::MujocoTest {};

// The hand's port from physical quantities (the grip weld's constraint force against its
// velocity, the finger's actuator power): on the passive master (no motor acts) the work the
// hand did minus the change of the model's mechanical energy is what damping and friction
// dissipated, so it is positive; with the haptic chain the operator, over the palpation, does
// not receive more than it put in.
TEST_F(Haptics, TheHandsPortEnergyBalancesOnThePassiveMaster) {
  const fs::path dir = testing::FreshTestDir();
  io::Scenario passive = LoadScenario(kScenarios + "default.yaml");
  passive.snapshots.times_s.clear();
  passive.duration_s = 3.0;
  const RunSummary summary = RunScenario(passive, (dir / "passive").string(), nullptr);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  const nlohmann::ordered_json& h = summary.json["hand_port"];
  const double work_J = h["work_J"].get<double>();
  const double dissipated_J = work_J - h["model_energy_change_J"].get<double>();
  EXPECT_GT(h["work_in_J"].get<double>(), 1e-3);  // the hand moved the device
  EXPECT_GT(dissipated_J, 0.0);
  EXPECT_LT(dissipated_J, h["work_in_J"].get<double>() + 1e-9);
  EXPECT_NEAR(work_J, h["work_in_J"].get<double>() - h["work_out_J"].get<double>(), 1e-12);
  RecordProperty("passive_hand_work_mJ", testing::Scientific(1e3 * work_J));
  RecordProperty("passive_dissipated_mJ", testing::Scientific(1e3 * dissipated_J));

  io::Scenario haptic = LoadScenario(kScenarios + "haptic_palpation.yaml");
  haptic.snapshots.times_s.clear();
  const RunSummary palpation = RunScenario(haptic, (dir / "haptic").string(), nullptr);
  ASSERT_EQ(palpation.status, RunStatus::kOk) << palpation.message;
  const nlohmann::ordered_json& p = palpation.json["hand_port"];
  EXPECT_GT(p["work_J"].get<double>(), 0.0);  // the operator ends having put energy in
  RecordProperty("palpation_hand_work_mJ", testing::Scientific(1e3 * p["work_J"].get<double>()));
  RecordProperty("palpation_received_max_uJ",
                 testing::Scientific(1e6 * p["received_max_J"].get<double>()));
}

TEST_F(Haptics, PalpationMeetsTheTrackingAndRenderingTargets) {
  const fs::path dir = testing::FreshTestDir();
  io::Scenario scenario = LoadScenario(kScenarios + "haptic_palpation.yaml");
  scenario.snapshots.times_s.clear();
  const RunSummary summary = RunScenario(scenario, (dir / "out").string(), nullptr);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  const nlohmann::ordered_json& t = summary.json["teleop"];
  // Free-space tracking with realistic sensors (issue 11's targets).
  EXPECT_LE(t["free_tip_rms_m"].get<double>(), 0.3e-3);
  EXPECT_LE(t["free_tracking_rms_deg"].get<double>(), 0.1);
  EXPECT_GT(t["tissue_contact_ticks"].get<long>(), 1000);  // it did press the tissue
  // The rendered wrench, scaled back, against the environment's: within 10 % of the peak.
  const nlohmann::ordered_json& f = t["force_feedback"];
  // It pressed, and its peak is the hold's force: no contact spike above it (with the 1 ms
  // contact the peak read 1.23 N over a 0.80 N hold, the jaws chattering; issue 24, item 5).
  const double peak_N = f["environment_axial_peak_N"].get<double>();
  EXPECT_GT(peak_N, 0.5);
  EXPECT_LT(peak_N, 1.1 * t["stability"]["tissue_force_mean_N"].get<double>());
  EXPECT_LE(f["axial_rms_error_percent_of_peak"].get<double>(), 10.0);
  EXPECT_LE(f["moment_rms_error_percent_of_peak"].get<double>(), 10.0);
  EXPECT_EQ(t["stability"]["stable"], 1);
  // The slave's two force measurements against the contact force.
  EXPECT_LE(summary.json["slave_forces"]["ft_sensor_rms_error_percent_of_peak"].get<double>(),
            10.0);
}

// Issue 11's delay target: stiff tissue (2000 N/m), 50 ms each way, the feedback at half
// the slave's wrench. Without a passivity layer the contact chatters; with wave variables
// it holds, the force steady within the verdict's 10 % and the observers bounded.
TEST_F(Haptics, WaveVariablesHoldStiffContactUnderDelay) {
  const fs::path dir = testing::FreshTestDir();
  const auto run = [&](bool passivity, const std::string& name) {
    const io::Scenario scenario = LoadScenario(
        kScenarios + "haptic_palpation.yaml",
        {"snapshots.times_s=[]", "tissue.stiffness_N_per_m=2000",
         "controllers[1].params.force_feedback.scale=0.5", "controllers[1].params.delay_s=0.05",
         std::string("controllers[1].params.passivity={method: wave, enabled: ") +
             (passivity ? "true}" : "false}")});
    const RunSummary summary = RunScenario(scenario, (dir / name).string(), nullptr);
    EXPECT_EQ(summary.status, RunStatus::kOk) << summary.message;
    return summary.json["teleop"];
  };
  const nlohmann::ordered_json off = run(false, "off"), wave = run(true, "wave");
  EXPECT_EQ(off["stability"]["stable"], 0);
  EXPECT_GT(off["stability"]["oscillation_percent"].get<double>(), 10.0);
  EXPECT_EQ(wave["stability"]["stable"], 1);
  EXPECT_LT(wave["stability"]["oscillation_percent"].get<double>(), 10.0);
  EXPECT_GT(wave["stability"]["tissue_force_mean_N"].get<double>(), 0.5);  // it does press
  EXPECT_EQ(wave["stability"]["left_tissue_ticks"], 0);
  EXPECT_GT(off["stability"]["left_tissue_ticks"].get<long>(), 0);  // the chatter leaves it
  EXPECT_EQ(wave["force_feedback"]["passivity_method"], "wave");
  EXPECT_GT(wave["force_feedback"]["master_observer_min_J"].get<double>(), -1e-3);
  EXPECT_GT(wave["force_feedback"]["slave_observer_min_J"].get<double>(), -1e-3);
  EXPECT_GT(wave["force_feedback"]["wave_compliance_max_m"].get<double>(), 0.0);
  EXPECT_GT(wave["force_feedback"]["passivity_dissipated_J"].get<double>(), 0.0);  // the damper
  EXPECT_EQ(off["force_feedback"]["passivity_dissipated_J"].get<double>(), 0.0);   // no layer
}

// The slave's compliance in the twin is the wave's: while the force holds, (F(t - 2T) - F(t))
// integrates to scale F T / b, T the one-way delay. At T = 2 ms a wave echoed one tick late
// would integrate five ticks for four: 1.25 times that.
TEST_F(Haptics, TheWaveCompliancePressesBackByTheDelayOverTheImpedance) {
  const fs::path dir = testing::FreshTestDir();
  const io::Scenario scenario =
      LoadScenario(kScenarios + "haptic_palpation.yaml",
                   {"snapshots.times_s=[]", "controllers[1].params.delay_s=0.002",
                    "controllers[1].params.force_feedback.scale=0.5",
                    "controllers[1].params.passivity={method: wave}"});
  const RunSummary summary = RunScenario(scenario, (dir / "out").string(), nullptr);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  std::ifstream in(dir / "out" / "log.csv");
  io::CsvReader csv(in, "log.csv");
  const int t = csv.RequireColumn("time_s"),
            compliance = csv.RequireColumn("wave_compliance_axial_m"),
            force = csv.RequireColumn("environment_axial_N");
  double compliance_sum = 0.0, force_sum = 0.0;
  int n = 0;
  while (csv.Next()) {
    if (csv.Number(t) < 4.5 || csv.Number(t) >= 5.5) continue;  // the hold
    compliance_sum += csv.Number(compliance);
    force_sum += csv.Number(force);
    ++n;
  }
  ASSERT_GT(n, 900);
  const double axial_b = 20.0;  // the default wave_impedance.axial_Ns_per_m
  const double expected_m = 0.5 * (force_sum / n) * 0.002 / axial_b;  // < 0: back, off the tissue
  EXPECT_LT(expected_m, -1e-5);
  EXPECT_NEAR(compliance_sum / n, expected_m, 0.05 * std::abs(expected_m));
}

TEST_F(Haptics, TheGravityCompensatedMasterStaysWhereTheHandLeavesIt) {
  const fs::path dir = testing::FreshTestDir();
  const auto drift_deg = [&](bool compensated) {
    std::ofstream(dir / "off.yaml")
        << "duration_s: 6\nmodel: " << kTeleopModel << "\n"
        << "hand: {kind: waypoints, release_s: 1.0, waypoints: [{time_s: 0, psi_deg: 30, "
           "theta_deg: 20, phi_deg: 10}]}\n"
        << "controllers:\n"
        << (compensated ? "  - builtin: gravity_compensation\n" : "")
        << "  - {builtin: fkm_monitor, params: {methods: [classic]}}\n"
        << "log_solve_time: false\n";
    const io::Scenario scenario = LoadScenario((dir / "off.yaml").string());
    const RunSummary summary =
        RunScenario(scenario, (dir / (compensated ? "on" : "off")).string(), nullptr);
    EXPECT_EQ(summary.status, RunStatus::kOk) << summary.message;
    // The platform's turn from the release (t = 1 s) to the end, from the log's ground truth.
    std::ifstream in(dir / (compensated ? "on" : "off") / "log.csv");
    io::CsvReader csv(in, "log.csv");
    const int t = csv.RequireColumn("time_s"), w = csv.RequireColumn("gt_qw"),
              x = csv.RequireColumn("gt_qx"), y = csv.RequireColumn("gt_qy"),
              z = csv.RequireColumn("gt_qz");
    Eigen::Quaterniond at_release = Eigen::Quaterniond::Identity(), last = at_release;
    bool released = false;
    while (csv.Next()) {
      last = Eigen::Quaterniond(csv.Number(w), csv.Number(x), csv.Number(y), csv.Number(z));
      if (!released && csv.Number(t) >= 1.0) {
        at_release = last;
        released = true;
      }
    }
    EXPECT_TRUE(released);
    return at_release.angularDistance(last) * 180.0 / M_PI;
  };
  const double held = drift_deg(true), fallen = drift_deg(false);
  EXPECT_LE(held, 0.1) << "hands off for 5 s";
  EXPECT_GT(fallen, 1.0) << "without compensation the handle falls (the test can tell)";
  std::printf("hands off 5 s in the twin: %.2e deg with gravity compensation, %.1f deg without\n",
              held, fallen);
}

// The operator's hand as an impedance (hand.operator): held still on the gravity-compensated
// master, the grip stays where the hand holds it (the compensation leaves the hand's mass out
// and the operator carries its weight: counted twice it would lift the grip by m g / k, 4.9 mm
// for the firm hand); on the passive master the hand's work less the model's energy change is
// dissipated (>= 0); the wrench is logged and the preset named in the summary.
TEST_F(Haptics, TheOperatorsHandIsAnImpedanceWhoseWeightTheOperatorCarries) {
  const fs::path dir = testing::FreshTestDir();
  std::ofstream(dir / "still.yaml")
      << "duration_s: 2\nmodel: " << kTeleopModel << "\n"
      << "hand: {kind: waypoints, operator: firm, waypoints: [{time_s: 0, psi_deg: 20, "
         "theta_deg: 15, phi_deg: 0}]}\n"
      << "controllers:\n  - builtin: gravity_compensation\n"
      << "  - {builtin: fkm_monitor, params: {methods: [classic]}}\nlog_solve_time: false\n";
  const RunSummary still =
      RunScenario(LoadScenario((dir / "still.yaml").string()), (dir / "still").string(), nullptr);
  ASSERT_EQ(still.status, RunStatus::kOk) << still.message;
  EXPECT_EQ(still.json["hand_port"]["operator"]["preset"], "firm");
  std::ifstream in(dir / "still" / "log.csv");
  io::CsvReader csv(in, "log.csv");
  const int fz = csv.RequireColumn("hand_force_z_N"), fx = csv.RequireColumn("hand_force_x_N");
  double worst_N = 0.0;
  while (csv.Next())
    worst_N = std::max({worst_N, std::abs(csv.Number(fz)), std::abs(csv.Number(fx))});
  // The spring's force is its deflection: < 0.5 mm at 500 N/m.
  EXPECT_LT(worst_N, 0.25) << "the grip is pushed off the hand";

  io::Scenario passive = LoadScenario(kScenarios + "default.yaml");
  passive.snapshots.times_s.clear();
  passive.duration_s = 3.0;
  passive.hand_operator = kin::OperatorImpedance::Preset("relaxed");
  passive.hand_operator_name = "relaxed";
  const RunSummary moved = RunScenario(passive, (dir / "passive").string(), nullptr);
  ASSERT_EQ(moved.status, RunStatus::kOk) << moved.message;
  const nlohmann::ordered_json& h = moved.json["hand_port"];
  const double dissipated_J = h["work_J"].get<double>() - h["model_energy_change_J"].get<double>();
  EXPECT_GT(h["work_in_J"].get<double>(), 1e-3);
  EXPECT_GT(dissipated_J, 0.0);
  EXPECT_LT(dissipated_J, h["work_in_J"].get<double>() + 1e-9);
  RecordProperty("relaxed_passive_dissipated_mJ", testing::Scientific(1e3 * dissipated_J));

  const auto error_of = [&](const std::string& operator_value) {
    std::ofstream(dir / "bad.yaml")
        << "duration_s: 1\nmodel: " << kTeleopModel
        << "\nhand: {kind: random, seed: 1, segment_s: 1, operator: " << operator_value << "}\n";
    try {
      LoadScenario((dir / "bad.yaml").string());
      return std::string();
    } catch (const io::InputError& error) {
      return std::string(error.what());
    }
  };
  EXPECT_NE(error_of("gentle").find(
                "hand.operator: 'gentle' is not an operator preset (relaxed, firm, tense)"),
            std::string::npos)
      << error_of("gentle");
  EXPECT_NE(error_of("{stiffness_N_per_m: -3}").find("hand.operator.stiffness_N_per_m"),
            std::string::npos)
      << error_of("{stiffness_N_per_m: -3}");
  EXPECT_NE(error_of("{preset: tense, grip: 3}").find("hand.operator.grip: unknown key"),
            std::string::npos)
      << error_of("{preset: tense, grip: 3}");
  std::ofstream(dir / "custom.yaml")
      << "duration_s: 1\nmodel: " << kTeleopModel
      << "\nhand: {kind: random, seed: 1, segment_s: 1, operator: {preset: tense, mass_kg: 0.5}}\n";
  const io::Scenario custom = LoadScenario((dir / "custom.yaml").string());
  EXPECT_EQ(custom.hand_operator_name, "custom");
  ASSERT_TRUE(custom.hand_operator.has_value());
  EXPECT_EQ(custom.hand_operator->mass_kg, 0.5);
  EXPECT_EQ(custom.hand_operator->stiffness_N_per_m, 1200.0);
}

// dVRK's behaviours: the motors hold the handle's orientation through a clutch (here the
// hand lets go as the clutch goes down and nothing compensates gravity: without the hold
// the handle falls), the alignment check refuses to engage a misaligned handle, and the
// insertion floor.
TEST_F(Haptics, ClutchHoldAlignmentAndInsertionFloor) {
  const fs::path dir = testing::FreshTestDir();
  const auto run = [&](const std::string& hand, const std::string& teleop) {
    std::ofstream(dir / "dvrk.yaml")
        << "duration_s: 2\nmodel: " << kTeleopModel << "\nhand: " << hand << "\n"
        << "controllers: [{builtin: teleop, params: " << teleop << "}]\nlog_solve_time: false\n";
    const io::Scenario scenario = LoadScenario((dir / "dvrk.yaml").string());
    const RunSummary summary = RunScenario(scenario, (dir / "out").string(), nullptr);
    EXPECT_EQ(summary.status, RunStatus::kOk) << summary.message;
    fs::remove_all(dir / "out");
    return summary.json["teleop"];
  };
  const std::string tilted =
      "{kind: waypoints, release_s: 0.5, waypoints: [{time_s: 0, psi_deg: 30, theta_deg: 20, "
      "phi_deg: 10}]}";
  const std::string clutch = "method: classic, clutch_s: [[0.5, 1.5]]";
  const double fallen =
      run(tilted, "{" + clutch + "}")["clutch_offset_change_max_deg"].get<double>();
  const double held =
      run(tilted,
          "{" + clutch + ", clutch_hold: {stiffness_Nm_per_rad: 2, damping_Nms_per_rad: 0.05}}")
          ["clutch_offset_change_max_deg"]
              .get<double>();
  EXPECT_GT(fallen, 5.0);
  EXPECT_LT(held, 0.2 * fallen);
  std::printf(
      "clutch 1 s, hand off, no gravity compensation: the handle-to-instrument offset "
      "changes %.2f deg, %.2f deg with the motors holding it\n",
      fallen, held);
  // Alignment: a handle 20 deg off home is refused at 5 deg and accepted at 30 deg.
  const std::string off_home =
      "{kind: waypoints, waypoints: [{time_s: 0, psi_deg: 0, theta_deg: 20, phi_deg: 0}]}";
  const nlohmann::ordered_json refused = run(off_home, "{method: classic, alignment_deg: 5}");
  EXPECT_EQ(refused["engagements"], 0);
  EXPECT_EQ(refused["alignment_refused_ticks"], 2000);
  EXPECT_EQ(run(off_home, "{method: classic, alignment_deg: 30}")["engagements"], 1);
  // Insertion floor: the slave starts at 5 cm; a 9 cm floor lifts every target.
  const nlohmann::ordered_json floored =
      run(off_home, "{method: classic, insertion_floor_m: 0.09, start_insertion_m: 0.05}");
  EXPECT_GT(floored["insertion_floored_ticks"].get<long>(), 1900);
}

TEST_F(Haptics, BadHapticInputIsRefusedNamingTheKey) {
  const fs::path dir = testing::FreshTestDir();
  const auto error_of = [&](const std::string& model, const std::string& extra,
                            const std::string& teleop) {
    std::ofstream(dir / "bad.yaml")
        << "duration_s: 1\nmodel: " << model << "\nhand: {kind: random, seed: 1, segment_s: 1}\n"
        << extra << "controllers: [{builtin: teleop, params: " << teleop << "}]\n";
    try {
      const io::Scenario scenario = LoadScenario((dir / "bad.yaml").string());
      RunScenario(scenario, (dir / "out").string(), nullptr);
      return std::string();
    } catch (const io::InputError& error) {
      return std::string(error.what());
    }
  };
  const std::string master_only = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";
  const struct {
    std::string model, extra, teleop, expected;
  } cases[] = {
      {kTeleopModel, "tissue: {stiffness_N_per_m: -5}\n", "{}",
       "tissue.stiffness_N_per_m: must be"},
      {kTeleopModel, "tissue: {stiffness_N_per_m: .nan}\n", "{}", "tissue.stiffness_N_per_m"},
      {kTeleopModel, "tissue: {damping_Ns_per_m: -1}\n", "{}", "tissue.damping_Ns_per_m"},
      {master_only, "tissue: {stiffness_N_per_m: 500}\n", "{}", "the model has no tissue"},
      {kTeleopModel, "", "{delay_s: -0.01}", "delay_s: must be a number in [0, 1] s"},
      {kTeleopModel, "", "{delay_s: .inf}", "delay_s"},
      {kTeleopModel, "", "{force_feedback: {source: magic}}", "force_feedback.source: unknown"},
      {kTeleopModel, "", "{force_feedback: {scale: -1}}", "force_feedback.scale"},
      {kTeleopModel, "", "{force_feedback: {}, passivity: {max_damping: 0}}",
       "passivity.max_damping"},
      {kTeleopModel, "", "{passivity: {enabled: true}}", "passivity: guards the force feedback"},
      {kTeleopModel, "", "{force_feedback: {scale: 0}, passivity: {}}",
       "passivity: needs a force_feedback scale"},
      {kTeleopModel, "", "{force_feedback: {}, passivity: {method: waves}}",
       "passivity.method: unknown method 'waves'"},
      {kTeleopModel, "", "{force_feedback: {}, passivity: {wave_impedance: {axial_Ns_per_m: 0}}}",
       "passivity.wave_impedance.axial_Ns_per_m: must be a number in (0, 100000) N s/m"},
      {kTeleopModel, "",
       "{force_feedback: {}, passivity: {wave_impedance: {rotation_Nms_per_rad: .nan}}}",
       "passivity.wave_impedance.rotation_Nms_per_rad"},
      {kTeleopModel, "", "{force_feedback: {}, passivity: {wave_force_filter_hz: -1}}",
       "passivity.wave_force_filter_hz"},
      {kTeleopModel, "hand_release: 1\n", "{}", "hand_release: unknown key"},
      {kTeleopModel, "", "{follow_error_deg: -2}",
       "follow_error_deg: must be an angle in (0, 180] deg"},
      {kTeleopModel, "", "{stability_window_s: [[2, 1]]}", "stability_window_s"},
      {kTeleopModel, "", "{command_filter_hz: -3}", "command_filter_hz"},
      {kTeleopModel, "", "{alignment_deg: 0}", "alignment_deg: must be an angle in (0, 180] deg"},
      {kTeleopModel, "", "{alignment_rad: 4}",
       "alignment_rad: must be an angle in (0, 3.14159] rad"},
      {kTeleopModel, "", "{start_insertion_m: -1}",
       "start_insertion_m: must be a number in [0, 0.2] m (the slave's insertion range)"},
      {kTeleopModel, "", "{insertion_scale: 1e6}", "insertion_scale: must be a number in (0, 100]"},
      {kTeleopModel, "", "{max_joint_speed_rad_s: 0}", "max_joint_speed_rad_s: must be a number"},
      {kTeleopModel, "", "{singularity_margin_deg: 60}",
       "singularity_margin_deg: must be an angle in [0, 45] deg"},
      {kTeleopModel, "", "{grip_offset_deg: 270}",
       "grip_offset_deg: must be an angle in [-180, 180] deg"},
      {kTeleopModel, "", "{insertion_floor_m: -0.1}", "insertion_floor_m"},
      {kTeleopModel, "", "{clutch_hold: {stiffness_Nm_per_rad: -1}}",
       "clutch_hold.stiffness_Nm_per_rad"},
  };
  for (const auto& c : cases) {
    const std::string error = error_of(c.model, c.extra, c.teleop);
    EXPECT_NE(error.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in '" << error << "'";
  }
}

}  // namespace
}  // namespace spmtwin::sim
