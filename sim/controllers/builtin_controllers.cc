#include "sim/controllers/builtin_controllers.h"

#include <array>

#include "sim/controllers/fkm_monitor.h"
#include "sim/controllers/gravity_compensation.h"
#include "sim/controllers/teleop_controller.h"

namespace spmtwin::sim {

std::span<const ControllerPlugin* const> BuiltinControllers() {
  static const std::array<const ControllerPlugin*, 3> kBuiltins = {
      &kFkmMonitorPlugin, &kTeleopPlugin, &kGravityCompensationPlugin};
  return kBuiltins;
}

}  // namespace spmtwin::sim
