// Master-to-slave mapping for non-homothetic kinematics (paper ref. 22; dVRK's teleop
// as the practical reference). On engage the master's and the slave's poses are
// captured; from then on the instrument turns by the master's rotation since engage,
// carried into the slave's base by a registration rotation and optionally scaled, and
// the insertion follows the handle's slider by a scale. A clutch holds the slave and
// re-engages from the new poses on release, so nothing jumps.
#pragma once

#include <Eigen/Core>

#include "src/core/units.h"
#include "src/slave/slave_kinematics.h"

namespace spmtwin::kin {

struct TeleopMappingParams {
  // R_SM, the registration: the master's base frame M (frame 0 of the master's
  // kinematics) seen from the slave's base frame S. A rotation omega of the handle (in M)
  // becomes R_SM omega (in S). Identity: the bases are aligned. (Not the slave chain's
  // R_S0 of docs/CONVENTIONS.md, its first joint's frame.)
  Eigen::Matrix3d R_SM = Eigen::Matrix3d::Identity();
  double rotation_scale = 1.0;   // k: the instrument turns k times the handle's angle
  double insertion_scale = 1.0;  // slave insertion (m) per master slider travel (m)
  double grip_scale = 2.0;       // jaw opening (rad) per trigger angle (rad) ...
  double grip_offset_rad = 0.0;  // ... plus this: g = offset + scale * trigger
};

// What the master gives at a tick.
struct MasterCommand {
  Eigen::Matrix3d R_0E = Eigen::Matrix3d::Identity();  // the handle, from the forward model
  double slider_m = 0.0;                               // handle slider along Z_E
  double trigger_rad = 0.0;                            // gripper trigger
};

class TeleopMapping {
 public:
  explicit TeleopMapping(const TeleopMappingParams& params = {}) : params_(params) {}

  // Captures the poses: from now on the slave moves by the master's motion since now.
  void Engage(const MasterCommand& master, const SlavePose& slave);
  bool engaged() const { return engaged_; }

  // The slave target for the master's current state (the engaged slave pose when not
  // engaged). The grip is absolute: offset + scale * trigger.
  SlavePose Map(const MasterCommand& master) const;

  // The rotation since engage, scaled: the axis-angle of R_SM (R_0E R_0E_engage^T) R_SM^T
  // with its angle times `rotation_scale`.
  Eigen::Matrix3d SlaveRotationSinceEngage(const Eigen::Matrix3d& R_0E) const;

  const TeleopMappingParams& params() const { return params_; }

 private:
  TeleopMappingParams params_;
  bool engaged_ = false;
  Eigen::Matrix3d R_0E_engage_ = Eigen::Matrix3d::Identity();
  double slider_engage_ = 0.0;
  SlavePose slave_engage_;
};

// Safety between the mapping and the slave's joints.
struct SlaveCommandLimits {
  double max_joint_step_rad = 0.01;                 // per tick, each revolute (10 rad/s at 1 kHz)
  double max_insertion_step_m = 0.0002;             // per tick (0.2 m/s at 1 kHz)
  double max_grip_step_rad = 0.01;                  // per tick
  double singularity_margin_rad = 5.0 * kDegToRad;  // kept from both singularities
};

struct SlaveCommand {
  SlaveJoints q;                        // the command sent to the joints
  bool unreachable = false;             // the target was moved to the nearest reachable orientation
  bool limited = false;                 // a joint was clamped to its range
  bool rate_limited = false;            // a joint's step was clamped to the per-tick limit
  bool margin_held = false;             // the step was shortened to keep the singularity margin
  double singularity_margin_rad = 0.0;  // of the command
};

// The joint command for `target` from the previous command, the limits in this order: the
// orientation brought within the reachable set (out of the singularity margin), the
// inverse kinematics (branch nearest `previous`, joint ranges), the per-tick rate limit,
// and last the margin again: a step that the ranges or the rate limit bent into the margin
// is shortened toward `previous` until it keeps the margin. Whenever `previous` keeps the
// margin, so does the command.
SlaveCommand ComputeSlaveCommand(const SlaveKinematics& slave, const SlavePose& target,
                                 const SlaveJoints& previous, const SlaveCommandLimits& limits);

}  // namespace spmtwin::kin
