#include "sim/runner/scenario_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "io/build_info.h"
#include "io/cpu_time.h"
#include "io/device_file.h"
#include "io/input_error.h"
#include "io/output_file.h"
#include "io/output_folder.h"
#include "io/stop_request.h"
#include "sim/controllers/fkm_monitor.h"
#include "sim/runner/controller_registry.h"
#include "sim/runner/log_table.h"
#include "sim/runner/render_worker.h"
#include "sim/runner/snapshotter.h"
#include "sim/runner/summary_json.h"
#include "sim/runner/twin.h"
#include "sim/runner/video_recorder.h"
#include "sim/runner/yaml_params.h"

namespace spmtwin::sim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

FailureReason ReasonOf(Divergence divergence) {
  switch (divergence) {
    case Divergence::kMujocoWarning: return FailureReason::kMujocoWarning;
    case Divergence::kNonFiniteState: return FailureReason::kNonFiniteState;
    case Divergence::kTimeReset: return FailureReason::kTimeReset;
    case Divergence::kNone: break;
  }
  return FailureReason::kNone;
}

// A progress line every second of wall time, for runs longer than two seconds.
class Progress {
 public:
  Progress(std::FILE* out, const io::Scenario& scenario) : out_(out), scenario_(scenario) {}
  void Report(double simulated_s) {
    const auto now = Clock::now();
    if (out_ == nullptr || Seconds(now - last_) < 1.0 || Seconds(now - start_) < 2.0) return;
    last_ = now;
    const double wall = Seconds(now - start_);
    fmt::print(out_, "spmtwin run {}: t = {:.1f} / {:.1f} s ({:.0f} %), {:.0f}x real time\n",
               scenario_.name, simulated_s, scenario_.duration_s,
               100.0 * simulated_s / scenario_.duration_s, wall > 0 ? simulated_s / wall : 0.0);
    std::fflush(out_);
  }

 private:
  std::FILE* out_;
  const io::Scenario& scenario_;
  Clock::time_point start_ = Clock::now(), last_ = start_;
};

// What a run writes and draws. Declared after the twin: the render worker, destroyed last of
// these, is stopped before the twin's model goes.
struct RunOutputs {
  RunOutputs(const io::Scenario& scenario, const fs::path& dir, bool images)
      : snapshots(scenario.snapshots, scenario.render_quality, dir, images, worker),
        video(scenario.video, scenario.render_quality, dir, images, worker) {}
  RenderWorker worker;
  Snapshotter snapshots;
  VideoRecorder video;
  std::unique_ptr<io::OutputFile> log_file;
};

// Steps the twin for the scenario's duration, recording every tick; stops at divergence.
// Images are only copied states here: the render worker draws them.
void Simulate(const io::Scenario& scenario, Twin& twin, LogTable& log, RunOutputs& outputs,
              std::FILE* progress_out, RunSummary& summary) {
  twin.loop().AfterTick([&](const ControlTick& tick) {
    for (Recorder* recorder : twin.log_recorders()) recorder->Record(tick, log);
    log.EndRow();
    outputs.snapshots.TakeDue(tick.model, tick.data, tick.time_s);
    outputs.video.OnTick(tick.model, tick.data, tick.time_s, log);
  });
  Progress progress(progress_out, scenario);
  const long steps = std::lround(scenario.duration_s / scenario.physics_timestep_s);
  const auto start = Clock::now();
  for (long step = 0; step < steps; ++step) {
    const StepResult result = twin.loop().Step();
    if (!result.sound()) {
      summary.status = RunStatus::kDiverged;
      summary.reason = ReasonOf(result.divergence);
      summary.message = result.message;
      break;
    }
    if (io::StopRequested()) {  // the tick is whole: stop here
      summary.status = RunStatus::kInterrupted;
      summary.reason = FailureReason::kSignal;
      summary.message =
          fmt::format("interrupted by {} at t = {:.4f} s", io::StopSignalName(), twin.data()->time);
      break;
    }
    progress.Report(twin.data()->time);
  }
  const double wall_s = Seconds(Clock::now() - start);
  if (summary.ok()) outputs.snapshots.TakeDue(twin.model(), twin.data(), scenario.duration_s);
  summary.sim_seconds_per_wall_second = wall_s > 0 ? twin.data()->time / wall_s : 0.0;
}

// device.yaml: the device this run simulates, whole, to reload (`device: {file: ...}`); written
// first, as it is what the run is about whatever becomes of it.
void WriteDeviceFile(const io::Scenario& scenario, const fs::path& dir) {
  const std::string written_by =
      fmt::format("spmtwin run {} (seed {}, device seed {})", scenario.source,
                  scenario.sensors.seed, scenario.sensors.DeviceSeed());
  io::WriteWholeFile((dir / "device.yaml").string(),
                     io::DeviceFileText(io::DeviceRecordOf(scenario), written_by));
}

// The run proper: the log opened, the twin stepped to the end (or to where it stopped), the
// images drawn up to there.
void Record(const io::Scenario& scenario, Twin& twin, const fs::path& dir,
            const RunOptions& options, std::FILE* progress, RunOutputs& outputs,
            RunSummary& summary) {
  if (options.write_files && scenario.device.enabled) WriteDeviceFile(scenario, dir);
  if (options.write_log && options.write_files) {
    outputs.log_file =
        std::make_unique<io::OutputFile>((dir / "log.csv").string(), io::OutputFile::Mode::kStream);
  }
  LogTable log(outputs.log_file.get());
  Simulate(scenario, twin, log, outputs, progress, summary);
  if (outputs.log_file) outputs.log_file->Commit();
  if (summary.status == RunStatus::kInterrupted) {
    outputs.worker.Abort();  // stop means stop: the images not drawn yet are dropped
    outputs.video.Abort("the run was interrupted");
  } else {  // ok, or diverged: the images up to where it stopped
    const auto wait_start = Clock::now();
    outputs.worker.Finish([&](std::size_t left) {
      if (progress == nullptr) return;
      fmt::print(progress, "spmtwin run {}: simulation done; drawing, {} images left\n",
                 scenario.name, left);
      std::fflush(progress);
    });
    outputs.video.Finish();
    summary.render_wait_s = Seconds(Clock::now() - wait_start);
  }
}

// After the run, however it ended: the log keeps every whole row written, nothing more is
// drawn, and a failed run's video is dropped.
void CloseOutputs(RunOutputs& outputs, const RunSummary& summary) {
  if (outputs.log_file) outputs.log_file->KeepPartial();
  outputs.worker.Abort();
  if (!summary.ok() && summary.status != RunStatus::kDiverged &&
      summary.status != RunStatus::kInterrupted) {
    outputs.video.Abort("the run failed");
  }
}

// The digest of the scenario file's bytes ("unreadable" when it cannot be read now).
std::string ScenarioFileDigest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "unreadable";
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return io::Fnv1a64(bytes.str());
}

// What identifies the run beyond the program: the scenario as run (its document after --set
// or a sweep's point), its seeds, every file it read and the model compiled: two runs with
// equal provenance are the same run.
void WriteInputProvenance(const io::Scenario& scenario, const Twin* twin, SummaryJson& j) {
  j.Text("scenario_fnv1a64", io::Fnv1a64(YAML::Dump(scenario.document)));
  j.BeginObject("seeds");
  if (scenario.random_hand.enabled) j.Integer("hand", scenario.random_hand.seed);
  j.Integer("sensors", scenario.sensors.seed);                 // the readings' noise: the trial
  j.Integer("sensors_device", scenario.sensors.DeviceSeed());  // their device part, the bench
  j.Integer("device", scenario.device.seed);
  j.EndObject();
  j.Text("model_fnv1a64", twin != nullptr ? twin->model_digest() : "not built");
  j.BeginObject("files");
  int plugins = 0;
  for (const auto& [role, path] : io::InputFilesOf(scenario)) {
    j.BeginObject(role == "plugin" ? fmt::format("plugin {}", ++plugins) : role);
    j.Text("path", path);
    j.Text("fnv1a64", ScenarioFileDigest(path));
    j.EndObject();
  }
  j.EndObject();
}

// summary.json: the run, then what the twin's recorders and the snapshots say.
nlohmann::ordered_json SummaryDocument(const io::Scenario& scenario, const RunSummary& r,
                                       const Twin* twin, const RunOutputs& outputs) {
  const RenderWorker& worker = outputs.worker;
  const VideoRecorder& video = outputs.video;
  SummaryJson j;
  j.Text("scenario", scenario.name);
  j.Text("source", scenario.source);
  // --set KEY=VALUE on top of the file, as given.
  if (!scenario.settings.empty()) j.Texts("settings", scenario.settings);
  // What ran it: the build and the exact scenario file (a digest of its bytes).
  const io::BuildInfoData& build = io::BuildInfo();
  j.BeginObject("provenance");
  j.Text("spmtwin_version", build.version);
  j.Text("commit", build.commit);
  j.Text("compiler", build.compiler);
  j.Text("mujoco_version", MujocoVersion());
  j.Text("scenario_file_fnv1a64", ScenarioFileDigest(scenario.source));
  WriteInputProvenance(scenario, twin, j);
  j.EndObject();
  j.Text("status", ToString(r.status));
  j.Text("message", r.message);
  if (!r.ok()) j.Text("reason", ToString(r.reason));
  j.Text("model", scenario.model_path);
  j.Text("hand", scenario.hand_description);
  j.Number("duration_s", scenario.duration_s);
  j.Number("physics_timestep_s", scenario.physics_timestep_s);
  j.Number("control_rate_hz", scenario.control_rate_hz);
  j.Number("simulated_s", r.simulated_s);
  j.Integer("steps", r.steps);
  j.Integer("ticks", r.ticks);
  j.Number("wall_s", r.wall_s);
  j.Number("sim_seconds_per_wall_second", r.sim_seconds_per_wall_second);
  // The whole run's pace beside the physics loop's: images drawn after the loop count here.
  j.Number("run_sim_seconds_per_wall_second", r.wall_s > 0 ? r.simulated_s / r.wall_s : 0.0);
  j.Number("render_wait_s", r.render_wait_s);
  // Where the run's CPU went (s): the thread that loaded and simulated, the render worker,
  // the video encoders (their own processes).
  j.BeginObject("cpu_s");
  j.Number("simulation", r.loop_cpu_s);
  j.Number("render", worker.cpu_seconds());
  j.Number("encode", video.encoder_cpu_seconds());
  j.Number("total", r.loop_cpu_s + worker.cpu_seconds() + video.encoder_cpu_seconds());
  j.Number("process", io::ProcessCpuSeconds());  // all of this process's threads (a sweep's other
  j.EndObject();                                 // runs too, Mesa's threads) and its encoders
  if (twin != nullptr) {
    for (const Recorder* recorder : twin->summary_recorders()) recorder->Summarize(j);
  }
  outputs.snapshots.Summarize(j);
  video.Summarize(j);
  return j.json();
}

void Fail(RunSummary& summary, FailureReason reason, const std::string& message,
          RunStatus status = RunStatus::kError) {
  summary.status = status;
  summary.reason = reason;
  summary.message = message;
}

// summary.json, written whole; a failure to write it is the run's io_error.
void WriteSummary(const fs::path& dir, RunSummary& summary) {
  try {
    io::WriteWholeFile((dir / "summary.json").string(), summary.json.dump(2) + "\n");
    summary.summary_written = true;
  } catch (const io::OutputError& error) {
    if (summary.ok() || summary.status != RunStatus::kIoError) {
      Fail(summary, FailureReason::kOutputError, error.what(), RunStatus::kIoError);
    } else {
      summary.message += fmt::format("; and {}", error.what());
    }
  }
}

// RunScenario, with the twin built before (`built`) or built here (none given).
RunSummary RunTwin(const io::Scenario& scenario, BuiltTwin built, const std::string& output_dir,
                   std::FILE* progress, const RunOptions& options) {
  const auto start = Clock::now();
  const double start_cpu_s = io::ThreadCpuSeconds();
  const fs::path dir(output_dir.empty() ? scenario.output_dir : output_dir);
  std::optional<io::OutputFolder> folder;
  if (options.write_files) folder.emplace(dir, io::IsRunOutput, options.overwrite);
  if (folder && progress != nullptr)
    for (const std::string& note : folder->notes()) fmt::print(progress, "spmtwin run: {}\n", note);
  RunSummary summary;
  ControllerRegistry registry;
  std::unique_ptr<Twin> twin = std::move(built.twin);
  RunOutputs outputs(scenario, dir, options.snapshots && options.write_files);
  try {
    if (!twin) twin = std::make_unique<Twin>(scenario, registry, options.models);
    Record(scenario, *twin, dir, options, progress, outputs, summary);
  } catch (const io::InputError& error) {
    Fail(summary, FailureReason::kBadInput, error.what());
  } catch (const io::OutputError& error) {
    Fail(summary, FailureReason::kOutputError, error.what(), RunStatus::kIoError);
  } catch (const ControllerFailure& error) {
    Fail(summary, FailureReason::kControllerError, error.what());
  } catch (const std::exception& error) {
    Fail(summary, FailureReason::kInternalError, error.what());
  }
  CloseOutputs(outputs, summary);
  if (twin) {  // how far it got, also when it stopped early
    summary.simulated_s = twin->data()->time;
    summary.steps = twin->loop().steps();
    summary.ticks = twin->loop().ticks();
  }
  summary.wall_s = Seconds(Clock::now() - start) + built.wall_s;
  summary.loop_cpu_s = io::ThreadCpuSeconds() - start_cpu_s + built.cpu_s;
  summary.json = SummaryDocument(scenario, summary, twin.get(), outputs);
  if (options.write_files) WriteSummary(dir, summary);
  return summary;
}

}  // namespace

std::string_view ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kError: return "error";
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kIoError: return "io_error";
  }
  return "unknown";
}

std::string_view ToString(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNone: return "none";
    case FailureReason::kMujocoWarning: return "mujoco_warning";
    case FailureReason::kNonFiniteState: return "non_finite_state";
    case FailureReason::kTimeReset: return "time_reset";
    case FailureReason::kBadInput: return "bad_input";
    case FailureReason::kControllerError: return "controller_error";
    case FailureReason::kInternalError: return "internal_error";
    case FailureReason::kSignal: return "signal";
    case FailureReason::kOutputError: return "output_error";
  }
  return "unknown";
}

io::Scenario LoadScenario(const std::string& path) { return LoadScenario(path, {}); }

io::Scenario LoadScenario(const std::string& path, const std::vector<std::string>& settings) {
  io::Scenario scenario = io::LoadScenarioFile(path, settings);
  CheckTwinBuilds(scenario, nullptr, Plugins::kCheckFilesOnly);  // a validation: no code loaded
  return scenario;
}

bool HasPlugins(const io::Scenario& scenario) {
  return std::any_of(scenario.controllers.begin(), scenario.controllers.end(),
                     [](const io::ControllerSpec& c) { return c.is_plugin; });
}

BuiltTwin CheckTwinBuilds(const io::Scenario& scenario, ModelCache* models, Plugins plugins) {
  const auto start = Clock::now();
  const double start_cpu_s = io::ThreadCpuSeconds();
  ControllerRegistry registry;  // the twin keeps the plugin libraries it loaded
  BuiltTwin built;
  built.twin = std::make_unique<Twin>(scenario, registry, models, plugins);
  built.wall_s = Seconds(Clock::now() - start);
  built.cpu_s = io::ThreadCpuSeconds() - start_cpu_s;
  return built;
}

RunSummary RunScenario(const io::Scenario& scenario, const std::string& output_dir,
                       std::FILE* progress, const RunOptions& options) {
  return RunTwin(scenario, BuiltTwin{}, output_dir, progress, options);
}

RunSummary RunScenario(BuiltTwin built, const std::string& output_dir, std::FILE* progress,
                       const RunOptions& options) {
  if (!built.twin) throw std::invalid_argument("RunScenario: no twin was built");
  if (!built.twin->plugins_loaded())
    throw std::invalid_argument("RunScenario: a twin built to check, without its plugins");
  const io::Scenario& scenario = built.twin->scenario();  // not the twin's: it outlives it
  return RunTwin(scenario, std::move(built), output_dir, progress, options);
}

std::vector<MethodFigures> MethodFiguresOf(const nlohmann::ordered_json& summary) {
  std::vector<MethodFigures> figures;
  if (!summary.contains("methods")) return figures;
  for (const auto& [name, m] : summary["methods"].items()) {
    MethodFigures f;
    f.method = name;
    f.max_error_rad = m.value("max_error_rad", 0.0);
    f.mean_error_rad = m.value("mean_error_rad", 0.0);
    f.rms_error_rad = m.value("rms_error_rad", 0.0);
    f.phi_error_mean_rad = m.value("phi_error_mean_rad", 0.0);
    f.phi_error_std_rad = m.value("phi_error_std_rad", 0.0);
    f.failures = m.value("failures", 0L);
    f.median_solve_ns = m.value("median_solve_ns", 0.0);
    // null in the summary when no tick had a finite NEES.
    if (m.contains("nees_mean") && m["nees_mean"].is_number()) f.nees_mean = m["nees_mean"];
    figures.push_back(f);
  }
  return figures;
}

std::vector<kin::FkmMethod> FkmMethodsOf(const io::Scenario& scenario) {
  for (const io::ControllerSpec& spec : scenario.controllers) {
    if (spec.is_plugin || spec.name != kFkmMonitorPlugin.name) continue;
    YamlControllerParams params(spec.params, scenario.source, spec.where + ".params");
    return ParseFkmMonitorParams(params).methods;
  }
  return {};
}

}  // namespace spmtwin::sim
