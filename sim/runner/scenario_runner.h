// Running a scenario: `spmtwin run SCENARIO.yaml [--out DIR]`. The runner builds the twin,
// steps it for the scenario's duration, and writes log.csv (one row per control tick, the
// recorders' columns), summary.json (the run's status and figures, the recorders' entries)
// and the PNG snapshots.
#pragma once

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/scenario_file.h"
#include "sim/runner/model_cache.h"
#include "sim/runner/twin.h"
#include "src/fkm/fkm_solver.h"

namespace spmtwin::sim {

// Reads a scenario file and checks all of it, the controllers' params included (by
// building its twin once). Throws io::InputError naming the file, line and key.
io::Scenario LoadScenario(const std::string& path);
// The same with KEY=VALUE settings on top of the file (io::LoadScenarioFile's).
io::Scenario LoadScenario(const std::string& path, const std::vector<std::string>& settings);

// A twin built ahead of its run, and what building it cost: the run's wall and CPU time
// count it, as when RunScenario builds the twin itself.
struct BuiltTwin {
  std::unique_ptr<Twin> twin;
  double wall_s = 0.0, cpu_s = 0.0;
};
// Builds the twin of a scenario already read, to check what only the twin checks (the
// controllers' params, the model's parts and cameras); throws io::InputError. The twin is
// ready to run once: give it to RunScenario rather than build another. `models` (may be
// null): the compiled models to copy from (model_cache.h).
// With Plugins::kCheckFilesOnly (a validation) no plugin is loaded, only its file checked;
// such a twin cannot be run (RunScenario builds its own).
BuiltTwin CheckTwinBuilds(const io::Scenario& scenario, ModelCache* models = nullptr,
                          Plugins plugins = Plugins::kLoad);
// Whether the scenario names a plugin (a library whose code runs when it is loaded).
bool HasPlugins(const io::Scenario& scenario);

// How a run ended (written as "ok", "diverged", "error", "interrupted", "io_error").
enum class RunStatus {
  kOk,
  kDiverged,     // the simulation became unsound (reason: what MuJoCo or the state said)
  kError,        // bad input, or a controller that failed
  kInterrupted,  // SIGINT or SIGTERM: the log holds every whole tick before
  kIoError,      // an output could not be written (the message names it and why)
};
std::string_view ToString(RunStatus status);

// Why a run did not end ok (summary.json's `reason`).
enum class FailureReason {
  kNone,
  kMujocoWarning,    // diverged: MuJoCo warned (bad qacc, full constraint buffer, bad ctrl)
  kNonFiniteState,   // diverged: a qpos or qvel went NaN or infinite
  kTimeReset,        // diverged: MuJoCo reset the state
  kBadInput,         // error: the scenario asks for what cannot be built
  kControllerError,  // error: a controller threw at a tick
  kInternalError,    // error: anything else (a bug: please report it)
  kSignal,           // interrupted: the message names the signal
  kOutputError,      // io_error: a write, flush, close or rename failed
};
std::string_view ToString(FailureReason reason);

struct RunSummary {
  RunStatus status = RunStatus::kOk;
  FailureReason reason = FailureReason::kNone;
  std::string message;
  double simulated_s = 0.0;
  long steps = 0, ticks = 0;
  double wall_s = 0.0;      // the whole run
  double loop_cpu_s = 0.0;  // CPU of the thread that loaded and ran it
  double sim_seconds_per_wall_second =
      0.0;                       // stepping, control and logging (images drawn elsewhere)
  double render_wait_s = 0.0;    // after the loop, waiting for the images still to draw
  nlohmann::ordered_json json;   // what summary.json holds
  bool summary_written = false;  // summary.json is in place, whole
  bool ok() const { return status == RunStatus::kOk; }
};

struct RunOptions {
  bool write_log = true;
  bool snapshots = true;
  bool overwrite = false;        // replace a previous run's outputs in the folder
  bool write_files = true;       // false: no folder, no file at all (the summary in memory only)
  ModelCache* models = nullptr;  // the runs of a study: one compile per distinct model
};

// Runs the scenario into `output_dir` (created if needed; empty = the scenario's own;
// ignored with options.write_files false), claimed for the run first (io/output_folder.h): throws
// io::InputError, touching nothing, when another live run holds it or when it holds a previous
// run's outputs and options.overwrite is false. Then always writes summary.json (atomically), also
// when the run fails or is interrupted; the log keeps every whole tick before. `progress` (may be
// null) gets a progress line every second of wall time for runs longer than two seconds.
RunSummary RunScenario(const io::Scenario& scenario, const std::string& output_dir,
                       std::FILE* progress, const RunOptions& options = {});
// The same with the twin CheckTwinBuilds built (the scenario is its scenario()): the run
// builds no other.
RunSummary RunScenario(BuiltTwin built, const std::string& output_dir, std::FILE* progress,
                       const RunOptions& options = {});

// One forward method's figures in a run's summary (the fkm_monitor's `methods`).
struct MethodFigures {
  std::string method;
  double max_error_rad = 0.0, mean_error_rad = 0.0, rms_error_rad = 0.0;
  double phi_error_mean_rad = 0.0, phi_error_std_rad = 0.0;  // Table 2 of the paper
  long failures = 0;
  double median_solve_ns = 0.0;
  double nees_mean = NAN;  // the fused method's (no other gives a covariance)
};
// Every method of the summary, in its order (none when the run had no fkm_monitor).
std::vector<MethodFigures> MethodFiguresOf(const nlohmann::ordered_json& summary);

// The forward methods the scenario's fkm_monitor runs (none without one).
std::vector<kin::FkmMethod> FkmMethodsOf(const io::Scenario& scenario);

}  // namespace spmtwin::sim
