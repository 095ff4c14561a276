#include "sim/runner/twin.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "io/build_info.h"
#include "io/input_error.h"
#include "io/yaml_fields.h"
#include "sim/mjcf/master_mjcf.h"
#include "sim/mjcf/model_names.h"
#include "sim/runner/yaml_params.h"
#include "src/calibration/calibration_prior.h"

namespace spmtwin::sim {
namespace {

// The error for `section.key` of the scenario, located in its file.
[[noreturn]] void FailAt(const io::Scenario& scenario, const std::string& section,
                         const std::string& key, const std::string& what) {
  io::YamlMap file(scenario.document, scenario.source, "");
  if (section.empty()) {
    if (file.Has(key)) file.Fail(key, what);
    throw io::InputError(fmt::format("{}: {}: {}", scenario.source, key, what));
  }
  if (file.Has(section)) file.Map(section).Fail(key, what);
  throw io::InputError(fmt::format("{}: {}.{}: {}", scenario.source, section, key, what));
}

// Images the model can render: its cameras, within its offscreen buffer.
void CheckImages(const io::Scenario& scenario, const mjModel* model, const std::string& section,
                 const std::vector<std::string>& cameras, int width, int height) {
  for (const std::string& camera : cameras) {
    if (mj_name2id(model, mjOBJ_CAMERA, camera.c_str()) < 0)
      FailAt(scenario, section, "cameras", fmt::format("the model has no camera '{}'", camera));
  }
  if (width > model->vis.global.offwidth || height > model->vis.global.offheight) {
    const bool video = section == "video";
    FailAt(scenario, section,
           video ? "size" : (width > model->vis.global.offwidth ? "width" : "height"),
           fmt::format("{}x{} px is larger than the model's offscreen buffer {}x{} "
                       "(<visual><global offwidth offheight> in the MJCF)",
                       width, height, model->vis.global.offwidth, model->vis.global.offheight));
  }
}

// Every point of a hand channel within the travel of its joint in the model.
void CheckProfileInRange(const io::Scenario& scenario, const mjModel* model,
                         const kin::ScalarProfile& profile, const char* joint,
                         const std::string& key, const char* unit) {
  const int id = mj_name2id(model, mjOBJ_JOINT, joint);
  if (id < 0 || !model->jnt_limited[id]) return;
  const double lo = model->jnt_range[2 * id], hi = model->jnt_range[2 * id + 1];
  for (std::size_t i = 0; i < profile.points().size(); ++i) {
    const double v = profile.points()[i].value;
    if (v < lo - 1e-12 || v > hi + 1e-12) {
      FailAt(scenario, "hand", key,
             fmt::format("point {}: {} {} is outside the model's range [{}, {}] {} of {}", i + 1, v,
                         unit, lo, hi, unit, joint));
    }
  }
}

// The device the scenario simulates: the nominal one of its geometry with a model file,
// else the `device` section's, as built.
kin::AsBuiltDevice DeviceOf(const io::Scenario& scenario) {
  if (!scenario.device.enabled) return kin::AsBuiltDevice::Nominal(scenario.geometry);
  try {
    return kin::AsBuiltDevice(scenario.geometry, scenario.device.Errors());
  } catch (const kin::GeometryError& error) {
    FailAt(scenario, "device", scenario.device.drawn() ? "tolerances" : "as_built",
           fmt::format("the device of seed {} cannot be assembled: {}", scenario.device.seed,
                       error.problem().Message()));
  }
}

// A model file must have been generated from the scenario's geometry: the solvers assume
// that geometry, and a model of another device would make every figure of the run wrong.
// Nor can it be a device as built: the twin would pose it with the nominal joint angles.
void CheckModelGeometry(const io::Scenario& scenario, const mjModel* model) {
  const std::optional<std::string> fingerprint = CustomText(model, mjcf::names::kGeometryText);
  const std::string expected = kin::GeometryFingerprint(scenario.geometry.params());
  const std::string geometry =
      scenario.geometry_path.empty() ? "the default geometry" : scenario.geometry_path;
  if (!fingerprint) {
    FailAt(
        scenario, "", "model",
        fmt::format("{} does not say which geometry it was generated from (no custom text '{}'): "
                    "generate it with `spmtwin model master{}`",
                    scenario.model_path, mjcf::names::kGeometryText,
                    scenario.geometry_path.empty() ? "" : " --geometry " + scenario.geometry_path));
  }
  if (CustomText(model, mjcf::names::kDeviceText).value_or("") == "as built") {
    FailAt(
        scenario, "", "model",
        fmt::format("{} is the model of a device as built: the twin sets a model file to the "
                    "nominal device's joint angles. Give the scenario `device: {{as_built: FILE}}` "
                    "instead, and the twin generates the model itself",
                    scenario.model_path));
  }
  if (!kin::SameGeometry(*fingerprint, expected)) {
    FailAt(
        scenario, "", "model",
        fmt::format("{} was generated from another geometry than the scenario's ({}): the model "
                    "has {}; the scenario {}. Regenerate the model with `spmtwin model master{}`, "
                    "or give the scenario the model's geometry",
                    scenario.model_path, geometry, *fingerprint, expected,
                    scenario.geometry_path.empty() ? "" : " --geometry " + scenario.geometry_path));
  }
}

// The scenario's `tissue` section, set in the compiled model: the slide's spring and damper,
// and the spring's rest so that gravity still leaves the surface where the model put it.
void SetTissue(const io::Scenario& scenario, mjModel* model) {
  if (!scenario.tissue.enabled) return;
  const int joint = mj_name2id(model, mjOBJ_JOINT, mjcf::names::kTissueJoint);
  if (joint < 0) {
    FailAt(scenario, "", "tissue",
           fmt::format("the model has no tissue (no joint '{}'): use models/teleop.xml or "
                       "models/slave.xml, or regenerate the model with `spmtwin model teleop`",
                       mjcf::names::kTissueJoint));
  }
  const double weight_N =
      model->body_subtreemass[model->jnt_bodyid[joint]] * std::abs(model->opt.gravity[2]);
  const double k = scenario.tissue.stiffness_N_per_m;
  model->jnt_stiffness[joint] = k;
  model->dof_damping[model->jnt_dofadr[joint]] = scenario.tissue.damping_Ns_per_m;
  model->qpos_spring[model->jnt_qposadr[joint]] = weight_N / k;
}

// The scenario's model: its model file, or the MJCF of its device; compiled, or copied from
// `models` (may be null). `digest`: the FNV-1a digest of the MJCF it was compiled from.
ModelPtr CompileModel(const io::Scenario& scenario, const kin::AsBuiltDevice& device,
                      ModelCache* models, std::string& digest) {
  if (!scenario.device.enabled) {
    std::ifstream in(scenario.model_path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    digest = io::Fnv1a64(bytes.str());
    return models ? models->CopyOfFile(scenario.model_path) : LoadModelFile(scenario.model_path);
  }
  mjcf::MasterModelOptions options;
  options.pin_theta5A = scenario.device.pinned;
  options.pin_stiffness_Nm_per_rad = scenario.device.pin_stiffness_Nm_per_rad;
  const std::string xml = mjcf::MasterMjcf(device, options);
  digest = io::Fnv1a64(xml);
  const std::string name = "the scenario's device";
  return models ? models->CopyOfText(xml, name) : LoadModelString(xml, name);
}

// What the scenario asks of the model's parts: its cameras and offscreen buffer, the travel
// of the handle's joints.
void CheckModelParts(const io::Scenario& scenario, const mjModel* model) {
  CheckImages(scenario, model, "snapshots", scenario.snapshots.cameras, scenario.snapshots.width,
              scenario.snapshots.height);
  if (scenario.video.enabled) {
    CheckImages(scenario, model, "video", scenario.video.cameras, scenario.video.width,
                scenario.video.height);
  }
  CheckProfileInRange(scenario, model, scenario.hand_slider_m, mjcf::names::kSliderJoint,
                      "slider_m", "m");
  CheckProfileInRange(scenario, model, scenario.hand_trigger_rad, mjcf::names::kTriggerJoint,
                      "trigger_rad", "rad");
}

}  // namespace

Twin::Twin(const io::Scenario& scenario, ControllerRegistry& registry, ModelCache* models,
           Plugins plugins)
    : scenario_(scenario),
      device_(DeviceOf(scenario)),
      master_model_(kin::AsBuiltDevice::Nominal(scenario.geometry)) {
  LoadModel(models);
  if (!scenario.device.enabled) CheckModelGeometry(scenario, model_.get());
  CheckModelParts(scenario, model_.get());
  data_.reset(mj_makeData(model_.get()));
  if (!master_->SetPose(model_.get(), data_.get(), device_,
                        scenario.hand.At(0.0).toRotationMatrix())) {
    throw io::InputError(scenario.source + ": hand: the start pose is unreachable");
  }
  sensors_ = MakeSensors(scenario);
  loop_ = std::make_unique<ControlLoop>(model_.get(), data_.get(), scenario.control_rate_hz);
  loop_->Add(sensors_.get(), "the master's sensors");
  loop_->ReserveForEnvironment(master_->finger());
  DriveHand();
  AddSlaveForces();
  WatchAfterEachStep();
  plugins_loaded_ = plugins == Plugins::kLoad;
  for (const io::ControllerSpec& spec : scenario.controllers) {
    if (spec.is_plugin && !plugins_loaded_)
      registry.CheckPluginFile(scenario.source, spec);  // no code of it runs
    else
      AddController(scenario, spec, registry);
  }
  CollectRecorders();
}

Twin::~Twin() = default;

void Twin::LoadModel(ModelCache* models) {
  try {
    model_ = CompileModel(scenario_, device_, models, model_digest_);
    model_->opt.timestep = scenario_.physics_timestep_s;
    master_ = std::make_unique<MasterBinding>(model_.get());
    SetTissue(scenario_, model_.get());
    if (scenario_.hand_operator)
      operator_hand_ = std::make_unique<OperatorHand>(model_.get(), *scenario_.hand_operator,
                                                      scenario_.hand_operator_name);
  } catch (const MujocoError& error) {
    throw io::InputError(fmt::format("{}: model: {}", scenario_.source, error.what()));
  }
}

void Twin::DriveHand() {
  const int grip_weld = mj_name2id(model_.get(), mjOBJ_EQUALITY, mjcf::names::kHandGripWeld);
  if (std::isfinite(scenario_.hand_release_s) && grip_weld < 0) {
    FailAt(scenario_, "hand", "release_s",
           fmt::format("the model has no hand grip (equality '{}') to let go of",
                       mjcf::names::kHandGripWeld));
  }
  loop_->BeforeStep([this, grip_weld](double t, mjData* d) {
    if (t >= scenario_.hand_release_s && grip_weld >= 0) {
      // Hands off: the handle is left to the motors.
      if (operator_hand_)
        operator_hand_->Release(model_.get(), d);
      else
        model_->eq_active[grip_weld] = 0;
      master_->SetFinger(d, 0.0);
      return;
    }
    master_->SetHand(d, scenario_.hand.At(t), scenario_.hand_slider_m.At(t));
    master_->SetFinger(d, scenario_.hand_trigger_rad.At(t));
  });
  if (operator_hand_) {
    loop_->AfterPositions([this](mjData* d) { operator_hand_->Apply(model_.get(), d); });
  }
}

void Twin::AddSlaveForces() {
  if (mj_name2id(model_.get(), mjOBJ_BODY, mjcf::names::kSlaveFirstLink) < 0) return;
  try {
    slave_forces_ = std::make_unique<SlaveForceRecorder>(model_.get());
  } catch (const MujocoError& error) {
    throw io::InputError(fmt::format("{}: model: the slave has no force sensing: {}",
                                     scenario_.source, error.what()));
  }
}

void Twin::WatchAfterEachStep() {
  hand_port_ = std::make_unique<HandPortRecorder>(
      model_.get(), mj_name2id(model_.get(), mjOBJ_EQUALITY, mjcf::names::kHandGripWeld),
      master_->finger(), operator_hand_.get(),
      mj_name2id(model_.get(), mjOBJ_BODY, mjcf::names::kGripBody));
  loop_->AfterStep([this](const mjData* d) {
    if (slave_forces_) slave_forces_->Update(model_.get(), d);
    hand_port_->Update(model_.get(), d);
  });
}

void Twin::CollectRecorders() {
  truth_ = std::make_unique<GroundTruthRecorder>(*master_);
  mechanism_ = std::make_unique<MechanismRecorder>(*master_, scenario_.hand);
  log_recorders_.push_back(truth_.get());
  log_recorders_.push_back(sensors_.get());  // the readings, replayable by spmtwin fkm
  summary_recorders_ = {mechanism_.get(), sensors_.get()};
  for (const LoadedController& c : controllers_) {
    log_recorders_.push_back(c.controller.get());
    summary_recorders_.push_back(c.controller.get());
  }
  if (slave_forces_) {
    log_recorders_.push_back(slave_forces_.get());
    summary_recorders_.push_back(slave_forces_.get());
  }
  log_recorders_.push_back(mechanism_.get());
  log_recorders_.push_back(hand_port_.get());
  summary_recorders_.push_back(hand_port_.get());
}

std::unique_ptr<MasterSensorStage> Twin::MakeSensors(const io::Scenario& scenario) {
  if (!scenario.sensors_enabled) return std::make_unique<MasterSensorStage>(*master_, nullptr);
  reading_std_rad_ = kin::ReadingStds(scenario.sensors);
  auto model = std::make_unique<kin::MasterSensorModel>(scenario.sensors);
  double fixture_error_rad = 0.0;
  if (scenario.calibration.enabled) {
    const Eigen::Vector3d error =
        kin::FixtureErrorFor(scenario.calibration, scenario.sensors.DeviceSeed());
    if (!kin::CalibrateOnBench(*model, device_, scenario.calibration, error)) {
      throw io::InputError(scenario.source + ": calibration: the reference pose is unreachable");
    }
    fixture_error_rad = error.norm();
    if (!scenario.identification.enabled)  // else the identified device's prior, below
      calibration_prior_ = kin::CalibrationPriorOf(scenario.sensors, scenario.calibration,
                                                   scenario.geometry, nullptr);
  }
  kin::MasterSensorModel& sensors = *model;
  auto stage = std::make_unique<MasterSensorStage>(*master_, std::move(model), fixture_error_rad);
  if (scenario.identification
          .enabled) {  // the bench procedure, then its correction on every reading
    const kin::IdentificationResult result = kin::IdentifyOnBench(
        sensors, device_, scenario.identification, scenario.sensors.DeviceSeed());
    if (result.status != kin::SolveStatus::kOk) {
      throw io::InputError(
          fmt::format("{}: calibration.identification: {}", scenario.source, result.message));
    }
    stage->SetIdentification(result, scenario.identification.fixture ? "fixture" : "redundancy",
                             reading_std_rad_);
    try {  // the identified leg errors: the device the controllers read the joints through
      master_model_.emplace(scenario.geometry, result.errors);
      // What it leaves for the fused covariance (each leg error stepped by its std).
      calibration_prior_ = kin::CalibrationPriorOf(scenario.sensors, scenario.calibration,
                                                   scenario.geometry, &result);
    } catch (const kin::GeometryError& error) {
      throw io::InputError(fmt::format(
          "{}: calibration.identification: the identified leg errors make no device: {}",
          scenario.source, error.what()));
    }
  }
  sensors.StartTrial();  // the bench is the device's; the run's noise is the trial's
  return stage;
}

void Twin::AddController(const io::Scenario& scenario, const io::ControllerSpec& spec,
                         ControllerRegistry& registry) {
  const ResolvedController resolved = registry.Resolve(scenario.source, spec);
  const std::string label = fmt::format("{} ({})", spec.where, resolved.plugin->name);
  YamlControllerParams params(spec.params, scenario.source, spec.where + ".params");
  ControllerContext context;
  context.model = model_.get();
  context.data = data_.get();
  context.geometry = &scenario.geometry;
  context.joint_readings = &sensors_->readings();
  context.slave_forces = slave_forces_ ? &slave_forces_->readings() : nullptr;
  context.joint_reading_std_rad = scenario.sensors_enabled ? &reading_std_rad_ : nullptr;
  context.master_model = &*master_model_;
  context.calibration_prior = calibration_prior_ ? &*calibration_prior_ : nullptr;
  context.hand_mass_on_grip_kg = operator_hand_ ? &operator_hand_->carried_mass_kg() : nullptr;
  context.control_rate_hz = scenario.control_rate_hz;
  context.duration_s = scenario.duration_s;
  context.log_wall_clock = scenario.log_solve_time;
  context.scenario_path = scenario.source;
  context.params = &params;
  LoadedController loaded{resolved.library, nullptr};
  try {
    loaded.controller = resolved.plugin->create(context);
  } catch (const io::InputError&) {
    throw;  // located already
  } catch (const std::exception& error) {
    io::YamlMap(spec.entry, scenario.source, spec.where)
        .Fail("", fmt::format("the {} controller cannot be built: {}", resolved.plugin->name,
                              error.what()));
  }
  if (!loaded.controller)
    io::YamlMap(spec.entry, scenario.source, spec.where)
        .Fail("", fmt::format("the {} controller built nothing", resolved.plugin->name));
  params.Finish();
  loop_->Add(loaded.controller.get(), label);
  controllers_.push_back(std::move(loaded));
}

}  // namespace spmtwin::sim
