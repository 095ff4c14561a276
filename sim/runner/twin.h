// The twin of one scenario, built and ready to step: the compiled model, the master at the
// hand's start pose, its sensors (calibrated on the bench when asked), the controllers in
// the scenario's order, the twin's own recorders, and the loop that runs them.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/scenario_file.h"
#include "sim/control_loop.h"
#include "sim/controller.h"
#include "sim/master_binding.h"
#include "sim/mujoco_model.h"
#include "sim/operator_hand.h"
#include "sim/runner/controller_registry.h"
#include "sim/runner/model_cache.h"
#include "sim/runner/twin_recorders.h"
#include "sim/sensor_stage.h"
#include "src/master/as_built.h"

namespace spmtwin::sim {

// Whether a twin loads its controller plugins (their code runs: constructors at dlopen) or
// only checks their files (a validation: `sweep --check`, the check before a run).
enum class Plugins { kLoad, kCheckFilesOnly };

class Twin {
 public:
  // Builds the twin of `scenario` (kept by reference: it must outlive the twin). Throws
  // io::InputError, naming the scenario's file and key, for what the scenario asks that
  // cannot be built: a model MuJoCo refuses or that lacks a camera or a part, a start pose
  // or calibration pose out of reach, a controller that cannot be found or loaded, or that
  // refuses its params. With `models` (may be null), the model is a copy of the one that
  // cache compiled from the same MJCF (once for all the twins that share it).
  // With Plugins::kCheckFilesOnly the plugins are left out (their files checked: an ELF
  // shared object); such a twin is for checking, not for running.
  Twin(const io::Scenario& scenario, ControllerRegistry& registry, ModelCache* models = nullptr,
       Plugins plugins = Plugins::kLoad);
  ~Twin();
  Twin(const Twin&) = delete;
  Twin& operator=(const Twin&) = delete;

  const io::Scenario& scenario() const { return scenario_; }
  bool plugins_loaded() const { return plugins_loaded_; }
  ControlLoop& loop() { return *loop_; }
  const mjModel* model() const { return model_.get(); }
  const kin::AsBuiltDevice& device() const { return device_; }
  // The FNV-1a digest of the MJCF the model was compiled from (the model file's bytes, or the
  // device's generated text).
  const std::string& model_digest() const { return model_digest_; }
  mjData* data() { return data_.get(); }
  // Every recorder, in the order of the log's columns: the ground truth, the controllers
  // in the scenario's order, the mechanism.
  const std::vector<Recorder*>& log_recorders() const { return log_recorders_; }
  // In the order of summary.json: the mechanism, the sensors, the controllers.
  const std::vector<const Recorder*>& summary_recorders() const { return summary_recorders_; }

 private:
  // One of the scenario's controllers, with the plugin library it came from (declared
  // first, so that it is unloaded after the controller is destroyed).
  struct LoadedController {
    std::shared_ptr<void> library;
    std::unique_ptr<Controller> controller;
  };
  // The steps of the constructor, in its order.
  void LoadModel(ModelCache* models);
  std::unique_ptr<MasterSensorStage> MakeSensors(const io::Scenario& scenario);
  void DriveHand();  // the hand's trajectory, set before every step
  void AddSlaveForces();
  void WatchAfterEachStep();  // the slave's forces and the hand's port, after every step
  void AddController(const io::Scenario& scenario, const io::ControllerSpec& spec,
                     ControllerRegistry& registry);
  void CollectRecorders();

  const io::Scenario& scenario_;
  kin::MasterJointArray reading_std_rad_{};  // the sensors' random error, for controllers
  std::optional<kin::FusedCalibrationPrior> calibration_prior_;  // what calibration leaves
  kin::AsBuiltDevice device_;                                    // the device simulated
  // The device the controllers read the joints through: the nominal one, or with the leg
  // errors the scenario's identification found.
  std::optional<kin::AsBuiltDevice> master_model_;
  bool plugins_loaded_ = true;
  ModelPtr model_;
  std::string model_digest_;
  DataPtr data_;
  std::unique_ptr<MasterBinding> master_;
  std::unique_ptr<MasterSensorStage> sensors_;
  std::unique_ptr<ControlLoop> loop_;
  std::vector<LoadedController> controllers_;
  std::unique_ptr<GroundTruthRecorder> truth_;
  std::unique_ptr<MechanismRecorder> mechanism_;
  std::unique_ptr<SlaveForceRecorder> slave_forces_;  // with a slave and its tissue
  std::unique_ptr<HandPortRecorder> hand_port_;       // the energy through the hand's port
  std::unique_ptr<OperatorHand> operator_hand_;       // hand.operator's (else the weld holds)
  std::vector<Recorder*> log_recorders_;
  std::vector<const Recorder*> summary_recorders_;
};

}  // namespace spmtwin::sim
