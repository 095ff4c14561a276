// The forces on the slave's instrument, three ways: MuJoCo's contact forces (the truth), a
// distal force/torque sensor between the shaft and the wrist (what a sensorised instrument
// gives), and an estimate from the servos' efforts minus the model's gravity and damping
// (what dVRK does without a sensor). All in the world frame (= the slave's base S), forces
// in N, moments about the RCM in N m.
//
// Read after each physics step (the contact forces and the sensor of the step just
// solved), so a control tick sees the readings of the step before it: one physics step of
// latency, as a real sensor has.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

namespace spmtwin::sim {

struct SlaveWrench {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();        // on the instrument
  Eigen::Vector3d moment_rcm_Nm = Eigen::Vector3d::Zero();  // about the RCM
};

struct SlaveForceReadings {
  double time_s = 0.0;  // of the state the readings are of (the step's start)
  int contacts = 0;     // instrument-tissue contacts
  SlaveWrench contact;  // MuJoCo's contact forces on the instrument (the truth)
  // The F/T sensor with the wrist's own weight removed (a tool-mass compensation, as a real
  // sensor's software does); contacts beyond the sensor (on the wrist and jaws) only.
  SlaveWrench sensor;
  // From the servos: tau = bias (gravity + Coriolis) - actuator - passive (damping) over
  // q1, q2, q3 and the insertion, the force at the tip that explains it in the least-squares
  // sense (the instrument's inertia left out, as dVRK leaves it out).
  SlaveWrench servo_estimate;
  bool servo_estimate_valid =
      false;  // false (and the estimate zero) with the tip within 1 mm of the RCM
  double tissue_indentation_m = 0.0;  // the tissue surface's depth below its rest
  double tissue_rate_m_s = 0.0;       // (the integrated velocity: one step after the position)
  double tissue_model_force_N = 0.0;  // k d + c d' of the tissue's spring and damper
};

class SlaveForceSensing {
 public:
  // Finds the slave's instrument, wrist, sensors and tissue (slave_mjcf.h); throws
  // MujocoError naming a missing part.
  explicit SlaveForceSensing(const mjModel* model);

  // The readings of the step just solved (call after mj_step2, or after mj_forward).
  SlaveForceReadings Read(const mjModel* m, const mjData* d) const;

 private:
  bool OnInstrument(const mjModel* m, int geom) const;

  int instrument_body_ = -1, wrist_body_ = -1, tissue_geom_ = -1, tip_site_ = -1, ft_site_ = -1,
      force_sensor_ = -1, torque_sensor_ = -1, tissue_joint_ = -1, tissue_sensor_ = -1;
  static constexpr double kMinLeverForEstimate_m = 1e-3;
  std::array<int, 4> dof_{};          // q1, q2, q3, insertion
  mutable std::vector<mjtNum> jacp_;  // the tip's Jacobian (Read's scratch: no allocation per step)
  double wrist_mass_kg_ = 0.0;        // the wrist's subtree (the wrist and the jaws)
  Eigen::Vector3d rcm_ = Eigen::Vector3d::Zero();
};

}  // namespace spmtwin::sim
