// The paper's experiments in the twin: the pinned model keeps phi at zero, Monte Carlo
// shards merge to the unsharded result, the dexterity map, and scenario errors of the
// sensor and calibration sections.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/csv_table.h"
#include "io/input_error.h"
#include "io/montecarlo_csv.h"
#include "sim/runner/scenario_runner.h"
#include "sim/runner/scenario_seed.h"
#include "src/master/dexterity_map.h"
#include "src/math/rotation.h"
#include "src/math/statistics.h"
#include "studies/monte_carlo.h"
#include "tests/mujoco_fixture.h"
#include "tests/test_support.h"

namespace spmtwin::sim {
namespace {

namespace fs = std::filesystem;
using io::MonteCarloRow;
using io::ReadMonteCarloRows;
using io::Scenario;
using studies::MergeMonteCarlo;
using studies::RunMonteCarlo;
using studies::StudentT95;

class PinnedExperiment : public testing::MujocoTest {};
class MonteCarlo : public testing::MujocoTest {};
class SensorScenario : public testing::MujocoTest {};
const std::string kModels = std::string(SPMTWIN_SOURCE_DIR) + "/models/";

std::string PinnedScenario(double duration_s, const std::string& extra = "") {
  return "name: pinned_test\nduration_s: " + std::to_string(duration_s) + "\nmodel: " + kModels +
         "master_pinned.xml\n" +
         "hand: {kind: random, seed: 2, segment_s: 0.8, zero_self_rotation: true}\n"
         "sensors: {preset: realistic, seed: 2}\n"
         "calibration: {fixture_error_std_deg: 0.15}\n" +
         extra;
}

TEST_F(PinnedExperiment, GroundTruthPhiStaysZero) {
  const fs::path dir = testing::FreshTestDir();
  std::ofstream(dir / "pinned.yaml") << PinnedScenario(3.0);
  const RunSummary summary =
      RunScenario(LoadScenario((dir / "pinned.yaml").string()), (dir / "out").string(), nullptr);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  std::ifstream log(dir / "out" / "log.csv");
  io::CsvReader csv(log, "log.csv");
  double worst = 0.0;
  int rows = 0;
  while (csv.Next()) {
    if (csv.Number(csv.RequireColumn("gt_theta_rad")) < 5.0 * M_PI / 180.0) continue;
    worst = std::max(worst, std::abs(csv.Number(csv.RequireColumn("gt_phi_rad"))));
    ++rows;
  }
  EXPECT_GT(rows, 2000);
  EXPECT_LT(worst, 5e-4);  // rad: only the closures' compliance
  // With modelled sensors the methods do see an error: the experiment measures something.
  for (const MethodFigures& m : MethodFiguresOf(summary.json))
    EXPECT_GT(m.phi_error_std_rad, 1e-4) << m.method;
}

TEST_F(PinnedExperiment, ThePinnedMasterRefusesPosesWithSelfRotation) {
  const fs::path dir = testing::FreshTestDir();
  std::ofstream(dir / "bad.yaml") << "duration_s: 1\nmodel: " << kModels << "master_pinned.xml\n"
                                  << "hand: {kind: waypoints, waypoints: [{time_s: 0, psi_deg: 0, "
                                     "theta_deg: 10, phi_deg: 20}]}\n";
  try {
    LoadScenario((dir / "bad.yaml").string());
    ADD_FAILURE() << "a pose with self-rotation accepted by the pinned master";
  } catch (const io::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("hand: the start pose is unreachable"),
              std::string::npos)
        << error.what();
  }
}

TEST_F(MonteCarlo, ShardsMergeToTheUnshardedRun) {
  const fs::path dir = testing::FreshTestDir();
  std::ofstream(dir / "mc.yaml") << PinnedScenario(0.6);
  const Scenario scenario = LoadScenario((dir / "mc.yaml").string());
  const std::vector<MonteCarloRow> all = RunMonteCarlo(
      scenario, {.first_seed = 3, .seeds = 5, .jobs = 2}, (dir / "all").string(), nullptr);
  ASSERT_EQ(all.size(), 20u);  // 5 seeds x 4 methods
  std::vector<std::string> shard_files;
  for (int shard = 0; shard < 3; ++shard) {
    RunMonteCarlo(scenario, {.first_seed = 3, .seeds = 5, .jobs = 1, .shard = shard, .shards = 3},
                  (dir / "shards").string(), nullptr);
    shard_files.push_back(
        (dir / "shards" / ("montecarlo_" + std::to_string(shard) + "_of_3.csv")).string());
  }
  const io::MonteCarloTable merged_table = ReadMonteCarloRows(shard_files);
  const io::MonteCarloTable unsharded_table =
      ReadMonteCarloRows({(dir / "all" / "montecarlo_0_of_1.csv").string()});
  const std::vector<MonteCarloRow>& merged = merged_table.rows;
  const std::vector<MonteCarloRow>& unsharded = unsharded_table.rows;
  ASSERT_EQ(merged.size(), unsharded.size());
  for (std::size_t i = 0; i < merged.size(); ++i) {
    EXPECT_EQ(merged[i].seed, unsharded[i].seed);
    EXPECT_EQ(merged[i].phi_std_rad, unsharded[i].phi_std_rad);  // bit for bit
    EXPECT_EQ(merged[i].max_error_rad, unsharded[i].max_error_rad);
  }
  // The same figures; the campaigns differ only in their shard count.
  io::MonteCarloTable as_one = merged_table;
  as_one.campaign.shards = 1;
  EXPECT_EQ(MergeMonteCarlo(as_one), MergeMonteCarlo(unsharded_table));
  // Each seed differs: the draws follow the seed.
  EXPECT_NE(unsharded[0].phi_std_rad, unsharded[3].phi_std_rad);
  // The fused method's NEES per seed (and no other method's: they give no covariance), merged.
  for (const MonteCarloRow& r : unsharded) {
    if (r.method == "fused")
      EXPECT_GT(r.nees_mean, 0.0) << r.seed;  // NaN fails too
    else
      EXPECT_TRUE(std::isnan(r.nees_mean)) << r.seed << " " << r.method;
  }
  const nlohmann::json result = nlohmann::json::parse(MergeMonteCarlo(unsharded_table));
  EXPECT_EQ(result["methods"]["fused"]["nees_mean"]["n"], 5);
  EXPECT_FALSE(result["methods"]["classic"].contains("nees_mean"));
  // A shard missing: refused, naming the missing seeds and their file.
  try {
    MergeMonteCarlo(ReadMonteCarloRows({shard_files[0], shard_files[2]}));
    ADD_FAILURE() << "an incomplete shard set merged";
  } catch (const io::InputError& error) {
    EXPECT_NE(
        std::string(error.what())
            .find("2 of 5 seeds missing: 4 (montecarlo_1_of_3.csv), 7 (montecarlo_1_of_3.csv)"),
        std::string::npos)
        << error.what();
  }
  // Two campaigns: refused.
  EXPECT_THROW(
      ReadMonteCarloRows({shard_files[0], (dir / "all" / "montecarlo_0_of_1.csv").string()}),
      io::InputError);
  // A seed twice is refused.
  EXPECT_THROW(ReadMonteCarloRows({shard_files[0], shard_files[0]}), io::InputError);
}

// --hold-device: the scenario's device (here its fixture error and sensor errors) for every
// seed, the trial (hand, noise) drawn per seed: the seeds' signed phi means spread far less
// than with a device per seed; the shard says so and does not merge with the other kind.
TEST_F(MonteCarlo, AHeldDeviceLeavesTheTrialsSpreadAlone) {
  const fs::path dir = testing::FreshTestDir();
  std::ofstream(dir / "mc.yaml") << PinnedScenario(0.6);
  const Scenario scenario = LoadScenario((dir / "mc.yaml").string());
  const auto spread_of = [](const std::vector<MonteCarloRow>& rows, const std::string& method) {
    kin::RunningStats means;
    for (const MonteCarloRow& r : rows)
      if (r.method == method) means.Add(r.phi_mean_rad);
    return means.std();
  };
  const std::vector<MonteCarloRow> both = RunMonteCarlo(
      scenario, {.first_seed = 1, .seeds = 6, .jobs = 2}, (dir / "both").string(), nullptr);
  const std::vector<MonteCarloRow> held =
      RunMonteCarlo(scenario, {.first_seed = 1, .seeds = 6, .jobs = 2, .hold_device = true},
                    (dir / "held").string(), nullptr);
  const double spread_both = spread_of(both, "serial"), spread_held = spread_of(held, "serial");
  EXPECT_LT(spread_held, 0.5 * spread_both);
  EXPECT_GT(spread_held, 0.0);  // the trials still differ
  RecordProperty("serial_phi_mean_spread_deg_device_per_seed",
                 testing::Scientific(spread_both * kin::kRadToDeg));
  RecordProperty("serial_phi_mean_spread_deg_device_held",
                 testing::Scientific(spread_held * kin::kRadToDeg));
  const std::string held_file = (dir / "held" / "montecarlo_0_of_1.csv").string();
  EXPECT_EQ(ReadMonteCarloRows({held_file}).campaign.draws, "trial");
  EXPECT_EQ(ReadMonteCarloRows({(dir / "both" / "montecarlo_0_of_1.csv").string()}).campaign.draws,
            "both");
  EXPECT_THROW(ReadMonteCarloRows({held_file, (dir / "both" / "montecarlo_0_of_1.csv").string()}),
               io::InputError);
  EXPECT_NE(MergeMonteCarlo(ReadMonteCarloRows({held_file})).find("\"draws\": \"trial\""),
            std::string::npos);
}

// Same seed, same log, bit for bit: the random hand, the sensor noise and the fixture
// error all follow the seed, and nothing in the log depends on the wall clock once the
// solve-time columns are off. A different seed does change the log.
TEST_F(PinnedExperiment, SameSeedWritesTheSameLogBitForBit) {
  const fs::path dir = testing::FreshTestDir();
  std::ofstream(dir / "seeded.yaml") << PinnedScenario(0.5, "log_solve_time: false\n");
  const Scenario scenario = LoadScenario((dir / "seeded.yaml").string());
  EXPECT_FALSE(scenario.log_solve_time);
  for (const char* out : {"a", "b"}) {
    const RunSummary summary = RunScenario(scenario, (dir / out).string(), nullptr);
    ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  }
  const RunSummary other = RunScenario(WithSeed(scenario, 7), (dir / "c").string(), nullptr);
  ASSERT_EQ(other.status, RunStatus::kOk) << other.message;
  const std::string first = testing::ReadFile(dir / "a" / "log.csv");
  EXPECT_GT(first.size(), 100000u);
  EXPECT_EQ(first.find("_solve_ns"), std::string::npos);
  EXPECT_TRUE(first == testing::ReadFile(dir / "b" / "log.csv"));
  EXPECT_FALSE(first == testing::ReadFile(dir / "c" / "log.csv"));
}

TEST_F(MonteCarlo, StudentQuantiles) {
  EXPECT_DOUBLE_EQ(StudentT95(1), 12.706);
  EXPECT_DOUBLE_EQ(StudentT95(9), 2.262);
  EXPECT_DOUBLE_EQ(StudentT95(30), 2.042);
  EXPECT_NEAR(StudentT95(1000), 1.96, 1e-12);
  EXPECT_TRUE(std::isnan(StudentT95(0)));
}

TEST(DexterityMap, HomeValueUnreachableCellsAndFlippedDetA) {
  const kin::MasterGeometry& g = kin::MasterGeometry::Default();
  const auto at_phi_0 = kin::DexterityMap(g, 0.0, -M_PI, M_PI, 37, 60.0 * M_PI / 180.0, 13);
  ASSERT_EQ(at_phi_0.size(), 37u * 13u);
  // theta = 0, psi = 0 is home.
  EXPECT_NEAR(at_phi_0[18].dexterity, 0.369403904819, 1e-9);
  EXPECT_TRUE(std::any_of(at_phi_0.begin(), at_phi_0.end(),
                          [](const auto& c) { return c.det_A_sign_changed; }));
  const auto at_phi_50 =
      kin::DexterityMap(g, 50.0 * M_PI / 180.0, -M_PI, M_PI, 37, 60.0 * M_PI / 180.0, 13);
  EXPECT_TRUE(std::any_of(at_phi_50.begin(), at_phi_50.end(), [](const auto& c) {
    return c.status == kin::SolveStatus::kUnreachable && std::isnan(c.dexterity);
  }));
  // Inside the workspace: reachable, det A as at home, dexterity above 0.17.
  for (const auto& c : at_phi_50) {
    if (c.theta > 30.0 * M_PI / 180.0 || std::abs(c.psi + c.phi) > 50.0 * M_PI / 180.0) continue;
    EXPECT_EQ(c.status, kin::SolveStatus::kOk);
    EXPECT_FALSE(c.det_A_sign_changed);
    EXPECT_GT(c.dexterity, 0.17);
  }
}

TEST_F(SensorScenario, BadSectionsAreRefused) {
  const fs::path dir = testing::FreshTestDir();
  const auto error_of = [&](const std::string& extra) {
    std::ofstream(dir / "s.yaml") << "duration_s: 1\nmodel: " << kModels << "master.xml\n"
                                  << "hand: {kind: random, seed: 1, segment_s: 1}\n"
                                  << extra;
    try {
      LoadScenario((dir / "s.yaml").string());
      return std::string();
    } catch (const io::InputError& error) {
      return std::string(error.what());
    }
  };
  EXPECT_NE(
      error_of("sensors: {preset: perfect}\n").find("sensors.preset: unknown preset 'perfect'"),
      std::string::npos);
  EXPECT_NE(
      error_of("sensors: {joints: {theta9Z: {noise_deg: 1}}}\n").find("not a joint of the master"),
      std::string::npos);
  EXPECT_NE(error_of("sensors: {passive: {noise_deg: -1}}\n")
                .find("noise_deg: must be an angle in [0, 10] deg"),
            std::string::npos);
  EXPECT_NE(error_of("sensors: {base: {delay_ticks: -2}}\n")
                .find("delay_ticks: must be an integer in [0, 1000]"),
            std::string::npos);
  EXPECT_NE(
      error_of("sensors: {base: {resolution: 12}}\n").find("sensors.base.resolution: unknown key"),
      std::string::npos);
  EXPECT_NE(error_of("calibration: {samples: 10}\n")
                .find("calibration: calibrates sensors: add a `sensors` section"),
            std::string::npos);
  EXPECT_NE(
      error_of("sensors: {}\ncalibration: {fixture_error_deg: [1, 2]}\n").find("fixture_error_deg"),
      std::string::npos);
  EXPECT_EQ(error_of("sensors: {preset: exact, joints: {theta3B: {noise_deg: 0.1, bias_deg: "
                     "2}}}\ncalibration: {samples: 5}\n"),
            "");
}

}  // namespace
}  // namespace spmtwin::sim
