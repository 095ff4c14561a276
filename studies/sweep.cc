#include "studies/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "io/cpu_time.h"
#include "io/csv_table.h"
#include "io/input_error.h"
#include "io/output_folder.h"
#include "io/stop_request.h"
#include "sim/runner/scenario_runner.h"
#include "sim/runner/scenario_seed.h"
#include "studies/monte_carlo.h"
#include "studies/worker_threads.h"

namespace spmtwin::studies {
namespace {

namespace fs = std::filesystem;

// Figures that depend on the wall clock are left out, so that the same sweep gives the same
// merged table, bit for bit, however it was sharded.
bool IsWallClock(const std::string& name) {
  return name == "wall_s" || name == "sim_seconds_per_wall_second" ||
         name == "run_sim_seconds_per_wall_second" || name == "render_wait_s" ||
         (name.size() > 9 && name.compare(name.size() - 9, 9, "_solve_ns") == 0);
}

// Every number of a run's summary.json, by its dotted path; with, per method, the size of
// the phi mean (Table 2's first column).
void Flatten(const nlohmann::ordered_json& node, const std::string& prefix,
             std::map<std::string, double>& out) {
  for (const auto& [key, value] : node.items()) {
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    if (key == "snapshots" || key == "video" || key == "cpu_s" || IsWallClock(key)) continue;
    if (value.is_object()) {
      Flatten(value, name, out);
    } else if (value.is_number()) {
      out[name] = value.get<double>();
      if (key == "phi_error_mean_rad")
        out[prefix + ".phi_error_mean_abs_rad"] = std::abs(value.get<double>());
    }
  }
}

bool IsShardOutput(const std::string& name, const SweepPlan& plan,
                   const std::set<std::string>& run_folders) {
  if (name.rfind(fmt::format("sweep_{}_of_{}.csv", plan.shard, plan.shards), 0) == 0) return true;
  return run_folders.count(name) > 0;
}

class SweepShard {
 public:
  SweepShard(const io::SweepSpec& sweep, const SweepPlan& plan, const std::string& output_dir,
             std::FILE* progress)
      : sweep_(sweep),
        plan_(plan),
        output_dir_(output_dir),
        progress_(progress),
        campaign_{sweep.id, sweep.name, sweep.runs(), plan.shards},
        file_((fs::path(output_dir) / fmt::format("sweep_{}_of_{}.csv", plan.shard, plan.shards))
                  .string()) {
    for (std::size_t p = 0; p < sweep.points.size(); ++p)
      scenarios_.push_back(io::PointScenario(sweep, p));
    for (const io::SweepRun& run : io::SweepRuns(sweep)) all_runs_.push_back(run);
    for (std::size_t r = 0; r < all_runs_.size(); ++r) {
      if (static_cast<int>(r % static_cast<std::size_t>(plan.shards)) == plan.shard)
        run_folders_.insert("run_" + all_runs_[r].id);
    }
  }

  // The points that bound the sweep, each built once.
  void CheckTwins() {
    std::set<std::size_t> points = {0};
    for (std::size_t k = 0; k < sweep_.keys.size(); ++k) {
      std::size_t lowest = 0, highest = 0;
      bool numeric = false;
      std::set<std::string> seen;
      for (std::size_t p = 0; p < sweep_.points.size(); ++p) {
        const std::string& text = sweep_.points[p].text[k];
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end != text.c_str() && *end == '\0') {
          const auto value_of = [&](std::size_t q) {
            return std::strtod(sweep_.points[q].text[k].c_str(), nullptr);
          };
          if (!numeric || v < value_of(lowest)) lowest = p;
          if (!numeric || v > value_of(highest)) highest = p;
          numeric = true;
        } else if (seen.insert(text).second && seen.size() <= 50) {
          points.insert(p);
        }
      }
      if (numeric) points.insert({lowest, highest});
    }
    for (std::size_t p : points) {
      try {
        sim::CheckTwinBuilds(sim::WithSeed(scenarios_[p], sweep_.first_seed, Draws()), &models_,
                             sim::Plugins::kCheckFilesOnly);  // no plugin's code runs here
      } catch (const io::InputError& error) {
        throw io::InputError(
            fmt::format("{}: point {}: the twin refuses it: {}", sweep_.source, p, error.what()));
      }
    }
  }

  const std::set<std::string>& run_folders() const { return run_folders_; }

  SweepCost Run() {
    const auto start = std::chrono::steady_clock::now();
    std::error_code no_file;
    const bool resuming = plan_.resume && fs::is_regular_file(file_, no_file);
    std::set<long> done;
    if (resuming) {
      const io::SweepTable previous = io::ReadSweepRows({file_});
      if (!previous.runs.empty() && !(previous.campaign == campaign_)) {
        throw io::InputError(fmt::format(
            "{}: --resume: the file holds another sweep (id {}, {} runs, {} shards)", file_,
            previous.campaign.id, previous.campaign.runs, previous.campaign.shards));
      }
      // A failed run's block is dropped from the file and the run runs again.
      std::vector<io::SweepRunResult> kept;
      for (const io::SweepRunResult& r : previous.runs) {
        if (r.status != "ok") continue;
        done.insert(r.run);
        statuses_[r.run] = r.status;
        kept.push_back(r);
      }
      if (kept.size() != previous.runs.size()) {
        io::SweepCsvWriter::Rewrite(file_, campaign_, kept);
        if (progress_ != nullptr)
          fmt::print(progress_, "spmtwin sweep: --resume: {} run(s) that failed before run again\n",
                     previous.runs.size() - kept.size());
      }
    }
    for (std::size_t r = 0; r < all_runs_.size(); ++r) {
      if (static_cast<int>(r % static_cast<std::size_t>(plan_.shards)) == plan_.shard &&
          !done.count(static_cast<long>(r)))
        todo_.push_back(static_cast<long>(r));
    }
    resumed_ = done.size();
    writer_ = std::make_unique<io::SweepCsvWriter>(file_, campaign_, resuming);
    RunOnThreads(plan_.jobs, [this] { Work(); });
    if (write_error_) std::rethrow_exception(write_error_);
    writer_->Commit();
    if (interrupted_ || io::StopRequested()) {
      throw io::Interrupted(
          fmt::format("{}: interrupted by {} with {} of {} runs of this shard finished (their rows "
                      "are in the file); run again with --resume to finish",
                      file_, io::StopSignalName(), finished_ + resumed_, todo_.size() + resumed_));
    }
    SweepCost cost;
    cost.runs = static_cast<long>(finished_);
    cost.cpu_s = cpu_s_;
    cost.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cost.statuses = statuses_;
    return cost;
  }

 private:
  sim::SeedDraws Draws() const {
    return sweep_.hold_device ? sim::SeedDraws::kTrial : sim::SeedDraws::kBoth;
  }
  void Work() {
    for (std::size_t k = next_++; k < todo_.size() && !io::StopRequested() && !write_failed_;
         k = next_++) {
      const io::SweepRun& run = all_runs_[static_cast<std::size_t>(todo_[k])];
      sim::RunSummary summary;
      const double cpu_start = io::ThreadCpuSeconds();
      try {
        const io::Scenario seeded = sim::WithSeed(scenarios_[run.point], run.seed, Draws());
        const sim::RunOptions options{.write_log = false,
                                      .snapshots = false,
                                      .overwrite = true,
                                      .write_files = plan_.keep_runs,
                                      .models = &models_};
        summary = sim::RunScenario(seeded, (fs::path(output_dir_) / ("run_" + run.id)).string(),
                                   nullptr, options);
      } catch (const io::OutputError& error) {  // its folder or files: a full disk
        summary.status = sim::RunStatus::kIoError;
        summary.message = error.what();
      } catch (const std::exception& error) {
        summary.status = sim::RunStatus::kError;
        summary.message = error.what();
      }
      io::SweepRunResult result;
      result.run = todo_[k];
      result.point = run.point;
      result.seed = run.seed;
      result.status = std::string(sim::ToString(summary.status));
      for (std::size_t i = 0; i < sweep_.keys.size(); ++i)
        result.keys.emplace_back(sweep_.keys[i], sweep_.points[run.point].text[i]);
      // A run that did not end ok has no figures, not its summary's partial ones.
      if (summary.status == sim::RunStatus::kOk) Flatten(summary.json, "", result.figures);
      result.cpu_s = io::ThreadCpuSeconds() - cpu_start;
      Finish(run, result, summary);
    }
  }

  void Finish(const io::SweepRun& run, const io::SweepRunResult& result,
              const sim::RunSummary& summary) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (summary.status == sim::RunStatus::kInterrupted) {
      interrupted_ = true;
      return;
    }
    try {
      writer_->AddRun(result);
    } catch (...) {
      if (!write_error_) write_error_ = std::current_exception();
      write_failed_ = true;
      return;
    }
    statuses_[result.run] = result.status;
    ++finished_;
    cpu_s_ += result.cpu_s;
    if (progress_ == nullptr) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::size_t total = todo_.size();
    if (finished_ == total || elapsed >= next_progress_s_ ||
        summary.status != sim::RunStatus::kOk) {
      next_progress_s_ = elapsed + 1.0;
      fmt::print(progress_, "spmtwin sweep: run {} {}{} ({}/{}, about {:.0f} s left)\n", run.id,
                 sim::ToString(summary.status),
                 summary.message.empty() ? "" : ": " + summary.message, finished_, total,
                 elapsed / static_cast<double>(finished_) * static_cast<double>(total - finished_));
      std::fflush(progress_);
    }
  }

  const io::SweepSpec& sweep_;
  const SweepPlan& plan_;
  const std::string output_dir_;
  std::FILE* progress_;
  const io::SweepCampaign campaign_;
  const std::string file_;
  std::vector<io::Scenario> scenarios_;  // one per point
  sim::ModelCache models_;               // each distinct model compiled once, for every run
  std::vector<io::SweepRun> all_runs_;
  std::set<std::string> run_folders_;
  std::vector<long> todo_;
  std::size_t resumed_ = 0;
  std::map<long, std::string> statuses_;  // every run of the shard, resumed or run here
  std::unique_ptr<io::SweepCsvWriter> writer_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> write_failed_{false};
  std::mutex mutex_;  // guards what follows
  std::size_t finished_ = 0;
  double cpu_s_ = 0.0;
  double next_progress_s_ = 0.0;
  bool interrupted_ = false;
  std::exception_ptr write_error_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

struct Stats {
  int n = 0;
  double mean = 0.0, std = 0.0, ci95 = NAN, min = 0.0, max = 0.0;
};

Stats StatsOf(const std::vector<double>& v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  double squares = 0.0;
  for (double x : v) squares += (x - s.mean) * (x - s.mean);
  s.std = s.n > 1 ? std::sqrt(squares / (s.n - 1)) : 0.0;
  if (s.n > 1) s.ci95 = StudentT95(s.n - 1) * s.std / std::sqrt(static_cast<double>(s.n));
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

// The error naming the runs missing from a table that is not the whole sweep (none: returns).
void CheckWholeSweep(const io::SweepTable& table) {
  const io::SweepCampaign& c = table.campaign;
  if (static_cast<long>(table.runs.size()) == c.runs) return;
  std::set<long> present;
  for (const io::SweepRunResult& r : table.runs) present.insert(r.run);
  std::string list;
  int listed = 0;
  for (long r = 0; r < c.runs && listed < 20; ++r) {
    if (present.count(r)) continue;
    list += fmt::format("{}{} (sweep_{}_of_{}.csv)", listed == 0 ? "" : ", ", r, r % c.shards,
                        c.shards);
    ++listed;
  }
  throw io::InputError(
      fmt::format("merge: the shards are not the whole sweep '{}': {} of {} runs missing: {}{}",
                  c.name, c.runs - static_cast<long>(table.runs.size()), c.runs, list,
                  c.runs - static_cast<long>(table.runs.size()) > 20 ? ", ..." : ""));
}

std::string CsvCell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

std::string CsvNumber(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "nan"; }

// The per-point CSV's header: the point, the keys, the run counts, each figure's mean and
// interval.
std::string CsvHeader(const std::vector<std::string>& keys, const std::set<std::string>& names) {
  std::vector<std::string> header = {"point"};
  header.insert(header.end(), keys.begin(), keys.end());
  header.insert(header.end(), {"runs", "runs_not_ok"});
  for (const std::string& n : names) {
    header.push_back(n + "_mean");
    header.push_back(n + "_ci95");
  }
  std::string csv;
  for (std::size_t i = 0; i < header.size(); ++i) csv += (i ? "," : "") + CsvCell(header[i]);
  return csv + "\n";
}

// One point of the merged sweep: its JSON entry and its CSV row.
struct MergedPoint {
  nlohmann::ordered_json json;
  std::string csv_row;
};

MergedPoint MergePoint(std::size_t point, const std::vector<const io::SweepRunResult*>& runs,
                       const std::set<std::string>& names) {
  MergedPoint merged;
  nlohmann::ordered_json& p = merged.json;
  p["point"] = point;
  nlohmann::ordered_json values;
  for (const auto& [key, value] : runs.front()->keys) values[key] = value;
  p["keys"] = values;
  int not_ok = 0;
  std::map<std::string, std::vector<double>> series;
  for (const io::SweepRunResult* r : runs) {
    if (r->status != "ok") {
      ++not_ok;
      continue;
    }
    for (const auto& [name, value] : r->figures) series[name].push_back(value);
  }
  p["runs"] = runs.size();
  p["runs_not_ok"] = not_ok;
  nlohmann::ordered_json figures;
  std::string& row = merged.csv_row;
  row = fmt::format("{}", point);
  for (const auto& kv : runs.front()->keys) row += "," + CsvCell(kv.second);
  row += fmt::format(",{},{}", runs.size(), not_ok);
  for (const std::string& n : names) {
    const Stats s = StatsOf(series[n]);
    if (s.n > 0) {
      figures[n] = {{"n", s.n},
                    {"mean", s.mean},
                    {"std", s.std},
                    {"ci95_half_width", std::isfinite(s.ci95) ? nlohmann::ordered_json(s.ci95)
                                                              : nlohmann::ordered_json(nullptr)},
                    {"min", s.min},
                    {"max", s.max}};
    }
    row += "," + (s.n > 0 ? CsvNumber(s.mean) : std::string("nan")) + "," +
           (s.n > 1 ? CsvNumber(s.ci95) : std::string("nan"));
  }
  p["figures"] = figures;
  return merged;
}

}  // namespace

void CheckSweep(const io::SweepSpec& sweep) {
  SweepShard(sweep, SweepPlan{}, "", nullptr).CheckTwins();
}

SweepCost RunSweep(const io::SweepSpec& sweep, const SweepPlan& plan, const std::string& output_dir,
                   std::FILE* progress) {
  const auto start = std::chrono::steady_clock::now();
  SweepShard shard(sweep, plan, output_dir, progress);
  shard.CheckTwins();  // before the folder is touched
  const io::OutputFolder folder(
      output_dir,
      [&](const std::string& name) {
        return !plan.resume && IsShardOutput(name, plan, shard.run_folders());
      },
      plan.overwrite, fmt::format(".spmtwin-sweep_{}_of_{}.lock", plan.shard, plan.shards));
  SweepCost cost = shard.Run();
  cost.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return cost;
}

MergedSweep MergeSweep(const io::SweepTable& table) {
  CheckWholeSweep(table);
  const io::SweepCampaign& c = table.campaign;
  // Runs in order (the table is sorted by run index), so the sums do not depend on the shards.
  std::vector<std::string> keys;
  if (!table.runs.empty())
    for (const auto& kv : table.runs.front().keys) keys.push_back(kv.first);
  std::map<std::size_t, std::vector<const io::SweepRunResult*>> by_point;
  std::set<std::string> names;
  for (const io::SweepRunResult& r : table.runs) {
    by_point[r.point].push_back(&r);
    for (const auto& f : r.figures) names.insert(f.first);
  }
  nlohmann::ordered_json j;
  j["sweep"] = c.name;
  j["sweep_id"] = c.id;
  j["runs"] = c.runs;
  j["keys"] = keys;
  j["interval"] =
      "95 % interval of the mean over the point's seeds: mean +- t(0.975, n - 1) std / sqrt(n)";
  j["points"] = nlohmann::ordered_json::array();
  std::string csv_text = CsvHeader(keys, names);
  long not_ok = 0;
  for (const auto& [point, runs] : by_point) {
    MergedPoint merged = MergePoint(point, runs, names);
    not_ok += merged.json["runs_not_ok"].get<long>();
    j["points"].push_back(std::move(merged.json));
    csv_text += merged.csv_row + "\n";
  }
  if (not_ok == c.runs) {
    throw io::InputError(
        fmt::format("merge: {}: no run of the sweep '{}' ended ok ({} runs): nothing to merge",
                    fmt::join(table.files, ", "), c.name, c.runs));
  }
  j["runs_not_ok"] = not_ok;
  return {j.dump(1) + "\n", csv_text, not_ok};
}

}  // namespace spmtwin::studies
