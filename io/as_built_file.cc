#include "io/as_built_file.h"

#include <cmath>

#include <fmt/format.h>

#include "io/input_error.h"
#include "io/yaml_fields.h"

namespace spmtwin::io {
namespace {

// The joints of a leg, in the order of LegErrors::axis_offset_m.
std::vector<std::string> JointsOf(kin::Leg leg) {
  if (leg == kin::Leg::kA) return {"theta1A", "theta2A", "theta3A", "theta4A", "theta5A"};
  const std::string k = kin::LegName(leg);
  return {"theta1" + k, "theta2" + k, "theta3" + k};
}

// Errors of manufacture are within these (a larger one is another device).
constexpr double kMaxAngleErrorRad = kMaxAsBuiltAngleErrorDeg * kin::kDegToRad;
constexpr kin::Range kAngleErrorRad = kin::Range::Closed(-kMaxAngleErrorRad, kMaxAngleErrorRad);
constexpr kin::Range kLengthErrorM =
    kin::Range::Closed(-kMaxLegALengthErrorM, kMaxLegALengthErrorM);

double AngleError(YamlMap& map, const std::string& name) {
  return map.HasAngle(name) ? map.Angle(name, kAngleErrorRad) : 0.0;
}

double LengthError(YamlMap& map, const std::string& key) {
  return map.Has(key) ? map.Number(key, kLengthErrorM, "m") : 0.0;
}

void LoadLeg(YamlMap& map, kin::Leg leg, kin::AsBuiltErrors& errors) {
  kin::LegErrors& e = errors[leg];
  std::vector<std::string> angles = {"gamma", "zeta"};
  if (leg != kin::Leg::kA) angles.insert(angles.end(), {"alpha", "beta", "beta1", "eta"});
  e.gamma_rad = AngleError(map, "gamma");
  e.zeta_rad = AngleError(map, "zeta");
  if (leg != kin::Leg::kA) {
    e.alpha_rad = AngleError(map, "alpha");
    e.beta_rad = AngleError(map, "beta");
    e.beta1_rad = AngleError(map, "beta1");
    e.eta_rad = AngleError(map, "eta");
  }
  if (map.Has("axis_offsets_m")) {
    YamlMap offsets = map.Map("axis_offsets_m");
    const std::vector<std::string> joints = JointsOf(leg);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (!offsets.Has(joints[j])) continue;
      const std::vector<double> v = offsets.Numbers(joints[j], 3);
      if (v.size() != 3)
        offsets.Fail(joints[j], "expected [x, y, z] in m (in the joint's body frame)");
      for (double component : v) {
        if (std::abs(component) > kMaxAxisOffsetM) {
          offsets.Fail(joints[j],
                       fmt::format("an offset of {} m: an axis misplaced by more than {} m is "
                                   "another device",
                                   component, kMaxAxisOffsetM));
        }
      }
      e.axis_offset_m[j] = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    offsets.Finish();
  } else {
    map.Allow("axis_offsets_m");
  }
  if (leg == kin::Leg::kA) {
    if (map.Has("chain_errors")) {
      YamlMap chain = map.Map("chain_errors");
      kin::UruChainDimensions& d = errors.leg_A_chain_error_m;
      d.u_joint_depth_m = LengthError(chain, "u_joint_depth_m");
      d.platform_joint_radius_m = LengthError(chain, "platform_joint_radius_m");
      d.link2_length_m = LengthError(chain, "link2_length_m");
      d.link3_length_m = LengthError(chain, "link3_length_m");
      chain.Finish();
    } else {
      map.Allow("chain_errors");
    }
  }
  std::vector<std::string> also_known;
  for (const std::string& a : angles) also_known.insert(also_known.end(), {a + "_deg", a + "_rad"});
  map.Finish(also_known);
}

}  // namespace

kin::AsBuiltErrors LoadAsBuiltLegs(YamlMap& legs) {
  kin::AsBuiltErrors errors;
  for (kin::Leg leg : {kin::Leg::kA, kin::Leg::kB, kin::Leg::kC}) {
    const std::string name = kin::LegName(leg);
    if (!legs.Has(name)) {
      legs.Allow(name);
      continue;
    }
    YamlMap one = legs.Map(name);
    LoadLeg(one, leg, errors);
  }
  legs.Finish();
  return errors;
}

kin::AsBuiltDevice AssembleAsBuilt(const kin::MasterGeometry& nominal,
                                   const kin::AsBuiltErrors& errors, YamlMap& legs) {
  try {
    return kin::AsBuiltDevice(nominal, errors);
  } catch (const kin::GeometryError& error) {
    // "legs.B.alpha", "legs.B.eta_B", "legs.A.leg_A.link2_length_m": point at that key.
    const kin::GeometryProblem& problem = error.problem();
    const std::string& field = problem.field;
    if (field.rfind("legs.", 0) == 0 && field.size() >= 6) {
      const std::string leg = field.substr(5, 1);
      std::string key = field.size() > 7 ? field.substr(7) : "";
      if (key.size() > 2 && key.substr(key.size() - 2) == "_" + leg) key.resize(key.size() - 2);
      if (legs.Has(leg)) {
        YamlMap one = legs.Map(leg);
        if (key.rfind("leg_A.", 0) == 0 && one.Has("chain_errors")) {
          one.Map("chain_errors").Fail(key.substr(6), problem.what);
        }
        if (!key.empty() && one.HasAngle(key)) one.Fail(one.AngleKey(key), problem.what);
        one.Fail("", problem.what);
      }
    }
    throw InputError(Located(legs.path(), 0, 0, problem.Message()));
  }
}

kin::AsBuiltDevice LoadAsBuiltDevice(const std::string& path, const kin::MasterGeometry& nominal) {
  YamlMap file(LoadYamlFile(path), path, "");
  YamlMap legs = file.Map("legs");
  const kin::AsBuiltErrors errors = LoadAsBuiltLegs(legs);
  file.Finish({"description"});
  return AssembleAsBuilt(nominal, errors, legs);
}

std::string AsBuiltLegsYaml(const kin::AsBuiltErrors& errors, int indent) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  std::string text;
  for (kin::Leg leg : {kin::Leg::kA, kin::Leg::kB, kin::Leg::kC}) {
    const kin::LegErrors& e = errors[leg];
    text += fmt::format("{}{}:\n", pad, kin::LegName(leg));
    for (const kin::LegErrorAngle& angle : kin::kLegErrorAngles) {
      const std::string name = angle.name;
      if (leg == kin::Leg::kA && name != "gamma" && name != "zeta") continue;
      text += fmt::format("{}  {}_rad: {:.17g}\n", pad, name, e.*angle.field);
    }
    text += fmt::format("{}  axis_offsets_m:\n", pad);
    const std::vector<std::string> joints = JointsOf(leg);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const Eigen::Vector3d& v = e.axis_offset_m[j];
      text += fmt::format("{}    {}: [{:.17g}, {:.17g}, {:.17g}]\n", pad, joints[j], v.x(), v.y(),
                          v.z());
    }
    if (leg == kin::Leg::kA) {
      const kin::UruChainDimensions& d = errors.leg_A_chain_error_m;
      text += fmt::format(
          "{0}  chain_errors:\n{0}    u_joint_depth_m: {1:.17g}\n"
          "{0}    platform_joint_radius_m: {2:.17g}\n{0}    link2_length_m: {3:.17g}\n"
          "{0}    link3_length_m: {4:.17g}\n",
          pad, d.u_joint_depth_m, d.platform_joint_radius_m, d.link2_length_m, d.link3_length_m);
    }
  }
  return text;
}

}  // namespace spmtwin::io
