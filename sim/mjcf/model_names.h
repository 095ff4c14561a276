// Names of the MJCF elements that code binds to: the generators write them and the
// bindings (sim/master_binding, sim/slave_binding) look them up, from this one list.
#pragma once

#include <string>
#include <string_view>

#include "src/core/joint_angles.h"

namespace spmtwin::mjcf::names {

// The master. Its hinges are named as kin::kMasterJointNames ("theta2B").
inline constexpr const char* kPlatformBody = "platform";
inline constexpr const char* kPlatformJoint = "platform_free";       // free: the legs alone hold it
inline constexpr const char* kPlatformQuatSensor = "platform_quat";  // framequat: the ground truth
inline constexpr const char* kHandBody = "hand";                     // a mocap body
inline constexpr const char* kHandGripWeld = "hand_grip";  // the weld of the hand on the grip
inline constexpr const char* kGripBody = "handle_grip";
inline constexpr const char* kSliderJoint = "handle_slider";
inline constexpr const char* kTriggerJoint = "handle_trigger";
inline constexpr const char* kTriggerBody = "handle_trigger";
inline constexpr const char* kFingerActuator = "hand_finger";  // the hand's finger on the trigger
inline constexpr const char* kHandleTipSite = "handle_tip";
// The force motor on the grip's slider (force feedback along Z_E, N).
inline constexpr const char* kSliderMotor = "motor_handle_slider";
// Leg k's bodies are "leg_<k>_link<n>", n = 1 .. kLastLink; the last one is welded onto the
// platform by "close_leg_<k>".
inline constexpr int kLegALastLink = 5;
inline constexpr int kRrrLegLastLink = 3;
inline std::string LegBody(std::string_view leg, int link) {
  return "leg_" + std::string(leg) + "_link" + std::to_string(link);
}
inline std::string ClosureWeld(std::string_view leg) { return "close_leg_" + std::string(leg); }
// The custom text holding the fingerprint of the nominal geometry a model was generated from
// (kin::GeometryFingerprint), and whether the model is of a device as built.
inline constexpr const char* kGeometryText = "spmtwin_geometry";
inline constexpr const char* kDeviceText = "spmtwin_device";
// The jointpos sensor of a joint (master or slave) and the master's motors.
inline std::string JointSensor(std::string_view joint) { return "jointpos_" + std::string(joint); }
inline std::string Motor(std::string_view joint) { return "motor_" + std::string(joint); }

// The slave: joints q1, q2, q3, the insertion and the two jaws, each a PD servo made of a
// position actuator "<joint>_pos" and a velocity actuator "<joint>_vel".
inline constexpr const char* kSlaveJoints[6] = {
    "slave_q1", "slave_q2", "slave_q3", "slave_insertion", "slave_jaw_left", "slave_jaw_right"};
inline constexpr const char* kSlaveFirstLink = "slave_link1";
inline constexpr const char* kInstrumentBody = "slave_holder";  // its frame is T
inline constexpr const char* kToolTipSite = "slave_tool_tip";
inline constexpr const char* kInstrumentQuatSensor = "slave_instrument_quat";
inline constexpr const char* kToolTipSensor = "slave_tool_tip_pos";
inline constexpr const char* kTissueGeom = "tissue";
// The tissue: a body on a vertical slide (its indentation, m) with the tissue's stiffness
// and damping on the joint (a Kelvin-Voigt element); its jointpos sensor is the truth.
inline constexpr const char* kTissueBody = "tissue";
inline constexpr const char* kTissueJoint = "tissue_indentation";
// The instrument's distal force/torque sensor: the wrist (with the jaws) is a body welded to
// the shaft, the sensor site between them; force and torque sensors on that site.
inline constexpr const char* kWristBody = "slave_wrist";
inline constexpr const char* kForceTorqueSite = "slave_ft_site";
inline constexpr const char* kForceSensor = "slave_ft_force";
inline constexpr const char* kTorqueSensor = "slave_ft_torque";
inline std::string ServoPosition(std::string_view joint) { return std::string(joint) + "_pos"; }
inline std::string ServoVelocity(std::string_view joint) { return std::string(joint) + "_vel"; }

}  // namespace spmtwin::mjcf::names
