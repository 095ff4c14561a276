#include "io/device_file.h"

#include <array>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "io/as_built_file.h"
#include "io/input_error.h"
#include "io/scenario_file.h"
#include "io/yaml_fields.h"

namespace spmtwin::io {
namespace {

constexpr const char* kFormat = "spmtwin device 1";

// The nominal geometry's parameters by their keys in the file.
struct GeometryAngle {
  const char* key;
  double kin::MasterGeometryParams::*field;
};
constexpr std::array<GeometryAngle, 9> kGeometryAngles = {{
    {"alpha_rad", &kin::MasterGeometryParams::alpha},
    {"beta_rad", &kin::MasterGeometryParams::beta},
    {"gamma_rad", &kin::MasterGeometryParams::gamma},
    {"beta1_rad", &kin::MasterGeometryParams::beta1},
    {"eta_B_rad", &kin::MasterGeometryParams::eta_B},
    {"eta_C_rad", &kin::MasterGeometryParams::eta_C},
    {"zeta_A_rad", &kin::MasterGeometryParams::zeta_A},
    {"zeta_B_rad", &kin::MasterGeometryParams::zeta_B},
    {"zeta_C_rad", &kin::MasterGeometryParams::zeta_C},
}};
struct ChainLength {
  const char* key;
  double kin::UruChainDimensions::*field;
};
constexpr std::array<ChainLength, 4> kChainLengths = {{
    {"u_joint_depth_m", &kin::UruChainDimensions::u_joint_depth_m},
    {"platform_joint_radius_m", &kin::UruChainDimensions::platform_joint_radius_m},
    {"link2_length_m", &kin::UruChainDimensions::link2_length_m},
    {"link3_length_m", &kin::UruChainDimensions::link3_length_m},
}};

std::string Exact(double value) { return fmt::format("{:.17g}", value); }

std::string GeometryYaml(const kin::MasterGeometryParams& g) {
  std::string text = "geometry:  # the nominal geometry it was built to\n";
  for (const GeometryAngle& a : kGeometryAngles)
    text += fmt::format("  {}: {}\n", a.key, Exact(g.*a.field));
  text += fmt::format("  working_mode_B: {}\n  working_mode_C: {}\n  leg_A_chain:\n",
                      g.working_mode_B, g.working_mode_C);
  for (const ChainLength& c : kChainLengths)
    text += fmt::format("    {}: {}\n", c.key, Exact(g.leg_A_chain.*c.field));
  return text;
}

std::string SensorsYaml(const DeviceRecord& d) {
  std::string text =
      "sensors:  # per joint: the kind (harmonic amplitude, play) and this device's draws\n";
  for (std::size_t i = 0; i < kin::kMasterJointCount; ++i) {
    text += fmt::format(
        "  {}: {{harmonic_amplitude_rad: {}, harmonic_phase_rad: {}, backlash_rad: {}, "
        "play_at_fixture_rad: {}, residual_offset_rad: {}}}\n",
        kin::kMasterJointNames[i], Exact(d.harmonic_amplitude_rad[i]),
        Exact(d.sensor_draws.harmonic_phase_rad[i]), Exact(d.backlash_rad[i]),
        Exact(d.sensor_draws.play_at_fixture_rad[i]), Exact(d.sensor_draws.residual_offset_rad[i]));
  }
  return text;
}

kin::MasterGeometryParams LoadGeometry(YamlMap& map) {
  kin::MasterGeometryParams g;
  for (const GeometryAngle& a : kGeometryAngles) g.*a.field = map.Number(a.key);
  g.working_mode_B = map.Integer("working_mode_B");
  g.working_mode_C = map.Integer("working_mode_C");
  YamlMap chain = map.Map("leg_A_chain");
  for (const ChainLength& c : kChainLengths) g.leg_A_chain.*c.field = chain.Number(c.key);
  chain.Finish();
  map.Finish();
  return g;
}

void LoadSensors(YamlMap& sensors, DeviceRecord& d) {
  for (std::size_t i = 0; i < kin::kMasterJointCount; ++i) {
    YamlMap one = sensors.Map(kin::kMasterJointNames[i]);
    const double half_turn = kin::kPi;
    d.harmonic_amplitude_rad[i] =
        one.Number("harmonic_amplitude_rad", kin::Range::Closed(0.0, 5.0 * kin::kDegToRad), "rad");
    d.sensor_draws.harmonic_phase_rad[i] =
        one.Number("harmonic_phase_rad", kin::Range::Closed(-2 * half_turn, 2 * half_turn), "rad");
    d.backlash_rad[i] =
        one.Number("backlash_rad", kin::Range::Closed(0.0, 5.0 * kin::kDegToRad), "rad");
    const double half_play = 0.5 * d.backlash_rad[i];
    d.sensor_draws.play_at_fixture_rad[i] =
        one.Number("play_at_fixture_rad", kin::Range::Closed(-half_play, half_play), "rad");
    d.sensor_draws.residual_offset_rad[i] =
        one.Number("residual_offset_rad",
                   kin::Range::Closed(-10.0 * kin::kDegToRad, 10.0 * kin::kDegToRad), "rad");
    one.Finish();
  }
  sensors.Finish();
}

// Reads the file into `d`; `file` stays open for errors located in it.
DeviceRecord LoadRecord(YamlMap& file) {
  DeviceRecord d;
  if (file.String("format") != kFormat)
    file.Fail("format",
              fmt::format("expected '{}' (a device file that spmtwin run wrote)", kFormat));
  d.device_seed = file.Seed("device_seed");
  YamlMap geometry = file.Map("geometry");
  d.geometry = LoadGeometry(geometry);
  YamlMap legs = file.Map("legs");
  d.errors = LoadAsBuiltLegs(legs);
  if (file.Has("sensors")) {
    YamlMap sensors = file.Map("sensors");
    LoadSensors(sensors, d);
    d.has_sensors = true;
  }
  if (file.Has("fixture_error_rad")) {
    const std::vector<double> v = file.Numbers("fixture_error_rad", 3);
    if (v.size() != 3) file.Fail("fixture_error_rad", "expected [x, y, z] (rotation vector, rad)");
    d.fixture_error_rad = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  file.Finish({"description", "written_by"});
  return d;
}

bool Same(double file, double scenario) { return std::abs(file - scenario) <= 1e-12; }

// The file's geometry against the scenario's.
void CheckGeometry(YamlMap& file, const DeviceRecord& d, const kin::MasterGeometryParams& g) {
  YamlMap geometry = file.Map("geometry");
  for (const GeometryAngle& a : kGeometryAngles) {
    if (!Same(d.geometry.*a.field, g.*a.field)) {
      geometry.Fail(a.key,
                    fmt::format("the device was built to {} deg; the scenario's geometry "
                                "has {} deg: another device",
                                d.geometry.*a.field / kin::kDegToRad, g.*a.field / kin::kDegToRad));
    }
  }
  if (d.geometry.working_mode_B != g.working_mode_B ||
      d.geometry.working_mode_C != g.working_mode_C)
    geometry.Fail("working_mode_B", "the scenario's geometry has other working modes");
  YamlMap chain = geometry.Map("leg_A_chain");
  for (const ChainLength& c : kChainLengths) {
    if (!Same(d.geometry.leg_A_chain.*c.field, g.leg_A_chain.*c.field)) {
      chain.Fail(c.key,
                 fmt::format("the device was built to {} m; the scenario's geometry has {} m",
                             d.geometry.leg_A_chain.*c.field, g.leg_A_chain.*c.field));
    }
  }
}

// The file's sensors and fixture against the scenario's sections.
void CheckSensors(YamlMap& file, const DeviceRecord& d, const Scenario& s) {
  if (d.has_sensors != s.sensors_enabled) {
    file.Fail(d.has_sensors ? "sensors" : "",
              d.has_sensors ? "the device has sensors; the scenario has no `sensors` section"
                            : "the device was simulated with exact sensors; the scenario has a "
                              "`sensors` section");
  }
  if (d.fixture_error_rad.has_value() != s.calibration.enabled) {
    file.Fail(d.fixture_error_rad ? "fixture_error_rad" : "",
              d.fixture_error_rad
                  ? "the device was calibrated on the bench; the scenario has no `calibration`"
                  : "the device was not calibrated on the bench; the scenario has a `calibration`");
  }
  if (!d.has_sensors) return;
  YamlMap sensors = file.Map("sensors");
  for (std::size_t i = 0; i < kin::kMasterJointCount; ++i) {
    const kin::JointSensorSpec& spec = s.sensors.joints[i];
    YamlMap one = sensors.Map(kin::kMasterJointNames[i]);
    const auto check = [&](const char* key, double file_rad, double scenario_rad) {
      if (Same(file_rad, scenario_rad)) return;
      one.Fail(key,
               fmt::format("the device's is {} deg; the scenario's sensors give {} deg for {}: "
                           "another device",
                           file_rad / kin::kDegToRad, scenario_rad / kin::kDegToRad,
                           kin::kMasterJointNames[i]));
    };
    check("harmonic_amplitude_rad", d.harmonic_amplitude_rad[i], spec.harmonic_amplitude_rad);
    check("backlash_rad", d.backlash_rad[i], spec.backlash_rad);
  }
}

}  // namespace

DeviceRecord DeviceRecordOf(const Scenario& scenario) {
  DeviceRecord d;
  d.device_seed = scenario.sensors.DeviceSeed();
  d.geometry = scenario.geometry.params();
  d.errors = scenario.device.enabled ? scenario.device.Errors() : kin::AsBuiltErrors{};
  if (scenario.sensors_enabled) {
    d.has_sensors = true;
    for (std::size_t i = 0; i < kin::kMasterJointCount; ++i) {
      d.harmonic_amplitude_rad[i] = scenario.sensors.joints[i].harmonic_amplitude_rad;
      d.backlash_rad[i] = scenario.sensors.joints[i].backlash_rad;
    }
    d.sensor_draws = kin::DrawSensorDevice(scenario.sensors);
  }
  if (scenario.calibration.enabled)
    d.fixture_error_rad = kin::FixtureErrorFor(scenario.calibration, d.device_seed);
  return d;
}

std::string DeviceFileText(const DeviceRecord& device, const std::string& written_by) {
  std::string text = fmt::format(
      "# One master as {} simulated it, exactly: reload it with `device: {{file: <this file>}}`\n"
      "# in a scenario of the same geometry and sensors (docs/as_built.md). rad and m.\n"
      "format: {}\nwritten_by: {}\ndevice_seed: {}  # its bench procedures' noise\n",
      written_by, kFormat, written_by, device.device_seed);
  text += GeometryYaml(device.geometry);
  text += "legs:  # its as-built errors, as in an as-built file\n";
  text += AsBuiltLegsYaml(device.errors, 2);
  if (device.has_sensors) text += SensorsYaml(device);
  if (const auto& e = device.fixture_error_rad) {
    text += fmt::format("fixture_error_rad: [{}, {}, {}]  # the bench fixture's, rotation vector\n",
                        Exact(e->x()), Exact(e->y()), Exact(e->z()));
  }
  return text;
}

DeviceRecord LoadDeviceFile(const std::string& path) {
  YamlMap file(LoadYamlFile(path), path, "");
  return LoadRecord(file);
}

void UseDeviceFile(Scenario& s, const std::string& path) {
  YamlMap file(LoadYamlFile(path), path, "");
  const DeviceRecord d = LoadRecord(file);
  CheckGeometry(file, d, s.geometry.params());
  CheckSensors(file, d, s);
  YamlMap legs = file.Map("legs");
  AssembleAsBuilt(s.geometry, d.errors, legs);  // fails at the leg's key
  s.device.errors = d.errors;
  s.device.tolerances = {};
  s.device.seed = d.device_seed;
  s.device.seed_given = true;
  s.sensors.device_seed = d.device_seed;
  if (d.has_sensors) s.sensors.device_draws = d.sensor_draws;
  if (d.fixture_error_rad) {
    s.calibration.fixture_error_rad = *d.fixture_error_rad;
    s.calibration.fixture_prior_std_rad = s.calibration.fixture_error_std_rad;
    s.calibration.fixture_error_std_rad = 0.0;
  }
}

}  // namespace spmtwin::io
