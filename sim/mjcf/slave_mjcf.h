// The slave's MJCF (models/slave.xml, `spmtwin model slave`), generated from the same
// SlaveKinematics the inverse model uses, and the tele-operation world with both robots
// (models/teleop.xml, `spmtwin model teleop`).
#pragma once

#include <string>

#include <Eigen/Core>

#include "sim/mjcf/master_mjcf.h"
#include "sim/mjcf/mjcf_document.h"
#include "src/slave/slave_kinematics.h"

namespace spmtwin::mjcf {

// Physical choices of the slave model (SI units).
struct SlaveModelOptions {
  Eigen::Vector3d rcm{0.0, 0.0, 0.32};  // remote centre of motion in the world (m)
  double link_radius_m = 0.16;          // the links are arcs at this distance from the RCM
  double link_mass_kg = 0.25;
  double holder_mass_kg = 0.15;  // the instrument carriage (roll q3 and insertion)
  double instrument_mass_kg = 0.04;
  double jaw_mass_kg = 0.004;
  double joint_damping_Nms = 0.05;
  double joint_armature_kgm2 = 2e-3;  // motor and gear inertia at the joint
  // PD position servos: position actuators kp (and velocity actuators kv, whose ctrl is
  // the commanded velocity, so the pair is a PD with velocity feed-forward).
  double kp_revolute_Nm_per_rad = 400.0, kv_revolute_Nms_per_rad = 6.0;
  double kp_insertion_N_per_m = 2000.0, kv_insertion_Ns_per_m = 40.0;
  double kp_jaw_Nm_per_rad = 0.5, kv_jaw_Nms_per_rad = 0.005;
  // A tissue block below the RCM that the instrument can touch (top face, m below it).
  double tissue_depth_m = 0.13;
  // The tissue's mechanics: its top moves down by the indentation d against a spring and a
  // damper, F = k d + c d' (a Kelvin-Voigt element; soft organs 200-2000 N/m). The block
  // rides on a vertical slide whose spring rests where gravity leaves the surface at
  // tissue_depth_m. The instrument meets it through a contact of this time constant (solref;
  // solimp 0.95-0.99 over 1 mm): 4 ms, eight physics steps. At 1 ms, two steps, MuJoCo's
  // floor, the light jaws chattered on the block: single-step drops to 0 and 2x spikes of
  // the contact force during holds (issue 24, item 5); the tip's depth below the rest surface
  // is still the indentation to well under a mm.
  // A scenario's `tissue` section overrides k and c in the compiled model.
  double tissue_stiffness_N_per_m = 500.0;
  double tissue_damping_Ns_per_m = 2.0;
  double tissue_mass_kg = 0.01;
  double tissue_contact_timeconst_s = 0.004;
  double tissue_max_indentation_m = 0.04;
  // The instrument's distal part beyond its force/torque sensor (the wrist and the jaws).
  double wrist_mass_kg = 0.002;
  double ft_sensor_from_tip_m = 0.012;  // the sensor sits this far up the shaft from the tip
};

// The slave's contribution to a document (bodies, actuators "<joint>_pos" and
// "<joint>_vel", sensors "jointpos_<joint>"); cameras `<camera_prefix><front|side|oblique>`.
Parts SlaveMjcfParts(const kin::SlaveKinematics& slave, const SlaveModelOptions& options,
                     const std::string& camera_prefix);

// models/slave.xml: the slave alone.
std::string SlaveMjcf(const kin::SlaveKinematics& slave, const SlaveModelOptions& options = {});

// Where the two robots stand in the tele-operation world.
struct TeleopWorldOptions {
  MasterModelOptions master = [] {
    MasterModelOptions o;
    o.cor_x_m = -0.34;
    return o;
  }();
  SlaveModelOptions slave = [] {
    SlaveModelOptions o;
    o.rcm = Eigen::Vector3d(0.34, 0.0, 0.34);
    return o;
  }();
};

// models/teleop.xml: master and slave side by side in one physics step; cameras
// master_*, slave_*, "both" and "instrument" (the tip over the tissue).
std::string TeleopMjcf(const kin::MasterGeometry& master, const kin::SlaveKinematics& slave,
                       const TeleopWorldOptions& options = {});

}  // namespace spmtwin::mjcf
