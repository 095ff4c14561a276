// The master's statics in the simulated mechanism: its motors (three torque motors on
// theta1A, theta1B, theta1C and the force motor on the grip's slider), the motions its
// closed loops admit, and the motor efforts that hold the mechanism against gravity,
// computed from the model's own masses.
//
// The admissible motions: the closure welds' constraint Jacobian Jc (from MuJoCo, at the
// current configuration) splits the generalized velocities into the free ones qa (theta1A,
// theta1B, theta1C, the slider, the trigger) and the passive rest qp; Jc_a qa + Jc_p qp = 0
// gives qp = -Jc_p^+ Jc_a qa, so qdot = N qa. By virtual work the efforts on qa that balance
// a generalized force f are N^T f.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

namespace spmtwin::sim {

// The order of the free coordinates qa.
enum class MasterFreeCoordinate : int { kTheta1A, kTheta1B, kTheta1C, kSlider, kTrigger };
inline constexpr int kMasterFreeCoordinates = 5;

struct MasterEfforts {
  Eigen::Vector3d motor_torques_Nm = Eigen::Vector3d::Zero();  // theta1A, theta1B, theta1C
  double slider_force_N = 0.0;
};

class MasterStatics {
 public:
  // Finds the master's motors, free coordinates and closure welds (master_mjcf.h); throws
  // MujocoError naming a missing element (a model without the slider's motor is refused).
  explicit MasterStatics(const mjModel* model);

  // N (nv x 5): the generalized velocities for unit rates of the free coordinates, at the
  // configuration of `d` (positions computed: after mj_step1 or mj_forward). Rows of
  // degrees of freedom that are not the master's are zero.
  Eigen::MatrixXd AdmissibleVelocities(const mjModel* m, const mjData* d) const;

  // The efforts that hold the master still against gravity (platform, legs, handle): the
  // free coordinates' share of the generalized gravity force, N^T (-G). The trigger's share is
  // left to the finger.
  // `carried_on_grip_kg`: a mass the model has on the grip that is not the device's (the
  // operator's hand, whose weight the operator carries), left out.
  MasterEfforts GravityCompensation(const mjModel* m, const mjData* d,
                                    double carried_on_grip_kg = 0.0) const;

  // Actuator indices: the three motors (theta1A, theta1B, theta1C) and the slider's motor.
  const std::array<int, 3>& motors() const { return motors_; }
  int slider_motor() const { return slider_motor_; }
  // The motors' limits (their ctrlrange's upper bound): N m, and N for the slider.
  double motor_limit_Nm() const { return motor_limit_Nm_; }
  double slider_limit_N() const { return slider_limit_N_; }

 private:
  std::array<int, 3> motors_{};
  int slider_motor_ = -1;
  double motor_limit_Nm_ = 0.0, slider_limit_N_ = 0.0;
  std::array<int, kMasterFreeCoordinates> free_dofs_{};
  std::vector<int> passive_dofs_;  // the master's other degrees of freedom
  std::vector<int> closure_welds_;
  int grip_body_ = -1;
  std::vector<int> master_bodies_;  // with mass, on the master's degrees of freedom
};

}  // namespace spmtwin::sim
