#include "apps/spmtwin/study_commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "apps/spmtwin/io_streams.h"
#include "io/csv_table.h"
#include "io/geometry_file.h"
#include "io/input_error.h"
#include "io/montecarlo_csv.h"
#include "io/output_folder.h"
#include "io/scenario_file.h"
#include "io/sweep_csv.h"
#include "io/sweep_file.h"
#include "io/thresholds_file.h"
#include "io/yaml_fields.h"
#include "sim/runner/scenario_runner.h"
#include "src/core/units.h"
#include "src/fkm/fkm_solver.h"
#include "src/master/dexterity_map.h"
#include "studies/monte_carlo.h"
#include "studies/sweep.h"

namespace spmtwin::app {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = kin::kDegToRad;

// "i/K" with 0 <= i < K.
std::pair<int, int> ParseShard(const std::string& text) {
  int shard = 0, shards = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> shard >> slash >> shards) || slash != '/' || !(in >> std::ws).eof() || shards < 1 ||
      shard < 0 || shard >= shards) {
    throw io::InputError(fmt::format("--shard: expected i/K with 0 <= i < K, got '{}'", text));
  }
  return {shard, shards};
}

// The default --jobs: this machine's cores (at least 1, at most the option's 256).
int DefaultJobs() {
  return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 256u));
}

struct MonteCarloOptions {
  bool resume = false, overwrite = false, hold_device = false;
  std::string scenario, shard = "0/1", out;
  int seeds = 10, jobs = DefaultJobs();
  std::uint32_t first_seed = 1;
};

// Each seed's status (a seed failed when any of its methods' rows did not end ok).
std::map<std::uint32_t, std::string> SeedStatuses(const std::vector<io::MonteCarloRow>& rows) {
  std::map<std::uint32_t, std::string> statuses;
  for (const io::MonteCarloRow& r : rows) {
    std::string& status = statuses[r.seed];
    if (status.empty() || status == "ok") status = r.status;
  }
  return statuses;
}

// A campaign's exit code: 0 when every run ended ok; else it says how many did not, by status,
// and exits 4 when any could not write its outputs (io_error), 1 otherwise.
template <typename Key>
int CampaignExitCode(const char* command, const char* what,
                     const std::map<Key, std::string>& statuses) {
  std::map<std::string, long> by_status;
  for (const auto& [key, status] : statuses) ++by_status[status];
  const long ok = by_status.count("ok") ? by_status.at("ok") : 0;
  const long failed = static_cast<long>(statuses.size()) - ok;
  if (failed == 0) return 0;
  std::string list;
  for (const auto& [status, n] : by_status)
    if (status != "ok") list += fmt::format("{}{}: {}", list.empty() ? "" : ", ", status, n);
  fmt::print(stderr, "{}: {} of {} {}s did not end ok ({}); --resume runs them again\n", command,
             failed, statuses.size(), what, list);
  return by_status.count("io_error") ? kExitOutputError : 1;
}

int RunMonteCarloCommand(const MonteCarloOptions& o) {
  studies::MonteCarloPlan plan;
  plan.first_seed = o.first_seed;
  plan.seeds = o.seeds;
  plan.jobs = o.jobs;
  plan.resume = o.resume;
  plan.overwrite = o.overwrite;
  plan.hold_device = o.hold_device;
  std::tie(plan.shard, plan.shards) = ParseShard(o.shard);
  const io::Scenario scenario = io::LoadScenarioFile(o.scenario);  // its twin: RunMonteCarlo's
  const std::string out = o.out.empty() ? scenario.output_dir + "_montecarlo" : o.out;
  const auto rows = studies::RunMonteCarlo(scenario, plan, out, stderr);
  fmt::print(stderr, "spmtwin montecarlo: {} rows in {}/montecarlo_{}_of_{}.csv\n", rows.size(),
             out, plan.shard, plan.shards);
  return CampaignExitCode("spmtwin montecarlo", "seed", SeedStatuses(rows));
}

struct SweepOptions {
  bool resume = false, overwrite = false, allow_large = false, check = false, keep_runs = false;
  std::string sweep, shard = "0/1", out;
  int jobs = DefaultJobs();
};

int RunSweepCommand(const SweepOptions& o) {
  studies::SweepPlan plan;
  plan.jobs = o.jobs;
  plan.resume = o.resume;
  plan.overwrite = o.overwrite;
  plan.keep_runs = o.keep_runs;
  std::tie(plan.shard, plan.shards) = ParseShard(o.shard);
  const io::SweepSpec sweep = io::LoadSweepFile(o.sweep, o.allow_large);
  if (o.check) {
    studies::CheckSweep(sweep);
    fmt::print(
        stderr,
        "spmtwin sweep: '{}' checked: {} points x {} seeds = {} runs, every point's scenario read, "
        "the twin of one point per value of each key built\n",
        sweep.name, sweep.points.size(), sweep.seeds, sweep.runs());
    return 0;
  }
  const std::string out = o.out.empty() ? "out/sweep_" + sweep.name : o.out;
  fmt::print(
      stderr,
      "spmtwin sweep: '{}': {} points x {} seeds = {} runs, shard {}/{} ({} runs), {} jobs\n",
      sweep.name, sweep.points.size(), sweep.seeds, sweep.runs(), plan.shard, plan.shards,
      (sweep.runs() - plan.shard + plan.shards - 1) / plan.shards, plan.jobs);
  const studies::SweepCost cost = studies::RunSweep(sweep, plan, out, stderr);
  const double cores = static_cast<double>(std::max(1, plan.jobs));
  fmt::print(stderr,
             "spmtwin sweep: {} runs in {:.2f} s wall; their CPU time {:.2f} s, / {} jobs = {:.2f} "
             "s; wall / that "
             "= {:.2f}; overhead {:.1f} ms per run. Rows in {}/sweep_{}_of_{}.csv\n",
             cost.runs, cost.wall_s, cost.cpu_s, plan.jobs, cost.cpu_s / cores,
             cost.cpu_s > 0 ? cost.wall_s / (cost.cpu_s / cores) : 0.0,
             cost.runs > 0
                 ? 1e3 * (cost.wall_s * cores - cost.cpu_s) / static_cast<double>(cost.runs)
                 : 0.0,
             out, plan.shard, plan.shards);
  return CampaignExitCode("spmtwin sweep", "run", cost.statuses);
}

struct MergeOptions {
  std::vector<std::string> files;
  std::string out, csv;
};

int RunMerge(const MergeOptions& o) {
  if (!o.files.empty() && io::IsSweepShardFile(o.files.front())) {
    const io::SweepTable table = io::ReadSweepRows(o.files);
    std::string csv = o.csv;
    if (csv.empty() && !o.out.empty() && o.out != "-")
      csv = fs::path(o.out).replace_extension(".csv").string();
    RefuseOutputOverInputs(o.out, o.files);
    RefuseOutputOverInputs(csv, o.files, o.csv.empty() ? "the table (--out with .csv)" : "--csv");
    const studies::MergedSweep merged = studies::MergeSweep(table);
    io::WriteWholeFile(o.out, merged.json);
    if (!csv.empty()) io::WriteWholeFile(csv, merged.csv);
    fmt::print(stderr,
               "spmtwin merge: sweep '{}', {} runs ({} not ok, left out of the figures){}{}\n",
               table.campaign.name, table.campaign.runs, merged.runs_not_ok,
               o.out.empty() ? "" : " -> " + o.out, csv.empty() ? "" : " and " + csv);
    return 0;
  }
  if (!o.csv.empty())
    throw io::InputError(
        "--csv: the per-point table of a sweep's shards; these are Monte Carlo shards");
  RefuseOutputOverInputs(o.out, o.files);
  const io::MonteCarloTable table = io::ReadMonteCarloRows(o.files);
  io::WriteWholeFile(o.out, studies::MergeMonteCarlo(table));
  const long not_ok = std::count_if(table.rows.begin(), table.rows.end(),
                                    [](const io::MonteCarloRow& r) { return r.status != "ok"; });
  fmt::print(stderr,
             "spmtwin merge: {} seeds of scenario '{}' x {} methods ({} rows not ok, left out of "
             "the figures){}\n",
             table.campaign.seeds, table.campaign.scenario, table.methods.size(), not_ok,
             o.out.empty() ? "" : " -> " + o.out);
  return 0;
}

bool IsDexterityOutput(const std::string& name) { return name.rfind("dexterity_phi", 0) == 0; }

struct DexterityOptions {
  bool overwrite = false;
  std::string geometry, out = "out/dexterity";
  std::vector<double> phi_deg{-50.0, 0.0, 50.0};
  int psi_steps = 121, theta_steps = 61;
  double theta_max_deg = 60.0;
};

int RunDexterity(const DexterityOptions& o) {
  const kin::MasterGeometry geometry = io::MasterGeometryOrDefault(o.geometry);
  const io::OutputFolder folder(o.out, IsDexterityOutput, o.overwrite);
  for (double phi : o.phi_deg) {
    if (io::StopRequested())
      throw Interruption("before the map for phi = " + fmt::format("{} deg", phi));
    const auto cells = kin::DexterityMap(geometry, phi * kDeg, -kin::kPi, kin::kPi, o.psi_steps,
                                         o.theta_max_deg * kDeg, o.theta_steps);
    const std::string file =
        (fs::path(o.out) / fmt::format("dexterity_phi{:+.0f}.csv", phi)).string();
    io::OutputFile output(file, io::OutputFile::Mode::kReplace);
    io::CsvWriter csv(&output);
    csv.Header(
        {"psi_deg", "theta_deg", "phi_deg", "status", "dexterity", "det_A", "det_A_sign_changed"});
    int reachable = 0;
    double lowest = 1.0;
    for (const kin::DexterityCell& c : cells) {
      csv.Number(c.psi / kDeg)
          .Number(c.theta / kDeg)
          .Number(c.phi / kDeg)
          .Text(kin::ToString(c.status));
      csv.Number(c.dexterity).Number(c.det_A).Integer(c.det_A_sign_changed);
      csv.EndRow();
      if (kin::HasValue(c.status)) {
        ++reachable;
        lowest = std::min(lowest, c.dexterity);
      }
    }
    output.Commit();
    fmt::print(stderr, "spmtwin dexterity: {} ({} cells, {} reachable, lowest dexterity {:.3f})\n",
               file, cells.size(), reachable, lowest);
  }
  return 0;
}

struct CheckOptions {
  std::string scenario, thresholds, out;
  bool overwrite = false;
};

// Runs the scenario and compares its figures with the thresholds file; 3 when any is
// exceeded.
int RunCheck(const CheckOptions& o) {
  const std::vector<io::Threshold> thresholds = io::LoadThresholds(o.thresholds);
  io::Scenario scenario = io::LoadScenarioFile(o.scenario);
  scenario.also_read.emplace_back("thresholds", o.thresholds);  // in the run's provenance
  sim::BuiltTwin twin = sim::CheckTwinBuilds(scenario);         // the twin checked is the one run
  const std::string out = o.out.empty() ? scenario.output_dir : o.out;
  const sim::RunSummary summary =
      sim::RunScenario(std::move(twin), out, nullptr,
                       {.write_log = true, .snapshots = false, .overwrite = o.overwrite});
  if (!summary.ok()) {
    fmt::print(stderr, "spmtwin check: the run did not finish: {}\n", summary.message);
    return 1;
  }
  const std::vector<sim::MethodFigures> produced = sim::MethodFiguresOf(summary.json);
  int exceeded = 0;
  for (const io::Threshold& t : thresholds) {
    const auto m = std::find_if(produced.begin(), produced.end(),
                                [&](const sim::MethodFigures& f) { return f.method == t.method; });
    if (m == produced.end()) {
      throw io::InputError(
          fmt::format("{}: methods.{}: the run of {} did not produce this method (its "
                      "fkm_monitor's methods are set in the scenario)",
                      o.thresholds, t.method, o.scenario));
    }
    const double measured = t.key == io::kCheckedFigures[0] ? std::abs(m->phi_error_mean_rad) / kDeg
                            : t.key == io::kCheckedFigures[1] ? m->phi_error_std_rad / kDeg
                            : t.key == io::kCheckedFigures[2] ? m->rms_error_rad / kDeg
                                                              : m->max_error_rad / kDeg;
    const bool ok = measured <= t.limit;
    exceeded += !ok;
    fmt::print(stderr, "  {:<9} {:<24} {:.6f} {} threshold {:.6f}{}\n", t.method, t.key, measured,
               ok ? "<=" : "> ", t.limit, ok ? "" : "   WORSE");
  }
  if (exceeded > 0) {
    fmt::print(stderr, "spmtwin check: {} figure(s) worse than their thresholds in {}\n", exceeded,
               o.thresholds);
    return 3;
  }
  fmt::print(stderr, "spmtwin check: all {} figures within their thresholds ({})\n",
             thresholds.size(), o.thresholds);
  return 0;
}

// The `spmtwin montecarlo` subcommand: its options and what runs it.
void AddMonteCarloCommand(CLI::App& app, int& exit_code) {
  auto mc = std::make_shared<MonteCarloOptions>();
  CLI::App* montecarlo = app.add_subcommand(
      "montecarlo",
      "Runs a scenario over many seeds (random hand, sensor noise, fixture error), in parallel;\n"
      "writes montecarlo_<i>_of_<K>.csv, one row per seed and method. Spread a sweep over\n"
      "machines with --shard i/K and combine the files with `spmtwin merge`.");
  montecarlo->add_option("scenario", mc->scenario, "Scenario file")->required();
  montecarlo->add_option("--seeds", mc->seeds, "Number of seeds")
      ->default_str("10")
      ->check(CLI::Range(1, 1000000));
  montecarlo->add_option("--first-seed", mc->first_seed, "First seed")->default_str("1");
  montecarlo->add_option("--jobs", mc->jobs, "Parallel runs on this machine (default: its cores)")
      ->default_str(std::to_string(DefaultJobs()))
      ->check(CLI::Range(1, 256));
  montecarlo
      ->add_option("--shard", mc->shard,
                   "This machine's share i/K (0 <= i < K): seeds whose index mod K is i")
      ->default_str("0/1");
  montecarlo->add_option("--out", mc->out, "Output folder (default: <scenario output>_montecarlo)");
  montecarlo->add_flag("--resume", mc->resume,
                       "Go on with an interrupted campaign: the seeds already in this shard's file "
                       "are not run again");
  montecarlo->add_flag("--overwrite", mc->overwrite,
                       "Replace a previous campaign's files in the folder");
  montecarlo->add_flag("--hold-device", mc->hold_device,
                       "One device for every seed (the scenario's: its as-built, sensor and "
                       "fixture errors and bench procedures); each seed draws the trial only "
                       "(hand, noise)");
  montecarlo->callback(
      [mc, &exit_code] { exit_code = Guarded([&] { return RunMonteCarloCommand(*mc); }); });
}

// The `spmtwin sweep` subcommand: its options and what runs it.
void AddSweepCommand(CLI::App& app, int& exit_code) {
  auto sw = std::make_shared<SweepOptions>();
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Runs a scenario at every point of a sweep file (a grid or random draws of scenario keys),\n"
      "each point over its seeds, in parallel; writes sweep_<i>_of_<K>.csv, each run's figures as\n"
      "it finishes. Every point is checked before the first run. Spread it over machines with\n"
      "--shard i/K (scripts/slurm/, GNU parallel) and combine the files with `spmtwin merge`.");
  sweep->add_option("sweep", sw->sweep, "Sweep file (e.g. sweeps/theta2B_encoder.yaml)")
      ->required();
  sweep->add_option("--jobs", sw->jobs, "Parallel runs on this machine (default: its cores)")
      ->default_str(std::to_string(DefaultJobs()))
      ->check(CLI::Range(1, 256));
  sweep
      ->add_option("--shard", sw->shard,
                   "This machine's share i/K (0 <= i < K): runs whose index mod K is i")
      ->default_str("0/1");
  sweep->add_option("--out", sw->out, "Output folder (default: out/sweep_<name>)");
  sweep->add_flag("--resume", sw->resume,
                  "Go on with an interrupted shard: runs already in its file are not redone");
  sweep->add_flag("--overwrite", sw->overwrite, "Replace a previous sweep's files in the folder");
  sweep->add_flag("--check", sw->check, "Check the sweep (every point) and run nothing");
  sweep->add_flag("--keep-runs", sw->keep_runs,
                  "Also write each run's summary.json into run_<id>/");
  sweep->add_flag(
      "--allow-large", sw->allow_large,
      fmt::format("Run a sweep of more than {} runs", io::kMaxSweepRunsWithoutAllowLarge));
  sweep->callback([sw, &exit_code] { exit_code = Guarded([&] { return RunSweepCommand(*sw); }); });
}

// The `spmtwin merge` subcommand: its options and what runs it.
void AddMergeCommand(CLI::App& app, int& exit_code) {
  auto merge_options = std::make_shared<MergeOptions>();
  CLI::App* merge = app.add_subcommand(
      "merge",
      "Combines shard files: Monte Carlo shards into per-method figures with 95 % intervals "
      "(JSON);\n"
      "sweep shards into one row per point, every figure's mean and 95 % interval (JSON and CSV).");
  merge
      ->add_option("files", merge_options->files, "montecarlo_*_of_*.csv or sweep_*_of_*.csv files")
      ->required();
  merge->add_option("--out", merge_options->out, "Output JSON (default: standard output)");
  merge->add_option("--csv", merge_options->csv,
                    "Sweeps: the per-point CSV (default: --out with .csv)");
  merge->callback([merge_options, &exit_code] {
    exit_code = Guarded([&] { return RunMerge(*merge_options); });
  });
}

// The `spmtwin dexterity` subcommand: its options and what runs it.
void AddDexterityCommand(CLI::App& app, int& exit_code) {
  auto dex = std::make_shared<DexterityOptions>();
  CLI::App* dexterity = app.add_subcommand(
      "dexterity",
      "Dexterity 1/cond(J) over a (psi, theta) grid for fixed phi (the paper's Figure 7): one CSV\n"
      "per phi with status (unreachable cells), dexterity, det A and det A's sign change.");
  dexterity->add_option("--phi-deg", dex->phi_deg, "Self-rotations (deg)")->default_str("-50 0 50");
  dexterity->add_option("--psi-steps", dex->psi_steps, "Grid steps in psi over [-180, 180] deg")
      ->default_str("121")
      ->check(CLI::Range(2, 2000));
  dexterity
      ->add_option("--theta-steps", dex->theta_steps, "Grid steps in theta over [0, theta-max]")
      ->default_str("61")
      ->check(CLI::Range(2, 2000));
  dexterity->add_option("--theta-max-deg", dex->theta_max_deg, "Largest nutation (deg)")
      ->default_str("60")
      ->check(CLI::Range(0.0, 180.0));
  dexterity->add_option("--geometry", dex->geometry,
                        "Master geometry YAML (default: docs/CONVENTIONS.md)");
  dexterity->add_option("--out", dex->out, "Output folder")->default_str("out/dexterity");
  dexterity->add_flag("--overwrite", dex->overwrite,
                      "Replace the maps of a previous run in the folder");
  dexterity->callback(
      [dex, &exit_code] { exit_code = Guarded([&] { return RunDexterity(*dex); }); });
}

// The `spmtwin check` subcommand: its options and what runs it.
void AddCheckCommand(CLI::App& app, int& exit_code) {
  auto check_options = std::make_shared<CheckOptions>();
  CLI::App* check = app.add_subcommand(
      "check",
      "Accuracy regression: runs a scenario and compares each method's figures with a thresholds\n"
      "file (YAML). Exit code 0: all within; 3: some worse; 1: the run failed; 2: bad input.");
  check->add_option("scenario", check_options->scenario, "Scenario file")->required();
  check->add_option("--thresholds", check_options->thresholds, "Thresholds YAML")->required();
  check->add_option("--out", check_options->out, "Output folder (default: the scenario's)");
  check->add_flag("--overwrite", check_options->overwrite,
                  "Replace the outputs of a previous check in the folder");
  check->callback([check_options, &exit_code] {
    exit_code = Guarded([&] { return RunCheck(*check_options); });
  });
}

}  // namespace

void AddStudyCommands(CLI::App& app, int& exit_code) {
  AddMonteCarloCommand(app, exit_code);
  AddSweepCommand(app, exit_code);
  AddMergeCommand(app, exit_code);
  AddDexterityCommand(app, exit_code);
  AddCheckCommand(app, exit_code);
}

}  // namespace spmtwin::app
