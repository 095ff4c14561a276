// Reading scenario files: every key checked, every error located. The sections have their
// own readers (io/scenario_sections.h); this file puts them together in the file's order.
#include "io/scenario_file.h"

#include <filesystem>

#include <fmt/format.h>

#include "io/device_file.h"
#include "io/geometry_file.h"
#include "io/input_error.h"
#include "io/scenario_sections.h"
#include "io/yaml_key_path.h"
#include "src/trajectory/hand_reach.h"

namespace spmtwin::io {
namespace {

namespace fs = std::filesystem;

// duration_s, physics_timestep_s and control_rate_hz: at least one control tick of at least
// one physics step.
void LoadTiming(YamlMap& file, Scenario& s) {
  s.duration_s = file.Number("duration_s", kin::Range::AboveUpTo(0.0, 24 * 3600.0), "s");
  s.physics_timestep_s =
      file.Number("physics_timestep_s", kin::Range::Closed(1e-6, 0.01), s.physics_timestep_s, "s");
  s.control_rate_hz = file.Number("control_rate_hz", s.control_rate_hz);
  if (!(s.control_rate_hz > 0.0) || 1.0 / s.control_rate_hz < s.physics_timestep_s * (1.0 - 1e-9)) {
    file.Fail("control_rate_hz",
              fmt::format("must be positive and at most 1 / physics_timestep_s = {} Hz",
                          1.0 / s.physics_timestep_s));
  }
  if (s.duration_s < 1.0 / s.control_rate_hz) {
    file.Fail("duration_s", fmt::format("{} s is shorter than one control tick ({} s)",
                                        s.duration_s, 1.0 / s.control_rate_hz));
  }
}

// The master's geometry, and its model: a `model` file or a `device` section.
void LoadModel(YamlMap& file, const std::string& path, Scenario& s) {
  if (file.Has("geometry")) {
    s.geometry_path = RequireExistingFile(file, "geometry", path);
    s.geometry = LoadMasterGeometry(s.geometry_path);
  }
  if (file.Has("device")) {
    if (file.Has("model"))
      file.Fail("model", "give a `model` file or a `device` section, not both");
    YamlMap device = file.Map("device");
    s.device = LoadDevice(device, path, s.geometry);
  } else {
    s.model_path = RequireExistingFile(file, "model", path);
  }
}

// Keys of older versions that are controllers' parameters now.
void RefuseMovedKeys(const YamlMap& file) {
  for (const char* moved : {"methods", "classic_tracking", "teleop"}) {
    if (file.Has(moved)) {
      file.Fail(moved,
                "is now a controller's parameter: list the controller under `controllers:`, e.g. "
                "`controllers: [{builtin: fkm_monitor, params: {methods: [classic, serial]}}]` "
                "(see sim/scenarios/default.yaml and teleop_default.yaml)");
    }
  }
}

// The sensors and their calibration (a calibration calibrates sensors).
void LoadSensorSections(YamlMap& file, Scenario& s) {
  if (file.Has("sensors")) {
    YamlMap sensors = file.Map("sensors");
    s.sensors = LoadSensors(sensors);
    s.sensors_enabled = true;
  }
  if (file.Has("calibration")) {
    if (!s.sensors_enabled) file.Fail("calibration", "calibrates sensors: add a `sensors` section");
    YamlMap calibration = file.Map("calibration");
    LoadCalibrationSection(calibration, s);
  }
  CheckResidualOffsets(file, s);
}

// One `spmtwin run --set KEY=VALUE` onto the scenario's YAML.
void ApplySetting(YAML::Node& document, const std::string& setting) {
  const std::size_t equals = setting.find('=');
  if (equals == std::string::npos || equals == 0)
    throw InputError(
        fmt::format("--set {}: expected KEY=VALUE, e.g. tissue.stiffness_N_per_m=2000", setting));
  const std::string key = setting.substr(0, equals);
  if (equals + 1 == setting.size())
    throw InputError(
        fmt::format("--set {}: no value after '=' (write [] or {{}} for empty)", setting));
  YAML::Node value;
  try {
    value = YAML::Load(setting.substr(equals + 1));
  } catch (const YAML::Exception& error) {
    throw InputError(fmt::format("--set {}: the value is not YAML: {}", setting, error.msg));
  }
  const std::string problem = SetKeyPath(document, key, value);
  if (!problem.empty()) throw InputError(fmt::format("--set {}: {}", setting, problem));
}

}  // namespace

std::string ResolveScenarioPath(const std::string& scenario_path, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return p.string();
  return (fs::path(scenario_path).parent_path() / p).lexically_normal().string();
}

std::string RequireExistingFile(YamlMap& map, const std::string& key,
                                const std::string& scenario_path) {
  const std::string path = ResolveScenarioPath(scenario_path, map.String(key));
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) {
    map.Fail(key, error && error != std::errc::no_such_file_or_directory
                      ? fmt::format("cannot use {}: {}", path, error.message())
                      : fmt::format("no such file: {}", path));
  }
  if (fs::is_directory(status)) map.Fail(key, fmt::format("{} is a folder, not a file", path));
  if (!fs::is_regular_file(status))
    map.Fail(key, fmt::format("{} is not a regular file (a device, a pipe?)", path));
  return path;
}

std::vector<std::pair<std::string, std::string>> InputFilesOf(const Scenario& scenario) {
  std::vector<std::pair<std::string, std::string>> files = {{"scenario", scenario.source}};
  if (!scenario.model_path.empty()) files.emplace_back("model", scenario.model_path);
  if (!scenario.geometry_path.empty()) files.emplace_back("geometry", scenario.geometry_path);
  if (!scenario.device.as_built_path.empty())
    files.emplace_back("as_built", scenario.device.as_built_path);
  if (!scenario.device.device_file_path.empty())
    files.emplace_back("device_file", scenario.device.device_file_path);
  if (!scenario.hand_file.empty()) files.emplace_back("hand", scenario.hand_file);
  for (const ControllerSpec& c : scenario.controllers)
    if (c.is_plugin) files.emplace_back("plugin", c.path);
  files.insert(files.end(), scenario.also_read.begin(), scenario.also_read.end());
  return files;
}

Scenario LoadScenarioFile(const std::string& path) {
  return LoadScenarioYaml(LoadYamlFile(path), path);
}

Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& settings) {
  if (settings.empty()) return LoadScenarioFile(path);
  YAML::Node document = LoadYamlFile(path);  // parsed afresh: its own lines kept for errors
  for (const std::string& setting : settings) ApplySetting(document, setting);
  Scenario scenario = LoadScenarioYaml(document, path);
  scenario.settings = settings;
  return scenario;
}

Scenario LoadScenarioYaml(const YAML::Node& document, const std::string& path) {
  YamlMap file(document, path, "");
  Scenario s;
  s.source = path;
  s.document = file.node();
  s.name = file.String("name", fs::path(path).stem().string());
  LoadTiming(file, s);
  LoadModel(file, path, s);
  YamlMap hand = file.Map("hand");
  LoadHandSection(hand, path, s);
  if (const auto problem = kin::UnreachablePart(s.hand, s.geometry, s.duration_s))
    file.Fail("hand", *problem);
  RefuseMovedKeys(file);
  s.controllers = LoadControllers(file, path);
  s.log_solve_time = file.Boolean("log_solve_time", s.log_solve_time);
  if (file.Has("tissue")) {
    YamlMap tissue = file.Map("tissue");
    s.tissue = LoadTissue(tissue);
  }
  if (file.Has("snapshots")) {
    YamlMap shots = file.Map("snapshots");
    s.snapshots = LoadSnapshots(shots, s.duration_s);
  }
  if (file.Has("video")) {
    YamlMap video = file.Map("video");
    s.video = LoadVideo(video, s.control_rate_hz);
  }
  if (file.Has("render")) {
    YamlMap render = file.Map("render");
    s.render_quality = LoadRenderQuality(render);
  }
  LoadSensorSections(file, s);
  // A device seed the file gives draws the whole device, its sensors' part included.
  if (s.device.seed_given) s.sensors.device_seed = s.device.seed;
  if (!s.device.device_file_path.empty()) UseDeviceFile(s, s.device.device_file_path);
  s.output_dir = file.String("output", "out/" + s.name);
  file.Finish();
  return s;
}

}  // namespace spmtwin::io
