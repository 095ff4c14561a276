// The `spmtwin` executable end to end: reference vectors through every subcommand, and
// the exit codes and messages of bad input.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/build_info.h"
#include "io/csv_table.h"
#include "src/master/master_ikm.h"
#include "src/master/workspace.h"
#include "src/math/rotation.h"
#include "tests/test_support.h"

namespace spmtwin {
namespace {

const std::string kCli = SPMTWIN_CLI_PATH;
const std::string kVectors = std::string(SPMTWIN_TEST_DATA_DIR) + "/master_poses.csv";

using CliRun = testing::CommandRun;

// A path in the running test's own folder (ctest runs the tests in parallel).
std::string TempPath(const std::string& name) {
  static std::string test_dir_of;
  static std::filesystem::path dir;
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  if (test != test_dir_of) {  // the first path of this test: a fresh folder
    dir = testing::FreshTestDir();
    test_dir_of = test;
  }
  return (dir / name).string();
}

// Runs `spmtwin <arguments>`, standard input from `input`.
CliRun Spmtwin(const std::string& arguments, const std::string& input = "") {
  return testing::RunCommand(kCli + " " + arguments, input);
}

Eigen::Matrix3d RotationOfRow(const io::CsvReader& csv) {
  return Eigen::Quaterniond(
             csv.Number(csv.RequireColumn("qw")), csv.Number(csv.RequireColumn("qx")),
             csv.Number(csv.RequireColumn("qy")), csv.Number(csv.RequireColumn("qz")))
      .toRotationMatrix();
}

TEST(Cli, FkmReproducesTheReferenceVectorsWithEveryMethod) {
  const std::vector<testing::ReferencePose> reference = testing::LoadReferencePoses();
  for (const char* method : {"classic", "improved", "serial", "classic --track"}) {
    const CliRun run = Spmtwin(std::string("fkm --method ") + method + " --in " + kVectors);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    std::istringstream out(run.out);
    io::CsvReader csv(out, "output");
    EXPECT_EQ(csv.header(), (std::vector<std::string>{"id", "status", "qw", "qx", "qy", "qz", "psi",
                                                      "theta", "phi", "roots"}));
    std::size_t row = 0;
    while (csv.Next()) {
      ASSERT_LT(row, reference.size());
      EXPECT_EQ(csv.Text(0), std::to_string(reference[row].id));
      EXPECT_EQ(csv.Text(1), "ok");
      EXPECT_GE(csv.Number(2), 0.0);  // w >= 0
      EXPECT_TRUE(testing::RotationNear(RotationOfRow(csv), reference[row].R_0E, 1e-9)) << method;
      EXPECT_NEAR(csv.Number(csv.RequireColumn("theta")), reference[row].theta, 1e-9);
      EXPECT_EQ(csv.Text(csv.RequireColumn("roots")), "1");
      ++row;
    }
    EXPECT_EQ(row, reference.size());
  }
}

TEST(Cli, IkReproducesTheReferenceVectors) {
  const CliRun run = Spmtwin("ik --in " + kVectors);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::istringstream out(run.out);
  io::CsvReader csv(out, "output");
  for (const testing::ReferencePose& ref : testing::LoadReferencePoses()) {
    ASSERT_TRUE(csv.Next());
    EXPECT_EQ(csv.Text(csv.RequireColumn("status")), "ok");
    EXPECT_TRUE(testing::AngleNear(csv.Number(csv.RequireColumn("t1A")), ref.q.leg_A.theta1, 1e-9));
    EXPECT_TRUE(testing::AngleNear(csv.Number(csv.RequireColumn("t2B")), ref.q.leg_B.theta2, 1e-9));
    EXPECT_TRUE(testing::AngleNear(csv.Number(csv.RequireColumn("t3C")), ref.q.leg_C.theta3, 1e-9));
    EXPECT_NEAR(csv.Number(csv.RequireColumn("dexterity")), ref.dexterity, 1e-9);
  }
}

TEST(Cli, TrackingGivesTheSameAnswersAsIndependentRows) {
  std::ostringstream path_csv;
  path_csv << "t1A,t1B,t1C\n";
  for (const Eigen::Matrix3d& R : kin::SmoothWorkspacePath(500, 2e-3, 5)) {
    const kin::BaseAngles b =
        kin::BaseAnglesOf(kin::InverseKinematics(kin::MasterGeometry::Default(), R).q);
    path_csv.precision(17);
    path_csv << b.theta1A << "," << b.theta1B << "," << b.theta1C << "\n";
  }
  const CliRun tracked = Spmtwin("fkm --method classic --track", path_csv.str());
  const CliRun independent = Spmtwin("fkm --method classic", path_csv.str());
  ASSERT_EQ(tracked.exit_code, 0);
  std::istringstream a(tracked.out), b(independent.out);
  io::CsvReader ca(a, "tracked"), cb(b, "independent");
  int rows = 0;
  while (ca.Next()) {
    ASSERT_TRUE(cb.Next());
    EXPECT_TRUE(testing::RotationNear(RotationOfRow(ca), RotationOfRow(cb), 1e-13));
    ++rows;
  }
  EXPECT_EQ(rows, 500);
}

TEST(Cli, UnsolvableRowsGetTheirStatusAndTheRunGoesOn) {
  const CliRun run =
      Spmtwin("fkm --method classic --details",
              "id,t1A,t1B,t1C\na,1.5707963267948966,-0.6206677183361817,0.6206677183361805\n"
              "b,2e4,0,0\nc,1.5707963267948966,2.38,-2.38\nd,1.5707963267948966,-0.62,0.62\n");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::istringstream out(run.out);
  io::CsvReader csv(out, "output");
  const std::vector<std::string> expected{"ok", "invalid_input", "no_real_root", "ok"};
  for (const std::string& status : expected) {
    ASSERT_TRUE(csv.Next());
    EXPECT_EQ(csv.Text(csv.RequireColumn("status")), status);
    if (status != "ok") {
      EXPECT_EQ(csv.Text(csv.RequireColumn("qw")), "nan");
    }
  }
  const CliRun ik = Spmtwin("ik", "qw,qx,qy,qz\n1,0,0,0\n0.5,0,0.866,0\n2,0,0,0\n");
  std::istringstream ik_out(ik.out);
  io::CsvReader ik_csv(ik_out, "output");
  for (const std::string status : {"ok", "unreachable", "invalid_input"}) {
    ASSERT_TRUE(ik_csv.Next());
    EXPECT_EQ(ik_csv.Text(0), status);
  }
}

TEST(Cli, MalformedInputStopsWithExitCodeTwoAndALocatedMessage) {
  struct Case {
    std::string arguments, input, message;
  } cases[] = {
      {"fkm --method improved", "t1A,t1B,t1C\n0,0,0\n",
       "<stdin>:1: missing column 't3B' (the header has: t1A,t1B,t1C)"},
      {"fkm --method serial", "t1B,t2B,t3B\n0,0,0\n0,zero,0\n",
       "<stdin>:3:2: column 't2B': 'zero' is not a finite number (sign, digits, point, exponent)"},
      {"fkm --method serial --leg C", "t1B,t2B,t3B\n0,0,0\n", "missing column 't1C'"},
      {"fkm --method classic", "t1A,t1B,t1C\n0,0\n",
       "<stdin>:2: expected 3 fields as in the header, found 2"},
      {"ik", "qw,qx,qy\n1,0,0\n", "missing column 'qz'"},
      {"fkm --method classic --geometry /nonexistent.yaml", "t1A,t1B,t1C\n",
       "/nonexistent.yaml: no such file"},
      {"fkm --method classic --in /nonexistent.csv", "", "/nonexistent.csv: no such file"},
      {"fkm --method fast", "", "--method: fast not in {classic,improved,serial,fused}"},
      {"fkm", "", "--method is required"},
  };
  for (const Case& c : cases) {
    const CliRun run = Spmtwin(c.arguments, c.input);
    EXPECT_EQ(run.exit_code, 2) << c.arguments;
    EXPECT_NE(run.err.find(c.message), std::string::npos)
        << c.arguments << ": expected '" << c.message << "' in '" << run.err << "'";
  }
}

// A run that fails leaves what it wrote as <out>.partial, never as a file that looks
// complete (and no older <out> beside it).
TEST(Cli, RowsBeforeAMalformedLineAreKeptAsPartial) {
  const std::string out_path = TempPath("poses.csv");
  std::ofstream(out_path) << "an older output\n";
  const CliRun run =
      Spmtwin("fkm --method serial --out " + out_path, "t1B,t2B,t3B\n0,0,0\n1,1,1\n1,x,1\n");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out_path));
  std::ifstream partial(out_path + ".partial");
  io::CsvReader csv(partial, out_path);
  int rows = 0;
  while (csv.Next()) ++rows;
  EXPECT_EQ(rows, 2);
  // A complete run replaces it.
  EXPECT_EQ(Spmtwin("fkm --method serial --out " + out_path, "t1B,t2B,t3B\n0,0,0\n").exit_code, 0);
  EXPECT_TRUE(std::filesystem::is_regular_file(out_path));
}

TEST(Cli, ModelRenderAndRun) {
  const std::string model = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";
  const std::string generated = TempPath("master.xml");
  ASSERT_EQ(Spmtwin("model master --out " + generated).exit_code, 0);
  EXPECT_EQ(testing::ReadFile(generated), testing::ReadFile(model));
  // A device as built: another model, of the same nominal geometry.
  const std::string as_built = TempPath("as_built.xml");
  ASSERT_EQ(Spmtwin("model master --as-built " + std::string(SPMTWIN_SOURCE_DIR) +
                    "/models/as_built/example.yaml --out " + as_built)
                .exit_code,
            0);
  const std::string as_built_text = testing::ReadFile(as_built);
  EXPECT_NE(as_built_text, testing::ReadFile(model));
  EXPECT_NE(as_built_text.find(R"(<text name="spmtwin_device" data="as built"/>)"),
            std::string::npos);
  const std::string bad_as_built = TempPath("bad_as_built.yaml");
  std::ofstream(bad_as_built) << "legs:\n  B: {alpha_deg: .inf}\n";

  const std::string png = TempPath("shot.png");
  const CliRun render =
      Spmtwin("render --model " + model + " --camera side --pose 0.9659,0.2588,0,0 --out " + png);
  EXPECT_EQ(render.exit_code, 0) << render.err;
  EXPECT_NE(render.err.find("640x480"), std::string::npos) << render.err;
  std::ifstream shot(png, std::ios::binary);
  char signature[8] = {};
  shot.read(signature, 8);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");

  const std::string qpos = TempPath("qpos.txt");
  std::ofstream(qpos) << "1 0 0 0\n1.5";  // too few values for nq = 20
  struct Case {
    std::string arguments, message;
  } cases[] = {
      {"render --model " + model + " --pose 2,0,0,0 --out " + png, "--pose: not a unit quaternion"},
      {"render --model " + model + " --pose 0.5,0,0.866,0 --out " + png,
       "the master cannot reach this orientation"},
      {"render --model " + model + " --camera fisheye --out " + png,
       "--camera: " + model + " has no camera 'fisheye'"},
      {"render --model " + model + " --qpos " + qpos + " --out " + png,
       "expected 20 qpos values (the model's nq), found 5"},
      {"render --model /nonexistent.xml --out " + png,
       "/nonexistent.xml: MuJoCo cannot load the model"},
      {"run /nonexistent/scenario.yaml", "/nonexistent/scenario.yaml: no such file"},
      {"model master --as-built " + bad_as_built,
       bad_as_built + ":2:18: legs.B.alpha_deg: expected a finite number"},
      {"model slave --as-built " + bad_as_built, "--as-built applies to the master"},
      {"model master --pin-stiffness 100",
       "--pin-stiffness: the stiffness of the pin of --pin-theta5A"},
  };
  for (const Case& c : cases) {
    const CliRun run = Spmtwin(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments;
    EXPECT_NE(run.err.find(c.message), std::string::npos)
        << "expected '" << c.message << "' in '" << run.err << "'";
  }

  const std::string scenario = TempPath("scenario.yaml"), out = TempPath("run_out");
  std::ofstream(scenario) << "duration_s: 0.2\nmodel: " << model
                          << "\nhand: {kind: random, seed: 2, segment_s: 0.2}\n";
  const CliRun run = Spmtwin("run " + scenario + " --out " + out);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("ok after 0.200 s simulated (200 ticks)"), std::string::npos) << run.err;
  std::ifstream summary(out + "/summary.json");
  ASSERT_TRUE(summary.good());
  // Provenance: the build that ran it, MuJoCo's version, the scenario file's digest.
  const nlohmann::json json = nlohmann::json::parse(summary);
  const nlohmann::json& provenance = json.at("provenance");
  EXPECT_EQ(provenance.at("spmtwin_version"), io::BuildInfo().version);
  EXPECT_EQ(provenance.at("mujoco_version"), "2.2.2");
  EXPECT_EQ(provenance.at("scenario_file_fnv1a64"), io::Fnv1a64(testing::ReadFile(scenario)));
  EXPECT_GE(provenance.at("commit").get<std::string>().size(), 7u);
  EXPECT_NE(provenance.at("compiler").get<std::string>(), "");
  EXPECT_EQ(provenance.at("files").at("scenario").at("fnv1a64"),
            io::Fnv1a64(testing::ReadFile(scenario)));
  // `check` reads a thresholds file for its run: in the run's provenance too.
  const std::string thresholds =
      std::string(SPMTWIN_SOURCE_DIR) + "/tests/data/accuracy_thresholds.yaml";
  const std::string checked = TempPath("check_out");
  const CliRun check =
      Spmtwin("check " + scenario + " --thresholds " + thresholds + " --out " + checked);
  EXPECT_NE(check.exit_code, 2) << check.err;  // it ran (its figures may miss: 3)
  std::ifstream check_summary(checked + "/summary.json");
  ASSERT_TRUE(check_summary.good()) << check.err;
  const nlohmann::json check_json = nlohmann::json::parse(check_summary);
  EXPECT_EQ(check_json.at("provenance").at("files").at("thresholds").at("fnv1a64"),
            io::Fnv1a64(testing::ReadFile(thresholds)));
}

// `run --set KEY=VALUE` changes the scenario for this run (checked as the file would be) and
// summary.json lists the settings; a bad setting is refused naming it, exit 2, nothing run.
TEST(Cli, RunSetChangesTheScenarioAndTheSummarySaysSo) {
  const std::string model = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";
  const std::string scenario = TempPath("set_scenario.yaml"), out = TempPath("set_out");
  std::ofstream(scenario) << "duration_s: 0.2\nmodel: " << model
                          << "\nhand: {kind: random, seed: 2, segment_s: 0.2}\n"
                          << "controllers: [{builtin: fkm_monitor, params: {methods: [serial]}}]\n";
  const CliRun run =
      Spmtwin("run " + scenario + " --out " + out +
              " --set duration_s=0.1 --set 'controllers[0].params.methods=[classic]'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("ok after 0.100 s simulated (100 ticks)"), std::string::npos) << run.err;
  std::ifstream summary(out + "/summary.json");
  const nlohmann::json json = nlohmann::json::parse(summary);
  EXPECT_EQ(json.at("settings"),
            nlohmann::json({"duration_s=0.1", "controllers[0].params.methods=[classic]"}));
  EXPECT_TRUE(json.at("methods").contains("classic"));
  EXPECT_FALSE(json.at("methods").contains("serial"));
  const struct {
    std::string setting, message;
  } cases[] = {
      {"duration_s", "--set duration_s: expected KEY=VALUE"},
      {"=1", "--set =1: expected KEY=VALUE"},
      {"duration_s=[1", "--set duration_s=[1: the value is not YAML"},
      {"controllers[3].params.methods=[serial]", "controllers has 1 entries: no [3]"},
      {"duration_s.x=1", "duration_s is a value, not a mapping"},
      {"controllers.x=1", "controllers is a list: name an entry, controllers[i]"},
      {"duration_s=", "--set duration_s=: no value after '='"},
      // The value has no line in the file: the error names the key alone.
      {"duration_s=-1", scenario + ": duration_s: "},
      {"hand.sed=1", scenario + ": hand.sed: unknown key"},
      {"controllers[0].params.methods=[fastest]",
       "controllers[0].params.methods: unknown method 'fastest'"},
      {"render.quality=ultra", "render.quality: unknown quality 'ultra'"},
  };
  // One KEY=VALUE per --set, so the scenario may come after; a second word is refused.
  EXPECT_EQ(
      Spmtwin("run --set duration_s=0.1 " + scenario + " --out " + out + " --overwrite").exit_code,
      0);
  EXPECT_EQ(Spmtwin("run " + scenario + " --out " + out + " --overwrite --set duration_s=0.1 x=1")
                .exit_code,
            2);
  for (const auto& c : cases) {
    const CliRun bad =
        Spmtwin("run " + scenario + " --out " + TempPath("set_bad") + " --set '" + c.setting + "'");
    EXPECT_EQ(bad.exit_code, 2) << c.setting;
    EXPECT_NE(bad.err.find(c.message), std::string::npos)
        << "expected '" << c.message << "' in '" << bad.err << "'";
  }
  EXPECT_FALSE(std::filesystem::exists(TempPath("set_bad") + "/summary.json"));
}

// A haptic run's console summary says what summary.json's teleop section holds: the tracking,
// the rendered force's fidelity and the stability verdict; a run without tele-operation says
// none of it.
TEST(Cli, AHapticRunPrintsItsForceFiguresOnTheConsole) {
  const std::string out = TempPath("haptic_out");
  const CliRun run = Spmtwin(
      fmt::format("run {}/sim/scenarios/haptic_palpation.yaml --out {}", SPMTWIN_SOURCE_DIR, out));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream summary(fmt::format("{}/summary.json", out));
  const nlohmann::json teleop = nlohmann::json::parse(summary).at("teleop");
  const nlohmann::json& feedback = teleop.at("force_feedback");
  const nlohmann::json& window = teleop.at("stability");
  for (const std::string& expected :
       {fmt::format("  teleop    tracking RMS {:.3g} deg, max {:.3g} deg",
                    teleop.at("tracking_rms_deg").get<double>(),
                    teleop.at("tracking_max_deg").get<double>()),
        fmt::format("  feedback  moment peak {:.3g} N m, RMS error {:.3g} N m",
                    feedback.at("environment_moment_peak_Nm").get<double>(),
                    feedback.at("moment_rms_error_Nm").get<double>()),
        fmt::format("axial peak {:.3g} N, RMS error {:.3g} N",
                    feedback.at("environment_axial_peak_N").get<double>(),
                    feedback.at("axial_rms_error_N").get<double>()),
        fmt::format("  stability 4.3-5.5 s: tissue force {:.3g} N, std {:.3g} N",
                    window.at("tissue_force_mean_N").get<double>(),
                    window.at("tissue_force_std_N").get<double>()),
        std::string("left the tissue 0 ticks: stable")}) {
    EXPECT_NE(run.err.find(expected), std::string::npos)
        << "expected '" << expected << "' in '" << run.err << "'";
  }
  const std::string model = fmt::format("{}/models/master.xml", SPMTWIN_SOURCE_DIR);
  const std::string plain = TempPath("plain.yaml");
  std::ofstream(plain) << "duration_s: 0.1\nmodel: " << model
                       << "\nhand: {kind: random, seed: 2, segment_s: 0.1}\n";
  const CliRun quiet = Spmtwin(fmt::format("run {} --out {}", plain, TempPath("plain_out")));
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("feedback"), std::string::npos) << quiet.err;
  EXPECT_EQ(quiet.err.find("teleop"), std::string::npos) << quiet.err;
}

// A run's log has the sensor readings under the names `spmtwin fkm` reads: replaying it
// gives each forward model's answers of the run, to 1e-12 rad.
TEST(Cli, ALogReplaysThroughFkm) {
  const std::string model = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";
  const std::string scenario = TempPath("replay.yaml"), out = TempPath("replay_out");
  std::ofstream(scenario)
      << "duration_s: 1\nmodel: " << model << "\nhand: {kind: random, seed: 3, segment_s: 0.5}\n"
      << "sensors: {preset: realistic, seed: 2}\nlog_solve_time: false\n"
      << "controllers: [{builtin: fkm_monitor, params: {methods: [classic, improved, serial], "
         "classic_tracking: true}}]\n";
  const CliRun run = Spmtwin("run " + scenario + " --out " + out + " --overwrite");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const std::string method : {"classic", "improved", "serial"}) {
    const std::string replay = TempPath("replay_" + method + ".csv");
    const CliRun fkm = Spmtwin("fkm --method " + method + (method == "classic" ? " --track" : "") +
                               " --in " + out + "/log.csv --out " + replay);
    ASSERT_EQ(fkm.exit_code, 0) << fkm.err;
    std::ifstream log_in(out + "/log.csv"), replay_in(replay);
    io::CsvReader log(log_in, "log.csv"), again(replay_in, replay);
    const int lw = log.RequireColumn(method + "_qw"), lx = log.RequireColumn(method + "_qx"),
              ly = log.RequireColumn(method + "_qy"), lz = log.RequireColumn(method + "_qz");
    const int rw = again.RequireColumn("qw"), rx = again.RequireColumn("qx"),
              ry = again.RequireColumn("qy"), rz = again.RequireColumn("qz");
    // The raw encoder outputs are logged beside the calibrated readings.
    EXPECT_GE(log.Column("raw_t2B"), 0);
    int rows = 0;
    double worst = 0.0;
    while (log.Next()) {
      ASSERT_TRUE(again.Next()) << method << ": the replay has fewer rows";
      const Eigen::Quaterniond logged(log.Number(lw), log.Number(lx), log.Number(ly),
                                      log.Number(lz));
      const Eigen::Quaterniond replayed(again.Number(rw), again.Number(rx), again.Number(ry),
                                        again.Number(rz));
      if (std::isnan(logged.w())) {
        EXPECT_TRUE(std::isnan(replayed.w())) << method << " row " << rows;
      } else {
        worst = std::max(worst, logged.angularDistance(replayed));
      }
      ++rows;
    }
    EXPECT_FALSE(again.Next());
    EXPECT_EQ(rows, 1000);
    EXPECT_LE(worst, 1e-12) << method;
  }
}

TEST(Cli, VersionNamesTheBuildMujocoAndTheCompiler) {
  const CliRun run = Spmtwin("--version");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const io::BuildInfoData& build = io::BuildInfo();
  EXPECT_EQ(run.out, "spmtwin " + build.version + " (commit " + build.commit + "), MuJoCo 2.2.2, " +
                         build.compiler + "\n");
  EXPECT_EQ(io::Fnv1a64(""), "cbf29ce484222325");  // the FNV-1a 64 offset basis
  EXPECT_EQ(io::Fnv1a64("a"), "af63dc4c8601ec8c");
}

TEST(Cli, AccuracyCheckFailsWhenAThresholdIsTightenedBelowTheMeasuredValue) {
  const std::string scenario = std::string(SPMTWIN_SOURCE_DIR) + "/sim/scenarios/regression.yaml";
  const std::string thresholds =
      std::string(SPMTWIN_SOURCE_DIR) + "/tests/data/accuracy_thresholds.yaml";
  const std::string out = TempPath("check");
  const CliRun passing =
      Spmtwin("check " + scenario + " --thresholds " + thresholds + " --out " + out);
  ASSERT_EQ(passing.exit_code, 0) << passing.err;
  std::ifstream summary_file(out + "/summary.json");
  std::stringstream summary;
  summary << summary_file.rdbuf();
  const std::string text = summary.str();
  // classic's rms_error_rad from summary.json
  const std::size_t classic = text.find("\"classic\"");
  const std::size_t key = text.find("\"rms_error_rad\": ", classic);
  ASSERT_NE(key, std::string::npos);
  const double measured_deg = std::stod(text.substr(key + 17)) * 180.0 / M_PI;
  for (const auto& [factor, expected_code] : {std::pair{0.99, 3}, {1.01, 0}}) {
    const std::string tightened = TempPath("thresholds.yaml");
    std::ofstream(tightened) << "methods:\n  classic: {rms_error_deg: " << std::setprecision(17)
                             << measured_deg * factor << "}\n";
    const CliRun run = Spmtwin("check " + scenario + " --thresholds " + tightened + " --out " +
                               out + " --overwrite");
    EXPECT_EQ(run.exit_code, expected_code) << factor << ": " << run.err;
    EXPECT_EQ(run.err.find("WORSE") != std::string::npos, expected_code == 3) << run.err;
  }
}

// The rendering module (and Mesa with it) is loaded only by a run that takes snapshots.
TEST(Cli, OnlyARunWithSnapshotsLoadsOsMesa) {
  const std::string model = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";
  const std::string plain = TempPath("plain.yaml"), shots = TempPath("shots.yaml");
  const std::string scenario =
      "duration_s: 0.1\nmodel: " + model + "\nhand: {kind: random, seed: 1, segment_s: 1}\n";
  std::ofstream(plain) << scenario;
  std::ofstream(shots) << scenario << "snapshots: {times_s: [0.1], width: 64, height: 48}\n";
  // The dynamic loader names every library it loads.
  const CliRun without = testing::RunCommand("LD_DEBUG=files " + kCli + " run " + plain +
                                             " --quiet --out " + TempPath("a"));
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_EQ(without.err.find("libOSMesa"), std::string::npos);
  EXPECT_EQ(without.err.find("libspmtwin_render"), std::string::npos);
  const CliRun with = testing::RunCommand("LD_DEBUG=files " + kCli + " run " + shots +
                                          " --quiet --out " + TempPath("b"));
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_NE(with.err.find("libOSMesa"), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_regular_file(TempPath("b") + "/snapshot_oblique_t000.100s.png"));
}

// Called by its name from PATH (the main program's file name is then just "spmtwin"), a run
// that draws still finds its rendering module.
TEST(Cli, ARunCalledFromThePathFindsItsRenderingModule) {
  const std::string model = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";
  const std::string shots = TempPath("path_shots.yaml");
  std::ofstream(shots) << "duration_s: 0.05\nmodel: " << model
                       << "\nhand: {kind: random, seed: 1, segment_s: 1}\n"
                          "snapshots: {times_s: [0.05], width: 64, height: 48}\n";
  const std::string folder = std::filesystem::path(kCli).parent_path().string();
  const CliRun run = testing::RunCommand("cd / && env -u SPMTWIN_RENDER_MODULE PATH=" + folder +
                                         ":/usr/bin:/bin spmtwin run " + shots + " --quiet --out " +
                                         TempPath("from_path"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(
      std::filesystem::is_regular_file(TempPath("from_path") + "/snapshot_oblique_t000.050s.png"));
}

TEST(Cli, HelpOnEveryCommand) {
  for (const char* command :
       {"--help", "fkm --help", "ik --help", "model --help", "render --help", "run --help",
        "montecarlo --help", "merge --help", "dexterity --help", "check --help"}) {
    const CliRun run = Spmtwin(command);
    EXPECT_EQ(run.exit_code, 0) << command;
    EXPECT_NE(run.out.find("Usage"), std::string::npos) << command;
  }
  EXPECT_NE(Spmtwin("fkm --help").out.find("t1A,t1B,t1C,t3B"), std::string::npos);
}

}  // namespace
}  // namespace spmtwin
