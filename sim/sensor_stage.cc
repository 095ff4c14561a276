#include "sim/sensor_stage.h"

#include <cmath>
#include <string>

namespace spmtwin::sim {

void MasterSensorStage::Update(const ControlTick& tick, ActuatorCommands& /*commands*/) {
  const kin::MasterJointAngles truth = binding_.JointSensors(tick.data);
  readings_ = model_ ? model_->Read(truth) : truth;
  if (corrector_) readings_ = kin::FromArray(corrector_->Correct(kin::ToArray(readings_)));
}

void MasterSensorStage::Summarize(SummaryWriter& summary) const {
  summary.Text("sensors", model_ ? "modelled" : "exact");
  summary.Number("calibration_fixture_error_rad", fixture_error_rad_);
  if (identification_) {
    const kin::IdentificationResult& r = *identification_;
    summary.BeginObject("calibration_identification");
    summary.Text("procedure", procedure_);
    summary.Integer("poses", r.poses);
    summary.Integer("distinct_poses", r.distinct_poses);
    summary.Integer("data_rank", r.data_rank);
    summary.Number("condition_number", r.condition_number);
    summary.Number("rms_weighted_residual", r.rms_weighted_residual);
    summary.BeginObject("parameters");
    for (const kin::IdentifiedParameter& p : r.parameters) {
      summary.BeginObject(p.name);
      summary.Integer("observable", p.observable ? 1 : 0);
      summary.Integer("from_prior", p.from_prior ? 1 : 0);
      summary.Number("value_rad", p.value);
      summary.Number("std_rad", p.observable || p.from_prior ? p.std : NAN);
      summary.EndObject();
    }
    summary.EndObject();
    summary.EndObject();
  }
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
