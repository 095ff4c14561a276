// The readers of a scenario file's sections, one file each (io/scenario_*.cc); the top-level
// assembly in io/scenario_file.cc calls them. Internal to io/: each takes the section's
// YamlMap and throws InputError naming file, line and key.
#pragma once

#include <string>
#include <vector>

#include "io/scenario_file.h"
#include "io/yaml_fields.h"
#include "src/core/range.h"
#include "src/core/units.h"

namespace spmtwin::io {

// [lo_deg, hi_deg] in rad: an angle's range, as the sections write them.
constexpr kin::Range ClosedDeg(double lo_deg, double hi_deg) {
  return kin::Range::Closed(lo_deg * kin::kDegToRad, hi_deg * kin::kDegToRad);
}

// A path from the scenario file: relative ones are relative to the file's folder.
std::string ResolveScenarioPath(const std::string& scenario_path, const std::string& path);
// The file at `key`, resolved; fails at the key when it is not a regular file.
std::string RequireExistingFile(YamlMap& map, const std::string& key,
                                const std::string& scenario_path);

// io/scenario_hand.cc: the `hand` section (the trajectory and its slider, trigger and release)
// into `s`'s hand fields; the reach is checked by the caller.
void LoadHandSection(YamlMap& hand, const std::string& scenario_path, Scenario& s);

// io/scenario_sensors.cc: the `sensors` section, and the `calibration` section with its
// `identification`; CheckResidualOffsets refuses residual offsets without a calibration.
kin::MasterSensorSpec LoadSensors(YamlMap& map);
void LoadCalibrationSection(YamlMap& calibration, Scenario& s);
void CheckResidualOffsets(YamlMap& file, const Scenario& s);

// io/scenario_device.cc: the simulated hardware, the `device` section (instead of a model
// file) and the `tissue` section.
DeviceSpec LoadDevice(YamlMap& map, const std::string& scenario_path,
                      const kin::MasterGeometry& nominal);
TissueSpec LoadTissue(YamlMap& map);

// io/scenario_output.cc: the `snapshots` and `video` sections.
SnapshotSpec LoadSnapshots(YamlMap& shots, double duration_s);
VideoSpec LoadVideo(YamlMap& video, double control_rate_hz);
// render: {quality: draft | normal | high}.
render::RenderQuality LoadRenderQuality(YamlMap& render);

// io/scenario_controllers.cc: the `controllers` list; without one, an fkm_monitor with its
// defaults.
std::vector<ControllerSpec> LoadControllers(YamlMap& file, const std::string& scenario_path);

}  // namespace spmtwin::io
