// The controller API: how controllers plug into the simulation loop (MuJoCo 2.2.2 has no
// engine plugins). Once per control tick, between mj_step1 (positions, sensors) and
// mj_step2 (forces, integration), each controller reads the state and writes actuators;
// after the tick it records its log columns, and at the end of the run its summary.
//
// Built-in controllers (fkm_monitor, teleop) and plugins go through the same table: a
// plugin is a shared library built against this header that exports one symbol,
//   extern "C" const spmtwin::sim::ControllerPlugin* spmtwin_controller_plugin();
// (SPMTWIN_EXPORT_CONTROLLER_PLUGIN below writes it). A scenario lists its controllers:
//   controllers:
//     - builtin: fkm_monitor
//       params: {methods: [classic, serial]}
//     - plugin: path/to/libmy_controller.so
//       params: {gain: 0.1}
// The plugin must be built with the same compiler family and C++ standard library as
// spmtwin (it shares C++ types with it); kControllerAbiVersion guards the layouts here.
// It needs nothing at link time but MuJoCo: every call into spmtwin goes through the
// virtual functions of the interfaces below. See examples/joint_damping/.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "sim/slave_forces.h"
#include "src/core/joint_angles.h"
#include "src/core/range.h"
#include "src/core/units.h"
#include "src/fkm/fused_fkm.h"
#include "src/master/as_built.h"
#include "src/master/master_geometry.h"

namespace spmtwin::sim {

// Changes whenever a type in this header changes in a way that breaks compiled plugins.
inline constexpr int kControllerAbiVersion = 3;

// What a controller sees at a tick: the state at time_s with positions and sensors
// computed (mjData::sensordata holds the position-stage sensors). Read only.
struct ControlTick {
  std::int64_t index = 0;  // 0, 1, 2, ...
  double time_s = 0.0;     // simulated time of the state (s)
  const mjModel* model = nullptr;
  const mjData* data = nullptr;
};

// Write access to the actuators for one tick. Every control tick starts from zero and
// each controller adds its part, so that several controllers can share a torque actuator
// (e.g. gravity compensation plus force feedback); a position servo belongs to one
// controller, which sets it. The values hold until the next tick.
class ActuatorCommands {
 public:
  ActuatorCommands(const mjModel* model, mjData* data) : model_(model), data_(data) {}
  int size() const { return model_->nu; }
  // Adds `value` (the actuator's unit, N m for the master's motors) to actuator `index`.
  void Add(int index, double value) { data_->ctrl[index] += value; }
  // Sets actuator `index` (a servo target owned by the calling controller).
  void Set(int index, double value) { data_->ctrl[index] = value; }
  double Get(int index) const { return data_->ctrl[index]; }

 private:
  const mjModel* model_;
  mjData* data_;
};

// A controller's `params` mapping in the scenario file. Getters throw an error that names
// the file, line and key when a value is missing or has the wrong type; the optional forms
// return the fallback when the key is absent. Once the controller is built, a key it never
// asked for is refused (a typo, or an option it does not have).
class ControllerParams {
 public:
  virtual ~ControllerParams() = default;
  virtual bool Has(std::string_view key) const = 0;
  virtual double Number(std::string_view key) = 0;
  virtual double Number(std::string_view key, double fallback) = 0;
  virtual int Integer(std::string_view key, int fallback) = 0;
  virtual bool Boolean(std::string_view key, bool fallback) = 0;
  virtual std::string String(std::string_view key, std::string_view fallback) = 0;
  // A list of strings, e.g. [classic, serial]; empty when the key is absent.
  virtual std::vector<std::string> Strings(std::string_view key) = 0;
  // A list of rows of `columns` numbers, e.g. [[0.5, 1.0], [2, 3]]; empty when absent.
  virtual std::vector<std::vector<double>> NumberRows(std::string_view key,
                                                      std::size_t columns) = 0;
  // An angle given as `<name>_deg` or `<name>_rad` (at most one of them), in rad.
  virtual double Angle(std::string_view name, double fallback_rad) = 0;
  virtual bool HasAngle(std::string_view name) const = 0;
  // A nested mapping (required: check Has first for an optional one).
  virtual std::unique_ptr<ControllerParams> Map(std::string_view key) = 0;
  // Throws the error for `key` ("" for the mapping itself), located in the file.
  [[noreturn]] virtual void Fail(std::string_view key, std::string_view what) const = 0;

  // Ranged forms (not virtual: a plugin built against an older header still fits). A number
  // in `range`, the fallback when the key is absent; otherwise it fails naming the key and
  // the range in `unit` ("delay_s: must be a number in [0, 1] s").
  double Number(std::string_view key, const kin::Range& range, double fallback,
                std::string_view unit = "") {
    const double value = Number(key, fallback);
    if (Has(key) && !range.Contains(value)) Fail(key, "must be a number " + range.Describe(unit));
    return value;
  }
  // An angle (`<name>_deg` or `<name>_rad`) in `range_rad`, the fallback when absent; the
  // error gives the range in the unit of the key that was written.
  double Angle(std::string_view name, const kin::Range& range_rad, double fallback_rad) {
    const double value = Angle(name, fallback_rad);
    if (!HasAngle(name) || range_rad.Contains(value)) return value;
    const std::string deg_key = std::string(name) + "_deg";
    if (Has(deg_key)) {
      const kin::Range range_deg{range_rad.lo * kin::kRadToDeg, range_rad.hi * kin::kRadToDeg,
                                 range_rad.lo_open, range_rad.hi_open};
      Fail(deg_key, "must be an angle " + range_deg.Describe("deg"));
    }
    Fail(std::string(name) + "_rad", "must be an angle " + range_rad.Describe("rad"));
    return value;
  }
};

// Log columns: a recorder adds its columns, each with its value, in Record(). Names and
// order are fixed by the first tick and checked at every tick after; names are unique
// across all recorders of a run. Use SI units in names (`_rad`, `_m`, `_Nm`).
class LogRow {
 public:
  virtual ~LogRow() = default;
  virtual void Number(std::string_view column, double value) = 0;  // NaN is written "nan"
  virtual void Integer(std::string_view column, long long value) = 0;
  virtual void Text(std::string_view column, std::string_view value) = 0;
};

// summary.json entries. Keys are unique within their object; a recorder's top-level keys
// must not clash with another's (checked).
class SummaryWriter {
 public:
  virtual ~SummaryWriter() = default;
  virtual void Number(std::string_view key, double value) = 0;
  virtual void Integer(std::string_view key, long long value) = 0;
  virtual void Text(std::string_view key, std::string_view value) = 0;
  virtual void Texts(std::string_view key, const std::vector<std::string>& values) = 0;
  // The entries until the matching EndObject() go into an object under `key`.
  virtual void BeginObject(std::string_view key) = 0;
  virtual void EndObject() = 0;
};

// A part of the run that adds log columns (every control tick, after the controllers)
// and summary entries (once, at the end, also when the run failed).
class Recorder {
 public:
  virtual ~Recorder() = default;
  virtual void Record(const ControlTick& tick, LogRow& row) {
    (void)tick;
    (void)row;
  }
  virtual void Summarize(SummaryWriter& summary) const { (void)summary; }
};

class Controller : public Recorder {
 public:
  // Called once per control tick, in the order of the scenario's `controllers` list. An
  // exception stops the run with status `error` and its message; the log is kept.
  virtual void Update(const ControlTick& tick, ActuatorCommands& commands) = 0;
};

// What a controller is built with.
struct ControllerContext {
  const mjModel* model = nullptr;
  // The state before the first step (the master already at its start pose). A controller
  // may put its own robot at its start here, then call mj_forward.
  mjData* data = nullptr;
  // The nominal geometry (the scenario's `geometry`); the joints are read through
  // `master_model`, below.
  const kin::MasterGeometry* geometry = nullptr;
  // The master's joint readings (model angles, rad; calibrated sensors, or the exact angles
  // when the scenario has no `sensors`), updated at every tick before any controller.
  const kin::MasterJointAngles* joint_readings = nullptr;
  double control_rate_hz = 0.0;
  double duration_s = 0.0;
  // False: leave out wall-clock columns, so that a seeded run writes the same log bit for bit.
  bool log_wall_clock = true;
  // The scenario file (relative paths in params are relative to its folder).
  std::string scenario_path;
  // The controller's `params` (an empty mapping when the scenario gives none).
  ControllerParams* params = nullptr;
  // The forces on the slave's instrument (sim/slave_forces.h), as read after the last
  // physics step; nullptr when the model has no slave.
  const SlaveForceReadings* slave_forces = nullptr;
  // The std (rad) of each joint reading's random error (noise and quantisation,
  // kin::ReadingStd), in the order of MasterJoint; nullptr with exact sensors.
  const kin::MasterJointArray* joint_reading_std_rad = nullptr;
  // The device the readings are read through (kin::FkmSolver's model constructor): the
  // nominal device of `geometry`, or, after the scenario's calibration.identification
  // identified leg errors, that device with them. Never null.
  const kin::AsBuiltDevice* master_model = nullptr;
  // What the scenario's calibration leaves on the readings (kin::CalibrationPriorOf), for the
  // fused model's covariance; nullptr without sensors or calibration.
  const kin::FusedCalibrationPrior* calibration_prior = nullptr;
  // The operator's hand mass the model carries on the master's grip now (kg; hand.operator,
  // 0 once it lets go): not the device's, so a controller built on the device's masses leaves
  // it out (the operator carries its weight). nullptr without an operator model.
  const double* hand_mass_on_grip_kg = nullptr;
};

// The table entry of a controller: what a plugin exports, and how built-ins register.
struct ControllerPlugin {
  int abi_version = kControllerAbiVersion;  // first, so that any version can read it
  const char* name = "";                    // e.g. "joint_damping"
  const char* description = "";
  // Builds the controller; throws (any std::exception) for bad params or a model that
  // lacks what it needs.
  std::unique_ptr<Controller> (*create)(const ControllerContext& context) = nullptr;
};

}  // namespace spmtwin::sim

// The name of the symbol a plugin exports.
#define SPMTWIN_CONTROLLER_PLUGIN_SYMBOL "spmtwin_controller_plugin"

// Exports `plugin` (a ControllerPlugin with static storage) from a shared library.
#define SPMTWIN_EXPORT_CONTROLLER_PLUGIN(plugin)                                            \
  extern "C" __attribute__((visibility("default"))) const ::spmtwin::sim::ControllerPlugin* \
  spmtwin_controller_plugin() {                                                             \
    return &(plugin);                                                                       \
  }
