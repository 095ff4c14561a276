// Strict reading of YAML mappings: every key must be known, every value of the right
// type, and every error names file, line and key. Used by every YAML reader of io/ and, behind
// sim::ControllerParams, by the controllers (sim/runner/yaml_params.h).
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "src/core/range.h"

namespace spmtwin::io {

// The number a scalar node writes, by the one number reader (io/number_text.h: sign, digits,
// point, exponent; no .inf, .nan, hex or spaces), or nothing (a non-scalar too).
std::optional<double> NumberOf(const YAML::Node& node);
std::optional<long long> IntegerOf(const YAML::Node& node);

// The limits of a YAML input (a scenario, a sweep, a geometry file is a few KB; the largest
// in the repository 3.7 KB): its size, and its nodes with every alias expanded where it is
// used.
inline constexpr std::uintmax_t kMaxYamlBytes = 2u << 20;  // 2 MiB
inline constexpr std::size_t kMaxYamlNodes = 1000000;

// Loads a YAML file; throws InputError (with the parser's line) when it cannot, when it is
// not a regular file, or beyond the limits above; Interrupted on SIGINT or SIGTERM.
YAML::Node LoadYamlFile(const std::string& path);

// A mapping whose keys are checked off as they are read; Finish() refuses the rest.
class YamlMap {
 public:
  // `path` is the file, `where` the dotted key path of this mapping ("" at the top).
  YamlMap(YAML::Node node, std::string path, std::string where);

  bool Has(const std::string& key) const;
  // Declares an optional key this mapping understands (read with Raw when present).
  void Allow(const std::string& key) { known_.insert(key); }
  // Typed required values; throw InputError naming the key when missing or ill-typed.
  double Number(const std::string& key);
  int Integer(const std::string& key);
  bool Boolean(const std::string& key);
  std::string String(const std::string& key);
  std::vector<double> Numbers(const std::string& key, std::size_t min_size = 0);
  // An angle given as `<name>_deg` or `<name>_rad` (exactly one of them); in rad.
  double Angle(const std::string& name);
  bool HasAngle(const std::string& name) const;
  YamlMap Map(const std::string& key);
  YAML::Node Raw(const std::string& key);

  // Optional forms: the default when the key is absent.
  double Number(const std::string& key, double fallback);
  int Integer(const std::string& key, int fallback);
  bool Boolean(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  double Angle(const std::string& name, double fallback_rad);

  // Ranged forms: a value in `range`, or an InputError naming the key and the range in `unit`
  // ("hand.segment_s: must be a number in [0.01, 3600] s"); the optional forms return the
  // fallback, unchecked, when the key is absent.
  double Number(const std::string& key, const kin::Range& range, std::string_view unit = "");
  double Number(const std::string& key, const kin::Range& range, double fallback,
                std::string_view unit = "");
  int Integer(const std::string& key, const kin::Range& range, std::string_view unit = "");
  int Integer(const std::string& key, const kin::Range& range, int fallback,
              std::string_view unit = "");
  // An angle (`<name>_deg` or `<name>_rad`) in `range_rad`; the error gives the range in the
  // unit of the key written ("noise_deg: must be an angle in [0, 10] deg").
  double Angle(const std::string& name, const kin::Range& range_rad);
  double Angle(const std::string& name, const kin::Range& range_rad, double fallback_rad);
  // A random generator's seed: an integer >= 0.
  std::uint32_t Seed(const std::string& key);
  std::uint32_t Seed(const std::string& key, std::uint32_t fallback);
  // The key an angle is written with here, `<name>_deg` or `<name>_rad` ("" for neither).
  std::string AngleKey(const std::string& name) const;

  // Throws InputError for the first key that was never asked for (a typo, or an option this
  // version does not know), listing the keys that are accepted.
  void Finish(const std::vector<std::string>& also_known = {}) const;

  // An InputError located at `key` (or at the mapping itself when key is "").
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

  const std::string& path() const { return path_; }
  const std::string& where() const { return where_; }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node Get(const std::string& key);
  std::string Dotted(const std::string& key) const;

  YAML::Node node_;
  std::string path_;
  std::string where_;
  // Keys read or asked for (optional ones too, by Has): the unknown-key hint lists them all.
  mutable std::set<std::string> known_;
};

}  // namespace spmtwin::io
