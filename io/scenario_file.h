// Scenario files (YAML): what a run of the twin simulates and records. A scenario gives
// the duration, physics timestep, control rate, model and geometry, the hand, the master's
// sensors and their calibration, the controllers with their parameters, the snapshots and
// the output folder. Every key, its unit, range and default: docs/twin.md (and the pages it
// links for each section); sim/scenarios/*.yaml are examples.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "render/render_quality.h"
#include "src/calibration/bench_procedure.h"
#include "src/master/as_built.h"
#include "src/master/master_geometry.h"
#include "src/master/workspace.h"
#include "src/sensors/sensor_model.h"
#include "src/teleop/operator_impedance.h"
#include "src/trajectory/hand_trajectory.h"

namespace spmtwin::io {

struct SnapshotSpec {
  std::vector<double> times_s;  // simulated times (each taken at the first tick at or after it)
  std::vector<std::string> cameras;  // the model's cameras (docs/rendering.md)
  int width = 640, height = 480;
};

// The scenario's video: MP4 files (H.264) of frames at a fixed rate, one per camera.
struct VideoSpec {
  bool enabled = false;
  double fps = 30.0;  // frames per simulated second (<= control rate)
  std::vector<std::string> cameras{"oblique"};
  int width = 640, height = 480;  // pixels, even
  bool overlay = true;            // the simulated time and the forward models' errors on the frame
  int crf = 23;  // x264's constant rate factor: 0 lossless .. 51 worst, 23 its default
  // Antialiasing samples per pixel; unset: the render quality's (0 but at `high`).
  std::optional<int> multisamples;
};

// A random hand kept as its parameters, so that a Monte Carlo run can draw it again
// (sim::WithSeed, sim/runner/scenario_seed.h).
struct RandomHandSpec {
  bool enabled = false;
  std::uint32_t seed = 1;
  double segment_s = 1.0;
  kin::Workspace workspace;
  bool zero_self_rotation = false;
  // The hand of this seed until `duration_s`, and what it is in words (summary.json's `hand`).
  kin::HandTrajectory Draw(double duration_s) const;
  std::string Description() const;
};

// One entry of the scenario's `controllers` list: a built-in controller by name, or a
// plugin (a shared library) by path, with its `params` mapping. The controller itself
// reads and checks its params when the twin is built.
struct ControllerSpec {
  bool is_plugin = false;
  std::string name;   // the built-in's name; for a plugin, the path as written
  std::string path;   // a plugin's library, resolved against the scenario's folder
  YAML::Node params;  // a mapping (empty when the scenario gives none)
  YAML::Node entry;   // the whole list entry, to locate errors
  std::string where;  // "controllers[2]"
};

// The `device` section: the master's MJCF generated in memory from the scenario's geometry,
// as one device was built (an as-built file) or as a device is drawn from manufacturing
// tolerances per seed; instead of a `model` file.
struct DeviceSpec {
  bool enabled = false;
  bool pinned = false;                    // master_pinned: Z5A sealed (paper section 5)
  double pin_stiffness_Nm_per_rad = 0.0;  // pinned: the elastic pin; 0: a rigid seal
  std::string as_built_path;              // "" : no file
  // `file`: a device file (io/device_file.h) that a run wrote, reloaded: its errors, its
  // sensors' draws, its fixture and its seed, held whatever a campaign's seed ("" : none).
  std::string device_file_path;
  kin::AsBuiltErrors errors;          // the as-built file's
  kin::AsBuiltTolerances tolerances;  // any > 0: a device drawn per seed instead
  // The device's seed: its as-built draw; when the file gives it (seed_given), the sensors'
  // device draws and bench procedures too (sensors.device_seed), apart from the trial's.
  std::uint32_t seed = 1;
  bool seed_given = false;
  bool drawn() const {
    return tolerances.angle_std_rad > 0.0 || tolerances.axis_offset_std_m > 0.0 ||
           tolerances.leg_A_length_std_m > 0.0;
  }
  // This run's device errors: the file's, or the draw of this seed.
  kin::AsBuiltErrors Errors() const {
    return drawn() ? kin::DrawAsBuiltErrors(tolerances, seed) : errors;
  }
};

// The tissue's mechanics, set in the compiled model (models/teleop.xml has a tissue on a
// spring and damper; mjcf::SlaveModelOptions for its defaults).
struct TissueSpec {
  bool enabled = false;  // false: the model's own values
  double stiffness_N_per_m = 500.0;
  double damping_Ns_per_m = 2.0;
};

struct Scenario {
  std::string source;   // the scenario file
  YAML::Node document;  // its YAML, to locate the errors found when the twin is built
  std::string name;
  double duration_s = 10.0;
  double physics_timestep_s = 0.0005;
  double control_rate_hz = 1000.0;
  std::string model_path;  // MJCF, resolved against the scenario's folder ("" with `device`)
  DeviceSpec device;
  std::string geometry_path;  // "" for the default device
  kin::MasterGeometry geometry = kin::MasterGeometry::Default();
  kin::HandTrajectory hand{{{0.0, Eigen::Quaterniond::Identity()}}};
  std::string hand_description;
  std::string hand_file;  // a recorded hand's CSV ("" otherwise)
  // Files a command read for this run beside the scenario's own (spmtwin check's thresholds):
  // role and path, digested into summary.json's provenance with the rest.
  std::vector<std::pair<std::string, std::string>> also_read;
  RandomHandSpec random_hand;
  kin::ScalarProfile hand_slider_m;     // the grip along Z_E (m): the insertion channel
  kin::ScalarProfile hand_trigger_rad;  // the trigger (rad): the grasp channel
  // The hand lets go of the handle at this time (s) and stays off (the grip's weld turned
  // off); infinity: it holds the handle to the end.
  double hand_release_s = std::numeric_limits<double>::infinity();
  // The operator's hand as an impedance on the grip (hand.operator: a preset or its values),
  // in place of the model's weld; none: the weld. hand_operator_name: the preset's ("custom"
  // when a value was changed).
  std::optional<kin::OperatorImpedance> hand_operator;
  std::string hand_operator_name;
  TissueSpec tissue;
  bool sensors_enabled = false;  // false: exact sensors (the model angles)
  kin::MasterSensorSpec sensors;
  kin::BenchCalibration calibration;
  // calibration.identification: a bench procedure after the zeroing, its identified offsets
  // taken off every reading (src/calibration/bench_procedure.h).
  kin::BenchProcedure identification;
  // Without a `controllers` section: one fkm_monitor with its defaults.
  std::vector<ControllerSpec> controllers;
  // false: no wall-clock columns in log.csv, so that two runs with the same seed write the
  // same file, bit for bit (summary.json keeps the timings).
  bool log_solve_time = true;
  SnapshotSpec snapshots;
  VideoSpec video;
  // The `render` section's quality: what snapshots and video frames cost and look like.
  render::RenderQuality render_quality = render::kDefaultRenderQuality;
  std::string output_dir;  // relative to the working directory
  // KEY=VALUE settings applied on top of the file (`spmtwin run --set`), as given.
  std::vector<std::string> settings;
};

// Every file the scenario reads, as (role, path): the scenario itself, the model or the
// as-built file, the geometry, the recorded hand, the plugins. summary.json's provenance
// digests each, so that two runs with equal provenance read the same bytes.
std::vector<std::pair<std::string, std::string>> InputFilesOf(const Scenario& scenario);

// Reads and checks a scenario file. Input paths inside it are relative to the file's
// folder. Throws InputError naming file, line and key for an unknown key, a wrong type, a
// missing file, or a hand trajectory the master cannot follow (checked every 5 ms).
// Controllers' params are checked when the twin is built (sim::LoadScenario does both).
Scenario LoadScenarioFile(const std::string& path);
// The same with `settings` on top, each KEY=VALUE (`spmtwin run --set`): KEY a dotted path of
// the scenario (`tissue.stiffness_N_per_m`, `controllers[1].params.delay_s`, as a sweep's
// keys; io/yaml_key_path.h), VALUE YAML (`2000`, `{method: wave}`); the result is checked
// as a file would be.
// Throws InputError naming the setting when it is not of that form or its path is blocked.
Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& settings);
// The same from a YAML document already read (a sweep's point: the scenario file's YAML
// with some keys set); `path` is the file its paths are relative to and its errors name.
Scenario LoadScenarioYaml(const YAML::Node& document, const std::string& path);

}  // namespace spmtwin::io
