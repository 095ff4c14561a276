// Reading scenario files: every key checked, every error located.
#include "io/scenario_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "io/as_built_file.h"
#include "io/geometry_file.h"
#include "io/hand_csv.h"
#include "io/input_error.h"
#include "io/video_encoder.h"
#include "io/yaml_fields.h"
#include "src/master/master_ikm.h"
#include "src/math/rotation.h"

namespace spmtwin::io {
namespace {

namespace fs = std::filesystem;

// One step of a key's path: a mapping key, with a list index when written `name[i]`.
struct PathStep {
  std::string name;
  int index = -1;
};

// "a.b[2].c" -> a, b[2], c; empty when the path is not of that form.
std::vector<PathStep> ParsePath(const std::string& path) {
  std::vector<PathStep> steps;
  std::stringstream in(path);
  for (std::string part; std::getline(in, part, '.');) {
    PathStep step;
    const std::size_t bracket = part.find('[');
    step.name = part.substr(0, bracket);
    if (bracket != std::string::npos) {
      if (part.back() != ']' || bracket + 2 > part.size() - 1) return {};
      const std::string digits = part.substr(bracket + 1, part.size() - bracket - 2);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
          digits.size() > 6)
        return {};
      step.index = std::stoi(digits);
    }
    if (step.name.empty()) return {};
    steps.push_back(step);
  }
  if (!path.empty() && path.back() == '.') return {};
  return steps;
}

// A copy of `node` without source marks: a value set from elsewhere (the command line, a
// sweep) has no line in the scenario file, so the errors about it name the key alone.
YAML::Node Unmarked(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return YAML::Node(node.Scalar());
    case YAML::NodeType::Sequence: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (const YAML::Node& item : node) list.push_back(Unmarked(item));
      return list;
    }
    case YAML::NodeType::Map: {
      YAML::Node map(YAML::NodeType::Map);
      for (const auto& entry : node) map[entry.first.Scalar()] = Unmarked(entry.second);
      return map;
    }
    default: return YAML::Node(YAML::NodeType::Null);
  }
}

// Bounds that keep a hand trajectory sane: no waypoint closer than this (s), and no more
// waypoints than this in all (memory, and time to check the reach).
constexpr double kMinSegmentS = 0.01;
constexpr std::size_t kMaxWaypoints = 100000;
// A path from the scenario file: relative ones are relative to the file's folder.
std::string Resolve(const std::string& scenario_path, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return p.string();
  return (fs::path(scenario_path).parent_path() / p).lexically_normal().string();
}

std::string RequireExistingFile(YamlMap& map, const std::string& key,
                                const std::string& scenario_path) {
  const std::string path = Resolve(scenario_path, map.String(key));
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    map.Fail(key, error && error != std::errc::no_such_file_or_directory
                      ? fmt::format("cannot use {}: {}", path, error.message())
                      : fmt::format("no such file: {}", path));
  }
  return path;
}

std::string RandomHandDescription(const RandomHandSpec& r) {
  return fmt::format(
      "random waypoints every {} s (seed {}, tilt <= {:.1f} deg, |torsion| <= {:.1f} deg{})",
      r.segment_s, r.seed, r.workspace.max_tilt / kin::kDegToRad,
      r.workspace.max_torsion / kin::kDegToRad, r.zero_self_rotation ? ", phi = 0" : "");
}

kin::HandTrajectory RandomHand(const RandomHandSpec& r, double duration_s) {
  return r.zero_self_rotation
             ? kin::HandTrajectory::RandomZeroSelfRotation(r.seed, duration_s, r.segment_s,
                                                           r.workspace)
             : kin::HandTrajectory::RandomInWorkspace(r.seed, duration_s, r.segment_s, r.workspace);
}

kin::HandTrajectory LoadHand(YamlMap& hand, double duration_s, const std::string& scenario_path,
                             std::string& description, RandomHandSpec& random) {
  const std::string kind = hand.String("kind");
  if (kind == "random") {
    const int seed = hand.Integer("seed");
    random.enabled = true;
    random.segment_s = hand.PositiveNumber("segment_s");
    if (random.segment_s < kMinSegmentS || random.segment_s > 3600.0) {
      hand.Fail("segment_s", fmt::format("must be in [{}, 3600] s", kMinSegmentS));
    }
    if (duration_s / random.segment_s > static_cast<double>(kMaxWaypoints)) {
      hand.Fail("segment_s",
                fmt::format("gives more than {} waypoints: make it longer", kMaxWaypoints));
    }
    random.workspace.max_tilt = hand.Angle("max_tilt", random.workspace.max_tilt);
    if (!(random.workspace.max_tilt >= 0.0 && random.workspace.max_tilt <= 0.5 * kin::kPi)) {
      hand.Fail(hand.Has("max_tilt_rad") ? "max_tilt_rad" : "max_tilt_deg",
                "must be in [0, 90] deg");
    }
    random.workspace.max_torsion = hand.Angle("max_torsion", random.workspace.max_torsion);
    if (!(random.workspace.max_torsion >= 0.0 && random.workspace.max_torsion <= kin::kPi)) {
      hand.Fail(hand.Has("max_torsion_rad") ? "max_torsion_rad" : "max_torsion_deg",
                "must be in [0, 180] deg");
    }
    random.zero_self_rotation = hand.Boolean("zero_self_rotation", false);
    hand.Finish();
    if (seed < 0) hand.Fail("seed", "must be a non-negative integer");
    random.seed = static_cast<std::uint32_t>(seed);
    description = RandomHandDescription(random);
    return RandomHand(random, duration_s);
  }
  if (kind == "waypoints") {
    const YAML::Node list = hand.Raw("waypoints");
    if (!list.IsSequence() || list.size() == 0)
      hand.Fail("waypoints", "expected a list of waypoints");
    std::vector<kin::HandTrajectory::Waypoint> waypoints;
    for (std::size_t i = 0; i < list.size(); ++i) {
      YamlMap w(list[i], hand.path(), fmt::format("hand.waypoints[{}]", i + 1));
      kin::HandTrajectory::Waypoint waypoint;
      waypoint.time_s = w.Number("time_s");
      if (w.Has("q")) {
        const std::vector<double> q = w.Numbers("q", 4);
        if (q.size() != 4) w.Fail("q", "expected [w, x, y, z]");
        waypoint.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
        if (std::abs(waypoint.orientation.norm() - 1.0) > 1e-3)
          w.Fail("q", "not a unit quaternion");
      } else {
        const kin::EulerZXZ e{w.Angle("psi"), w.Angle("theta"), w.Angle("phi")};
        waypoint.orientation = Eigen::Quaterniond(kin::RotationFromEuler(e));
      }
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
  if (kind == "csv") {
    const std::string file = RequireExistingFile(hand, "file", scenario_path);
    hand.Finish();
    description = "samples from " + file;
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
    double t = 0.0, v = 0.0;
    if (!item.IsSequence() || item.size() != 2 || !YAML::convert<double>::decode(item[0], t) ||
        !YAML::convert<double>::decode(item[1], v) || !std::isfinite(t) || !std::isfinite(v)) {
      map.Fail(key, fmt::format("point {}: expected [time_s, value], two finite numbers",
                                points.size() + 1));
    }
    if (!points.empty() && !(t > points.back().time_s)) {
      map.Fail(key, fmt::format("point {}: times must increase", points.size() + 1));
    }
    points.push_back({t, v});
    if (points.size() > kMaxWaypoints)
      map.Fail(key, fmt::format("more than {} points", kMaxWaypoints));
  }
  return kin::ScalarProfile(std::move(points));
}

void LoadSensorGroup(YamlMap& map, kin::JointSensorSpec& spec) {
  spec.counts_per_rev = map.Number("counts_per_rev", spec.counts_per_rev);
  if (!(spec.counts_per_rev == 0.0 ||
        (spec.counts_per_rev >= 4.0 && spec.counts_per_rev <= 4294967296.0))) {
    map.Fail("counts_per_rev", "must be 0 (no quantisation) or in [4, 2^32] counts per revolution");
  }
  spec.noise_std_rad = map.Angle("noise", spec.noise_std_rad);
  if (spec.noise_std_rad < 0.0 || spec.noise_std_rad > 10.0 * kin::kDegToRad) {
    map.Fail(map.Has("noise_rad") ? "noise_rad" : "noise_deg", "must be in [0, 10] deg");
  }
  spec.bias_rad = map.Angle("bias", spec.bias_rad);
  if (std::abs(spec.bias_rad) > kin::kPi)
    map.Fail(map.Has("bias_rad") ? "bias_rad" : "bias_deg", "must be in [-180, 180] deg");
  spec.delay_ticks = map.Integer("delay_ticks", spec.delay_ticks);
  if (spec.delay_ticks < 0 || spec.delay_ticks > 1000)
    map.Fail("delay_ticks", "must be in [0, 1000]");
  // The joint's and encoder's errors (README, "The as-built device").
  const auto angle_in = [&map](const std::string& name, double value, double lo_deg,
                               double hi_deg) {
    const double v = map.Angle(name, value);
    if (!(v >= lo_deg * kin::kDegToRad && v <= hi_deg * kin::kDegToRad)) {
      map.Fail(map.Has(name + "_rad") ? name + "_rad" : name + "_deg",
               fmt::format("must be in [{}, {}] deg", lo_deg, hi_deg));
    }
    return v;
  };
  spec.harmonic_amplitude_rad = angle_in("harmonic", spec.harmonic_amplitude_rad, 0.0, 5.0);
  spec.backlash_rad = angle_in("backlash", spec.backlash_rad, 0.0, 5.0);
  spec.residual_offset_rad = angle_in("residual_offset", spec.residual_offset_rad, -5.0, 5.0);
  spec.residual_offset_std_rad =
      angle_in("residual_offset_std", spec.residual_offset_std_rad, 0.0, 5.0);
  map.Finish();
}

kin::MasterSensorSpec LoadSensors(YamlMap& map) {
  const std::string preset = map.String("preset", "realistic");
  const int seed = map.Integer("seed", 1);
  if (seed < 0) map.Fail("seed", "must be a non-negative integer");
  kin::MasterSensorSpec spec;
  if (preset == "realistic") {
    spec = kin::RealisticMasterSensors(static_cast<std::uint32_t>(seed));
  } else if (preset == "exact") {
    spec.seed = static_cast<std::uint32_t>(seed);
  } else {
    map.Fail("preset", fmt::format("unknown preset '{}' (realistic or exact)", preset));
  }
  if (map.Has("base")) {
    YamlMap group = map.Map("base");
    kin::JointSensorSpec common = spec[kin::MasterJoint::k1A];
    LoadSensorGroup(group, common);
    for (kin::MasterJoint joint : kin::kBaseJoints) spec[joint] = common;
  }
  if (map.Has("passive")) {
    YamlMap group = map.Map("passive");
    kin::JointSensorSpec common = spec[kin::MasterJoint::k2B];
    LoadSensorGroup(group, common);
    for (std::size_t i = 0; i < kin::kMasterJointCount; ++i) {
      if (!kin::IsBaseJoint(static_cast<kin::MasterJoint>(i))) spec.joints[i] = common;
    }
  }
  if (map.Has("joints")) {
    YamlMap joints = map.Map("joints");
    for (const auto& entry : joints.node()) {
      const std::string name = entry.first.as<std::string>();
      const std::optional<kin::MasterJoint> joint = kin::ParseMasterJoint(name);
      if (!joint) joints.Fail(name, "not a joint of the master (theta1A .. theta3C)");
      YamlMap one = joints.Map(name);
      LoadSensorGroup(one, spec[*joint]);
    }
    joints.Finish();
  } else {
    map.Allow("joints");
  }
  map.Allow("base");
  map.Allow("passive");
  map.Finish();
  return spec;
}

// calibration.identification.
kin::BenchProcedure LoadIdentification(YamlMap& map) {
  kin::BenchProcedure spec;
  const std::string procedure = map.String("procedure", "redundancy");
  if (procedure != "redundancy" && procedure != "fixture" && procedure != "none") {
    map.Fail("procedure",
             "expected redundancy (the poses unknown), fixture (a jig's poses) or "
             "none (the one-pose calibration alone)");
  }
  spec.enabled = procedure != "none";
  spec.fixture = procedure == "fixture";
  const int poses = map.Integer("poses", 100);
  const int jig_poses = map.Integer("jig_poses", 8);
  if (poses < 2 || poses > 100000) map.Fail("poses", "must be in [2, 100000]");
  if (jig_poses < 2 || jig_poses > 10000) map.Fail("jig_poses", "must be in [2, 10000]");
  spec.poses = spec.fixture ? jig_poses : poses;
  spec.samples_per_pose = map.Integer("samples_per_pose", spec.samples_per_pose);
  if (spec.samples_per_pose < 1 || spec.samples_per_pose > 10000)
    map.Fail("samples_per_pose", "must be in [1, 10000]");
  if (map.HasAngle("jig_std")) {
    spec.jig_std_rad = map.Angle("jig_std");
    if (!(spec.jig_std_rad > 0.0) || spec.jig_std_rad > kin::kDegToRad)
      map.Fail(map.Has("jig_std_rad") ? "jig_std_rad" : "jig_std_deg", "must be in (0, 1] deg");
  } else if (spec.fixture) {
    map.Fail("", "a fixture procedure needs the jig's accuracy, jig_std_deg");
  }
  if (map.HasAngle("leg_tolerance")) {  // the prior on the leg errors (one std)
    spec.leg_error_prior_std_rad = map.Angle("leg_tolerance");
    if (!(spec.leg_error_prior_std_rad >= 0.0) || spec.leg_error_prior_std_rad > kin::kDegToRad) {
      map.Fail(map.Has("leg_tolerance_rad") ? "leg_tolerance_rad" : "leg_tolerance_deg",
               "must be in [0, 1] deg");
    }
  }
  if (map.Has("parameters")) {
    const YAML::Node list = map.Raw("parameters");
    const std::vector<std::string> known = kin::IdentifiableParameterNames();
    if (!list.IsSequence() || list.size() == 0)
      map.Fail("parameters", "expected a list, e.g. [offset_t1A, offset_t2B, B.alpha]");
    for (const YAML::Node& item : list) {
      if (!item.IsScalar() || std::find(known.begin(), known.end(), item.Scalar()) == known.end())
        map.Fail("parameters", "unknown parameter '" +
                                   (item.IsScalar() ? item.Scalar() : std::string("?")) + "'");
      spec.parameters.push_back(item.Scalar());
    }
  }
  map.Finish({"jig_std_deg", "jig_std_rad", "leg_tolerance_deg", "leg_tolerance_rad"});
  return spec;
}

kin::BenchCalibration LoadCalibration(YamlMap& map) {
  kin::BenchCalibration spec;
  spec.enabled = true;
  if (map.Has("reference")) {
    YamlMap r = map.Map("reference");
    spec.R_reference = kin::RotationFromEuler({r.Angle("psi"), r.Angle("theta"), r.Angle("phi")});
    r.Finish();
  } else {
    map.Allow("reference");
  }
  if (map.Has("fixture_error_deg")) {
    const std::vector<double> v = map.Numbers("fixture_error_deg", 3);
    if (v.size() != 3)
      map.Fail("fixture_error_deg", "expected [x, y, z] (a rotation vector in deg)");
    spec.fixture_error_rad = kin::kDegToRad * Eigen::Vector3d(v[0], v[1], v[2]);
    if (spec.fixture_error_rad.norm() > 10.0 * kin::kDegToRad)
      map.Fail("fixture_error_deg", "must be within 10 deg");
  } else {
    map.Allow("fixture_error_deg");
  }
  if (map.HasAngle("fixture_error_std"))
    spec.fixture_error_std_rad = map.Angle("fixture_error_std");
  if (spec.fixture_error_std_rad < 0.0 || spec.fixture_error_std_rad > 5.0 * kin::kDegToRad) {
    map.Fail(map.Has("fixture_error_std_rad") ? "fixture_error_std_rad" : "fixture_error_std_deg",
             "must be in [0, 5] deg");
  }
  spec.samples = map.Integer("samples", spec.samples);
  if (spec.samples < 1 || spec.samples > 100000) map.Fail("samples", "must be in [1, 100000]");
  map.Finish({"fixture_error_std_deg", "fixture_error_std_rad", "identification"});
  return spec;
}

DeviceSpec LoadDevice(YamlMap& map, const std::string& scenario_path,
                      const kin::MasterGeometry& nominal) {
  DeviceSpec spec;
  spec.enabled = true;
  const std::string model = map.String("model", "master");
  if (model != "master" && model != "master_pinned")
    map.Fail("model", fmt::format("unknown model '{}' (master or master_pinned)", model));
  spec.pinned = model == "master_pinned";
  spec.pin_stiffness_Nm_per_rad = map.Number("pin_stiffness_Nm_per_rad", 0.0);
  if (!(spec.pin_stiffness_Nm_per_rad >= 0.0 && spec.pin_stiffness_Nm_per_rad <= 1e6))
    map.Fail("pin_stiffness_Nm_per_rad", "must be in [0, 1e6] N m/rad (0: a rigid seal)");
  if (spec.pin_stiffness_Nm_per_rad > 0.0 && !spec.pinned)
    map.Fail("pin_stiffness_Nm_per_rad", "the pin seals Z5A in the master_pinned model only");
  if (map.Has("as_built")) {
    spec.as_built_path = RequireExistingFile(map, "as_built", scenario_path);
    spec.errors = LoadAsBuiltDevice(spec.as_built_path, nominal).errors();
  }
  if (map.Has("tolerances")) {
    if (map.Has("as_built"))
      map.Fail("tolerances", "give an `as_built` file or `tolerances`, not both");
    YamlMap t = map.Map("tolerances");
    spec.tolerances.angle_std_rad = t.Angle("link_angle_std", 0.0);
    if (!(spec.tolerances.angle_std_rad >= 0.0 &&
          spec.tolerances.angle_std_rad <= 1.0 * kin::kDegToRad)) {
      t.Fail(t.Has("link_angle_std_rad") ? "link_angle_std_rad" : "link_angle_std_deg",
             "must be in [0, 1] deg");
    }
    spec.tolerances.axis_offset_std_m = t.Number("axis_offset_std_m", 0.0);
    if (!(spec.tolerances.axis_offset_std_m >= 0.0 && spec.tolerances.axis_offset_std_m <= 5e-4))
      t.Fail("axis_offset_std_m", "must be in [0, 5e-4] m");
    spec.tolerances.leg_A_length_std_m = t.Number("leg_A_length_std_m", 0.0);
    if (!(spec.tolerances.leg_A_length_std_m >= 0.0 && spec.tolerances.leg_A_length_std_m <= 1e-3))
      t.Fail("leg_A_length_std_m", "must be in [0, 1e-3] m");
    t.Finish();
  } else {
    map.Allow("tolerances");
  }
  const int seed = map.Integer("seed", 1);
  if (seed < 0) map.Fail("seed", "must be a non-negative integer");
  spec.seed = static_cast<std::uint32_t>(seed);
  map.Finish();
  return spec;
}

// A list of camera names at `key`.
std::vector<std::string> LoadCameraNames(YamlMap& map, const std::string& key) {
  std::vector<std::string> names;
  const YAML::Node cameras = map.Raw(key);
  if (!cameras.IsSequence() || cameras.size() == 0)
    map.Fail(key, "expected a list of camera names, e.g. [oblique, front]");
  for (const YAML::Node& camera : cameras) {
    if (!camera.IsScalar()) map.Fail(key, "expected a list of camera names, e.g. [oblique, front]");
    names.push_back(camera.Scalar());
  }
  return names;
}

// The `snapshots` section.
SnapshotSpec LoadSnapshots(YamlMap& shots, double duration_s) {
  SnapshotSpec spec;
  spec.times_s = shots.Numbers("times_s");
  if (spec.times_s.size() > 10000) shots.Fail("times_s", "more than 10000 snapshot times");
  for (double t : spec.times_s) {
    if (t < 0.0 || t > duration_s)
      shots.Fail("times_s", fmt::format("{} s is outside [0, duration_s]", t));
  }
  std::sort(spec.times_s.begin(), spec.times_s.end());
  spec.cameras = {"oblique"};
  if (shots.Has("cameras")) spec.cameras = LoadCameraNames(shots, "cameras");
  spec.width = shots.Integer("width", spec.width);
  spec.height = shots.Integer("height", spec.height);
  if (spec.width < 16 || spec.width > 1280) shots.Fail("width", "must be in [16, 1280] px");
  if (spec.height < 16 || spec.height > 960) shots.Fail("height", "must be in [16, 960] px");
  shots.Finish();
  return spec;
}

// The `video` section. The encoder is looked for now, so that a run that cannot make its
// video fails before it starts.
VideoSpec LoadVideo(YamlMap& video, double control_rate_hz) {
  VideoSpec spec;
  spec.enabled = video.Boolean("enabled", true);
  spec.fps = video.PositiveNumber("fps", spec.fps);
  if (spec.fps > control_rate_hz) {
    video.Fail("fps", fmt::format("{} frames/s is above the control rate ({} Hz): frames are "
                                  "taken at control ticks",
                                  spec.fps, control_rate_hz));
  }
  if (spec.fps > 240.0) video.Fail("fps", "must be at most 240 frames/s");
  if (video.Has("cameras")) spec.cameras = LoadCameraNames(video, "cameras");
  if (video.Has("size")) {
    const std::vector<double> size = video.Numbers("size", 2);
    if (size.size() != 2 || size[0] != std::floor(size[0]) || size[1] != std::floor(size[1]))
      video.Fail("size", "expected [width, height] in whole pixels, e.g. [640, 480]");
    spec.width = static_cast<int>(size[0]);
    spec.height = static_cast<int>(size[1]);
  }
  if (spec.width < 16 || spec.width > 1280) video.Fail("size", "width must be in [16, 1280] px");
  if (spec.height < 16 || spec.height > 960) video.Fail("size", "height must be in [16, 960] px");
  if (spec.width % 2 != 0 || spec.height % 2 != 0) {
    video.Fail("size", fmt::format("{}x{}: H.264 (yuv420p) needs an even width and height",
                                   spec.width, spec.height));
  }
  spec.overlay = video.Boolean("overlay", spec.overlay);
  spec.crf = video.Integer("crf", spec.crf);
  spec.multisamples = video.Integer("multisamples", spec.multisamples);
  if (spec.multisamples < 0 || spec.multisamples > 16)
    video.Fail("multisamples", "must be in [0, 16] samples per pixel");
  if (spec.crf < 0 || spec.crf > 51) video.Fail("crf", "must be in [0, 51] (x264's scale)");
  video.Finish();
  if (spec.enabled) {
    try {
      RequireVideoEncoder();
    } catch (const std::runtime_error& error) {
      video.Fail("", error.what());
    }
  }
  return spec;
}

// The `controllers` list; without one, an fkm_monitor with its defaults.
std::vector<ControllerSpec> LoadControllers(YamlMap& file, const std::string& scenario_path) {
  std::vector<ControllerSpec> controllers;
  if (!file.Has("controllers")) {
    file.Allow("controllers");
    controllers.push_back({false, "fkm_monitor", "", YAML::Node(YAML::NodeType::Map),
                           YAML::Node(YAML::NodeType::Map), "controllers"});
    return controllers;
  }
  const YAML::Node list = file.Raw("controllers");
  if (!list.IsSequence() || list.size() == 0) {
    file.Fail("controllers", "expected a list of controllers, e.g. [{builtin: fkm_monitor}]");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    ControllerSpec spec;
    spec.where = fmt::format("controllers[{}]", i);  // 0-based, as sweeps and --set name it
    spec.entry = list[i];
    YamlMap entry(list[i], file.path(), spec.where);
    if (entry.Has("builtin") == entry.Has("plugin")) {
      entry.Fail("", "give exactly one of `builtin: NAME` and `plugin: PATH` (a shared library)");
    }
    spec.is_plugin = entry.Has("plugin");
    if (spec.is_plugin) {
      spec.name = entry.String("plugin");
      spec.path = Resolve(scenario_path, spec.name);
      entry.Allow("builtin");
    } else {
      spec.name = entry.String("builtin");
      entry.Allow("plugin");
    }
    spec.params = YAML::Node(YAML::NodeType::Map);
    if (entry.Has("params")) {
      spec.params = entry.Raw("params");
      if (!spec.params.IsMap())
        entry.Fail("params", "expected a mapping of the controller's parameters");
    } else {
      entry.Allow("params");
    }
    entry.Finish();
    controllers.push_back(std::move(spec));
  }
  return controllers;
}

// The first time the master cannot follow the hand (checked every 5 ms), if any.
std::optional<std::string> UnreachablePart(const kin::HandTrajectory& hand,
                                           const kin::MasterGeometry& geometry, double duration_s) {
  const long samples = static_cast<long>(std::ceil(duration_s / 0.005));
  for (long i = 0; i <= samples; ++i) {
    const double t = std::min(duration_s, 0.005 * static_cast<double>(i));
    const kin::IkmResult ik = kin::InverseKinematics(geometry, hand.At(t).toRotationMatrix());
    if (ik.status != kin::SolveStatus::kOk) {
      return fmt::format(
          "the master cannot follow the hand at t = {:.3f} s (leg {} cannot reach the pose)", t,
          kin::LegName(ik.failed_leg));
    }
  }
  return std::nullopt;
}

}  // namespace

Scenario LoadScenarioFile(const std::string& path) {
  return LoadScenarioYaml(LoadYamlFile(path), path);
}

std::string SetKeyPath(YAML::Node document, const std::string& path, const YAML::Node& value) {
  const std::vector<PathStep> steps = ParsePath(path);
  if (steps.empty()) return "not a key path (names joined by '.', a list element as name[i])";
  YAML::Node node;
  node.reset(document);
  std::string walked;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PathStep& step = steps[i];
    const bool last = i + 1 == steps.size();
    if (node.IsSequence()) return fmt::format("{} is a list: name an entry, {}[i]", walked, walked);
    if (!node.IsMap() && !node.IsNull()) return fmt::format("{} is a value, not a mapping", walked);
    walked += (walked.empty() ? "" : ".") + step.name;
    if (step.index < 0) {
      if (last) {
        node[step.name] = Unmarked(value);
        return "";
      }
      if (!node[step.name]) node[step.name] = YAML::Node(YAML::NodeType::Map);
      YAML::Node child = node[step.name];
      node.reset(child);
      continue;
    }
    YAML::Node list = node[step.name];
    if (!list || !list.IsSequence()) return fmt::format("{} is not a list in the scenario", walked);
    if (step.index >= static_cast<int>(list.size()))
      return fmt::format("{} has {} entries: no [{}]", walked, list.size(), step.index);
    walked += fmt::format("[{}]", step.index);
    if (last) {
      list[static_cast<std::size_t>(step.index)] = Unmarked(value);
      return "";
    }
    YAML::Node child = list[static_cast<std::size_t>(step.index)];
    node.reset(child);
  }
  return "";
}

Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& settings) {
  if (settings.empty()) return LoadScenarioFile(path);
  YAML::Node document = LoadYamlFile(path);  // parsed afresh: its own lines kept for errors
  for (const std::string& setting : settings) {
    const std::size_t equals = setting.find('=');
    if (equals == std::string::npos || equals == 0)
      throw InputError(
          fmt::format("--set {}: expected KEY=VALUE, e.g. tissue.stiffness_N_per_m=2000", setting));
    const std::string key = setting.substr(0, equals);
    if (equals + 1 == setting.size())
      throw InputError(
          fmt::format("--set {}: no value after '=' (write [] or {{}} for empty)", setting));
    YAML::Node value;
    try {
      value = YAML::Load(setting.substr(equals + 1));
    } catch (const YAML::Exception& error) {
      throw InputError(fmt::format("--set {}: the value is not YAML: {}", setting, error.msg));
    }
    const std::string problem = SetKeyPath(document, key, value);
    if (!problem.empty()) throw InputError(fmt::format("--set {}: {}", setting, problem));
  }
  Scenario scenario = LoadScenarioYaml(document, path);
  scenario.settings = settings;
  return scenario;
}

Scenario LoadScenarioYaml(const YAML::Node& document, const std::string& path) {
  YamlMap file(document, path, "");
  Scenario s;
  s.source = path;
  s.document = file.node();
  s.name = file.String("name", fs::path(path).stem().string());
  s.duration_s = file.PositiveNumber("duration_s");
  if (s.duration_s > 24 * 3600.0) file.Fail("duration_s", "more than a day of simulated time");
  s.physics_timestep_s = file.Number("physics_timestep_s", s.physics_timestep_s);
  if (!(s.physics_timestep_s >= 1e-6 && s.physics_timestep_s <= 0.01)) {
    file.Fail("physics_timestep_s",
              fmt::format("must be in [1e-6, 0.01] s, got {}", s.physics_timestep_s));
  }
  s.control_rate_hz = file.Number("control_rate_hz", s.control_rate_hz);
  if (!(s.control_rate_hz > 0.0) || 1.0 / s.control_rate_hz < s.physics_timestep_s * (1.0 - 1e-9)) {
    file.Fail("control_rate_hz",
              fmt::format("must be positive and at most 1 / physics_timestep_s = {} Hz",
                          1.0 / s.physics_timestep_s));
  }
  if (s.duration_s < 1.0 / s.control_rate_hz) {
    file.Fail("duration_s", fmt::format("{} s is shorter than one control tick ({} s)",
                                        s.duration_s, 1.0 / s.control_rate_hz));
  }
  if (file.Has("geometry")) {
    s.geometry_path = RequireExistingFile(file, "geometry", path);
    s.geometry = LoadMasterGeometry(s.geometry_path);
  }
  if (file.Has("device")) {
    if (file.Has("model"))
      file.Fail("model", "give a `model` file or a `device` section, not both");
    YamlMap device = file.Map("device");
    s.device = LoadDevice(device, path, s.geometry);
  } else {
    s.model_path = RequireExistingFile(file, "model", path);
  }
  YamlMap hand = file.Map("hand");
  s.hand_slider_m = LoadProfile(hand, "slider_m");
  s.hand_trigger_rad = LoadProfile(hand, "trigger_rad");
  if (hand.Has("release_s")) {
    s.hand_release_s = hand.Number("release_s");
    if (!(s.hand_release_s >= 0.0 && s.hand_release_s <= s.duration_s))
      hand.Fail("release_s", "the time the hand lets go must be within [0, duration_s]");
  }
  s.hand = LoadHand(hand, s.duration_s, path, s.hand_description, s.random_hand);
  if (const auto problem = UnreachablePart(s.hand, s.geometry, s.duration_s))
    file.Fail("hand", *problem);

  for (const char* moved : {"methods", "classic_tracking", "teleop"}) {
    if (file.Has(moved)) {
      file.Fail(moved,
                "is now a controller's parameter: list the controller under `controllers:`, e.g. "
                "`controllers: [{builtin: fkm_monitor, params: {methods: [classic, serial]}}]` "
                "(see sim/scenarios/default.yaml and teleop_default.yaml)");
    }
  }
  s.controllers = LoadControllers(file, path);
  s.log_solve_time = file.Boolean("log_solve_time", s.log_solve_time);
  if (file.Has("tissue")) {
    YamlMap tissue = file.Map("tissue");
    s.tissue.enabled = true;
    s.tissue.stiffness_N_per_m = tissue.Number("stiffness_N_per_m", s.tissue.stiffness_N_per_m);
    if (!(s.tissue.stiffness_N_per_m > 0.0 && s.tissue.stiffness_N_per_m <= 1e6))
      tissue.Fail("stiffness_N_per_m", "must be a positive number of N/m, at most 1e6");
    s.tissue.damping_Ns_per_m = tissue.Number("damping_Ns_per_m", s.tissue.damping_Ns_per_m);
    if (!(s.tissue.damping_Ns_per_m >= 0.0 && s.tissue.damping_Ns_per_m <= 1e4))
      tissue.Fail("damping_Ns_per_m", "must be a non-negative number of N s/m, at most 1e4");
    tissue.Finish();
  }
  if (file.Has("snapshots")) {
    YamlMap shots = file.Map("snapshots");
    s.snapshots = LoadSnapshots(shots, s.duration_s);
  }
  if (file.Has("video")) {
    YamlMap video = file.Map("video");
    s.video = LoadVideo(video, s.control_rate_hz);
  }
  if (file.Has("sensors")) {
    YamlMap sensors = file.Map("sensors");
    s.sensors = LoadSensors(sensors);
    s.sensors_enabled = true;
  }
  if (file.Has("calibration")) {
    if (!s.sensors_enabled) file.Fail("calibration", "calibrates sensors: add a `sensors` section");
    YamlMap calibration = file.Map("calibration");
    s.calibration = LoadCalibration(calibration);
    if (calibration.Has("identification")) {
      YamlMap identification = calibration.Map("identification");
      // The procedure moves the free platform, also on a pinned device: the pin is set after
      // it, for the experiment (on a phi = 0 bench the redundancy procedure leaves a bias).
      s.identification = LoadIdentification(identification);
    }
  }
  if (s.sensors_enabled && !s.calibration.enabled) {
    for (const kin::JointSensorSpec& joint : s.sensors.joints) {
      if (joint.residual_offset_rad != 0.0 || joint.residual_offset_std_rad != 0.0) {
        file.Fail("sensors",
                  "residual_offset is what a calibration leaves: add a `calibration` section "
                  "(or give the sensor a `bias`)");
      }
    }
  }
  s.output_dir = file.String("output", "out/" + s.name);
  file.Finish();
  return s;
}

Scenario WithSeed(const Scenario& scenario, std::uint32_t seed) {
  Scenario s = scenario;
  if (s.random_hand.enabled) {
    s.random_hand.seed = seed;
    s.hand = RandomHand(s.random_hand, s.duration_s);
    s.hand_description = RandomHandDescription(s.random_hand);
    if (const auto problem = UnreachablePart(s.hand, s.geometry, s.duration_s)) {
      throw InputError(fmt::format("{}: hand with seed {}: {}", s.source, seed, *problem));
    }
  }
  s.sensors.seed = seed;
  s.device.seed = seed;
  return s;
}

}  // namespace spmtwin::io
