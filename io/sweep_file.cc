#include "io/sweep_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "io/build_info.h"
#include "io/input_error.h"
#include "io/yaml_fields.h"
#include "io/yaml_key_path.h"

namespace spmtwin::io {
namespace {

namespace fs = std::filesystem;

std::string Text(const YAML::Node& value) {
  YAML::Emitter out;
  out << YAML::Flow << value;
  return out.c_str();
}

std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void LoadGrid(YamlMap& grid, SweepSpec& sweep) {
  std::vector<std::vector<YAML::Node>> lists;
  for (const auto& entry : grid.node()) {
    const std::string key = entry.first.as<std::string>();
    const YAML::Node values = grid.Raw(key);
    if (!values.IsSequence() || values.size() == 0)
      grid.Fail(key, "expected a list of the values to sweep, e.g. [1024, 4096, 16384]");
    sweep.keys.push_back(key);
    lists.emplace_back(values.begin(), values.end());
  }
  if (sweep.keys.empty()) grid.Fail("", "an empty grid: name at least one key and its values");
  // Every combination, the last key varying fastest.
  long total = 1;
  for (const auto& list : lists) {
    total *= static_cast<long>(list.size());
    if (total > 100000000L) grid.Fail("", "more than 1e8 points");
  }
  std::vector<std::size_t> at(lists.size(), 0);
  for (long p = 0; p < total; ++p) {
    SweepPoint point;
    for (std::size_t k = 0; k < lists.size(); ++k) point.values.push_back(lists[k][at[k]]);
    sweep.points.push_back(point);
    for (std::size_t k = lists.size(); k-- > 0;) {
      if (++at[k] < lists[k].size()) break;
      at[k] = 0;
    }
  }
}

// How a random sweep draws one key: uniform, log-uniform or a uniform integer in [lo, hi].
struct Draw {
  enum Kind { kUniform, kLogUniform, kInteger } kind;
  double lo, hi;
};

// One key's entry of `random.keys`: exactly one of uniform, log_uniform and integer.
Draw LoadDraw(YamlMap& spec) {
  Draw draw{Draw::kUniform, 0.0, 0.0};
  int given = 0;
  for (const auto& [name, kind] :
       {std::pair{"uniform", Draw::kUniform}, std::pair{"log_uniform", Draw::kLogUniform},
        std::pair{"integer", Draw::kInteger}}) {
    if (!spec.Has(name)) {
      spec.Allow(name);
      continue;
    }
    ++given;
    const std::vector<double> bounds = spec.Numbers(name, 2);
    if (bounds.size() != 2 || !(bounds[0] < bounds[1]))
      spec.Fail(name, "expected [lower, upper] with lower < upper");
    if (kind == Draw::kLogUniform && !(bounds[0] > 0.0))
      spec.Fail(name, "log_uniform needs bounds above 0");
    draw = {kind, bounds[0], bounds[1]};
  }
  spec.Finish();
  if (given != 1)
    spec.Fail("",
              "give exactly one of uniform: [lo, hi], log_uniform: [lo, hi], integer: [lo, hi]");
  return draw;
}

void LoadRandom(YamlMap& random, SweepSpec& sweep) {
  const int count = random.Integer("points", kin::Range::Closed(1, 1e6));
  const std::uint32_t seed = random.Seed("seed", 1);
  YamlMap keys = random.Map("keys");
  std::vector<Draw> draws;
  for (const auto& entry : keys.node()) {
    const std::string key = entry.first.as<std::string>();
    YamlMap spec = keys.Map(key);
    draws.push_back(LoadDraw(spec));
    sweep.keys.push_back(key);
  }
  keys.Finish(sweep.keys);
  if (sweep.keys.empty()) keys.Fail("", "name at least one key and how to draw it");
  random.Finish();
  std::mt19937_64 rng(0x853c49e6748fea9bULL ^ static_cast<std::uint64_t>(seed));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int p = 0; p < count; ++p) {
    SweepPoint point;
    for (const Draw& d : draws) {
      const double u = unit(rng);
      double value = d.lo + u * (d.hi - d.lo);
      if (d.kind == Draw::kLogUniform)
        value = std::exp(std::log(d.lo) + u * (std::log(d.hi) - std::log(d.lo)));
      if (d.kind == Draw::kInteger) value = std::floor(d.lo + u * (d.hi - d.lo + 1.0));
      point.values.push_back(YAML::Node(d.kind == Draw::kInteger ? fmt::format("{:.0f}", value)
                                                                 : fmt::format("{:.10g}", value)));
    }
    sweep.points.push_back(point);
  }
}

// `seeds: N`, or `seeds: {first, count, hold_device}`.
void LoadSeeds(YamlMap& file, SweepSpec& sweep) {
  constexpr kin::Range kSeedCount = kin::Range::Closed(1, 100000);
  if (file.Has("seeds") && file.Raw("seeds").IsMap()) {
    YamlMap seeds = file.Map("seeds");
    sweep.first_seed = seeds.Seed("first", 1);
    sweep.seeds = seeds.Integer("count", kSeedCount);
    sweep.hold_device = seeds.Boolean("hold_device", false);
    seeds.Finish();
  } else {
    sweep.seeds = file.Integer("seeds", kSeedCount, 1);
  }
}

// `set`: keys given one value for every point.
void LoadFixed(YamlMap& set, SweepSpec& sweep) {
  for (const auto& entry : set.node()) {
    const std::string key = entry.first.as<std::string>();
    if (!entry.second.IsDefined() || entry.second.IsNull())
      set.Fail(key, "expected the value every point gets (a number, a word or a list)");
    sweep.fixed.emplace_back(key, entry.second);
  }
  if (sweep.fixed.empty())
    set.Fail("", "an empty `set`: name a key and its value, or leave it out");
  std::vector<std::string> fixed_keys;
  for (const auto& fixed : sweep.fixed) fixed_keys.push_back(fixed.first);
  set.Finish(fixed_keys);
}

// Point `p`'s scenario is refused: the error at the swept (or set) key the scenario's error
// names, else at the section.
[[noreturn]] void FailPoint(YamlMap& file, const std::string& section, const SweepSpec& sweep,
                            std::size_t p, const std::string& scenario_error) {
  YamlMap keys_map = file.Map(section);
  std::string values;
  for (std::size_t k = 0; k < sweep.keys.size(); ++k)
    values += fmt::format("{}{} = {}", k == 0 ? "" : ", ", sweep.keys[k], sweep.points[p].text[k]);
  const std::string what =
      fmt::format("point {} ({}): the scenario refuses it: {}", p, values, scenario_error);
  for (const std::string& key : sweep.keys) {
    if (scenario_error.find(key) != std::string::npos) {
      if (section == "grid") keys_map.Fail(key, what);
      keys_map.Map("keys").Fail(key, what);
    }
  }
  for (const auto& fixed : sweep.fixed) {
    if (scenario_error.find(fixed.first) != std::string::npos)
      file.Map("set").Fail(fixed.first, what);
  }
  keys_map.Fail("", what);
}

// Every point's scenario, read by the strict reader before anything runs.
void CheckPointScenarios(YamlMap& file, const std::string& section, const SweepSpec& sweep) {
  const YAML::Node document = LoadYamlFile(sweep.scenario_path);
  YamlMap keys_map = file.Map(section);
  YAML::Node fixed_document = YAML::Clone(document);
  for (const auto& [key, value] : sweep.fixed) {
    const std::string problem = SetKeyPath(fixed_document, key, value);
    if (!problem.empty()) file.Map("set").Fail(key, problem);
  }
  for (std::size_t p = 0; p < sweep.points.size(); ++p) {
    YAML::Node point_document = YAML::Clone(fixed_document);
    for (std::size_t k = 0; k < sweep.keys.size(); ++k) {
      const std::string problem =
          SetKeyPath(point_document, sweep.keys[k], sweep.points[p].values[k]);
      if (!problem.empty()) {
        if (section == "grid") keys_map.Fail(sweep.keys[k], problem);
        keys_map.Map("keys").Fail(sweep.keys[k], problem);
      }
    }
    try {
      LoadScenarioYaml(point_document, sweep.scenario_path);
    } catch (const InputError& scenario_error) {
      FailPoint(file, section, sweep, p, scenario_error.what());
    }
  }
}

// Everything that decides the runs, as text (its digest is the sweep's id).
std::string Identity(const SweepSpec& sweep) {
  std::string identity = ReadWhole(sweep.scenario_path);
  identity += fmt::format("\nseeds {} {}\n", sweep.first_seed, sweep.seeds);
  if (sweep.hold_device) identity += "hold_device\n";  // absent before: old ids unchanged
  for (const auto& [key, value] : sweep.fixed) identity += "set " + key + " " + Text(value) + "\n";
  for (const std::string& key : sweep.keys) identity += key + "\n";
  for (const SweepPoint& point : sweep.points) {
    for (const std::string& t : point.text) identity += t + "\t";
    identity += "\n";
  }
  return identity;
}

}  // namespace

SweepSpec LoadSweepFile(const std::string& path, bool allow_large) {
  YamlMap file(LoadYamlFile(path), path, "");
  SweepSpec sweep;
  sweep.source = path;
  sweep.name = file.String("name", fs::path(path).stem().string());
  const std::string scenario = file.String("scenario");
  sweep.scenario_path = (fs::path(path).parent_path() / scenario).lexically_normal().string();
  std::error_code error;
  if (!fs::is_regular_file(sweep.scenario_path, error))
    file.Fail("scenario", fmt::format("no such file: {}", sweep.scenario_path));
  LoadSeeds(file, sweep);
  if (file.Has("set")) {
    YamlMap set = file.Map("set");
    LoadFixed(set, sweep);
  }
  if (file.Has("grid") == file.Has("random"))
    file.Fail("", "give a `grid` or a `random` section (one of them)");
  const std::string section = file.Has("grid") ? "grid" : "random";
  if (file.Has("grid")) {
    YamlMap grid = file.Map("grid");
    LoadGrid(grid, sweep);
    grid.Finish(sweep.keys);
  } else {
    YamlMap random = file.Map("random");
    LoadRandom(random, sweep);
  }
  file.Finish();
  if (sweep.runs() > kMaxSweepRunsWithoutAllowLarge && !allow_large) {
    file.Fail(section,
              fmt::format(
                  "{} runs ({} points x {} seeds): more than {}; pass --allow-large to run them",
                  sweep.runs(), sweep.points.size(), sweep.seeds, kMaxSweepRunsWithoutAllowLarge));
  }
  for (SweepPoint& point : sweep.points) {
    for (const YAML::Node& v : point.values) point.text.push_back(Text(v));
  }
  CheckPointScenarios(file, section, sweep);
  sweep.id = Fnv1a64(Identity(sweep));
  return sweep;
}

Scenario PointScenario(const SweepSpec& sweep, std::size_t p) {
  YAML::Node document = YAML::Clone(LoadYamlFile(sweep.scenario_path));
  for (const auto& [key, value] : sweep.fixed) SetKeyPath(document, key, value);
  for (std::size_t k = 0; k < sweep.keys.size(); ++k)
    SetKeyPath(document, sweep.keys[k], sweep.points[p].values[k]);
  return LoadScenarioYaml(document, sweep.scenario_path);
}

std::vector<SweepRun> SweepRuns(const SweepSpec& sweep) {
  std::vector<SweepRun> runs;
  for (std::size_t p = 0; p < sweep.points.size(); ++p) {
    for (int s = 0; s < sweep.seeds; ++s) {
      const std::uint32_t seed = sweep.first_seed + static_cast<std::uint32_t>(s);
      runs.push_back({p, seed, fmt::format("p{:04d}_s{}", p, seed)});
    }
  }
  return runs;
}

}  // namespace spmtwin::io
