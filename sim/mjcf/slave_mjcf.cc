#include "sim/mjcf/slave_mjcf.h"

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "sim/mjcf/model_names.h"
#include "src/math/rotation.h"

namespace spmtwin::mjcf {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

std::string Range(const kin::JointRange& range) { return Num(range.min) + " " + Num(range.max); }

constexpr const char* kSlaveMaterials =
    R"(    <material name="slave_link" rgba="0.82 0.84 0.88 1" specular="0.3" shininess="0.3"/>
    <material name="slave_joint" rgba="0.25 0.30 0.40 1" specular="0.2" shininess="0.2"/>
    <material name="instrument" rgba="0.20 0.20 0.22 1" specular="0.5" shininess="0.5"/>
    <material name="jaw" rgba="0.75 0.75 0.80 1" specular="0.6" shininess="0.6"/>
    <material name="tissue" rgba="0.85 0.45 0.45 1" specular="0.1" shininess="0.1"/>
)";

// Cameras around the RCM; the static parts: a column from the floor to the first joint
// (above the incision, behind), and the tissue below the RCM.
std::string CamerasColumnAndTissue(const kin::SlaveKinematics& slave, const SlaveModelOptions& o,
                                   const std::string& camera_prefix) {
  const Vector3d rcm = o.rcm;
  const Vector3d look_at = rcm + Vector3d(0.0, 0.0, -0.02);
  std::string w;
  w += Camera(camera_prefix + "front", rcm + Vector3d(0.0, -0.62, 0.10), look_at);
  w += Camera(camera_prefix + "side", rcm + Vector3d(0.62, 0.0, 0.10), look_at);
  w += Camera(camera_prefix + "oblique", rcm + Vector3d(0.40, -0.46, 0.30), look_at);
  const Vector3d u1 = slave.FirstAxis();
  const Vector3d joint1 = rcm - o.link_radius_m * u1;
  w += fmt::format(
      R"(    <geom name="slave_column" type="capsule" size="0.02" fromto="{} {}" material="slave_joint"/>
    <geom type="cylinder" size="0.10 0.01" pos="{}" material="slave_joint"/>
    <geom type="capsule" size="0.018" fromto="{} {}" material="slave_joint"/>
)",
      Vec(Vector3d(joint1.x(), joint1.y() + 0.12, 0.0)),
      Vec(Vector3d(joint1.x(), joint1.y() + 0.12, joint1.z() - 0.06)),
      Vec(Vector3d(joint1.x(), joint1.y() + 0.12, 0.01)),
      Vec(Vector3d(joint1.x(), joint1.y() + 0.12, joint1.z() - 0.06)), Vec(joint1 - 0.04 * u1));
  constexpr double kGravity_m_s2 = 9.81;
  const double sag_m = o.tissue_mass_kg * kGravity_m_s2 / o.tissue_stiffness_N_per_m;
  w += fmt::format(
      R"(    <body name="{body}" pos="{pos}">
      <joint name="{joint}" type="slide" axis="0 0 1" limited="true" range="-{max_indentation} 0.005" stiffness="{k}" springref="{sag}" damping="{c}" armature="0"/>
      <geom name="{geom}" type="box" size="0.09 0.09 0.03" mass="{mass}" material="tissue" contype="0" conaffinity="1" priority="1" solref="{contact_timeconst} 1" solimp="0.95 0.99 0.001" friction="0.8 0.005 0.0001"/>
    </body>
    <geom type="cylinder" size="0.012 0.003" pos="{rcm}" rgba="0.95 0.9 0.3 0.5" group="1"/>
)",
      fmt::arg("contact_timeconst", Num(o.tissue_contact_timeconst_s)),
      fmt::arg("body", names::kTissueBody), fmt::arg("joint", names::kTissueJoint),
      fmt::arg("geom", names::kTissueGeom),
      fmt::arg("pos", Vec(rcm - (o.tissue_depth_m + 0.03) * Vector3d::UnitZ())),
      fmt::arg("max_indentation", Num(o.tissue_max_indentation_m)),
      fmt::arg("k", Num(o.tissue_stiffness_N_per_m)), fmt::arg("sag", Num(sag_m)),
      fmt::arg("c", Num(o.tissue_damping_Ns_per_m)), fmt::arg("mass", Num(o.tissue_mass_kg)),
      fmt::arg("rcm", Vec(rcm)));
  return w;
}

// The moving chain: three links about the RCM, the instrument holder (roll), the
// instrument (insertion) and its two jaws. Each link is an arc of a sphere about the RCM,
// drawn as a chord from joint to joint on the far side of the RCM from the patient (-r
// along each axis).
std::string Chain(const kin::SlaveKinematics& slave, const SlaveModelOptions& o) {
  const kin::SlaveParams& p = slave.params();
  const kin::SlaveJoints& home = slave.home();
  const double r = o.link_radius_m;
  const Vector3d Z = Vector3d::UnitZ();
  const Vector3d u2_local = kin::Rx(p.a1) * Z;  // in link 1's frame
  const Vector3d u3_local = kin::Rx(p.a2) * Z;  // in link 2's frame
  const auto hinge = [&](const char* name, double ref, const kin::JointRange& range) {
    return fmt::format(
        R"(<joint name="{}" type="hinge" axis="0 0 1" ref="{}" limited="true" range="{}" damping="{}" armature="{}"/>)",
        name, Num(ref), Range(range), Num(o.joint_damping_Nms), Num(o.joint_armature_kgm2));
  };
  const auto& joints = names::kSlaveJoints;
  return fmt::format(
      R"(    <body name="{link1}" pos="{rcm}" quat="{q_link1}">
      {hinge1}
      <geom type="cylinder" size="0.026 0.025" fromto="{j1a} {j1b}" material="slave_joint" mass="{link_mass}"/>
      <geom type="capsule" size="0.012" fromto="{l1a} {l1b}" material="slave_link" mass="{link_mass}"/>
      <body name="slave_link2" quat="{q_link2}">
        {hinge2}
        <geom type="cylinder" size="0.024 0.022" fromto="{j2a} {j2b}" material="slave_joint" mass="{link_mass}"/>
        <geom type="capsule" size="0.011" fromto="{l2a} {l2b}" material="slave_link" mass="{link_mass}"/>
        <body name="{holder}" quat="{q_holder}">
          {hinge3}
          <geom type="box" size="0.022 0.022 0.035" pos="0 0 {holder_z}" material="slave_joint" mass="{holder_mass}"/>
          <site name="slave_rcm" pos="0 0 0" size="0.003"/>
          <body name="slave_instrument">
            <joint name="{insertion_joint}" type="slide" axis="0 0 1" ref="0" limited="true" range="{insertion}" damping="{insertion_damping}" armature="0.05"/>
            <geom type="capsule" size="0.0035" fromto="0 0 -{ft_z} 0 0 -0.34" material="instrument" mass="{instrument_mass}" contype="1" conaffinity="0"/>
            <site name="{tip}" pos="0 0 0" size="0.003"/>
            <body name="{wrist}">
              <site name="{ft_site}" pos="0 0 -{ft_z}" size="0.004" rgba="0.9 0.6 0.1 1"/>
              <geom type="capsule" size="0.0035" fromto="0 0 -{ft_z} 0 0 -0.004" material="instrument" mass="{wrist_mass}" contype="1" conaffinity="0"/>
              <body name="slave_jaw_left">
                <joint name="{jaw_left}" type="hinge" axis="1 0 0" limited="true" range="0 {half_grip}" damping="0.001" armature="1e-06"/>
                <geom type="capsule" size="0.0016" fromto="0 0 0 0 -0.002 0.014" material="jaw" mass="{jaw_mass}" contype="1" conaffinity="0"/>
              </body>
              <body name="slave_jaw_right">
                <joint name="{jaw_right}" type="hinge" axis="1 0 0" limited="true" range="-{half_grip} 0" damping="0.001" armature="1e-06"/>
                <geom type="capsule" size="0.0016" fromto="0 0 0 0 0.002 0.014" material="jaw" mass="{jaw_mass}" contype="1" conaffinity="0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
)",
      fmt::arg("link1", names::kSlaveFirstLink), fmt::arg("holder", names::kInstrumentBody),
      fmt::arg("tip", names::kToolTipSite), fmt::arg("insertion_joint", joints[3]),
      fmt::arg("jaw_left", joints[4]), fmt::arg("jaw_right", joints[5]),
      fmt::arg("rcm", Vec(o.rcm)),
      fmt::arg("q_link1", Quat(slave.chain().R_base * kin::Rz(home.q1))),
      fmt::arg("hinge1", hinge(joints[0], home.q1, p.q1)), fmt::arg("j1a", Vec(-(r + 0.02) * Z)),
      fmt::arg("j1b", Vec(-(r - 0.03) * Z)), fmt::arg("l1a", Vec(-r * Z)),
      fmt::arg("l1b", Vec(-r * u2_local)), fmt::arg("link_mass", Num(o.link_mass_kg / 2)),
      fmt::arg("q_link2", Quat(kin::Rx(p.a1) * kin::Rz(home.q2))),
      fmt::arg("hinge2", hinge(joints[1], home.q2, p.q2)), fmt::arg("j2a", Vec(-(r + 0.018) * Z)),
      fmt::arg("j2b", Vec(-(r - 0.026) * Z)), fmt::arg("l2a", Vec(-r * Z)),
      fmt::arg("l2b", Vec(-r * u3_local)),
      fmt::arg("q_holder", Quat(kin::Rx(p.a2) * kin::Rz(home.q3))),
      fmt::arg("hinge3", hinge(joints[2], home.q3, p.q3)), fmt::arg("holder_z", Num(-r)),
      fmt::arg("holder_mass", Num(o.holder_mass_kg)), fmt::arg("insertion", Range(p.insertion_m)),
      fmt::arg("insertion_damping", Num(20.0 * o.joint_damping_Nms)),
      fmt::arg("instrument_mass", Num(o.instrument_mass_kg)),
      fmt::arg("half_grip", Num(p.grip_rad.max / 2.0)), fmt::arg("jaw_mass", Num(o.jaw_mass_kg)),
      fmt::arg("wrist", names::kWristBody), fmt::arg("ft_site", names::kForceTorqueSite),
      fmt::arg("ft_z", Num(o.ft_sensor_from_tip_m)), fmt::arg("wrist_mass", Num(o.wrist_mass_kg)));
}

// A PD servo per joint: a position actuator and a velocity actuator.
std::string Servos(const kin::SlaveKinematics& slave, const SlaveModelOptions& o) {
  const kin::SlaveParams& p = slave.params();
  const auto& joints = names::kSlaveJoints;
  const struct {
    const char* joint;
    double kp, kv;
    kin::JointRange range;
  } servos[] = {
      {joints[0], o.kp_revolute_Nm_per_rad, o.kv_revolute_Nms_per_rad, p.q1},
      {joints[1], o.kp_revolute_Nm_per_rad, o.kv_revolute_Nms_per_rad, p.q2},
      {joints[2], o.kp_revolute_Nm_per_rad / 4.0, o.kv_revolute_Nms_per_rad / 4.0, p.q3},
      {joints[3], o.kp_insertion_N_per_m, o.kv_insertion_Ns_per_m, p.insertion_m},
      {joints[4], o.kp_jaw_Nm_per_rad, o.kv_jaw_Nms_per_rad, {0.0, p.grip_rad.max / 2.0}},
      {joints[5], o.kp_jaw_Nm_per_rad, o.kv_jaw_Nms_per_rad, {-p.grip_rad.max / 2.0, 0.0}}};
  std::string xml;
  for (const auto& servo : servos) {
    xml += fmt::format(
        R"(    <position name="{}" joint="{}" kp="{}" ctrllimited="true" ctrlrange="{}"/>
    <velocity name="{}" joint="{}" kv="{}"/>
)",
        names::ServoPosition(servo.joint), servo.joint, Num(servo.kp), Range(servo.range),
        names::ServoVelocity(servo.joint), servo.joint, Num(servo.kv));
  }
  return xml;
}

std::string Sensors() {
  std::string xml;
  for (const char* joint : names::kSlaveJoints) {
    xml +=
        fmt::format("    <jointpos name=\"{}\" joint=\"{}\"/>\n", names::JointSensor(joint), joint);
  }
  xml += fmt::format(R"(    <framequat name="{}" objtype="xbody" objname="{}"/>
    <framepos name="{}" objtype="site" objname="{}"/>
    <force name="{}" site="{}"/>
    <torque name="{}" site="{}"/>
    <jointpos name="{}" joint="{}"/>
)",
                     names::kInstrumentQuatSensor, names::kInstrumentBody, names::kToolTipSensor,
                     names::kToolTipSite, names::kForceSensor, names::kForceTorqueSite,
                     names::kTorqueSensor, names::kForceTorqueSite,
                     names::JointSensor(names::kTissueJoint), names::kTissueJoint);
  return xml;
}

}  // namespace

Parts SlaveMjcfParts(const kin::SlaveKinematics& slave, const SlaveModelOptions& o,
                     const std::string& camera_prefix) {
  Parts parts;
  parts.assets = kSlaveMaterials;
  parts.worldbody = CamerasColumnAndTissue(slave, o, camera_prefix) + Chain(slave, o);
  parts.actuator = Servos(slave, o);
  parts.sensor = Sensors();
  return parts;
}

std::string SlaveMjcf(const kin::SlaveKinematics& slave, const SlaveModelOptions& o) {
  WorldOptions world;
  world.model_name = "spmtwin_slave";
  world.contacts = true;  // the instrument and the tissue
  world.comment = fmt::format(
      R"(The slave: a PROMIS-like RCM robot (docs/CONVENTIONS.md), generated by `spmtwin model slave`
     from the parameters its inverse model uses; do not edit by hand. Three revolute joints
     whose axes meet at the remote centre of motion {}, the instrument roll q3, an
     insertion along the instrument axis and a two-jaw gripper, each joint a PD servo
     (position actuator + velocity actuator fed the commanded velocity). Slave base frame S
     = world axes at the RCM. A tissue block lies below the RCM.)",
      Vec(o.rcm));
  return Document(world, SlaveMjcfParts(slave, o, ""));
}

std::string TeleopMjcf(const kin::MasterGeometry& master, const kin::SlaveKinematics& slave,
                       const TeleopWorldOptions& o) {
  WorldOptions world;
  world.model_name = "spmtwin_teleop";
  world.timestep_s = o.master.timestep_s;
  world.integrator = o.master.integrator;
  world.contacts = true;
  world.comment =
      R"(Tele-operation: the special SPM master (left) drives the RCM slave (right) in one
     physics step. Generated by `spmtwin model teleop`; do not edit by hand. Master and
     slave bases both have the world's axes.)";
  Parts parts = MasterMjcfParts(kin::AsBuiltDevice::Nominal(master), o.master, "master_");
  parts += SlaveMjcfParts(slave, o.slave, "slave_");
  const Vector3d cor(o.master.cor_x_m, o.master.cor_y_m, o.master.cor_height_m);
  const Vector3d middle = 0.5 * (cor + o.slave.rcm) + Vector3d(0.0, 0.0, -0.06);
  parts.worldbody += Camera("both", middle + Vector3d(0.0, -1.15, 0.35), middle);
  const Vector3d tissue_top = o.slave.rcm - o.slave.tissue_depth_m * Vector3d::UnitZ();
  parts.worldbody += Camera("instrument", tissue_top + Vector3d(0.10, -0.16, 0.08),
                            tissue_top + Vector3d(0, 0, 0.03));
  return Document(world, parts);
}

}  // namespace spmtwin::mjcf
