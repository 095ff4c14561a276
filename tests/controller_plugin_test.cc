// Controller plugins: the example built as its own project joins a run like a built-in
// (its actuators, columns and summary entries), and every way a plugin can be wrong gives a
// clear error and exit code 2.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/csv_table.h"
#include "io/input_error.h"
#include "io/scenario_file.h"
#include "sim/runner/controller_registry.h"
#include "sim/runner/scenario_runner.h"
#include "sim/runner/twin.h"
#include "tests/mujoco_fixture.h"
#include "tests/test_support.h"

namespace spmtwin::sim {
namespace {

namespace fs = std::filesystem;
const std::string kModel = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";
const std::string kExample = SPMTWIN_EXAMPLE_PLUGIN;
const std::string kFaulty = SPMTWIN_TEST_PLUGIN_DIR;

class ControllerPlugins : public testing::MujocoTest {
 protected:
  // A short scenario with the fkm_monitor and then `plugin_entry` (a YAML flow mapping).
  std::string Write(const std::string& plugin_entry, double duration_s = 0.5) {
    if (dir_.empty()) dir_ = testing::FreshTestDir();
    const fs::path file = dir_ / "plugin.yaml";
    std::ofstream(file)
        << "duration_s: " << duration_s << "\nmodel: " << kModel
        << "\nhand: {kind: random, seed: 5, segment_s: 0.5}\n"
        << "controllers:\n  - {builtin: fkm_monitor, params: {methods: [serial]}}\n  - "
        << plugin_entry << "\n";
    return file.string();
  }
  // The error of building the twin of the scenario with `plugin_entry`, the plugin loaded.
  std::string ErrorOf(const std::string& plugin_entry) {
    try {
      CheckTwinBuilds(io::LoadScenarioFile(Write(plugin_entry)));
      return "accepted";
    } catch (const io::InputError& error) {
      return error.what();
    }
  }
  fs::path dir_;
};

TEST_F(ControllerPlugins, TheExampleWritesItsTorquesColumnsAndSummary) {
  const io::Scenario scenario =
      LoadScenario(Write("{plugin: " + kExample + ", params: {damping_Nms_per_rad: 0.02}}"));
  // At every tick the motors get -b * joint speed, added to what the controllers before gave.
  ControllerRegistry registry;
  Twin twin(scenario, registry);
  const mjModel* m = twin.model();
  int ticks = 0;
  twin.loop().AfterTick([&](const ControlTick& tick) {
    for (const char* joint : {"theta1A", "theta1B", "theta1C"}) {
      const int dof = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, joint)];
      const int motor = mj_name2id(m, mjOBJ_ACTUATOR, (std::string("motor_") + joint).c_str());
      EXPECT_EQ(tick.data->ctrl[motor], -0.02 * tick.data->qvel[dof])
          << joint << " at tick " << tick.index;
    }
    ++ticks;
  });
  for (int step = 0; step < 200; ++step) ASSERT_TRUE(twin.loop().Step().sound());
  EXPECT_EQ(ticks, 100);

  const RunSummary summary = RunScenario(scenario, (dir_ / "out").string(), nullptr);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  const nlohmann::ordered_json& damping = summary.json["joint_damping"];
  EXPECT_EQ(damping["damping_Nms_per_rad"], 0.02);
  EXPECT_GT(damping["max_torque_Nm"].get<double>(), 0.0);
  EXPECT_GT(damping["energy_dissipated_J"].get<double>(), 0.0);  // a damper takes energy out
  std::ifstream log(dir_ / "out" / "log.csv");
  io::CsvReader csv(log, "log.csv");
  // The plugin's columns come in its place: after the fkm_monitor's, before the mechanism's.
  EXPECT_LT(csv.RequireColumn("serial_error_rad"), csv.RequireColumn("damping_torque_1A_Nm"));
  EXPECT_LT(csv.RequireColumn("damping_torque_1C_Nm"), csv.RequireColumn("closure_residual_rad"));
  double largest = 0.0;
  int rows = 0;
  while (csv.Next()) {
    ++rows;
    largest = std::max(largest, std::abs(csv.Number(csv.RequireColumn("damping_torque_1B_Nm"))));
  }
  EXPECT_EQ(rows, 500);
  EXPECT_LE(largest, damping["max_torque_Nm"].get<double>());
  EXPECT_GT(largest, 0.0);
}

TEST_F(ControllerPlugins, ParamsAreCheckedLikeEveryKeyOfTheFile) {
  EXPECT_NE(
      ErrorOf("{plugin: " + kExample + ", params: {damping: 0.02}}")
          .find("controllers[1].params.damping: unknown key (known here: damping_Nms_per_rad)"),
      std::string::npos)
      << ErrorOf("{plugin: " + kExample + ", params: {damping: 0.02}}");
  EXPECT_NE(ErrorOf("{plugin: " + kExample + ", params: {damping_Nms_per_rad: -1}}")
                .find("controllers[1].params.damping_Nms_per_rad: must be a finite number >= 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{plugin: " + kExample + ", params: {damping_Nms_per_rad: soft}}")
                .find("controllers[1].params.damping_Nms_per_rad: expected a finite number (sign, "
                      "digits, point, exponent), got 'soft'"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("{plugin: " + kExample + "}"), "accepted");  // the default damping
}

TEST_F(ControllerPlugins, BadPluginsAreRefusedWithTheReason) {
  if (dir_.empty()) dir_ = testing::FreshTestDir();
  std::ofstream(dir_ / "not_a_library.so") << "hello\n";
  const struct {
    std::string path, expected;
  } cases[] = {
      {"/nonexistent/libnothing.so",
       "controllers[1].plugin: no such file: /nonexistent/libnothing.so"},
      {(dir_ / "not_a_library.so").string(),
       "controllers[1].plugin: " + (dir_ / "not_a_library.so").string() +
           " is not a shared library (an ELF shared object)"},
      {kFaulty + "/libtest_plugin_no_symbol.so", "does not export spmtwin_controller_plugin()"},
      {kFaulty + "/libtest_plugin_wrong_abi.so",
       "was built for controller ABI version " + std::to_string(kControllerAbiVersion + 41) +
           ", this spmtwin has version " + std::to_string(kControllerAbiVersion) + ": rebuild it"},
      {kFaulty + "/libtest_plugin_throws_at_build.so",
       "controllers[1]: the faulty controller cannot be built: no motor here"},
  };
  int case_index = 0;
  for (const auto& c : cases) {
    const std::string error = ErrorOf("{plugin: " + c.path + "}");
    EXPECT_NE(error.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in '" << error << "'";
    EXPECT_NE(error.find("plugin.yaml:6:"), std::string::npos) << error;  // located at the entry
    // The command line: exit code 2, the same message, nothing run (a library that is one is
    // loaded only once the output folder is claimed: its summary says why it stopped).
    const std::string out = (dir_ / ("cli_" + std::to_string(case_index++))).string();
    const testing::CommandRun run =
        testing::RunCommand(std::string(SPMTWIN_CLI_PATH) + " run " +
                            Write("{plugin: " + c.path + "}") + " --out " + out);
    EXPECT_EQ(run.exit_code, 2) << c.path << ": " << run.err;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << run.err;
  }
}

TEST_F(ControllerPlugins, APluginThatThrowsAtATickStopsTheRunKeepingTheLog) {
  const std::string scenario = Write("{plugin: " + kFaulty + "/libtest_plugin_throws_at_tick.so}");
  const RunSummary summary = RunScenario(LoadScenario(scenario), (dir_ / "out").string(), nullptr);
  EXPECT_EQ(summary.status, RunStatus::kError);
  EXPECT_EQ(summary.reason, FailureReason::kControllerError);
  EXPECT_EQ(summary.message, "controllers[1] (faulty) failed at t = 0.1000 s: sensor cable cut");
  EXPECT_EQ(summary.ticks, 100);
  std::ifstream json_file(dir_ / "out" / "summary.json");
  const nlohmann::json json = nlohmann::json::parse(json_file);
  EXPECT_EQ(json["status"], "error");
  EXPECT_EQ(json["reason"], "controller_error");
  EXPECT_TRUE(json.contains("methods"));  // the recorders still summarise what they saw
  std::ifstream log(dir_ / "out" / "log.csv");
  io::CsvReader csv(log, "log.csv");
  int rows = 0;
  while (csv.Next()) EXPECT_EQ(csv.Number(csv.RequireColumn("faulty_tick")), rows++);
  EXPECT_EQ(rows, 100);  // every tick before the failing one, whole

  const testing::CommandRun run = testing::RunCommand(
      std::string(SPMTWIN_CLI_PATH) + " run " + scenario + " --out " + (dir_ / "cli").string());
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("sensor cable cut"), std::string::npos) << run.err;
}

// A scenario's plugin is code: no validation loads it (sweep --check, the check before a run,
// a run its output folder refuses); only a run that goes ahead does.
TEST_F(ControllerPlugins, NoValidationLoadsAPlugin) {
  const std::string cli = SPMTWIN_CLI_PATH;
  const std::string scenario =
      Write("{plugin: " + kFaulty + "/libtest_plugin_marks_its_loading.so}", 0.05);
  const fs::path marker = dir_ / "loaded.txt";
  const std::string env = "SPMTWIN_TEST_PLUGIN_MARKER=" + marker.string() + " ";
  const fs::path sweep = dir_ / "sweep.yaml";
  std::ofstream(sweep) << "name: marks\nscenario: " << scenario
                       << "\nseeds: 1\ngrid:\n  duration_s: [0.05, 0.1]\n";
  EXPECT_EQ(testing::RunCommand(env + cli + " sweep " + sweep.string() + " --check").exit_code, 0);
  EXPECT_FALSE(fs::exists(marker)) << "sweep --check loaded the plugin";
  ::setenv("SPMTWIN_TEST_PLUGIN_MARKER", marker.string().c_str(), 1);
  LoadScenario(scenario);
  ::unsetenv("SPMTWIN_TEST_PLUGIN_MARKER");
  EXPECT_FALSE(fs::exists(marker)) << "LoadScenario loaded the plugin";
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "{}\n";  // a previous run's: the run is refused
  const testing::CommandRun refused =
      testing::RunCommand(env + cli + " run " + scenario + " --out " + out.string());
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_FALSE(fs::exists(marker)) << "a refused run loaded the plugin";
  const testing::CommandRun ran =
      testing::RunCommand(env + cli + " run " + scenario + " --overwrite --out " + out.string());
  EXPECT_EQ(ran.exit_code, 0) << ran.err;
  EXPECT_EQ(testing::ReadFile(marker), "loaded\n");  // once: the run's build
}

// A campaign whose runs fail says so: exit code 1 and how many, NaN (never 0) in the failed
// rows' figures, a merge of nothing ok refused; --resume runs the failed seeds again. The
// plugin is reached through a link, so that the same campaign can fail and then succeed.
TEST_F(ControllerPlugins, ACampaignWhoseRunsFailSaysSoAndResumeRunsThemAgain) {
  const std::string cli = SPMTWIN_CLI_PATH;
  const std::string scenario = Write("{plugin: plugin_link.so}", 0.2);
  const fs::path link = dir_ / "plugin_link.so";
  fs::create_symlink(kFaulty + "/libtest_plugin_throws_at_tick.so", link);
  const std::string out = (dir_ / "campaign").string();
  const testing::CommandRun failed =
      testing::RunCommand(cli + " montecarlo " + scenario + " --seeds 3 --jobs 2 --out " + out);
  EXPECT_EQ(failed.exit_code, 1) << failed.err;
  EXPECT_NE(failed.err.find("3 of 3 seeds did not end ok (error: 3)"), std::string::npos)
      << failed.err;
  const std::string shard = out + "/montecarlo_0_of_1.csv";
  {
    std::ifstream in(shard);
    io::CsvReader csv(in, shard);
    while (csv.Next()) {
      EXPECT_EQ(csv.Text(csv.RequireColumn("status")), "error");
      EXPECT_EQ(csv.Text(csv.RequireColumn("rms_error_rad")), "nan");
      EXPECT_EQ(csv.Text(csv.RequireColumn("failures")), "nan");
    }
  }
  const testing::CommandRun merge_nothing = testing::RunCommand(cli + " merge " + shard);
  EXPECT_EQ(merge_nothing.exit_code, 2);
  EXPECT_NE(merge_nothing.err.find("no run of the campaign"), std::string::npos)
      << merge_nothing.err;

  fs::remove(link);
  fs::create_symlink(kExample, link);  // the same campaign, now with a plugin that works
  const testing::CommandRun resumed = testing::RunCommand(
      cli + " montecarlo " + scenario + " --seeds 3 --jobs 2 --resume --out " + out);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("3 seed(s) that failed before run again"), std::string::npos)
      << resumed.err;
  const testing::CommandRun merged = testing::RunCommand(cli + " merge " + shard);
  EXPECT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_NE(merged.err.find("(0 rows not ok"), std::string::npos) << merged.err;
  const nlohmann::json figures = nlohmann::json::parse(merged.out);
  EXPECT_EQ(figures["methods"]["serial"]["rms_error_rad"]["n"], 3);
}

// A sweep of which some runs fail exits 1 saying how many, and its merge leaves them out.
TEST_F(ControllerPlugins, ASweepWithFailedRunsSaysHowMany) {
  const std::string cli = SPMTWIN_CLI_PATH;
  const std::string scenario = Write("{plugin: " + kExample + "}", 0.2);
  const fs::path sweep = dir_ / "sweep.yaml";
  std::ofstream(sweep) << "name: failing\nscenario: " << scenario << "\nseeds: 2\ngrid:\n"
                       << "  controllers[1].plugin: [" << kExample << ", " << kFaulty
                       << "/libtest_plugin_throws_at_tick.so]\n";
  const std::string out = (dir_ / "sweep").string();
  const testing::CommandRun run =
      testing::RunCommand(cli + " sweep " + sweep.string() + " --jobs 2 --out " + out);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("2 of 4 runs did not end ok (error: 2)"), std::string::npos) << run.err;
  const testing::CommandRun merged =
      testing::RunCommand(cli + " merge " + out + "/sweep_0_of_1.csv");
  EXPECT_EQ(merged.exit_code, 0) << merged.err;
  const nlohmann::json j = nlohmann::json::parse(merged.out);
  EXPECT_EQ(j["runs_not_ok"], 2);
  for (const auto& point : j["points"]) {
    const bool faulty = point["runs_not_ok"] == 2;
    EXPECT_EQ(point["figures"].contains("methods.serial.rms_error_rad"), !faulty) << point.dump();
  }
}

}  // namespace
}  // namespace spmtwin::sim
