// Sweep files (YAML): one scenario run over a set of points, each point a value for every
// swept key of the scenario, and each point over seeds. The points are a grid (every
// combination of the keys' value lists) or seeded random draws (each key uniform or
// log-uniform between two bounds). A key is the dotted path of a scenario key
// (`sensors.joints.theta2B.noise_deg`, `controllers[0].params.phi_min_theta_deg`).
// sweeps/*.yaml are examples; docs/sweeps.md.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "io/scenario_file.h"

namespace spmtwin::io {

// Above this many runs (points x seeds) a sweep is refused unless allowed explicitly.
inline constexpr long kMaxSweepRunsWithoutAllowLarge = 10000;

struct SweepPoint {
  std::vector<YAML::Node> values;  // one per key, in the order of SweepSpec::keys
  std::vector<std::string> text;   // the same as text (CSV and JSON cells)
};

struct SweepSpec {
  std::string source;         // the sweep file
  std::string name;           // default: the file's stem
  std::string scenario_path;  // relative to the sweep file
  std::vector<std::string> keys;
  std::vector<SweepPoint> points;
  // `set`: keys given one value (a scalar or a list) for every point (e.g. duration_s),
  // applied before the
  // swept keys; not columns of the result.
  std::vector<std::pair<std::string, YAML::Node>> fixed;
  std::uint32_t first_seed = 1;
  int seeds = 1;  // per point
  // `seeds: {..., hold_device: true}`: each seed draws the trial only (the hand, the
  // readings' noise), the scenario's device held (sim::SeedDraws::kTrial); false: both.
  bool hold_device = false;
  // A digest of everything that decides the runs (the scenario file's bytes, the keys, the
  // points, the seeds): shards of two different sweeps do not merge.
  std::string id;
  long runs() const { return static_cast<long>(points.size()) * seeds; }
};

// Reads a sweep file and checks it whole before any run: every point's scenario is read by
// the strict scenario reader (a key the scenario format does not have, a value of the wrong
// type or out of range: an InputError naming the sweep file, the key and the value). Throws
// InputError for an empty grid or one of more than kMaxSweepRunsWithoutAllowLarge runs
// without `allow_large`.
SweepSpec LoadSweepFile(const std::string& path, bool allow_large);

// The scenario of point `p` (its keys set in the scenario file's YAML), not yet seeded.
Scenario PointScenario(const SweepSpec& sweep, std::size_t p);

// A run of a sweep: its point and seed, and the id it is known by in every file.
struct SweepRun {
  std::size_t point = 0;
  std::uint32_t seed = 0;
  std::string id;  // "p0003_s12": stable for the same sweep file
};
// Every run of the sweep, point by point, seed by seed (run r has index r).
std::vector<SweepRun> SweepRuns(const SweepSpec& sweep);

}  // namespace spmtwin::io
