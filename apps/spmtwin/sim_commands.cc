#include "apps/spmtwin/sim_commands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <utility>

#include <fmt/format.h>

#include "apps/spmtwin/io_streams.h"
#include "io/as_built_file.h"
#include "io/geometry_file.h"
#include "io/input_error.h"
#include "io/scenario_file.h"
#include "sim/master_binding.h"
#include "sim/mjcf/master_mjcf.h"
#include "sim/mjcf/slave_mjcf.h"
#include "sim/mujoco_model.h"
#include "sim/runner/render_loader.h"
#include "sim/runner/scenario_runner.h"
#include "src/math/rotation.h"

namespace spmtwin::app {
namespace {

struct ModelOptions {
  std::string robot, geometry, as_built, out;
  bool pin_theta5A = false;
  double pin_stiffness_Nm_per_rad = 0.0;
};

int RunModel(const ModelOptions& options) {
  const kin::MasterGeometry geometry = io::MasterGeometryOrDefault(options.geometry);
  const kin::SlaveKinematics slave;
  mjcf::MasterModelOptions master_options;
  master_options.pin_theta5A = options.pin_theta5A;
  master_options.pin_stiffness_Nm_per_rad = options.pin_stiffness_Nm_per_rad;
  if (options.pin_theta5A && options.robot != "master")
    throw io::InputError("--pin-theta5A applies to the master");
  if (options.pin_stiffness_Nm_per_rad != 0.0 && !options.pin_theta5A)
    throw io::InputError(
        "--pin-stiffness: the stiffness of the pin of --pin-theta5A; add --pin-theta5A");
  if (!options.as_built.empty() && options.robot != "master")
    throw io::InputError("--as-built applies to the master");
  const kin::AsBuiltDevice device = options.as_built.empty()
                                        ? kin::AsBuiltDevice::Nominal(geometry)
                                        : io::LoadAsBuiltDevice(options.as_built, geometry);
  const std::string xml = options.robot == "master"  ? mjcf::MasterMjcf(device, master_options)
                          : options.robot == "slave" ? mjcf::SlaveMjcf(slave)
                                                     : mjcf::TeleopMjcf(geometry, slave);
  sim::LoadModelString(xml, "generated model");  // refuse to write what MuJoCo rejects
  io::WriteWholeFile(options.out, xml);          // "" or "-": standard output
  return 0;
}

struct RenderOptions {
  std::string model, geometry, pose, qpos_file, camera = "oblique", out;
  int width = 640, height = 480;
  int repeat = 1;
  std::string quality = render::ToString(render::kDefaultRenderQuality);
};

// "w,x,y,z" or "w x y z".
Eigen::Quaterniond ParseQuaternion(std::string text) {
  for (char& c : text) c = c == ',' ? ' ' : c;
  std::istringstream in(text);
  double w, x, y, z;
  if (!(in >> w >> x >> y >> z) || !(in >> std::ws).eof()) {
    throw io::InputError(fmt::format("--pose: expected four numbers w,x,y,z, got '{}'", text));
  }
  const Eigen::Quaterniond q(w, x, y, z);
  if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-3) {
    throw io::InputError("--pose: not a unit quaternion (norm must be within 1e-3 of 1)");
  }
  return q.normalized();
}

// The state to draw: the --qpos file's, the --pose the legs follow, or home.
void PoseForRender(const RenderOptions& options, const mjModel* model, mjData* data) {
  if (!options.qpos_file.empty()) {
    std::ifstream file(options.qpos_file);
    if (!file) throw io::InputError(options.qpos_file + ": cannot open the file for reading");
    std::string text((std::istreambuf_iterator<char>(file)), {});
    for (char& c : text) c = c == ',' ? ' ' : c;
    std::istringstream in(text);
    for (int i = 0; i < model->nq; ++i) {
      if (!(in >> data->qpos[i])) {
        throw io::InputError(fmt::format("{}: expected {} qpos values (the model's nq), found {}",
                                         options.qpos_file, model->nq, i));
      }
    }
    mj_forward(model, data);
  } else if (!options.pose.empty()) {
    const kin::MasterGeometry geometry = io::MasterGeometryOrDefault(options.geometry);
    const sim::MasterBinding binding(model);
    if (!binding.SetPose(model, data, geometry, ParseQuaternion(options.pose).toRotationMatrix())) {
      throw io::InputError("--pose: the master cannot reach this orientation");
    }
  } else {
    mj_forward(model, data);  // the reference configuration (home)
  }
}

int RunRender(const RenderOptions& options) {
  const sim::ModelPtr model = sim::LoadModelFile(options.model);
  sim::DataPtr data(mj_makeData(model.get()));
  PoseForRender(options, model.get(), data.get());
  if (mj_name2id(model.get(), mjOBJ_CAMERA, options.camera.c_str()) < 0) {
    throw io::InputError(
        fmt::format("--camera: {} has no camera '{}'", options.model, options.camera));
  }
  const auto start = std::chrono::steady_clock::now();
  const render::RenderModule& module = sim::LoadRenderModule();
  const render::RenderSettings settings =
      render::SettingsFor(*render::ParseRenderQuality(options.quality), /*video=*/false);
  const std::unique_ptr<render::FrameRenderer> renderer =
      module.make_renderer(model.get(), options.width, options.height, settings);
  const double setup_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::vector<double> times_ms;
  render::RgbImage image;
  for (int i = 0; i < options.repeat; ++i) {
    const auto begin = std::chrono::steady_clock::now();
    image = renderer->Render(data.get(), options.camera, {});
    sim::WritePngFile(module, image, options.out, settings);
    times_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin)
            .count());
  }
  std::vector<double> sorted = times_ms;
  std::sort(sorted.begin(), sorted.end());
  fmt::print(stderr,
             "spmtwin render: {} ({}x{}, camera {}): GL setup {:.0f} ms, render + PNG {:.1f} ms "
             "(first {:.1f} ms, median of {} {:.1f} ms)\n",
             options.out, image.width, image.height, options.camera, setup_ms, times_ms.back(),
             times_ms.front(), times_ms.size(), sorted[sorted.size() / 2]);
  return 0;
}

struct RunOptions {
  std::string scenario, out;
  std::vector<std::string> settings;  // --set KEY=VALUE
  bool quiet = false, overwrite = false;
};

// The exit code of a run that did not end ok (documented in `spmtwin run --help`).
int ExitCodeOf(const sim::RunSummary& summary) {
  switch (summary.status) {
    case sim::RunStatus::kOk: return 0;
    case sim::RunStatus::kDiverged: return 1;
    case sim::RunStatus::kError: return kExitBadInput;
    case sim::RunStatus::kIoError: return kExitOutputError;
    case sim::RunStatus::kInterrupted: return 128 + io::StopSignal();
  }
  return 1;
}

// A figure of summary.json, NaN where it has none (or not a number).
double Figure(const nlohmann::ordered_json& object, const char* key) {
  return object.contains(key) && object[key].is_number() ? object[key].get<double>() : NAN;
}

// A tele-operation run's figures from summary.json's `teleop` (docs/outputs.md): the tracking,
// and with force feedback (a haptic scenario) what the hand felt against what the slave met
// and, with a stability window, the verdict.
void PrintTeleopFigures(const nlohmann::ordered_json& summary) {
  if (!summary.contains("teleop")) return;
  const nlohmann::ordered_json& t = summary["teleop"];
  fmt::print(stderr, "  teleop    tracking RMS {:.3g} deg, max {:.3g} deg; tip RMS {:.3g} mm\n",
             Figure(t, "tracking_rms_deg"), Figure(t, "tracking_max_deg"),
             1e3 * Figure(t, "tip_tracking_rms_m"));
  if (t.contains("force_feedback")) {
    const nlohmann::ordered_json& f = t["force_feedback"];
    fmt::print(stderr,
               "  feedback  moment peak {:.3g} N m, RMS error {:.3g} N m ({:.3g} % of peak); "
               "axial peak {:.3g} N, RMS error {:.3g} N ({:.3g} %)\n",
               Figure(f, "environment_moment_peak_Nm"), Figure(f, "moment_rms_error_Nm"),
               Figure(f, "moment_rms_error_percent_of_peak"), Figure(f, "environment_axial_peak_N"),
               Figure(f, "axial_rms_error_N"), Figure(f, "axial_rms_error_percent_of_peak"));
    fmt::print(stderr, "  passivity {}, {:.3g} J dissipated; feedback saturated {:.0f} ticks\n",
               f.value("passivity_method", std::string("?")), Figure(f, "passivity_dissipated_J"),
               Figure(f, "saturated_ticks"));
  }
  if (t.contains("stability")) {
    const nlohmann::ordered_json& w = t["stability"];
    fmt::print(stderr,
               "  stability {:g}-{:g} s: tissue force {:.3g} N, std {:.3g} N ({:.3g} %); left the "
               "tissue {:.0f} ticks: {}\n",
               Figure(w, "window_start_s"), Figure(w, "window_end_s"),
               Figure(w, "tissue_force_mean_N"), Figure(w, "tissue_force_std_N"),
               Figure(w, "oscillation_percent"), Figure(w, "left_tissue_ticks"),
               Figure(w, "stable") == 1.0
                   ? std::string("stable")
                   : "not stable (" + w.value("unstable_because", std::string("?")) + ")");
  }
}

int RunRun(const RunOptions& options) {
  const io::Scenario scenario = io::LoadScenarioFile(options.scenario, options.settings);
  // The twin checked is the one run; with a plugin, the check loads none (no code runs before
  // the scenario and its output folder are accepted) and the run builds the twin again.
  const bool plugins = sim::HasPlugins(scenario);
  sim::BuiltTwin twin = sim::CheckTwinBuilds(
      scenario, nullptr, plugins ? sim::Plugins::kCheckFilesOnly : sim::Plugins::kLoad);
  const std::string out = options.out.empty() ? scenario.output_dir : options.out;
  sim::RunOptions run_options;
  run_options.overwrite = options.overwrite;
  std::FILE* progress = options.quiet ? nullptr : stderr;
  const sim::RunSummary summary =
      plugins ? sim::RunScenario(scenario, out, progress, run_options)
              : sim::RunScenario(std::move(twin), out, progress, run_options);
  if (!options.quiet) {
    fmt::print(stderr,
               "spmtwin run {}: {} after {:.3f} s simulated ({} ticks), {:.1f}x real time "
               "(physics), {:.1f}x with the images ({:.2f} s waiting for them at the end)\n",
               scenario.name, sim::ToString(summary.status), summary.simulated_s, summary.ticks,
               summary.sim_seconds_per_wall_second,
               summary.wall_s > 0 ? summary.simulated_s / summary.wall_s : 0.0,
               summary.render_wait_s);
    for (const sim::MethodFigures& m : sim::MethodFiguresOf(summary.json)) {
      fmt::print(
          stderr,
          "  {:<9} error max {:.3g} rad, RMS {:.3g} rad; failures {}; median solve {:.0f} ns\n",
          m.method, m.max_error_rad, m.rms_error_rad, m.failures, m.median_solve_ns);
    }
    const nlohmann::ordered_json& j = summary.json;
    PrintTeleopFigures(j);
    if (j.contains("closure_residual")) {
      fmt::print(stderr, "  closure residual max {:.3g} rad; ",
                 j["closure_residual"]["max_rad"].get<double>());
    }
    fmt::print(stderr, "{} snapshots (median {:.0f} ms); ", j["snapshots"]["files"].size(),
               j["snapshots"]["median_ms"].get<double>());
    if (j.contains("video")) {
      const std::size_t files = j["video"]["files"].size();
      fmt::print(stderr, "video: {} frames, {} file{}; ", j["video"]["frames"].get<long>(), files,
                 files == 1 ? "" : "s");
    }
    fmt::print(stderr, "CPU {:.2f} s; outputs in {}\n", j["cpu_s"]["total"].get<double>(), out);
  }
  if (!summary.ok()) {
    fmt::print(stderr, "spmtwin: {}: the run stopped ({}): {} ({})\n",
               summary.status == sim::RunStatus::kInterrupted ? "stopped" : "error",
               sim::ToString(summary.status), summary.message,
               summary.summary_written ? "the log so far and summary.json are in " + out
                                       : "summary.json could not be written in " + out);
  }
  return ExitCodeOf(summary);
}

// The `spmtwin model` subcommand: its options and what runs it.
void AddModelCommand(CLI::App& app, int& exit_code) {
  auto model_options = std::make_shared<ModelOptions>();
  CLI::App* model = app.add_subcommand(
      "model", "Writes the MJCF of a robot from its parameters (the same values the solvers use).");
  model
      ->add_option(
          "robot", model_options->robot,
          "master (models/master.xml), slave (models/slave.xml) or teleop, both in one world "
          "(models/teleop.xml)")
      ->required()
      ->check(CLI::IsMember({"master", "slave", "teleop"}));
  model->add_option("--geometry", model_options->geometry,
                    "Master geometry YAML (default: docs/CONVENTIONS.md)");
  model->add_option("--out", model_options->out, "Output MJCF file (default: standard output)");
  model->add_flag("--pin-theta5A", model_options->pin_theta5A,
                  "Master: seal the Z5A joint (phi = 0), the pinned self-rotation experiment "
                  "(models/master_pinned.xml)");
  model
      ->add_option(
          "--pin-stiffness", model_options->pin_stiffness_Nm_per_rad,
          "With --pin-theta5A: an elastic pin, a torsion spring of this stiffness (N m/rad) "
          "on theta5A (default 0: a rigid seal)")
      ->check(CLI::Range(0.0, 1e6));
  model->add_option(
      "--as-built", model_options->as_built,
      "Master: the device as built, the errors of manufacture of this YAML file added to "
      "the nominal geometry (e.g. models/as_built/example.yaml); the solvers keep the "
      "nominal one");
  model->callback([model_options, &exit_code] {
    exit_code = Guarded([&] { return RunModel(*model_options); });
  });
}

// The `spmtwin render` subcommand: its options and what runs it.
void AddRenderCommand(CLI::App& app, int& exit_code) {
  auto render_options = std::make_shared<RenderOptions>();
  CLI::App* render = app.add_subcommand(
      "render", "Renders one offscreen snapshot (OSMesa: no display or GPU needed) to a PNG file.");
  render->add_option("--model", render_options->model, "MJCF file, e.g. models/master.xml")
      ->required();
  render->add_option(
      "--pose", render_options->pose,
      "The master's platform orientation as a unit quaternion w,x,y,z; the legs follow "
      "by inverse kinematics (default: the model's reference configuration, home)");
  render->add_option(
      "--qpos", render_options->qpos_file,
      "File of the model's nq qpos values (whitespace or comma separated) instead of --pose");
  render->add_option("--geometry", render_options->geometry,
                     "Master geometry YAML for --pose (default: docs/CONVENTIONS.md)");
  render->add_option("--camera", render_options->camera, "front, side, top or oblique")
      ->default_str("oblique");
  render->add_option("--width", render_options->width, "Image width (px)")
      ->default_str("640")
      ->check(CLI::Range(16, 1280));
  render->add_option("--height", render_options->height, "Image height (px)")
      ->default_str("480")
      ->check(CLI::Range(16, 960));
  render->add_option("--out", render_options->out, "Output PNG file")->required();
  render
      ->add_option("--repeat", render_options->repeat,
                   "Render N times and report the median time (a benchmark of the renderer)")
      ->default_str("1")
      ->check(CLI::Range(1, 1000));
  render
      ->add_option("--quality", render_options->quality,
                   "draft, normal or high: a scenario's render.quality (docs/rendering.md)")
      ->default_str(render::ToString(render::kDefaultRenderQuality))
      ->check(CLI::IsMember({"draft", "normal", "high"}));
  render->get_option("--pose")->excludes("--qpos");
  render->callback([render_options, &exit_code] {
    exit_code = Guarded([&] { return RunRender(*render_options); });
  });
}

// The `spmtwin run` subcommand: its options and what runs it.
void AddRunCommand(CLI::App& app, int& exit_code) {
  auto run_options = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand(
      "run",
      "Runs a scenario (YAML, see sim/scenarios/): the master in MuJoCo driven by a hand\n"
      "trajectory, the forward models on its sensors at every control tick, compared with\n"
      "the simulated ground truth. Writes log.csv (one row per tick), summary.json, the PNG\n"
      "snapshots and the MP4 videos the scenario asks for (`snapshots:`, `video:`; drawn on a\n"
      "worker thread from states copied at the ticks). The output folder is claimed for the run: "
      "one another live run writes into,\n"
      "or one holding a previous run's outputs (unless --overwrite), is refused.\n"
      "Exit code 0: ok; 1: the simulation diverged (summary.json says why, the log keeps\n"
      "every tick before); 2: a bad scenario file, model or controller, a refused output\n"
      "folder, or a controller that failed during the run (status error, the log kept);\n"
      "4: an output could not be written (status io_error); 130/143: stopped by SIGINT or\n"
      "SIGTERM (status interrupted, the log whole to the last tick).");
  run->add_option("scenario", run_options->scenario, "Scenario file")->required();
  run->add_option("--out", run_options->out, "Output folder (default: the scenario's `output`)");
  run->add_flag("--overwrite", run_options->overwrite,
                "Replace the outputs of a previous run in the folder");
  run->add_flag("--quiet", run_options->quiet, "No progress or summary on standard error");
  run->add_option(
         "--set", run_options->settings,
         "KEY=VALUE on top of the scenario, repeatable: KEY a dotted path as in sweeps\n"
         "(tissue.stiffness_N_per_m=2000, controllers[1].params.delay_s=0.05), VALUE\n"
         "YAML ('controllers[1].params.passivity={method: wave}'); summary.json lists them")
      ->allow_extra_args(false)  // one KEY=VALUE per --set: the scenario may follow
      ->take_all();
  run->callback(
      [run_options, &exit_code] { exit_code = Guarded([&] { return RunRun(*run_options); }); });
}

}  // namespace

void AddSimCommands(CLI::App& app, int& exit_code) {
  AddModelCommand(app, exit_code);
  AddRenderCommand(app, exit_code);
  AddRunCommand(app, exit_code);
}

}  // namespace spmtwin::app
