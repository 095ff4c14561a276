#include "sim/operator_hand.h"

#include <utility>

#include "sim/mjcf/model_names.h"
#include "sim/mujoco_model.h"
#include "src/math/rotation.h"

namespace spmtwin::sim {
namespace {

Eigen::Quaterniond QuatAt(const mjtNum* q) { return {q[0], q[1], q[2], q[3]}; }
Eigen::Vector3d VecAt(const mjtNum* v) { return {v[0], v[1], v[2]}; }

}  // namespace

OperatorHand::OperatorHand(mjModel* model, const kin::OperatorImpedance& hand, std::string name)
    : hand_(hand), name_(std::move(name)) {
  grip_body_ = RequireId(model, mjOBJ_BODY, mjcf::names::kGripBody);
  hand_body_ = RequireId(model, mjOBJ_BODY, mjcf::names::kHandBody);
  const int weld = RequireId(model, mjOBJ_EQUALITY, mjcf::names::kHandGripWeld);
  if (model->body_mocapid[hand_body_] < 0)
    throw MujocoError(std::string("the body '") + mjcf::names::kHandBody + "' is not a mocap body");
  model->eq_active[weld] = 0;
  model->body_mass[grip_body_] += hand_.mass_kg;
  carried_mass_kg_ = hand_.mass_kg;
  for (int a = 0; a < 3; ++a) model->body_inertia[3 * grip_body_ + a] += hand_.inertia_kgm2;
  // The constants that depend on the masses (the constraints' inverse weights at qpos0), as
  // MuJoCo's compiler would have set them with the hand's mass in the model.
  mjData* scratch = mj_makeData(model);
  mj_setConst(model, scratch);
  mj_deleteData(scratch);
}

void OperatorHand::Apply(const mjModel* model, mjData* data) {
  mjtNum* applied = data->xfrc_applied + 6 * grip_body_;
  if (!holding_) return;
  // The target: the mocap frame, at the grip's centre of mass as the grip's frame has it.
  const int mocap = model->body_mocapid[hand_body_];
  kin::GripState target;
  target.R_0 = QuatAt(data->mocap_quat + 4 * mocap).normalized();
  target.p_0 =
      VecAt(data->mocap_pos + 3 * mocap) + target.R_0 * VecAt(model->body_ipos + 3 * grip_body_);
  const double dt = data->time - last_time_s_;
  if (has_last_ && dt > 0.0) {
    target.v_0 = (target.p_0 - last_target_.p_0) / dt;
    target.w_0 = kin::RotationVectorBetween(last_target_.R_0, target.R_0) / dt;
  }
  last_target_ = target;
  last_time_s_ = data->time;
  has_last_ = true;
  kin::GripState grip;
  grip.p_0 = VecAt(data->xipos + 3 * grip_body_);
  grip.R_0 = QuatAt(data->xquat + 4 * grip_body_);
  mjtNum velocity[6];  // [angular, linear] at the centre of mass, base frame
  mj_objectVelocity(model, data, mjOBJ_BODY, grip_body_, velocity, 0);
  grip.w_0 = VecAt(velocity);
  grip.v_0 = VecAt(velocity + 3);
  wrench_ = kin::OperatorWrench(hand_, target, grip);
  power_W_ = wrench_.PowerInto(grip);
  for (int a = 0; a < 3; ++a) {
    // The operator carries the hand's weight: its mass on the grip weighs nothing.
    applied[a] = wrench_.force_N[a] - hand_.mass_kg * model->opt.gravity[a];
    applied[3 + a] = wrench_.moment_Nm[a];
  }
}

void OperatorHand::Release(mjModel* model, mjData* data) {
  if (!holding_) return;
  holding_ = false;
  for (int a = 0; a < 6; ++a) data->xfrc_applied[6 * grip_body_ + a] = 0.0;
  model->body_mass[grip_body_] -= hand_.mass_kg;
  carried_mass_kg_ = 0.0;
  for (int a = 0; a < 3; ++a) model->body_inertia[3 * grip_body_ + a] -= hand_.inertia_kgm2;
  wrench_ = {};
  power_W_ = 0.0;
}

}  // namespace spmtwin::sim
