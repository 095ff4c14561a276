#include "sim/mjcf/master_mjcf.h"

#include <cmath>
#include <string_view>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "sim/mjcf/model_names.h"
#include "src/master/as_built.h"
#include "src/master/master_ikm.h"
#include "src/math/rotation.h"

namespace spmtwin::mjcf {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Materials (asset section): matte, so that colours read the same from every camera.
constexpr std::string_view kColourBase = "base";
constexpr std::string_view kColourLegA = "leg_A";
constexpr std::string_view kColourLegB = "leg_B";
constexpr std::string_view kColourLegC = "leg_C";
constexpr std::string_view kColourPlatform = "platform";
constexpr std::string_view kColourHandle = "handle";

constexpr double kLinkRadius = 0.006;   // m
constexpr double kJointRadius = 0.011;  // m, joint housings drawn as short cylinders
constexpr double kJointHalfLength = 0.010;

// A short cylinder along `axis` (unit, in the body frame) centred at `centre`.
std::string JointHousing(const Vector3d& centre, const Vector3d& axis, std::string_view colour,
                         double mass) {
  return fmt::format(
      R"(<geom type="cylinder" size="{} {}" fromto="{} {}" material="{}" mass="{}"/>)",
      Num(kJointRadius), Num(kJointHalfLength), Vec(centre - kJointHalfLength * axis),
      Vec(centre + kJointHalfLength * axis), colour, Num(mass));
}

std::string Link(const Vector3d& from, const Vector3d& to, std::string_view colour, double mass) {
  return fmt::format(R"(<geom type="capsule" size="{}" fromto="{} {}" material="{}" mass="{}"/>)",
                     Num(kLinkRadius), Vec(from), Vec(to), colour, Num(mass));
}

// A hinge about `axis` through `pos` (body frame: the origin, unless the device as built has
// the axis off the centre of rotation).
std::string Hinge(std::string_view name, const Vector3d& axis, double ref, bool motor,
                  const MasterModelOptions& o, const Vector3d& pos = Vector3d::Zero()) {
  const std::string at = pos.isZero(0.0) ? std::string() : fmt::format(R"( pos="{}")", Vec(pos));
  return fmt::format(
      R"(<joint name="{}" type="hinge"{} axis="{}" ref="{}" damping="{}" armature="{}"/>)", name,
      at, Vec(axis), Num(ref), Num(o.joint_damping_Nms),
      Num(motor ? o.motor_armature_kgm2 : o.joint_armature_kgm2));
}

// Leg k (B or C): three bodies, each rotating about its own z axis through the CoR.
std::string RrrLeg(const kin::MasterGeometry& geometry, kin::Leg k, const kin::RrrLegAngles& home,
                   const kin::LegErrors& errors, const Vector3d& cor, const MasterModelOptions& o,
                   std::string_view colour) {
  const kin::RrrLegConstants& leg = geometry.rrr_leg(k);
  const std::string id = kin::LegName(k);
  const double alpha = geometry.params().alpha, beta = geometry.params().beta;
  const double r = o.rrr_joint_radius_m, r3 = o.platform_joint_radius_m;
  const Vector3d Z = Vector3d::UnitZ();
  const Vector3d Z_next_alpha = kin::Rx(alpha) * Z, Z_next_beta = kin::Rx(beta) * Z;
  std::string xml;
  xml += fmt::format(
      R"(    <body name="{0}" pos="{1}" quat="{2}">
      {3}
      {4}
      {5}
      <body name="{13}" quat="{6}">
        {7}
        {8}
        {9}
        <body name="{14}" quat="{10}">
          {11}
          {12}
        </body>
      </body>
    </body>
)",
      names::LegBody(id, 1), Vec(cor), Quat(leg.R_0k * kin::Rz(home.theta1)),
      Hinge("theta1" + id, Z, home.theta1, true, o, errors.axis_offset_m[0]),
      Link(r * Z, r * Z_next_alpha, colour, o.link_mass_kg),
      JointHousing(r * Z_next_alpha, Z_next_alpha, colour, o.bearing_mass_kg),
      Quat(kin::Rx(alpha) * kin::Rz(home.theta2)),
      Hinge("theta2" + id, Z, home.theta2, false, o, errors.axis_offset_m[1]),
      Link(r * Z, r3 * Z_next_beta, colour, o.link_mass_kg),
      // the outer half of joint 3's bearing; the inner half is on link 3
      JointHousing((r3 + 1.2 * kJointHalfLength) * Z_next_beta, Z_next_beta, colour,
                   o.bearing_mass_kg),
      Quat(kin::Rx(beta) * kin::Rz(home.theta3)),
      Hinge("theta3" + id, Z, home.theta3, false, o, errors.axis_offset_m[2]),
      JointHousing((r3 - 0.8 * kJointHalfLength) * Z, Z, kColourPlatform, o.bearing_mass_kg),
      names::LegBody(id, 2), names::LegBody(id, names::kRrrLegLastLink));
  return xml;
}

// The platform joint of leg A: free, sealed with a rigid pin (no hinge: link 5 is part of
// link 4 at the home angle), or sealed with an elastic pin (a stiff spring to the home angle).
std::string Theta5A(double home, const MasterModelOptions& o, const Vector3d& offset) {
  const std::string name = kin::JointName(kin::MasterJoint::k5A);
  if (o.pin_theta5A && o.pin_stiffness_Nm_per_rad <= 0.0)
    return "<!-- theta5A sealed with a pin -->";
  std::string hinge = Hinge(name, Vector3d::UnitX(), home, false, o, offset);
  if (o.pin_theta5A) {
    hinge.insert(hinge.size() - 2, fmt::format(R"( stiffness="{}" springref="{}")",
                                               Num(o.pin_stiffness_Nm_per_rad), Num(home)));
    hinge = "<!-- theta5A sealed with an elastic pin -->\n              " + hinge;
  }
  return hinge;
}

// Leg A: the U-joint (theta1A about Z, theta2A about Y1A) at P2, the elbow at P3, the
// platform U-joint (theta4A about Y1A, theta5A about Z5A) at P4.
std::string UruLeg(const kin::MasterGeometry& geometry, const kin::UruLegAngles& home,
                   const kin::LegErrors& errors, const Vector3d& cor, const MasterModelOptions& o) {
  const auto& offset = errors.axis_offset_m;
  const kin::UruChainDimensions& dims = geometry.params().leg_A_chain;
  const Vector3d X = Vector3d::UnitX(), Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  const std::string_view c = kColourLegA;
  return fmt::format(
      R"(    <body name="{22}" pos="{0}" quat="{1}">
      {2}
      <geom type="box" size="0.008 0.014 0.008" pos="0 0 {3}" material="{4}" mass="{5}"/>
      <body name="{23}" pos="0 0 {3}" quat="{6}">
        {7}
        {8}
        {9}
        <body name="{24}" pos="{10} 0 0" quat="{11}">
          {12}
          {13}
          {14}
          <body name="{25}" pos="{15} 0 0" quat="{16}">
            {17}
            {18}
            <body name="{26}" quat="{19}">
              {20}
              {21}
            </body>
          </body>
        </body>
      </body>
    </body>
)",
      Vec(cor), Quat(kin::Rz(home.theta1)),
      Hinge(kin::JointName(kin::MasterJoint::k1A), Z, home.theta1, true, o, offset[0]),
      Num(-dims.u_joint_depth_m), c, Num(o.link_mass_kg / 2), Quat(kin::Ry(home.theta2)),
      Hinge(kin::JointName(kin::MasterJoint::k2A), Y, home.theta2, false, o, offset[1]),
      JointHousing(Vector3d::Zero(), Y, c, o.bearing_mass_kg),
      Link(Vector3d::Zero(), dims.link2_length_m * X, c, o.link_mass_kg), Num(dims.link2_length_m),
      Quat(kin::Ry(home.theta3)),
      Hinge(kin::JointName(kin::MasterJoint::k3A), Y, home.theta3, false, o, offset[2]),
      JointHousing(Vector3d::Zero(), Y, c, o.bearing_mass_kg),
      Link(Vector3d::Zero(), dims.link3_length_m * X, c, o.link_mass_kg), Num(dims.link3_length_m),
      Quat(kin::Ry(home.theta4)),
      Hinge(kin::JointName(kin::MasterJoint::k4A), Y, home.theta4, false, o, offset[3]),
      JointHousing(Vector3d::Zero(), Y, c, o.bearing_mass_kg), Quat(kin::Rx(home.theta5)),
      Theta5A(home.theta5, o, offset[4]),
      JointHousing(-0.012 * X, X, kColourPlatform, o.bearing_mass_kg), names::LegBody("A", 1),
      names::LegBody("A", 2), names::LegBody("A", 3), names::LegBody("A", 4),
      names::LegBody("A", names::kLegALastLink));
}

// The materials of the master's parts (asset section): matte, so that colours read the same
// from every camera.
constexpr const char* kMasterMaterials =
    R"(    <material name="base" rgba="0.35 0.37 0.40 1" specular="0.2" shininess="0.2"/>
    <material name="leg_A" rgba="0.20 0.45 0.85 1" specular="0.15" shininess="0.2"/>
    <material name="leg_B" rgba="0.20 0.70 0.30 1" specular="0.15" shininess="0.2"/>
    <material name="leg_C" rgba="0.85 0.25 0.25 1" specular="0.15" shininess="0.2"/>
    <material name="platform" rgba="0.95 0.55 0.10 1" specular="0.1" shininess="0.1"/>
    <material name="handle" rgba="0.15 0.15 0.15 1" specular="0.3" shininess="0.3"/>
    <material name="grip" rgba="0.55 0.55 0.58 1" specular="0.3" shininess="0.3"/>
)";

// Cameras around the centre of rotation, and the static parts on the base: the three
// motors, drawn on their axes.
std::string CamerasAndBase(const kin::MasterGeometry& geometry, const Vector3d& cor,
                           const MasterModelOptions& o, const std::string& camera_prefix) {
  const Vector3d Z = Vector3d::UnitZ();
  const Vector3d look_at = cor + Vector3d(0.0, 0.0, -0.03);
  std::string w;
  w += Camera(camera_prefix + "front", cor + Vector3d(0.0, -0.48, 0.06), look_at);
  w += Camera(camera_prefix + "side", cor + Vector3d(0.48, 0.0, 0.06), look_at);
  w += Camera(camera_prefix + "top", cor + Vector3d(0.0, -0.001, 0.52), look_at, Vector3d::UnitY());
  w += Camera(camera_prefix + "oblique", cor + Vector3d(0.30, -0.34, 0.22), look_at);

  const double r = o.rrr_joint_radius_m;
  const Vector3d Z1B = geometry.leg_B().Z1k, Z1C = geometry.leg_C().Z1k;
  const double depth = geometry.params().leg_A_chain.u_joint_depth_m;
  const double floor_of_base = cor.z() - r - 0.03;
  w += fmt::format(
      R"(    <geom name="base_plate" type="cylinder" size="0.11 0.004" pos="{}" material="{}"/>
)",
      Vec(Vector3d(cor.x(), cor.y(), floor_of_base)), kColourBase);
  for (const Vector3d& axis : {Z1B, Z1C}) {
    const Vector3d motor_end = cor + (r + 0.044) * axis;
    w += fmt::format(R"(    <geom type="cylinder" size="0.018 0.02" fromto="{} {}" material="{}"/>
    <geom type="capsule" size="0.008" fromto="{} {}" material="{}"/>
)",
                     Vec(cor + (r + 0.004) * axis), Vec(motor_end), kColourBase, Vec(motor_end),
                     Vec(Vector3d(motor_end.x(), motor_end.y(), floor_of_base)), kColourBase);
  }
  w += fmt::format(R"(    <geom type="cylinder" size="0.018 0.02" fromto="{} {}" material="{}"/>
)",
                   Vec(cor - (depth + 0.012) * Z), Vec(cor - (r + 0.03) * Z), kColourBase);
  return w;
}

// The platform: a hub on Z_E, arms to the three platform joints, the handle on Z_E with its
// sliding grip and trigger.
std::string Platform(const kin::AsBuiltDevice& device, const Vector3d& cor,
                     const MasterModelOptions& o) {
  constexpr double kHandleLength = 0.11;
  std::string platform_arms;
  const struct {
    const Vector3d axis;
    double radius;
  } arms[] = {
      {device.leg(kin::Leg::kA).v_A_E(),
       device.leg(kin::Leg::kA).params().leg_A_chain.platform_joint_radius_m - 0.012},
      {device.leg(kin::Leg::kB).leg_B().v_k_E, o.platform_joint_radius_m - kJointHalfLength},
      {device.leg(kin::Leg::kC).leg_C().v_k_E, o.platform_joint_radius_m - kJointHalfLength}};
  for (const auto& arm : arms) {
    platform_arms +=
        "      " + Link(Vector3d::Zero(), arm.radius * arm.axis, kColourPlatform, 0.0) + "\n";
  }
  return fmt::format(
      R"(    <body name="{platform}" pos="{cor}">
      <joint name="{joint}" type="free" damping="{damping}" armature="{armature}"/>
      <geom type="cylinder" size="0.03 0.006" material="platform" mass="{platform_mass}"/>
{platform_arms}      <geom type="capsule" size="0.008" fromto="0 0 0.012 0 0 {handle_shaft}" material="handle" mass="0.01"/>
      <geom type="sphere" size="0.014" pos="0 0 {handle_length}" material="handle" mass="0.01"/>
      <site name="{tip}" pos="0 0 {handle_length}" size="0.004"/>
      <body name="{grip}" pos="0 0 {grip_height}">
        <joint name="{slider}" type="slide" axis="0 0 1" limited="true" range="{slider_range}" damping="0.2" armature="0.002"/>
        <geom type="cylinder" size="0.0125 0.016" material="grip" mass="0.015"/>
        <body name="{trigger_body}" pos="0 -0.014 0.004">
          <joint name="{trigger}" type="hinge" axis="1 0 0" limited="true" range="0 {trigger_range}" damping="0.002" armature="1e-05"/>
          <geom type="capsule" size="0.003" fromto="0 0 0 0 -0.012 -0.018" material="handle" mass="0.005"/>
        </body>
      </body>
    </body>
)",
      fmt::arg("platform", names::kPlatformBody), fmt::arg("joint", names::kPlatformJoint),
      fmt::arg("tip", names::kHandleTipSite), fmt::arg("grip", names::kGripBody),
      fmt::arg("slider", names::kSliderJoint), fmt::arg("trigger_body", names::kTriggerBody),
      fmt::arg("trigger", names::kTriggerJoint), fmt::arg("cor", Vec(cor)),
      fmt::arg("damping", Num(o.joint_damping_Nms)),
      fmt::arg("armature", Num(o.joint_armature_kgm2)),
      fmt::arg("platform_mass", Num(o.platform_mass_kg)), fmt::arg("platform_arms", platform_arms),
      fmt::arg("handle_shaft", Num(kHandleLength - 0.012)),
      fmt::arg("handle_length", Num(kHandleLength)), fmt::arg("grip_height", Num(o.grip_height_m)),
      fmt::arg("slider_range", Num(-o.slider_range_m) + " " + Num(o.slider_range_m)),
      fmt::arg("trigger_range", Num(o.trigger_range_rad)));
}

// The hand: a mocap body holding the grip.
std::string Hand(const Vector3d& cor, const MasterModelOptions& o) {
  return fmt::format(R"(    <body name="{}" mocap="true" pos="{}">
      <geom type="sphere" size="0.022" rgba="0.95 0.80 0.70 0.35" group="1"/>
    </body>
)",
                     names::kHandBody, Vec(cor + o.grip_height_m * Vector3d::UnitZ()));
}

// The pose at home of each leg's last body in the platform frame (the platform at the centre
// with R_0E = I), from the kinematics: the weld's target. A model whose legs are laid out
// otherwise (a link mis-assembled) then shows a closure residual at home.
struct LastBodyPose {
  Vector3d p;
  Matrix3d R;
};
LastBodyPose LegALastBody(const kin::MasterGeometry& leg, const kin::UruLegAngles& q) {
  const kin::UruChainDimensions& d = leg.params().leg_A_chain;
  const Matrix3d R1 = kin::Rz(q.theta1), R2 = R1 * kin::Ry(q.theta2), R3 = R2 * kin::Ry(q.theta3);
  const Vector3d p = R1 * Vector3d(0.0, 0.0, -d.u_joint_depth_m) +
                     R2 * Vector3d(d.link2_length_m, 0.0, 0.0) +
                     R3 * Vector3d(d.link3_length_m, 0.0, 0.0);
  return {p, R3 * kin::Ry(q.theta4) * kin::Rx(q.theta5)};
}
LastBodyPose RrrLastBody(const kin::MasterGeometry& leg, kin::Leg k, const kin::RrrLegAngles& q) {
  const kin::MasterGeometryParams& p = leg.params();
  return {Vector3d::Zero(), leg.rrr_leg(k).R_0k * kin::Rz(q.theta1) * kin::Rx(p.alpha) *
                                kin::Rz(q.theta2) * kin::Rx(p.beta) * kin::Rz(q.theta3)};
}

// The closures (each leg's last body welded onto the platform at its pose from the
// kinematics) and the hand's grip.
std::string Equalities(const kin::AsBuiltDevice& device, const MasterModelOptions& o) {
  const std::string closure_solref = Num(o.closure_timeconst_s) + " " + Num(o.closure_dampratio);
  const std::string closure_solimp =
      Num(o.closure_solimp[0]) + " " + Num(o.closure_solimp[1]) + " " + Num(o.closure_solimp[2]);
  const kin::MasterJointAngles& home = device.home_joint_angles();
  const LastBodyPose last[3] = {LegALastBody(device.leg(kin::Leg::kA), home.leg_A),
                                RrrLastBody(device.leg(kin::Leg::kB), kin::Leg::kB, home.leg_B),
                                RrrLastBody(device.leg(kin::Leg::kC), kin::Leg::kC, home.leg_C)};
  std::string xml;
  for (int k = 0; k < 3; ++k) {
    const char* leg = k == 0 ? "A" : k == 1 ? "B" : "C";
    const int last_link = k == 0 ? names::kLegALastLink : names::kRrrLegLastLink;
    xml += fmt::format(
        R"(    <weld name="{}" body1="{}" body2="{}" relpose="{} {}" solref="{}" solimp="{}"/>
)",
        names::ClosureWeld(leg), names::kPlatformBody, names::LegBody(leg, last_link),
        Vec(last[k].p), Quat(last[k].R), closure_solref, closure_solimp);
  }
  xml += fmt::format(
      R"(    <weld name="{}" body1="{}" body2="{}" solref="{} {}" solimp="0.9 0.95 0.001"/>
)",
      names::kHandGripWeld, names::kHandBody, names::kGripBody, Num(o.grip_timeconst_s),
      Num(o.grip_dampratio));
  return xml;
}

// Torque motors on the base joints, a force motor on the grip's slider; the hand's finger
// on the trigger.
std::string Actuators(const MasterModelOptions& o) {
  const std::string ctrl = Num(-o.motor_torque_limit_Nm) + " " + Num(o.motor_torque_limit_Nm);
  std::string xml;
  for (kin::MasterJoint joint : kin::kBaseJoints) {
    xml +=
        fmt::format(R"(    <motor name="{}" joint="{}" gear="1" ctrllimited="true" ctrlrange="{}"/>
)",
                    names::Motor(kin::JointName(joint)), kin::JointName(joint), ctrl);
  }
  xml += fmt::format(
      R"(    <motor name="{}" joint="{}" gear="1" ctrllimited="true" ctrlrange="{} {}"/>
    <position name="{}" joint="{}" kp="{}" ctrllimited="true" ctrlrange="0 {}"/>
)",
      names::kSliderMotor, names::kSliderJoint, Num(-o.slider_force_limit_N),
      Num(o.slider_force_limit_N), names::kFingerActuator, names::kTriggerJoint,
      Num(o.finger_stiffness_Nm_per_rad), Num(o.trigger_range_rad));
  return xml;
}

// The platform's orientation (the ground truth) and every joint's position.
std::string Sensors(const MasterModelOptions& o) {
  std::string xml = fmt::format(R"(    <framequat name="{}" objtype="xbody" objname="{}"/>
)",
                                names::kPlatformQuatSensor, names::kPlatformBody);
  const auto jointpos = [](std::string_view joint) {
    return fmt::format("    <jointpos name=\"{}\" joint=\"{}\"/>\n", names::JointSensor(joint),
                       joint);
  };
  for (const char* joint : kin::kMasterJointNames) {
    const bool sealed_rigid = o.pin_theta5A && o.pin_stiffness_Nm_per_rad <= 0.0;
    if (sealed_rigid && std::string_view(joint) == kin::JointName(kin::MasterJoint::k5A)) continue;
    xml += jointpos(joint);
  }
  for (const char* joint : {names::kSliderJoint, names::kTriggerJoint}) xml += jointpos(joint);
  return xml;
}

}  // namespace

Parts MasterMjcfParts(const kin::AsBuiltDevice& device, const MasterModelOptions& o,
                      const std::string& camera_prefix) {
  const kin::MasterJointAngles& home = device.home_joint_angles();
  const kin::AsBuiltErrors& errors = device.errors();
  const Vector3d cor(o.cor_x_m, o.cor_y_m, o.cor_height_m);
  Parts parts;
  parts.assets = kMasterMaterials;
  parts.worldbody =
      CamerasAndBase(device.nominal(), cor, o, camera_prefix) + Platform(device, cor, o) +
      UruLeg(device.leg(kin::Leg::kA), home.leg_A, errors.A, cor, o) +
      RrrLeg(device.leg(kin::Leg::kB), kin::Leg::kB, home.leg_B, errors.B, cor, o, kColourLegB) +
      RrrLeg(device.leg(kin::Leg::kC), kin::Leg::kC, home.leg_C, errors.C, cor, o, kColourLegC) +
      Hand(cor, o);
  parts.equality = Equalities(device, o);
  parts.actuator = Actuators(o);
  parts.sensor = Sensors(o);
  parts.custom =
      fmt::format(R"(    <text name="{}" data="{}"/>
    <text name="{}" data="{}"/>
)",
                  names::kGeometryText, kin::GeometryFingerprint(device.nominal().params()),
                  names::kDeviceText, device.is_nominal() ? "nominal" : "as built");
  return parts;
}

std::string MasterMjcf(const kin::AsBuiltDevice& device, const MasterModelOptions& o) {
  WorldOptions world;
  world.model_name = std::string(o.pin_theta5A ? "spmtwin_master_pinned" : "spmtwin_master") +
                     (device.is_nominal() ? "" : "_as_built");
  world.timestep_s = o.timestep_s;
  world.integrator = o.integrator;
  world.contacts = false;
  const std::string pin =
      !o.pin_theta5A ? ""
      : o.pin_stiffness_Nm_per_rad <= 0.0
          ? "\n     Pinned: the Z5A joint is sealed with a pin (no theta5A hinge: link 5 is rigid "
            "on link 4\n"
            "     at the home angle), so X_E stays horizontal and phi = 0 (paper section 5)."
          : fmt::format(
                "\n     Pinned: the Z5A joint is sealed with an elastic pin, a spring of {} N "
                "m/rad to its home\n"
                "     angle, so that X_E stays close to horizontal and phi close to 0 (paper "
                "section 5).",
                Num(o.pin_stiffness_Nm_per_rad));
  world.comment = fmt::format(
      R"(The special SPM master of Saafi et al. 2020 (leg A URU, legs B and C RRR), generated
     by `spmtwin model master` from the geometry the solvers use{}; do not edit by hand.
     Frames: docs/CONVENTIONS.md, base frame 0 = world axes, centre of rotation at {}.
     Every hinge's qpos is its model angle (ref = home angle). The platform is a free body
     held by the three legs alone (its body frame is the ground truth); each leg is its own
     tree from the base, closed onto the platform by a weld of the leg's last body (the
     platform-side half of its last revolute joint) at the pose the kinematics gives it at
     home. The hand (a mocap body) holds the handle's sliding grip through a compliant
     weld; its finger drives the trigger.{})",
      device.is_nominal() ? ""
                          : ",\n     as built: with the errors of manufacture of its as-built file",
      Vec(Vector3d(o.cor_x_m, o.cor_y_m, o.cor_height_m)), pin);
  return Document(world, MasterMjcfParts(device, o, ""));
}

std::string MasterMjcf(const kin::MasterGeometry& geometry, const MasterModelOptions& o) {
  return MasterMjcf(kin::AsBuiltDevice::Nominal(geometry), o);
}

}  // namespace spmtwin::mjcf
