// The device file (YAML): one master as a run simulated it, whole. Every run with a `device`
// section writes its own as <output>/device.yaml; a scenario reloads it with
// `device: {file: <path>}` and simulates that device again, exactly: its as-built errors (the
// `legs` of an as-built file), its sensors' draws (each encoder's harmonic phase, the zero
// offset calibration leaves on each joint, where each drive sits in its play at the fixture),
// its fixture's error, and the seed of its bench procedures' noise. Same trial seed, same
// run, bit for bit (docs/as_built.md, "One device, many trials"). Values are rad and m,
// written with 17 significant digits, so that they read back as the same doubles.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "src/master/as_built.h"
#include "src/master/master_geometry.h"
#include "src/sensors/sensor_model.h"

namespace spmtwin::io {

struct Scenario;

// What a device file holds.
struct DeviceRecord {
  std::uint32_t device_seed = 1;       // the noise of its bench procedures
  kin::MasterGeometryParams geometry;  // the nominal geometry it was built to
  kin::AsBuiltErrors errors;
  // With sensors: their kind the draws were made for (checked on reload: another amplitude
  // or play is another device) and the draws.
  bool has_sensors = false;
  kin::MasterJointArray harmonic_amplitude_rad{};
  kin::MasterJointArray backlash_rad{};
  kin::SensorDeviceDraws sensor_draws;
  std::optional<Eigen::Vector3d> fixture_error_rad;  // with a bench calibration; rotation vector
};

// The device `scenario` simulates (its seeds' draws, or its device file's).
DeviceRecord DeviceRecordOf(const Scenario& scenario);

// The file's text; `written_by` says where it came from in its first comment.
std::string DeviceFileText(const DeviceRecord& device, const std::string& written_by);

// Reads a device file: every key checked (unknown, missing, not a number, an as-built error
// beyond an as-built file's limits, a play position outside its play). Throws InputError
// naming the file, line and key.
DeviceRecord LoadDeviceFile(const std::string& path);

// `s` (its geometry, sensors and calibration read) simulating the device of the file at `path`
// instead of its seeds' draws. Throws InputError naming the device file's key when the device
// does not fit the scenario: another nominal geometry, sensors of another amplitude or play,
// sensors or a bench calibration on one side only, or a leg that cannot be assembled.
void UseDeviceFile(Scenario& s, const std::string& path);

}  // namespace spmtwin::io
