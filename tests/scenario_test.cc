// Scenarios: a short simulated run in which every forward model tracks the simulated
// ground truth, the outputs a run leaves, and the errors of bad scenario files.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/as_built_file.h"
#include "io/csv_table.h"
#include "io/geometry_file.h"
#include "io/input_error.h"
#include "sim/mjcf/master_mjcf.h"
#include "sim/runner/scenario_runner.h"
#include "sim/runner/scenario_seed.h"
#include "tests/mujoco_fixture.h"
#include "tests/test_support.h"

namespace spmtwin::sim {
namespace {

namespace fs = std::filesystem;
using io::Scenario;

class ScenarioRun : public testing::MujocoTest {};
const std::string kModel = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";

std::string Write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

std::string ShortScenario(const std::string& extra = "") {
  return "name: short\nduration_s: 2\nmodel: " + kModel + "\n" +
         "hand: {kind: random, seed: 3, segment_s: 1.0}\n" + extra;
}

TEST_F(ScenarioRun, EveryMethodTracksTheGroundTruth) {
  const fs::path dir = testing::FreshTestDir();
  const Scenario scenario = LoadScenario(Write(dir, "short.yaml", ShortScenario()));
  const RunSummary summary = RunScenario(scenario, (dir / "out").string(), nullptr);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  EXPECT_EQ(summary.ticks, 2000);
  EXPECT_EQ(summary.steps, 4000);  // 0.5 ms physics, 1 kHz control
  const std::vector<MethodFigures> methods = MethodFiguresOf(summary.json);
  ASSERT_EQ(methods.size(), 4u);  // every method: classic, improved, serial, fused
  for (const MethodFigures& m : methods) {
    EXPECT_LE(m.max_error_rad, 1e-5) << m.method;
    EXPECT_EQ(m.failures, 0) << m.method;
  }
  EXPECT_LE(summary.json["closure_residual"]["max_rad"].get<double>(), 1e-5);

  // log.csv: one row per tick with every method's columns; summary.json says the same.
  std::ifstream log(dir / "out" / "log.csv");
  io::CsvReader csv(log, "log.csv");
  for (const char* column :
       {"time_s", "gt_qw", "classic_qx", "classic_error_rad", "classic_status", "improved_solve_ns",
        "serial_qz", "classic_fell_back", "closure_residual_rad"}) {
    EXPECT_GE(csv.Column(column), 0) << column;
  }
  int rows = 0;
  double worst = 0.0;
  while (csv.Next()) {
    ++rows;
    EXPECT_EQ(csv.Text(csv.RequireColumn("serial_status")), "ok");
    worst = std::max(worst, csv.Number(csv.RequireColumn("serial_error_rad")));
  }
  EXPECT_EQ(rows, 2000);
  EXPECT_DOUBLE_EQ(worst, methods[2].max_error_rad);
  std::ifstream json_file(dir / "out" / "summary.json");
  const nlohmann::json json = nlohmann::json::parse(json_file);
  EXPECT_EQ(json["status"], "ok");
  EXPECT_DOUBLE_EQ(json["methods"]["serial"]["max_error_rad"].get<double>(), worst);
  EXPECT_GT(json["sim_seconds_per_wall_second"].get<double>(), 0.0);
  // The whole run (loading, the wait for images) is slower than its physics loop alone.
  EXPECT_GT(json["run_sim_seconds_per_wall_second"].get<double>(), 0.0);
  EXPECT_LT(json["run_sim_seconds_per_wall_second"].get<double>(),
            json["sim_seconds_per_wall_second"].get<double>());
  EXPECT_GE(json["render_wait_s"].get<double>(), 0.0);
}

TEST_F(ScenarioRun, SnapshotsAreWrittenAtTheirTimes) {
  const fs::path dir = testing::FreshTestDir();
  const Scenario scenario = LoadScenario(
      Write(dir, "shots.yaml",
            ShortScenario(
                "snapshots: {times_s: [0, 2], cameras: [front, top], width: 320, height: 240}\n")));
  const RunSummary summary = RunScenario(scenario, (dir / "out").string(), nullptr);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  const std::vector<std::string> expected{
      "snapshot_front_t000.000s.png", "snapshot_top_t000.000s.png", "snapshot_front_t002.000s.png",
      "snapshot_top_t002.000s.png"};
  EXPECT_EQ(summary.json["snapshots"]["files"].get<std::vector<std::string>>(), expected);
  EXPECT_EQ(summary.json["snapshots"]["quality"], "normal");
  for (const std::string& file : expected)
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / file)) << file;
  EXPECT_GT(summary.json["snapshots"]["median_ms"].get<double>(), 0.0);
}

TEST_F(ScenarioRun, DivergenceStopsTheRunAndKeepsTheLog) {
  // Closures stiffer than the step can integrate (MuJoCo's refsafe guard off): the run
  // blows up. The summary must say so and the log must keep the ticks before.
  const fs::path dir = testing::FreshTestDir();
  std::string xml = testing::ReadFile(kModel);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"<flag contact=\"disable\"/>",
                                            "<flag contact=\"disable\" refsafe=\"disable\"/>"},
        {"solref=\"0.001 1\"", "solref=\"0.0001 1\""}}) {
    for (std::size_t at = xml.find(from); at != std::string::npos; at = xml.find(from, at))
      xml.replace(at, from.size(), to);
  }
  const std::string unstable = Write(dir, "unstable.xml", xml);
  std::string text = ShortScenario();
  text.replace(text.find(kModel), kModel.size(), unstable);
  ExpectMujocoMessages();  // the warning that stops the run
  const Scenario scenario = LoadScenario(Write(dir, "bad.yaml", text));
  const RunSummary summary = RunScenario(scenario, (dir / "out").string(), nullptr);
  EXPECT_EQ(summary.status, RunStatus::kDiverged);
  EXPECT_EQ(summary.reason, FailureReason::kMujocoWarning);
  EXPECT_NE(summary.message.find("MuJoCo warning"), std::string::npos) << summary.message;
  std::ifstream json_file(dir / "out" / "summary.json");
  const nlohmann::json json = nlohmann::json::parse(json_file);
  EXPECT_EQ(json["status"], "diverged");
  EXPECT_EQ(json["reason"], "mujoco_warning");
  std::ifstream log(dir / "out" / "log.csv");
  io::CsvReader csv(log, "log.csv");
  int rows = 0;
  while (csv.Next()) ++rows;
  EXPECT_EQ(rows, summary.ticks);
  EXPECT_LT(summary.ticks, 2000);
}

// The message of LoadScenario on `text` ("" when accepted).
std::string ErrorOf(const std::string& text) {
  const fs::path dir = testing::FreshTestDir();
  try {
    LoadScenario(Write(dir, "scenario.yaml", text));
    return "";
  } catch (const io::InputError& error) {
    return error.what();
  }
}

TEST_F(ScenarioRun, TheRenderQualityIsReadAndNormalByDefault) {
  const fs::path dir = testing::FreshTestDir();
  EXPECT_EQ(LoadScenario(Write(dir, "plain.yaml", ShortScenario())).render_quality,
            render::RenderQuality::kNormal);
  for (const auto quality : {render::RenderQuality::kDraft, render::RenderQuality::kNormal,
                             render::RenderQuality::kHigh}) {
    const std::string text =
        ShortScenario(fmt::format("render: {{quality: {}}}\n", render::ToString(quality)));
    EXPECT_EQ(LoadScenario(Write(dir, "q.yaml", text)).render_quality, quality);
  }
}

TEST_F(ScenarioRun, BadFilesGiveClearErrors) {
  struct Case {
    std::string text, expected;
  } cases[] = {
      {ShortScenario("colour: red\n"), "scenario.yaml:5:1: colour: unknown key"},
      {ShortScenario("control_rate_hz: fast\n"),
       "control_rate_hz: expected a finite number (sign, digits, point, exponent), got 'fast'"},
      {ShortScenario("control_rate_hz: 5000\n"),
       "control_rate_hz: must be positive and at most 1 / physics_timestep_s = 2000 Hz"},
      {"duration_s: 2\nmodel: /nonexistent/master.xml\nhand: {kind: random, seed: 1, segment_s: "
       "1}\n",
       "scenario.yaml:2:8: model: no such file: /nonexistent/master.xml"},
      {ShortScenario(
           "controllers: [{builtin: fkm_monitor, params: {methods: [classic, fastest]}}]\n"),
       "controllers[0].params.methods: unknown method 'fastest' (classic, improved, serial, "
       "fused)"},
      {ShortScenario(
           "controllers: [{builtin: fkm_monitor, params: {methods: [serial, serial]}}]\n"),
       "controllers[0].params.methods: 'serial' is listed twice"},
      {ShortScenario("controllers: [{builtin: fkm_monitor, params: {method: serial}}]\n"),
       "controllers[0].params.method: unknown key (known here: classic_tracking, "
       "fused_covariance, fused_joints, methods, phi_min_theta_deg, phi_reference)"},
      {ShortScenario("controllers: [{builtin: kalman}]\n"),
       "controllers[0].builtin: unknown controller 'kalman' (built-in: fkm_monitor, teleop"},
      {ShortScenario("controllers: [{builtin: fkm_monitor, plugin: x.so}]\n"),
       "controllers[0]: give exactly one of"},
      {ShortScenario("controllers: []\n"), "controllers: expected a list of controllers"},
      {ShortScenario("methods: [classic]\n"), "methods: is now a controller's parameter"},
      {ShortScenario("snapshots: {times_s: [0], cameras: [fisheye]}\n"),
       "snapshots.cameras: the model has no camera 'fisheye'"},
      {"duration_s: 2\nmodel: " + kModel + "\nhand: {kind: spiral}\n",
       "hand.kind: unknown hand kind 'spiral'"},
      {"duration_s: 2\nmodel: " + kModel + "\nhand: {kind: random, seed: 1}\n",
       "hand: missing key 'segment_s'"},
      {"duration_s: 2\nmodel: " + kModel +
           "\nhand: {kind: random, seed: 1, segment_s: 1, speed: 2}\n",
       "hand.speed: unknown key"},
      {"duration_s: 2\nmodel: " + kModel +
           "\nhand:\n  kind: waypoints\n  waypoints:\n    - {time_s: 0, psi_deg: 0, theta_deg: 0, "
           "phi_deg: 0}\n    - {time_s: 1, psi_deg: -90, theta_deg: 70, phi_deg: 90}\n",
       "hand: the master cannot follow the hand at t ="},
      {"duration_s: 2\nmodel: " + kModel +
           "\nhand:\n  kind: waypoints\n  waypoints:\n    - {time_s: 1, q: [1, 0, 0, 0]}\n    - "
           "{time_s: 0.5, q: [1, 0, 0, 0]}\n",
       "hand.waypoints[2].time_s: waypoint times must increase"},
      {"duration_s: 2\nmodel: " + kModel + "\nhand: {kind: csv, file: missing.csv}\n",
       "hand.file: no such file"},
      {ShortScenario("snapshots: {times_s: [0, 3]}\n"),
       "snapshots.times_s: 3 s is outside [0, duration_s]"},
      {ShortScenario("snapshots: {times_s: [0], width: 5000}\n"),
       "snapshots.width: must be an integer in [16, 1280] px"},
      {ShortScenario("render: {quality: ultra}\n"),
       "render.quality: unknown quality 'ultra': expected draft, normal or high"},
      {ShortScenario("render: {quality: [draft]}\n"), "render.quality: "},
      {ShortScenario("render: {shadows: true}\n"), "render.shadows: unknown key"},
      {"model: " + kModel + "\nhand: {kind: random, seed: 1, segment_s: 1}\n",
       "missing key 'duration_s'"},
      {"duration_s: [2\n", "not valid YAML"},
      {ShortScenario("device: {model: master}\n"),
       "model: give a `model` file or a `device` section, not both"},
      {"duration_s: 2\ndevice: {model: slave}\nhand: {kind: random, seed: 1, segment_s: 1}\n",
       "device.model: unknown model 'slave' (master or master_pinned)"},
      {"duration_s: 2\ndevice: {model: master, pin_stiffness_Nm_per_rad: 100}\nhand: {kind: "
       "random, seed: 1, "
       "segment_s: 1}\n",
       "device.pin_stiffness_Nm_per_rad: the pin seals Z5A in the master_pinned model only"},
      {"duration_s: 2\ndevice: {tolerances: {link_angle_std_deg: 3}}\nhand: {kind: random, seed: "
       "1, segment_s: 1}\n",
       "device.tolerances.link_angle_std_deg: must be an angle in [0, 1] deg"},
      {"duration_s: 2\ndevice: {tolerances: {axis_offset_std: 1e-5}}\nhand: {kind: random, seed: "
       "1, segment_s: 1}\n",
       "device.tolerances.axis_offset_std: unknown key"},
      {"duration_s: 2\ndevice: {as_built: none.yaml}\nhand: {kind: random, seed: 1, segment_s: "
       "1}\n",
       "device.as_built: no such file"},
      {ShortScenario("sensors: {passive: {harmonic_deg: 9}}\n"),
       "sensors.passive.harmonic_deg: must be an angle in [0, 5] deg"},
      {ShortScenario("sensors: {base: {backlash_deg: -0.1}}\n"),
       "sensors.base.backlash_deg: must be an angle in [0, 5] deg"},
      {ShortScenario("controllers: [{builtin: fkm_monitor, params: {phi_reference: paper}}]\n"),
       "controllers[0].params.phi_reference: expected truth"},
      {ShortScenario("controllers: [{builtin: fkm_monitor, params: {phi_min_theta_deg: 95}}]\n"),
       "controllers[0].params.phi_min_theta_deg: must be in [0, 90] deg"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(c.text);
    EXPECT_NE(error.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in '" << error << "'";
  }
  try {
    LoadScenario("/nonexistent/scenario.yaml");
    ADD_FAILURE() << "no error for a missing scenario";
  } catch (const io::InputError& error) {
    EXPECT_STREQ(error.what(), "/nonexistent/scenario.yaml: no such file");
  }
}

// A model file made from another geometry than the scenario's is refused (it used to run,
// with status ok and 0.32 rad errors): the solvers would assume a device the model is not.
TEST_F(ScenarioRun, AModelOfAnotherGeometryIsRefused) {
  // Outside the test's folder, which ErrorOf empties.
  const fs::path other = fs::path(::testing::TempDir()) /
                         ("spmtwin_other_geometry_" + std::to_string(getpid()) + ".yaml");
  std::string geometry =
      testing::ReadFile(std::string(SPMTWIN_SOURCE_DIR) + "/models/master_default.yaml");
  geometry.replace(geometry.find("alpha_deg: 40"), 13, "alpha_deg: 45");
  std::ofstream(other) << geometry;
  const std::string error = ErrorOf(ShortScenario("geometry: " + other.string() + "\n"));
  fs::remove(other);
  EXPECT_NE(
      error.find("model: " + kModel + " was generated from another geometry than the scenario's"),
      std::string::npos)
      << error;
  EXPECT_NE(error.find("spmtwin model master --geometry"), std::string::npos) << error;
  // A model of that geometry, and the same geometry written in rad instead of deg: the same.
  std::ofstream(other) << geometry;
  const std::string model45 =
      (fs::path(::testing::TempDir()) / ("spmtwin_model45_" + std::to_string(getpid()) + ".xml"))
          .string();
  std::ofstream(model45) << mjcf::MasterMjcf(io::LoadMasterGeometry(other.string()));
  std::string in_rad = geometry;
  in_rad.replace(in_rad.find("alpha_deg: 45"), 13, "alpha_rad: 0.7853981634");  // 10 digits
  std::ofstream(other) << in_rad;
  std::string text = ShortScenario("geometry: " + other.string() + "\n");
  text.replace(text.find(kModel), kModel.size(), model45);
  EXPECT_EQ(ErrorOf(text), "");
  fs::remove(other);
  fs::remove(model45);
}

// A model file of a device as built is refused: the twin poses a model file as the nominal
// device, which would open its loops and mis-calibrate it.
TEST_F(ScenarioRun, AnAsBuiltModelFileIsRefused) {
  const fs::path file =
      fs::path(::testing::TempDir()) / ("spmtwin_as_built_" + std::to_string(getpid()) + ".xml");
  std::ofstream(file) << mjcf::MasterMjcf(
      io::LoadAsBuiltDevice(std::string(SPMTWIN_SOURCE_DIR) + "/models/as_built/example.yaml",
                            kin::MasterGeometry::Default()));
  std::string text = ShortScenario();
  text.replace(text.find(kModel), kModel.size(), file.string());
  const std::string error = ErrorOf(text);
  fs::remove(file);
  EXPECT_NE(error.find("is the model of a device as built"), std::string::npos) << error;
  EXPECT_NE(error.find("device: {as_built: FILE}"), std::string::npos) << error;
}

// The device as built is simulated, the solvers keep the nominal geometry: their errors are
// the device's, not the solvers'.
TEST_F(ScenarioRun, ADeviceAsBuiltIsSimulatedWhileTheSolversKeepTheNominalGeometry) {
  const fs::path dir = testing::FreshTestDir();
  const std::string hand = "hand: {kind: random, seed: 3, segment_s: 1.0}\n";
  const std::string as_built = std::string(SPMTWIN_SOURCE_DIR) + "/models/as_built/example.yaml";
  const auto max_error = [&](const std::string& device, const std::string& name) {
    const Scenario scenario =
        LoadScenario(Write(dir, name + ".yaml", "duration_s: 2\n" + device + hand));
    const RunSummary summary = RunScenario(scenario, (dir / name).string(), nullptr);
    EXPECT_EQ(summary.status, RunStatus::kOk) << summary.message;
    EXPECT_LE(summary.json["closure_residual"]["max_m"].get<double>(), 1e-4) << name;
    double worst = 0.0;
    for (const MethodFigures& m : MethodFiguresOf(summary.json))
      worst = std::max(worst, m.max_error_rad);
    return worst;
  };
  EXPECT_LE(max_error("device: {model: master}\n", "nominal"), 1e-5);
  EXPECT_GE(max_error("device: {as_built: " + as_built + "}\n", "as_built"), 5e-4);
  // A device drawn from tolerances: another per seed, the same for the same seed.
  const Scenario drawn = LoadScenario(Write(dir, "drawn.yaml",
                                            "duration_s: 2\ndevice: {tolerances: "
                                            "{link_angle_std_deg: 0.1}}\n" +
                                                hand));
  EXPECT_EQ(drawn.device.Errors().B.alpha_rad, WithSeed(drawn, 1).device.Errors().B.alpha_rad);
  EXPECT_NE(drawn.device.Errors().B.alpha_rad, WithSeed(drawn, 2).device.Errors().B.alpha_rad);
  // The device held, the trial drawn: the same as-built errors and sensors' device seed for
  // every seed, another noise seed.
  const Scenario held = WithSeed(drawn, 2, SeedDraws::kTrial);
  EXPECT_EQ(held.device.Errors().B.alpha_rad, drawn.device.Errors().B.alpha_rad);
  EXPECT_EQ(held.sensors.DeviceSeed(), drawn.sensors.DeviceSeed());
  EXPECT_EQ(held.sensors.seed, 2u);
  // A device seed in the file draws the sensors' device part too, apart from their seed.
  const Scenario seeded = LoadScenario(Write(dir, "seeded.yaml",
                                             "duration_s: 2\nsensors: {preset: realistic, seed: "
                                             "4}\ndevice: {seed: 9, tolerances: "
                                             "{link_angle_std_deg: 0.1}}\n" +
                                                 hand));
  EXPECT_EQ(seeded.sensors.seed, 4u);
  EXPECT_EQ(seeded.sensors.DeviceSeed(), 9u);
  EXPECT_EQ(WithSeed(seeded, 5).sensors.DeviceSeed(), 5u);  // both drawn again
  EXPECT_EQ(WithSeed(seeded, 5, SeedDraws::kTrial).sensors.DeviceSeed(), 9u);
  EXPECT_EQ(WithSeed(seeded, 5, SeedDraws::kTrial).device.seed, 9u);
}

// phi against zero (the paper's pinned measure) is the computed phi itself; the cut in
// theta decides which ticks count.
TEST_F(ScenarioRun, PhiAgainstZeroIsThePhiItselfOverTheTicksTheCutKeeps) {
  const fs::path dir = testing::FreshTestDir();
  const auto summary_of = [&](const std::string& params, const std::string& name) {
    const Scenario scenario = LoadScenario(
        Write(dir, name + ".yaml",
              ShortScenario("controllers: [{builtin: fkm_monitor, params: " + params + "}]\n")));
    const RunSummary summary = RunScenario(scenario, (dir / name).string(), nullptr);
    EXPECT_EQ(summary.status, RunStatus::kOk) << summary.message;
    return summary.json;
  };
  const nlohmann::json truth = summary_of("{}", "truth");
  const nlohmann::json zero = summary_of("{phi_reference: zero, phi_min_theta_deg: 15}", "zero");
  const nlohmann::json all = summary_of("{phi_min_theta_deg: 0}", "all");
  EXPECT_EQ(truth["phi"]["reference"], "truth");
  EXPECT_EQ(zero["phi"]["reference"], "zero");
  // Exact sensors: every method's phi is the truth's to 1e-5 rad.
  EXPECT_LT(std::abs(truth["methods"]["serial"]["phi_error_mean_rad"].get<double>()), 1e-5);
  EXPECT_NEAR(zero["methods"]["serial"]["phi_error_mean_rad"].get<double>(),
              zero["phi"]["truth_mean_rad"].get<double>(), 1e-5);
  EXPECT_GT(std::abs(zero["phi"]["truth_mean_rad"].get<double>()),
            1e-3);  // the hand's phi is not 0
  // The cut: 0 counts every tick, 15 deg fewer than the default 5 deg.
  EXPECT_EQ(all["methods"]["classic"]["phi_ticks"].get<long>(), 2000);
  EXPECT_LT(zero["methods"]["classic"]["phi_ticks"].get<long>(),
            truth["methods"]["classic"]["phi_ticks"].get<long>());
  EXPECT_LT(truth["methods"]["classic"]["phi_ticks"].get<long>(), 2000);
  // The figures for every cut beside the one chosen: the chosen one's are the headline's, and
  // a higher cut counts fewer ticks.
  const nlohmann::json& by_cut = zero["methods"]["serial"]["phi_error_by_min_theta_deg"];
  EXPECT_EQ(by_cut["15"]["ticks"], zero["methods"]["serial"]["phi_ticks"]);
  EXPECT_DOUBLE_EQ(by_cut["15"]["mean_deg"].get<double>(),
                   zero["methods"]["serial"]["phi_error_mean_deg"].get<double>());
  EXPECT_DOUBLE_EQ(by_cut["15"]["std_deg"].get<double>(),
                   zero["methods"]["serial"]["phi_error_std_deg"].get<double>());
  EXPECT_EQ(by_cut["0"]["ticks"], 2000);
  long previous = 2001;
  for (const char* cut : {"0", "1", "2", "5", "10", "15", "20"}) {
    const long ticks = by_cut[cut]["ticks"].get<long>();
    EXPECT_LE(ticks, previous) << cut;
    previous = ticks;
  }
  EXPECT_LT(by_cut["20"]["ticks"].get<long>(), by_cut["0"]["ticks"].get<long>());
}

TEST_F(ScenarioRun, ShippedScenariosLoad) {
  int count = 0;
  for (const auto& entry :
       fs::directory_iterator(fs::path(SPMTWIN_SOURCE_DIR) / "sim" / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadScenario(entry.path().string())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 3);
}

// A scenario that the file check passes but the twin cannot build (here: a camera the model
// lacks) fails before the first tick when run without LoadScenario's check.
TEST_F(ScenarioRun, WhatCannotBeBuiltStopsBeforeTheFirstTick) {
  const fs::path dir = testing::FreshTestDir();
  const Scenario scenario = io::LoadScenarioFile(
      Write(dir, "cam.yaml", ShortScenario("snapshots: {times_s: [0], cameras: [fisheye]}\n")));
  const RunSummary summary = RunScenario(scenario, (dir / "out").string(), nullptr);
  EXPECT_EQ(summary.status, RunStatus::kError);
  EXPECT_EQ(summary.reason, FailureReason::kBadInput);
  EXPECT_NE(summary.message.find("the model has no camera 'fisheye'"), std::string::npos)
      << summary.message;
  EXPECT_EQ(summary.ticks, 0);
  std::ifstream json_file(dir / "out" / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(json_file)["reason"], "bad_input");
}

TEST_F(ScenarioRun, HandFromCsvAndWaypoints) {
  const fs::path dir = testing::FreshTestDir();
  std::string samples = "time_s,qw,qx,qy,qz\n";
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.01 * i, half = 0.5 * 0.3 * std::sin(3.0 * t);
    samples += std::to_string(t) + "," + std::to_string(std::cos(half)) + "," +
               std::to_string(std::sin(half)) + ",0,0\n";
  }
  Write(dir, "hand.csv", samples);
  const Scenario from_csv = LoadScenario(
      Write(dir, "csv.yaml",
            "duration_s: 1\nmodel: " + kModel + "\nhand: {kind: csv, file: hand.csv}\n"));
  EXPECT_NEAR(from_csv.hand.At(0.5).angularDistance(Eigen::Quaterniond(
                  Eigen::AngleAxisd(0.3 * std::sin(1.5), Eigen::Vector3d::UnitX()))),
              0.0, 1e-5);
  const Scenario waypoints = LoadScenario(
      Write(dir, "w.yaml",
            "duration_s: 1\nmodel: " + kModel +
                "\nhand:\n  kind: waypoints\n  waypoints:\n    - {time_s: 0, q: [1, 0, 0, 0]}\n    "
                "- {time_s: 1, psi_deg: 30, theta_deg: 20, phi_deg: -30}\n"));
  EXPECT_EQ(waypoints.hand.waypoints().size(), 2u);
  const RunSummary summary = RunScenario(waypoints, (dir / "out").string(), nullptr);
  EXPECT_EQ(summary.status, RunStatus::kOk) << summary.message;
}

}  // namespace
}  // namespace spmtwin::sim
