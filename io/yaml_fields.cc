#include "io/yaml_fields.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/depthguard.h>

#include "io/input_error.h"
#include "io/number_text.h"
#include "io/stop_request.h"
#include "io/utf8.h"
#include "src/core/units.h"

namespace spmtwin::io {

namespace {

// Nesting deeper than this is no scenario of ours, and is refused before it costs stack.
constexpr int kMaxDepth = 32;

// What yaml-cpp lets through: a key given twice in a mapping (it keeps the first silently),
// text that is not UTF-8, nesting deeper than kMaxDepth, and a document that expands (through
// its aliases) to more than kMaxYamlNodes nodes: each alias is counted where it is used, so a
// few lines of nested aliases cannot make a reader walk billions of nodes.
void CheckTree(const YAML::Node& node, const std::string& path, int depth, std::size_t& visited) {
  const YAML::Mark mark = node.Mark();
  const auto fail = [&](const YAML::Mark& at, const std::string& what) {
    throw InputError(
        Located(path, at.is_null() ? 0 : at.line + 1, at.is_null() ? 0 : at.column + 1, what));
  };
  if (++visited > kMaxYamlNodes) {
    fail(mark, fmt::format("the document expands to more than {} nodes (with its aliases "
                           "expanded): no scenario of spmtwin's is that large",
                           kMaxYamlNodes));
  }
  if (visited % 4096 == 0 && StopRequested())
    throw Interrupted(fmt::format("interrupted by {} while reading {}", StopSignalName(), path));
  if (depth > kMaxDepth) fail(mark, fmt::format("nested deeper than {} levels", kMaxDepth));
  if (node.IsScalar()) {
    if (!IsValidUtf8(node.Scalar())) fail(mark, "text that is not UTF-8");
  } else if (node.IsSequence()) {
    for (const YAML::Node& item : node) CheckTree(item, path, depth + 1, visited);
  } else if (node.IsMap()) {
    std::map<std::string, int> lines;
    for (const auto& entry : node) {
      const YAML::Node& key = entry.first;
      if (!key.IsScalar()) fail(key.Mark(), "a key must be a plain name");
      CheckTree(key, path, depth + 1, visited);
      const auto [first, inserted] = lines.emplace(key.Scalar(), key.Mark().line + 1);
      if (!inserted) {
        fail(key.Mark(), fmt::format("{}: the key is given twice (first at line {}): remove one",
                                     key.Scalar(), first->second));
      }
      CheckTree(entry.second, path, depth + 1, visited);
    }
  }
}

}  // namespace

YAML::Node LoadYamlFile(const std::string& path) {
  std::error_code fs_error;
  if (std::filesystem::is_directory(path, fs_error))
    throw InputError(Located(path, 0, 0, "is a folder, not a file"));
  if (!std::filesystem::exists(path, fs_error))
    throw InputError(Located(path, 0, 0, "no such file"));
  if (!std::filesystem::is_regular_file(path, fs_error))
    throw InputError(
        Located(path, 0, 0, "is not a regular file (a device, a pipe?): expected YAML"));
  const std::uintmax_t bytes = std::filesystem::file_size(path, fs_error);
  if (!fs_error && bytes > kMaxYamlBytes) {
    throw InputError(Located(path, 0, 0,
                             fmt::format("is {} bytes, more than the {} a YAML input may have "
                                         "(a scenario is a few KB)",
                                         bytes, kMaxYamlBytes)));
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(Located(path, 0, 0, "cannot open the file"));
  } catch (const YAML::DeepRecursion& error) {
    throw InputError(Located(path, error.mark.line + 1, error.mark.column + 1,
                             "not valid YAML: nested too deep for the YAML reader"));
  } catch (const YAML::ParserException& error) {
    throw InputError(
        Located(path, error.mark.line + 1, error.mark.column + 1, "not valid YAML: " + error.msg));
  } catch (const std::exception& error) {  // e.g. a read error of the stream
    throw InputError(Located(path, 0, 0, std::string("cannot read the file: ") + error.what()));
  }
  if (StopRequested())
    throw Interrupted(fmt::format("interrupted by {} while reading {}", StopSignalName(), path));
  std::size_t visited = 0;
  CheckTree(root, path, 0, visited);
  return root;
}

YamlMap::YamlMap(YAML::Node node, std::string path, std::string where)
    : node_(node), path_(std::move(path)), where_(std::move(where)) {
  if (!node_.IsMap()) {
    Fail("", node_.IsNull() ? "is empty, expected a mapping of keys to values"
                            : "expected a mapping of keys to values");
  }
}

std::string YamlMap::Dotted(const std::string& key) const {
  if (where_.empty()) return key;
  if (key.empty()) return where_;
  return where_ + "." + key;
}

void YamlMap::Fail(const std::string& key, const std::string& what) const {
  YAML::Mark mark = node_.Mark();
  if (!key.empty() && node_.IsMap() && node_[key]) mark = node_[key].Mark();
  const std::string name = Dotted(key);
  const std::string message = name.empty() ? what : name + ": " + what;
  throw InputError(Located(path_, mark.is_null() ? 0 : mark.line + 1,
                           mark.is_null() ? 0 : mark.column + 1, message));
}

bool YamlMap::Has(const std::string& key) const {
  known_.insert(key);  // a key asked about is one this mapping understands
  return static_cast<bool>(node_[key]);
}

YAML::Node YamlMap::Get(const std::string& key) {
  known_.insert(key);
  YAML::Node value = node_[key];
  if (!value) Fail("", fmt::format("missing key '{}'", key));
  return value;
}

std::optional<double> NumberOf(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  return ParseNumber(node.Scalar());
}

std::optional<long long> IntegerOf(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  return ParseInteger(node.Scalar());
}

double YamlMap::Number(const std::string& key) {
  const YAML::Node value = Get(key);
  const std::optional<double> number = NumberOf(value);
  if (!number) {
    Fail(key, fmt::format("expected a finite number (sign, digits, point, exponent), got '{}'",
                          value.IsScalar() ? value.Scalar() : "a non-scalar"));
  }
  return *number;
}

int YamlMap::Integer(const std::string& key) {
  const YAML::Node value = Get(key);
  const std::optional<long long> number = IntegerOf(value);
  if (!number || *number < std::numeric_limits<int>::min() ||
      *number > std::numeric_limits<int>::max()) {
    Fail(key, fmt::format("expected an integer, got '{}'",
                          value.IsScalar() ? value.Scalar() : "a non-scalar"));
  }
  return static_cast<int>(*number);
}

bool YamlMap::Boolean(const std::string& key) {
  const YAML::Node value = Get(key);
  bool flag = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, flag)) {
    Fail(key, fmt::format("expected true or false, got '{}'",
                          value.IsScalar() ? value.Scalar() : "a non-scalar"));
  }
  return flag;
}

std::string YamlMap::String(const std::string& key) {
  const YAML::Node value = Get(key);
  if (!value.IsScalar()) Fail(key, "expected a string");
  return value.Scalar();
}

std::vector<double> YamlMap::Numbers(const std::string& key, std::size_t min_size) {
  const YAML::Node value = Get(key);
  if (!value.IsSequence()) Fail(key, "expected a list of numbers, e.g. [1, 2, 3]");
  std::vector<double> numbers;
  for (const YAML::Node& item : value) {
    const std::optional<double> number = NumberOf(item);
    if (!number) Fail(key, fmt::format("item {} is not a finite number", numbers.size() + 1));
    numbers.push_back(*number);
  }
  if (numbers.size() < min_size) {
    Fail(key, fmt::format("expected at least {} numbers, got {}", min_size, numbers.size()));
  }
  return numbers;
}

bool YamlMap::HasAngle(const std::string& name) const {
  return Has(name + "_deg") || Has(name + "_rad");
}

std::string YamlMap::AngleKey(const std::string& name) const {
  if (Has(name + "_deg")) return name + "_deg";
  return Has(name + "_rad") ? name + "_rad" : "";
}

double YamlMap::Angle(const std::string& name) {
  known_.insert(name + "_deg");
  known_.insert(name + "_rad");
  const bool in_deg = Has(name + "_deg"), in_rad = Has(name + "_rad");
  if (in_deg && in_rad) Fail(name + "_rad", fmt::format("give {0}_deg or {0}_rad, not both", name));
  if (!in_deg && !in_rad) Fail("", fmt::format("missing key '{0}_deg' (or '{0}_rad')", name));
  return in_deg ? Number(name + "_deg") * kin::kDegToRad : Number(name + "_rad");
}

double YamlMap::Angle(const std::string& name, double fallback_rad) {
  if (!HasAngle(name)) {
    known_.insert(name + "_deg");
    known_.insert(name + "_rad");
    return fallback_rad;
  }
  return Angle(name);
}

YamlMap YamlMap::Map(const std::string& key) { return YamlMap(Get(key), path_, Dotted(key)); }

YAML::Node YamlMap::Raw(const std::string& key) { return Get(key); }

double YamlMap::Number(const std::string& key, double fallback) {
  known_.insert(key);
  return Has(key) ? Number(key) : fallback;
}
int YamlMap::Integer(const std::string& key, int fallback) {
  known_.insert(key);
  return Has(key) ? Integer(key) : fallback;
}
bool YamlMap::Boolean(const std::string& key, bool fallback) {
  known_.insert(key);
  return Has(key) ? Boolean(key) : fallback;
}
std::string YamlMap::String(const std::string& key, const std::string& fallback) {
  known_.insert(key);
  return Has(key) ? String(key) : fallback;
}

double YamlMap::Number(const std::string& key, const kin::Range& range, std::string_view unit) {
  const double value = Number(key);
  if (!range.Contains(value)) Fail(key, "must be a number " + range.Describe(unit));
  return value;
}

double YamlMap::Number(const std::string& key, const kin::Range& range, double fallback,
                       std::string_view unit) {
  known_.insert(key);
  return Has(key) ? Number(key, range, unit) : fallback;
}

int YamlMap::Integer(const std::string& key, const kin::Range& range, std::string_view unit) {
  const int value = Integer(key);
  if (!range.Contains(value)) Fail(key, "must be an integer " + range.Describe(unit));
  return value;
}

int YamlMap::Integer(const std::string& key, const kin::Range& range, int fallback,
                     std::string_view unit) {
  known_.insert(key);
  return Has(key) ? Integer(key, range, unit) : fallback;
}

double YamlMap::Angle(const std::string& name, const kin::Range& range_rad) {
  const double value = Angle(name);
  if (range_rad.Contains(value)) return value;
  const std::string key = AngleKey(name);
  if (key == name + "_rad") Fail(key, "must be an angle " + range_rad.Describe("rad"));
  const kin::Range range_deg{range_rad.lo * kin::kRadToDeg, range_rad.hi * kin::kRadToDeg,
                             range_rad.lo_open, range_rad.hi_open};
  Fail(key, "must be an angle " + range_deg.Describe("deg"));
}

double YamlMap::Angle(const std::string& name, const kin::Range& range_rad, double fallback_rad) {
  if (!HasAngle(name)) return Angle(name, fallback_rad);
  return Angle(name, range_rad);
}

std::uint32_t YamlMap::Seed(const std::string& key) {
  return static_cast<std::uint32_t>(Integer(key, kin::Range::NonNegative()));
}

std::uint32_t YamlMap::Seed(const std::string& key, std::uint32_t fallback) {
  known_.insert(key);
  return Has(key) ? Seed(key) : fallback;
}

void YamlMap::Finish(const std::vector<std::string>& also_known) const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (known_.count(key) ||
        std::find(also_known.begin(), also_known.end(), key) != also_known.end()) {
      continue;
    }
    std::vector<std::string> known(known_.begin(), known_.end());
    known.insert(known.end(), also_known.begin(), also_known.end());
    const YAML::Mark mark = entry.first.Mark();
    throw InputError(Located(
        path_, mark.line + 1, mark.column + 1,
        fmt::format("{}: unknown key (known here: {})", Dotted(key), fmt::join(known, ", "))));
  }
}

}  // namespace spmtwin::io
