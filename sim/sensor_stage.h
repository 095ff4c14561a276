// The master's joint sensors in the loop: sampled once per control tick, exact (the model
// angles) without a sensor model, else through it (src/sensors/sensor_model.h). Added to
// the loop before every controller; they read its readings().
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "sim/controller.h"
#include "sim/master_binding.h"
#include "src/calibration/identification.h"
#include "src/sensors/sensor_model.h"

namespace spmtwin::sim {

class MasterSensorStage : public Controller {
 public:
  // `model` null: exact sensors. `fixture_error_rad`: the angle of the calibration
  // fixture's error this run (0 without calibration), for the summary.
  MasterSensorStage(const MasterBinding& binding, std::unique_ptr<kin::MasterSensorModel> model,
                    double fixture_error_rad = 0.0)
      : binding_(binding), model_(std::move(model)), fixture_error_rad_(fixture_error_rad) {}
  void Update(const ControlTick& tick, ActuatorCommands& commands) override;
  // summary.json: `sensors` (exact or modelled) and `calibration_fixture_error_rad`.
  void Summarize(SummaryWriter& summary) const override;
  // log.csv: the readings the controllers got, under the column names `spmtwin fkm` reads
  // (t1A, t2A, ..., t3C: model angles, rad), so `spmtwin fkm --in log.csv` replays the run's
  // forward models; with a sensor model also each encoder's raw output (raw_t1A, ...).
  void Record(const ControlTick& tick, LogRow& row) override;

  // The readings of the last tick (model angles, rad).
  const kin::MasterJointAngles& readings() const { return readings_; }
  // An identification's result: its correction comes off every reading from now on
  // (kin::ReadingCorrector, each play's direction from readings of `reading_std_rad`), and
  // its parameters go to the summary (calibration_identification).
  void SetIdentification(const kin::IdentificationResult& result, const std::string& procedure,
                         const kin::MasterJointArray& reading_std_rad) {
    identification_ = result;
    procedure_ = procedure;
    corrector_.emplace(result.correction, reading_std_rad);
  }

 private:
  const MasterBinding& binding_;
  std::unique_ptr<kin::MasterSensorModel> model_;
  double fixture_error_rad_;
  kin::MasterJointAngles readings_;
  std::optional<kin::IdentificationResult> identification_;
  std::optional<kin::ReadingCorrector> corrector_;
  std::string procedure_;
};

}  // namespace spmtwin::sim
