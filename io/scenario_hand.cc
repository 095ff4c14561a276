// The scenario's `hand`: a random, waypoint or recorded (CSV) trajectory of the handle, and
// the hand's scalar channels (slider, trigger) and release.
#include <cmath>

#include <fmt/format.h>

#include "io/hand_csv.h"
#include "io/scenario_sections.h"
#include "src/math/rotation.h"

namespace spmtwin::io {
namespace {

// Bounds that keep a hand trajectory sane: no waypoint closer than this (s), and no more
// waypoints than this in all (memory, and time to check the reach).
constexpr double kMinSegmentS = 0.01;
constexpr std::size_t kMaxWaypoints = 100000;

kin::HandTrajectory LoadRandomHand(YamlMap& hand, double duration_s, std::string& description,
                                   RandomHandSpec& random) {
  random.enabled = true;
  random.seed = hand.Seed("seed");
  random.segment_s = hand.Number("segment_s", kin::Range::Closed(kMinSegmentS, 3600.0), "s");
  if (duration_s / random.segment_s > static_cast<double>(kMaxWaypoints)) {
    hand.Fail("segment_s",
              fmt::format("gives more than {} waypoints: make it longer", kMaxWaypoints));
  }
  random.workspace.max_tilt =
      hand.Angle("max_tilt", kin::Range::Closed(0.0, 0.5 * kin::kPi), random.workspace.max_tilt);
  random.workspace.max_torsion =
      hand.Angle("max_torsion", kin::Range::Closed(0.0, kin::kPi), random.workspace.max_torsion);
  random.zero_self_rotation = hand.Boolean("zero_self_rotation", false);
  hand.Finish();
  description = random.Description();
  return random.Draw(duration_s);
}

kin::HandTrajectory::Waypoint LoadWaypoint(YamlMap& w) {
  kin::HandTrajectory::Waypoint waypoint;
  waypoint.time_s = w.Number("time_s");
  if (w.Has("q")) {
    const std::vector<double> q = w.Numbers("q", 4);
    if (q.size() != 4) w.Fail("q", "expected [w, x, y, z]");
    waypoint.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    if (std::abs(waypoint.orientation.norm() - 1.0) > 1e-3) w.Fail("q", "not a unit quaternion");
  } else {
    const kin::EulerZXZ e{w.Angle("psi"), w.Angle("theta"), w.Angle("phi")};
    waypoint.orientation = Eigen::Quaterniond(kin::RotationFromEuler(e));
  }
  return waypoint;
}

kin::HandTrajectory LoadWaypoints(YamlMap& hand, std::string& description) {
  const YAML::Node list = hand.Raw("waypoints");
  if (!list.IsSequence() || list.size() == 0)
    hand.Fail("waypoints", "expected a list of waypoints");
  std::vector<kin::HandTrajectory::Waypoint> waypoints;
  for (std::size_t i = 0; i < list.size(); ++i) {
    YamlMap w(list[i], hand.path(), fmt::format("hand.waypoints[{}]", i + 1));
    const kin::HandTrajectory::Waypoint waypoint = LoadWaypoint(w);
    if (!waypoints.empty() && !(waypoint.time_s > waypoints.back().time_s)) {
      w.Fail("time_s", "waypoint times must increase");
    }
    w.Finish();
    waypoints.push_back(waypoint);
    if (waypoints.size() > kMaxWaypoints)
      hand.Fail("waypoints", fmt::format("more than {} waypoints", kMaxWaypoints));
  }
  hand.Finish();
  description = fmt::format("{} waypoints, minimum jerk between them", waypoints.size());
  return kin::HandTrajectory(std::move(waypoints));
}

kin::HandTrajectory LoadHand(YamlMap& hand, double duration_s, const std::string& scenario_path,
                             std::string& description, RandomHandSpec& random,
                             std::string& file_read) {
  const std::string kind = hand.String("kind");
  if (kind == "random") return LoadRandomHand(hand, duration_s, description, random);
  if (kind == "waypoints") return LoadWaypoints(hand, description);
  if (kind == "csv") {
    const std::string file = RequireExistingFile(hand, "file", scenario_path);
    hand.Finish();
    description = "samples from " + file;
    file_read = file;
    return LoadHandTrajectoryCsv(file);
  }
  hand.Fail("kind", fmt::format("unknown hand kind '{}' (random, waypoints or csv)", kind));
}

// An optional list of [time_s, value] points (a scalar channel of the hand).
kin::ScalarProfile LoadProfile(YamlMap& map, const std::string& key) {
  map.Allow(key);
  if (!map.Has(key)) return {};
  const YAML::Node list = map.Raw(key);
  if (!list.IsSequence()) map.Fail(key, "expected a list of [time_s, value] points");
  std::vector<kin::ScalarProfile::Point> points;
  for (const YAML::Node& item : list) {
    const bool pair = item.IsSequence() && item.size() == 2;
    const std::optional<double> time = pair ? NumberOf(item[0]) : std::nullopt;
    const std::optional<double> value = pair ? NumberOf(item[1]) : std::nullopt;
    if (!time || !value) {
      map.Fail(key, fmt::format("point {}: expected [time_s, value], two finite numbers",
                                points.size() + 1));
    }
    const double t = *time, v = *value;
    if (!points.empty() && !(t > points.back().time_s)) {
      map.Fail(key, fmt::format("point {}: times must increase", points.size() + 1));
    }
    points.push_back({t, v});
    if (points.size() > kMaxWaypoints)
      map.Fail(key, fmt::format("more than {} points", kMaxWaypoints));
  }
  return kin::ScalarProfile(std::move(points));
}

}  // namespace

std::string RandomHandSpec::Description() const {
  return fmt::format(
      "random waypoints every {} s (seed {}, tilt <= {:.1f} deg, |torsion| <= {:.1f} deg{})",
      segment_s, seed, workspace.max_tilt / kin::kDegToRad, workspace.max_torsion / kin::kDegToRad,
      zero_self_rotation ? ", phi = 0" : "");
}

kin::HandTrajectory RandomHandSpec::Draw(double duration_s) const {
  return zero_self_rotation
             ? kin::HandTrajectory::RandomZeroSelfRotation(seed, duration_s, segment_s, workspace)
             : kin::HandTrajectory::RandomInWorkspace(seed, duration_s, segment_s, workspace);
}

// hand.operator: a preset's name, or a map of its values over a preset's (firm by default).
void LoadOperator(YamlMap& hand, Scenario& s) {
  hand.Allow("operator");
  if (!hand.Has("operator")) return;
  const auto preset = [](YamlMap& where, const std::string& key, const std::string& name) {
    const std::optional<kin::OperatorImpedance> values = kin::OperatorImpedance::Preset(name);
    if (!values) {
      where.Fail(key, fmt::format("'{}' is not an operator preset ({})", name,
                                  kin::OperatorImpedance::kPresetNames));
    }
    return *values;
  };
  if (!hand.Raw("operator").IsMap()) {
    s.hand_operator_name = hand.String("operator");
    s.hand_operator = preset(hand, "operator", s.hand_operator_name);
    return;
  }
  YamlMap map = hand.Map("operator");
  s.hand_operator_name = map.String("preset", "firm");
  kin::OperatorImpedance o = preset(map, "preset", s.hand_operator_name);
  const kin::OperatorImpedance base = o;
  o.mass_kg = map.Number("mass_kg", kin::Range::Closed(0.0, 5.0), o.mass_kg, "kg");
  o.stiffness_N_per_m =
      map.Number("stiffness_N_per_m", kin::Range::AboveUpTo(0.0, 1e5), o.stiffness_N_per_m, "N/m");
  o.damping_Ns_per_m =
      map.Number("damping_Ns_per_m", kin::Range::Closed(0.0, 1e3), o.damping_Ns_per_m, "N s/m");
  o.inertia_kgm2 =
      map.Number("inertia_kgm2", kin::Range::Closed(0.0, 0.1), o.inertia_kgm2, "kg m^2");
  o.rotational_stiffness_Nm_per_rad =
      map.Number("rotational_stiffness_Nm_per_rad", kin::Range::AboveUpTo(0.0, 1e3),
                 o.rotational_stiffness_Nm_per_rad, "N m/rad");
  o.rotational_damping_Nms_per_rad =
      map.Number("rotational_damping_Nms_per_rad", kin::Range::Closed(0.0, 100.0),
                 o.rotational_damping_Nms_per_rad, "N m s/rad");
  map.Finish();
  if (!(o == base)) s.hand_operator_name = "custom";
  s.hand_operator = o;
}

void LoadHandSection(YamlMap& hand, const std::string& scenario_path, Scenario& s) {
  LoadOperator(hand, s);
  s.hand_slider_m = LoadProfile(hand, "slider_m");
  s.hand_trigger_rad = LoadProfile(hand, "trigger_rad");
  if (hand.Has("release_s"))
    s.hand_release_s = hand.Number("release_s", kin::Range::Closed(0.0, s.duration_s), "s");
  s.hand =
      LoadHand(hand, s.duration_s, scenario_path, s.hand_description, s.random_hand, s.hand_file);
}

}  // namespace spmtwin::io
