#include "sim/sensor_stage.h"

#include <string>

namespace spmtwin::sim {

void MasterSensorStage::Update(const ControlTick& tick, ActuatorCommands& /*commands*/) {
  const kin::MasterJointAngles truth = binding_.JointSensors(tick.data);
  readings_ = model_ ? model_->Read(truth) : truth;
}

void MasterSensorStage::Summarize(SummaryWriter& summary) const {
  summary.Text("sensors", model_ ? "modelled" : "exact");
  summary.Number("calibration_fixture_error_rad", fixture_error_rad_);
}

void MasterSensorStage::Record(const ControlTick& tick, LogRow& row) {
  (void)tick;
  const kin::MasterJointArray reading = kin::ToArray(readings_);
  for (std::size_t i = 0; i < kin::kMasterJointCount; ++i)
    row.Number(kin::kMasterJointColumns[i], reading[i]);
  if (model_) {
    for (std::size_t i = 0; i < kin::kMasterJointCount; ++i)
      row.Number(std::string("raw_") + kin::kMasterJointColumns[i], model_->last_raw()[i]);
  }
}

}  // namespace spmtwin::sim
