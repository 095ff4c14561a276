#include "studies/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "io/input_error.h"
#include "io/output_folder.h"
#include "io/stop_request.h"
#include "sim/runner/scenario_runner.h"
#include "sim/runner/scenario_seed.h"
#include "studies/worker_threads.h"

namespace spmtwin::studies {

namespace fs = std::filesystem;

double StudentT95(int dof) {
  // t_{0.975, dof}: exact values to 3 decimals; 1.96 beyond 120 (the normal limit).
  static const double kTable[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                  2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                  2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                  2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return NAN;
  if (dof <= 30) return kTable[dof - 1];
  if (dof <= 40) return 2.042 + (2.021 - 2.042) * (dof - 30) / 10.0;
  if (dof <= 60) return 2.021 + (2.000 - 2.021) * (dof - 40) / 20.0;
  if (dof <= 120) return 2.000 + (1.980 - 2.000) * (dof - 60) / 60.0;
  return 1.96;
}

namespace {

// This shard's outputs: its CSV (and its temporary forms) and its seeds' folders.
bool IsShardOutput(const std::string& name, const MonteCarloPlan& plan) {
  const std::string file = fmt::format("montecarlo_{}_of_{}.csv", plan.shard, plan.shards);
  if (name.rfind(file, 0) == 0) return true;
  unsigned seed = 0;
  if (std::sscanf(name.c_str(), "seed_%u", &seed) != 1 || name != fmt::format("seed_{}", seed))
    return false;
  const std::int64_t index = static_cast<std::int64_t>(seed) - plan.first_seed;
  return index >= 0 && index < plan.seeds && index % plan.shards == plan.shard;
}

// One seed's rows, one per method, from its run's summary.
std::vector<io::MonteCarloRow> RowsOf(std::uint32_t seed, const sim::RunSummary& summary,
                                      const std::vector<kin::FkmMethod>& methods) {
  std::vector<io::MonteCarloRow> rows;
  const std::vector<sim::MethodFigures> figures = sim::MethodFiguresOf(summary.json);
  for (kin::FkmMethod method : methods) {
    io::MonteCarloRow row{seed, std::string(kin::MethodName(method)),
                          std::string(sim::ToString(summary.status))};
    // A run that did not end ok has no figures (NaN), not the partial ones of its summary.
    for (const sim::MethodFigures& m : figures) {
      if (m.method != row.method || summary.status != sim::RunStatus::kOk) continue;
      row.phi_mean_rad = m.phi_error_mean_rad;
      row.phi_std_rad = m.phi_error_std_rad;
      row.rms_error_rad = m.rms_error_rad;
      row.max_error_rad = m.max_error_rad;
      row.failures = static_cast<double>(m.failures);
      row.nees_mean = m.nees_mean;
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

namespace {

// One shard of a campaign being run: the seeds still to do, the shard file, and what the
// workers share (the writer, the rows, the progress; under one mutex).
class ShardRun {
 public:
  ShardRun(const io::Scenario& scenario, const MonteCarloPlan& plan, const std::string& output_dir,
           std::FILE* progress, sim::ModelCache& models)
      : scenario_(scenario),
        models_(models),
        plan_(plan),
        output_dir_(output_dir),
        progress_(progress),
        methods_(sim::FkmMethodsOf(scenario)),
        campaign_{scenario.name, plan.first_seed, plan.seeds, plan.shards,
                  plan.hold_device ? "trial" : "both"},
        file_(
            (fs::path(output_dir) / fmt::format("montecarlo_{}_of_{}.csv", plan.shard, plan.shards))
                .string()) {
    if (methods_.empty()) {
      throw io::InputError(scenario.source +
                           ": controllers: a Monte Carlo campaign measures the fkm_monitor's "
                           "figures; the scenario has none");
    }
  }

  std::vector<io::MonteCarloRow> Run() {
    std::error_code no_file;
    const bool resuming = plan_.resume && fs::is_regular_file(file_, no_file);
    if (resuming) LoadFinished();
    if (retried_ > 0 && progress_ != nullptr)
      fmt::print(progress_,
                 "spmtwin montecarlo: --resume: {} seed(s) that failed before run again\n",
                 retried_);
    for (int i = 0; i < plan_.seeds; ++i) {
      const std::uint32_t seed = plan_.first_seed + static_cast<std::uint32_t>(i);
      if (i % plan_.shards == plan_.shard && !done_.count(seed)) seeds_.push_back(seed);
    }
    finished_ = done_.size();
    writer_ = std::make_unique<io::MonteCarloCsvWriter>(file_, campaign_, resuming);
    RunOnThreads(plan_.jobs, [this] { Work(); });
    if (write_error_) std::rethrow_exception(write_error_);
    writer_->Commit();
    if (interrupted_ || io::StopRequested()) {
      throw io::Interrupted(
          fmt::format("{}: interrupted by {} with {} of {} seeds of this shard finished (their "
                      "rows are in the file); run again with --resume to finish",
                      file_, io::StopSignalName(), finished_, Total()));
    }
    std::sort(rows_.begin(), rows_.end(),
              [](const io::MonteCarloRow& a, const io::MonteCarloRow& b) {
                return a.seed != b.seed ? a.seed < b.seed : a.method < b.method;
              });
    return rows_;
  }

 private:
  std::size_t Total() const { return seeds_.size() + done_.size(); }

  // --resume: the rows already in the file, checked to be of this campaign; the seeds with
  // a row for every method are done.
  void LoadFinished() {
    const io::MonteCarloTable previous = io::ReadMonteCarloRows({file_});
    if (!previous.rows.empty() && !(previous.campaign == campaign_)) {
      throw io::InputError(fmt::format(
          "{}: --resume: the file holds another campaign (scenario '{}', {} seeds "
          "from {}, {} shards, draws {})",
          file_, previous.campaign.scenario, previous.campaign.seeds, previous.campaign.first_seed,
          previous.campaign.shards, previous.campaign.draws));
    }
    // A seed is done when each method has its row and the run ended ok; a failed seed's rows
    // are dropped from the file and the seed runs again.
    std::map<std::uint32_t, std::size_t> ok_per_seed;
    for (const io::MonteCarloRow& r : previous.rows) ok_per_seed[r.seed] += r.status == "ok";
    for (const auto& [seed, count] : ok_per_seed) {
      if (count == methods_.size()) done_.insert(seed);
    }
    for (const io::MonteCarloRow& r : previous.rows)
      if (done_.count(r.seed)) rows_.push_back(r);
    if (rows_.size() != previous.rows.size()) {
      io::MonteCarloCsvWriter::Rewrite(file_, campaign_, rows_);
      retried_ = ok_per_seed.size() - done_.size();
    }
  }

  // A worker: takes the next seed until none is left, a stop is asked or a write failed.
  void Work() {
    for (std::size_t k = next_++; k < seeds_.size() && !io::StopRequested() && !write_failed_;
         k = next_++) {
      sim::RunSummary summary;
      try {
        const io::Scenario seeded =
            sim::WithSeed(scenario_, seeds_[k],
                          plan_.hold_device ? sim::SeedDraws::kTrial : sim::SeedDraws::kBoth);
        const sim::RunOptions options{
            .write_log = false, .snapshots = false, .overwrite = true, .models = &models_};
        summary = sim::RunScenario(
            seeded, (fs::path(output_dir_) / fmt::format("seed_{}", seeds_[k])).string(), nullptr,
            options);
      } catch (const io::OutputError& error) {  // its folder or files: a full disk
        summary.status = sim::RunStatus::kIoError;
        summary.message = error.what();
      } catch (const std::exception& error) {
        summary.status = sim::RunStatus::kError;
        summary.message = error.what();
      }
      Finish(seeds_[k], summary);
    }
  }

  // A seed's rows to the file and the progress line; an interrupted seed is not finished.
  void Finish(std::uint32_t seed, const sim::RunSummary& summary) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (summary.status == sim::RunStatus::kInterrupted) {
      interrupted_ = true;  // --resume runs it again
      return;
    }
    const std::vector<io::MonteCarloRow> seed_rows = RowsOf(seed, summary, methods_);
    try {
      writer_->AddSeed(seed_rows);
    } catch (...) {
      if (!write_error_) write_error_ = std::current_exception();
      write_failed_ = true;  // the other workers stop; Run() reports it
    }
    rows_.insert(rows_.end(), seed_rows.begin(), seed_rows.end());
    ++finished_;
    if (progress_ == nullptr) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double ran = static_cast<double>(finished_ - done_.size());
    fmt::print(progress_, "spmtwin montecarlo: seed {} {}{} ({}/{}, about {:.0f} s left)\n", seed,
               sim::ToString(summary.status), summary.message.empty() ? "" : ": " + summary.message,
               finished_, Total(), elapsed / ran * static_cast<double>(Total() - finished_));
    std::fflush(progress_);
  }

  const io::Scenario& scenario_;
  sim::ModelCache& models_;  // every seed's model copied from one compile
  const MonteCarloPlan& plan_;
  const std::string output_dir_;
  std::FILE* progress_;
  const std::vector<kin::FkmMethod> methods_;
  const io::MonteCarloCampaign campaign_;
  const std::string file_;
  std::vector<std::uint32_t> seeds_;
  std::set<std::uint32_t> done_;
  std::unique_ptr<io::MonteCarloCsvWriter> writer_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> write_failed_{false};
  std::mutex mutex_;  // guards what follows
  std::vector<io::MonteCarloRow> rows_;
  std::size_t finished_ = 0;
  std::size_t retried_ = 0;  // --resume: failed seeds of the previous run, run again
  bool interrupted_ = false;
  std::exception_ptr write_error_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

std::vector<io::MonteCarloRow> RunMonteCarlo(const io::Scenario& scenario,
                                             const MonteCarloPlan& plan,
                                             const std::string& output_dir, std::FILE* progress) {
  sim::ModelCache models;
  // What only the twin checks, before any file; no plugin loaded (each seed's run loads it).
  sim::CheckTwinBuilds(scenario, &models, sim::Plugins::kCheckFilesOnly);
  ShardRun shard(scenario, plan, output_dir, progress, models);  // touches no file either
  const io::OutputFolder folder(
      output_dir,
      [&](const std::string& name) { return !plan.resume && IsShardOutput(name, plan); },
      plan.overwrite, fmt::format(".spmtwin-montecarlo_{}_of_{}.lock", plan.shard, plan.shards));
  return shard.Run();
}

namespace {

MonteCarloFigure Figure(const std::vector<double>& values) {
  MonteCarloFigure f;
  f.n = static_cast<int>(values.size());
  if (f.n == 0) return f;
  double sum = 0.0;
  for (double v : values) sum += v;
  f.mean = sum / f.n;
  double squares = 0.0;
  for (double v : values) squares += (v - f.mean) * (v - f.mean);
  f.std = f.n > 1 ? std::sqrt(squares / (f.n - 1)) : 0.0;
  f.ci95_half_width =
      f.n > 1 ? StudentT95(f.n - 1) * f.std / std::sqrt(static_cast<double>(f.n)) : NAN;
  f.min = *std::min_element(values.begin(), values.end());
  f.max = *std::max_element(values.begin(), values.end());
  return f;
}

}  // namespace

std::string MergeMonteCarlo(const io::MonteCarloTable& table) {
  const std::vector<std::uint32_t> missing = io::MissingSeeds(table);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 20; ++i) {
      const int shard =
          static_cast<int>((missing[i] - table.campaign.first_seed) % table.campaign.shards);
      list += fmt::format("{}{} (montecarlo_{}_of_{}.csv)", i == 0 ? "" : ", ", missing[i], shard,
                          table.campaign.shards);
    }
    throw io::InputError(
        fmt::format("merge: the shards are not the whole campaign of scenario '{}': {} of {} "
                    "seeds missing: {}{}",
                    table.campaign.scenario, missing.size(), table.campaign.seeds, list,
                    missing.size() > 20 ? ", ..." : ""));
  }
  // Seeds in order, whatever the shards were, so that the sums are the same.
  const std::vector<io::MonteCarloRow>& sorted = table.rows;
  std::map<std::string, std::map<std::string, std::vector<double>>> values;
  std::map<std::string, int> not_ok;
  std::set<std::uint32_t> seeds;
  for (const io::MonteCarloRow& r : sorted) {
    seeds.insert(r.seed);
    if (r.status != "ok") {
      ++not_ok[r.method];
      continue;
    }
    auto& m = values[r.method];
    m["phi_mean_rad"].push_back(r.phi_mean_rad);
    m["phi_mean_abs_rad"].push_back(std::abs(r.phi_mean_rad));  // the calibration error's size
    m["phi_std_rad"].push_back(r.phi_std_rad);
    m["rms_error_rad"].push_back(r.rms_error_rad);
    m["max_error_rad"].push_back(r.max_error_rad);
    if (std::isfinite(r.nees_mean)) m["nees_mean"].push_back(r.nees_mean);
  }
  if (values.empty()) {
    throw io::InputError(fmt::format(
        "merge: {}: no run of the campaign of scenario '{}' ended ok ({} seeds): nothing to merge",
        fmt::join(table.files, ", "), table.campaign.scenario, seeds.size()));
  }
  nlohmann::ordered_json j;
  j["scenario"] = table.campaign.scenario;
  j["seeds"] = seeds.size();
  j["draws"] = table.campaign.draws;  // both: a device per seed; trial: one device held
  j["interval"] = "95 % interval of the mean over seeds: mean +- t(0.975, n - 1) std / sqrt(n)";
  for (const auto& [method, figures] : values) {
    nlohmann::ordered_json m;
    m["runs_not_ok"] = not_ok[method];
    for (const auto& [name, list] : figures) {
      const MonteCarloFigure f = Figure(list);
      m[name] = {{"n", f.n},     {"mean", f.mean},
                 {"std", f.std}, {"ci95_half_width", f.ci95_half_width},
                 {"min", f.min}, {"max", f.max}};
    }
    j["methods"][method] = m;
  }
  return j.dump(2) + "\n";
}

}  // namespace spmtwin::studies
