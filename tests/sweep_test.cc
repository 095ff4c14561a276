// Parameter sweeps: the file (grids, random draws, every point checked before a run), the
// runs' stable ids, sharding that does not change the merged table (bit for bit), resuming
// a shard cut short, and merges that refuse what is not one whole sweep.
#include "studies/sweep.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/input_error.h"
#include "io/sweep_csv.h"
#include "io/sweep_file.h"
#include "tests/mujoco_fixture.h"
#include "tests/test_support.h"

namespace spmtwin::studies {
namespace {

namespace fs = std::filesystem;
const std::string kSmall = std::string(SPMTWIN_TEST_DATA_DIR) + "/sweep_small.yaml";
const std::string kScenario = std::string(SPMTWIN_TEST_DATA_DIR) + "/sweep_small_scenario.yaml";

class Sweep : public testing::MujocoTest {};

// A sweep file next to a copy of the small scenario (its paths relative to tests/data).
std::string WriteSweep(const fs::path& dir, const std::string& body) {
  const std::string path = (dir / "sweep.yaml").string();
  std::ofstream(path) << "name: t\nscenario: " << kScenario << "\n" << body;
  return path;
}

std::string ErrorOf(const std::string& path, bool allow_large = false) {
  try {
    io::LoadSweepFile(path, allow_large);
    return "";
  } catch (const io::InputError& error) {
    return error.what();
  }
}

MergedSweep MergeFolder(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("sweep_", 0) == 0)
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return MergeSweep(io::ReadSweepRows(files));
}

TEST_F(Sweep, AGridIsEveryCombinationWithStableIds) {
  const io::SweepSpec sweep = io::LoadSweepFile(kSmall, false);
  ASSERT_EQ(sweep.keys.size(), 2u);
  ASSERT_EQ(sweep.points.size(), 4u);
  EXPECT_EQ(sweep.points[1].text, (std::vector<std::string>{"0.01", "5"}));  // the last key fastest
  EXPECT_EQ(sweep.points[2].text, (std::vector<std::string>{"0.1", "0"}));
  const std::vector<io::SweepRun> runs = io::SweepRuns(sweep);
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[3].id, "p0001_s4");  // seeds 3 and 4 per point
  EXPECT_EQ(io::LoadSweepFile(kSmall, false).id, sweep.id);
  // The point's scenario has the swept values.
  const io::Scenario s = io::PointScenario(sweep, 2);
  EXPECT_NEAR(s.sensors[kin::MasterJoint::k2B].noise_std_rad, 0.1 * kin::kDegToRad, 1e-15);
  EXPECT_EQ(s.controllers[0].params["phi_min_theta_deg"].as<double>(), 0.0);
}

TEST_F(Sweep, SetGivesEveryPointOneValueAndChangesTheSweepId) {
  const fs::path dir = testing::FreshTestDir();
  const std::string grid = "grid:\n  sensors.passive.noise_deg: [0.01, 0.1]\n";
  const io::SweepSpec plain = io::LoadSweepFile(WriteSweep(dir, grid), false);
  const io::SweepSpec with_set =
      io::LoadSweepFile(WriteSweep(dir, "set: {duration_s: 0.2}\n" + grid), false);
  EXPECT_EQ(with_set.keys, plain.keys);  // not a swept key
  EXPECT_NE(with_set.id, plain.id);
  for (std::size_t p = 0; p < with_set.points.size(); ++p) {
    EXPECT_EQ(io::PointScenario(with_set, p).duration_s, 0.2);
    EXPECT_NE(io::PointScenario(plain, p).duration_s, 0.2);
  }
}

TEST_F(Sweep, RandomDrawsAreSeededAndWithinTheirBounds) {
  const fs::path dir = testing::FreshTestDir();
  const std::string path =
      WriteSweep(dir,
                 "random:\n  points: 50\n  seed: 4\n  keys:\n"
                 "    sensors.passive.noise_deg: {log_uniform: [0.001, 0.1]}\n"
                 "    sensors.passive.counts_per_rev: {integer: [1024, 2048]}\n");
  const io::SweepSpec a = io::LoadSweepFile(path, false), b = io::LoadSweepFile(path, false);
  ASSERT_EQ(a.points.size(), 50u);
  std::set<std::string> counts;
  for (std::size_t p = 0; p < a.points.size(); ++p) {
    EXPECT_EQ(a.points[p].text, b.points[p].text);
    const double noise = std::stod(a.points[p].text[0]);
    EXPECT_GE(noise, 0.001);
    EXPECT_LE(noise, 0.1);
    const int count = std::stoi(a.points[p].text[1]);
    EXPECT_GE(count, 1024);
    EXPECT_LE(count, 2048);
    EXPECT_EQ(a.points[p].text[1].find('.'), std::string::npos);
    counts.insert(a.points[p].text[1]);
  }
  EXPECT_GT(counts.size(), 40u);
}

TEST_F(Sweep, BadSweepsAreRefusedBeforeAnyRunNamingTheKey) {
  const fs::path dir = testing::FreshTestDir();
  const struct {
    std::string body, expected;
  } cases[] = {
      {"grid:\n  sensors.passive.noize_deg: [0.01]\n",
       "sweep.yaml:4:30: grid.sensors.passive.noize_deg: point 0 (sensors.passive.noize_deg = "
       "0.01): the scenario "
       "refuses it"},
      {"grid:\n  sensors.passive.noise_deg: [fast]\n", "grid.sensors.passive.noise_deg: point 0"},
      {"grid:\n  sensors.passive.noise_deg: [0.01, 20]\n",
       "grid.sensors.passive.noise_deg: point 1 (sensors.passive.noise_deg = 20)"},
      {"grid:\n  duration_s.x: [1]\n", "grid.duration_s.x: duration_s is a value, not a mapping"},
      {"grid:\n  controllers[3].params.methods: [[serial]]\n", "controllers has 1 entries: no [3]"},
      {"grid:\n  sensors..noise_deg: [1]\n", "not a key path"},
      {"grid:\n  sensors.passive.noise_deg: []\n",
       "grid.sensors.passive.noise_deg: expected a list"},
      {"grid: {}\n", "grid: an empty grid"},
      {"", "give a `grid` or a `random` section"},
      {"grid:\n  sensors.passive.noise_deg: [0.01]\nrandom: {points: 2, keys: {}}\n",
       "(one of them)"},
      {"seeds: 0\ngrid:\n  sensors.passive.noise_deg: [0.01]\n",
       "seeds: must be an integer in [1, 100000]"},
      {"seeds: 1000\ngrid:\n  sensors.passive.noise_deg: [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, "
       "0.07, 0.08, 0.09, "
       "0.1, 0.11]\n",
       "grid: 11000 runs (11 points x 1000 seeds): more than 10000; pass --allow-large"},
      {"random: {points: 3, keys: {sensors.passive.noise_deg: {uniform: [0.1, 0.01]}}}\n",
       "expected [lower, upper] with lower < upper"},
      {"random: {points: 3, keys: {sensors.passive.noise_deg: {normal: [0, 1]}}}\n",
       "normal: unknown key"},
      {"grid:\n  sensors.passive.noise_deg: [0.01]\ncolour: red\n", "colour: unknown key"},
      {"set: {duration_s: -1}\ngrid:\n  sensors.passive.noise_deg: [0.01]\n",
       "set.duration_s: point 0"},
      {"set: {duration_s: [1, 2]}\ngrid:\n  sensors.passive.noise_deg: [0.01]\n",
       "set.duration_s: point 0"},
      {"set: {duration_s: ~}\ngrid:\n  sensors.passive.noise_deg: [0.01]\n",
       "set.duration_s: expected the value every point gets"},
      {"set: {}\ngrid:\n  sensors.passive.noise_deg: [0.01]\n", "set: an empty `set`"},
  };
  for (const auto& c : cases) {
    const std::string error = ErrorOf(WriteSweep(dir, c.body));
    EXPECT_NE(error.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in '" << error << "'";
  }
  // --allow-large lets the large one through.
  EXPECT_EQ(ErrorOf(WriteSweep(
                        dir,
                        "seeds: 1000\ngrid:\n  sensors.passive.noise_deg: [0.01, 0.02, 0.03, 0.04, "
                        "0.05, 0.06, 0.07, 0.08, 0.09, 0.1, 0.11]\n"),
                    true),
            "");
  // What only the twin checks (a controller's param) is refused before the first run, too.
  const io::SweepSpec bad = io::LoadSweepFile(
      WriteSweep(dir, "grid:\n  controllers[0].params.phi_reference: [truth, paper]\n"), false);
  SweepPlan plan;
  try {
    RunSweep(bad, plan, (dir / "out").string(), nullptr);
    ADD_FAILURE() << "ran";
  } catch (const io::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("point 1: the twin refuses it"), std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "sweep_0_of_1.csv"));
}

TEST_F(Sweep, ShardingDoesNotChangeTheMergedTableBitForBit) {
  const fs::path dir = testing::FreshTestDir();
  const io::SweepSpec sweep = io::LoadSweepFile(kSmall, false);
  SweepPlan one;
  one.jobs = 2;
  const SweepCost cost = RunSweep(sweep, one, (dir / "whole").string(), nullptr);
  EXPECT_EQ(cost.runs, 8);
  EXPECT_GT(cost.cpu_s, 0.0);
  for (int shard = 0; shard < 3; ++shard) {
    SweepPlan plan;
    plan.shard = shard;
    plan.shards = 3;
    RunSweep(sweep, plan, (dir / "sharded").string(), nullptr);  // shards share a folder
  }
  const MergedSweep whole = MergeFolder(dir / "whole"), sharded = MergeFolder(dir / "sharded");
  EXPECT_EQ(whole.json, sharded.json);
  EXPECT_EQ(whole.csv, sharded.csv);
  // One row per point, and the noisier points have the larger errors.
  EXPECT_EQ(std::count(whole.csv.begin(), whole.csv.end(), '\n'), 5);
  const auto json = nlohmann::json::parse(whole.json);
  const double quiet = json["points"][0]["figures"]["methods.serial.rms_error_rad"]["mean"];
  const double noisy = json["points"][2]["figures"]["methods.serial.rms_error_rad"]["mean"];
  EXPECT_GT(noisy, 2.0 * quiet);
  // The swept cut is seen: at 0 every tick counts.
  EXPECT_EQ(json["points"][0]["figures"]["methods.classic.phi_ticks"]["mean"], 300.0);
  EXPECT_LT(json["points"][1]["figures"]["methods.classic.phi_ticks"]["mean"].get<double>(), 300.0);
}

TEST_F(Sweep, AResumedShardDoesNotRedoItsFinishedRuns) {
  const fs::path dir = testing::FreshTestDir();
  const io::SweepSpec sweep = io::LoadSweepFile(kSmall, false);
  RunSweep(sweep, SweepPlan{}, (dir / "whole").string(), nullptr);
  // A shard cut short: the first three runs whole, the fourth's block without its status.
  const std::string text = testing::ReadFile(dir / "whole" / "sweep_0_of_1.csv");
  std::size_t at = 0;
  for (int closed = 0; closed < 3; ++closed) at = text.find(",status,", at) + 1;
  at = text.find('\n', at) + 1;
  const std::size_t cut = text.find(",cpu_s,", at);  // in the middle of the fourth block
  fs::create_directories(dir / "cut");
  std::ofstream(dir / "cut" / "sweep_0_of_1.csv") << text.substr(0, text.rfind('\n', cut) + 1);
  EXPECT_EQ(io::ReadSweepRows({(dir / "cut" / "sweep_0_of_1.csv").string()}).runs.size(), 3u);
  SweepPlan resume;
  resume.resume = true;
  const SweepCost cost = RunSweep(sweep, resume, (dir / "cut").string(), nullptr);
  EXPECT_EQ(cost.runs, 5);  // 8 - 3
  EXPECT_EQ(MergeFolder(dir / "cut").json, MergeFolder(dir / "whole").json);
}

TEST_F(Sweep, MergeRefusesWhatIsNotOneWholeSweep) {
  const fs::path dir = testing::FreshTestDir();
  const io::SweepSpec sweep = io::LoadSweepFile(kSmall, false);
  SweepPlan half;
  half.shards = 2;
  RunSweep(sweep, half, (dir / "a").string(), nullptr);
  try {
    MergeFolder(dir / "a");
    ADD_FAILURE() << "merged half a sweep";
  } catch (const io::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("4 of 8 runs missing: 1 (sweep_1_of_2.csv)"),
              std::string::npos)
        << error.what();
  }
  // A shard of another sweep (another grid) among them.
  const std::string other =
      WriteSweep(dir,
                 "seeds: {first: 3, count: 2}\ngrid:\n  sensors.passive.noise_deg: [0.01, 0.2]\n"
                 "  controllers[0].params.phi_min_theta_deg: [0, 5]\n");
  SweepPlan second = half;
  second.shard = 1;
  RunSweep(io::LoadSweepFile(other, false), second, (dir / "a").string(), nullptr);
  try {
    MergeFolder(dir / "a");
    ADD_FAILURE() << "merged two sweeps";
  } catch (const io::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("shards of different sweeps do not merge"),
              std::string::npos)
        << error.what();
  }
  // The same shard given twice.
  RunSweep(sweep, SweepPlan{}, (dir / "b").string(), nullptr);
  const std::string file = (dir / "b" / "sweep_0_of_1.csv").string();
  EXPECT_THROW(io::ReadSweepRows({file, file}), io::InputError);
}

// `seeds: {hold_device: true}`: every seed runs the scenario's one device (its device.yaml the
// same), the trial drawn again; without it each seed is another device.
TEST_F(Sweep, HoldDeviceRunsOneDeviceOverTheSeeds) {
  const fs::path dir = testing::FreshTestDir();
  std::ofstream(dir / "scenario.yaml")
      << "duration_s: 0.2\ndevice: {tolerances: {link_angle_std_deg: 0.05}}\n"
         "hand: {kind: random, seed: 1, segment_s: 0.2}\nsensors: {preset: realistic, seed: 1}\n";
  const auto device_files = [&](const std::string& name, const std::string& seeds) {
    const std::string path = (dir / (name + ".yaml")).string();
    std::ofstream(path) << "scenario: scenario.yaml\nseeds: " << seeds
                        << "\ngrid:\n  sensors.passive.noise_deg: [0.01]\n";
    const io::SweepSpec sweep = io::LoadSweepFile(path, false);
    SweepPlan plan;
    plan.keep_runs = true;
    RunSweep(sweep, plan, (dir / name).string(), nullptr);
    return std::make_pair(testing::ReadFile(dir / name / "run_p0000_s3" / "device.yaml"),
                          testing::ReadFile(dir / name / "run_p0000_s4" / "device.yaml"));
  };
  const auto [held_3, held_4] = device_files("held", "{first: 3, count: 2, hold_device: true}");
  ASSERT_FALSE(held_3.empty());
  const auto strip = [](const std::string& text) {  // the comment and written_by name the seed
    return text.substr(text.find("device_seed:"));
  };
  EXPECT_EQ(strip(held_3), strip(held_4));
  const auto [both_3, both_4] = device_files("both", "{first: 3, count: 2}");
  ASSERT_FALSE(both_3.empty());
  EXPECT_NE(strip(both_3), strip(both_4));
  // Two sweeps that differ only in it are two sweeps.
  EXPECT_NE(io::LoadSweepFile((dir / "held.yaml").string(), false).id,
            io::LoadSweepFile((dir / "both.yaml").string(), false).id);
}

}  // namespace
}  // namespace spmtwin::studies
