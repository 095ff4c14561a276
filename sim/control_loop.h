// The simulation loop: physics steps at the model's timestep, controllers at their own
// rate, and a watch for divergence. Steps are counted; nothing loops on d->time alone.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "sim/controller.h"

namespace spmtwin::sim {

// Why a physics step left the simulation unsound.
enum class Divergence {
  kNone,
  kMujocoWarning,   // MuJoCo warned: bad qacc, a full constraint buffer, a bad ctrl, ...
  kNonFiniteState,  // a qpos or qvel is NaN or infinite
  kTimeReset,       // time went back (MuJoCo reset the state)
};
// "none", "mujoco_warning", "non_finite_state", "time_reset".
std::string_view ToString(Divergence divergence);

struct StepResult {
  Divergence divergence = Divergence::kNone;
  std::string message;  // what happened, with the time ("" when sound)
  bool sound() const { return divergence == Divergence::kNone; }
};

// A controller threw at a tick: the controller's label, the time and its message.
class ControllerFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ControlLoop {
 public:
  // A loop on `model`/`data` (not owned) with control ticks at `control_rate_hz`. Throws
  // std::invalid_argument when the control period is shorter than the physics timestep.
  // Ticks fall on the first step at or after each k / rate (exactly on the steps when
  // the period is a multiple of the timestep).
  ControlLoop(const mjModel* model, mjData* data, double control_rate_hz);

  // Adds a controller (not owned), called after those added before it; `label` names it
  // in errors ("controllers[2] (joint_damping)").
  void Add(Controller* controller, std::string label);
  // Called before every physics step with the time of the state about to be stepped,
  // e.g. to move a mocap body along a trajectory.
  void BeforeStep(std::function<void(double time_s, mjData* data)> callback) {
    before_step_ = std::move(callback);
  }
  // Called after every step's positions and velocities (mj_step1), before the tick's
  // controllers: e.g. to apply a force that depends on them (the operator's hand).
  void AfterPositions(std::function<void(mjData* data)> callback) {
    after_positions_ = std::move(callback);
  }
  // Called after every physics step (mj_step2), with the state integrated and the step's
  // contacts, constraint forces and acceleration-stage sensors, e.g. to read force sensors.
  void AfterStep(std::function<void(const mjData* data)> callback) {
    after_step_ = std::move(callback);
  }
  // Marks an actuator as the environment's (e.g. the hand's finger, set in BeforeStep):
  // ticks do not reset it, controllers leave it alone.
  void ReserveForEnvironment(int actuator) { environment_actuators_.push_back(actuator); }
  const std::vector<int>& environment_actuators() const { return environment_actuators_; }
  // Called after the controllers at each tick (e.g. to log the tick).
  void AfterTick(std::function<void(const ControlTick& tick)> callback) {
    after_tick_ = std::move(callback);
  }

  // One physics step (and a control tick when one is due). Returns whether the state is
  // sound, and if not why. Throws ControllerFailure when a controller throws.
  StepResult Step() {
    BeginStep();
    return EndStep();
  }
  // Step() in two halves, for a caller that acts between them (a controller outside the
  // loop, e.g. in Python): BeginStep runs the hand, mj_step1 and, when one is due, the tick
  // (the controllers and AfterTick), returning whether it did; EndStep integrates (mj_step2)
  // and checks the state. What the caller adds to `ctrl` in between acts with the tick's.
  bool BeginStep();
  StepResult EndStep();

  std::int64_t steps() const { return steps_; }
  std::int64_t ticks() const { return ticks_; }

 private:
  void Tick(double time_s);
  StepResult Check(double time_before_s);

  struct Entry {
    Controller* controller;
    std::string label;
  };
  const mjModel* model_;
  mjData* data_;
  double control_period_s_;
  std::vector<Entry> controllers_;
  std::vector<int> environment_actuators_;
  std::function<void(double, mjData*)> before_step_;
  std::function<void(const ControlTick&)> after_tick_;
  std::function<void(const mjData*)> after_step_;
  std::function<void(mjData*)> after_positions_;
  std::int64_t steps_ = 0, ticks_ = 0;
  double step_time_s_ = 0.0;  // the time of the state being stepped
  int warnings_seen_ = 0;
};

}  // namespace spmtwin::sim
