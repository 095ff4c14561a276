// The as-built device file (YAML, e.g. models/as_built/example.yaml): the errors of
// manufacture and assembly of one master, leg by leg, added to the nominal geometry the
// solvers assume. Angles as `<name>_deg` or `<name>_rad`, lengths in metres.
#pragma once

#include <string>

#include "io/yaml_fields.h"
#include "src/master/as_built.h"

namespace spmtwin::io {

// Limits of what an as-built file may give: errors of manufacture, not another device.
inline constexpr double kMaxAsBuiltAngleErrorDeg = 5.0;
inline constexpr double kMaxAxisOffsetM = 0.002;
inline constexpr double kMaxLegALengthErrorM = 0.005;

// Reads an as-built file. Throws InputError naming the file, line and key for an unknown
// key, a missing or non-numeric value, an error beyond the limits above, or a device that
// cannot be assembled at home.
kin::AsBuiltDevice LoadAsBuiltDevice(const std::string& path, const kin::MasterGeometry& nominal);

// The parts of it a device file shares (io/device_file.h). The `legs` section's errors, every
// key checked as above:
kin::AsBuiltErrors LoadAsBuiltLegs(YamlMap& legs);
// the device of `errors` on `nominal`, a leg that cannot be built failing at its key in `legs`;
kin::AsBuiltDevice AssembleAsBuilt(const kin::MasterGeometry& nominal,
                                   const kin::AsBuiltErrors& errors, YamlMap& legs);
// and `errors` as a `legs` section's lines (its keys, not `legs:` itself), indented by
// `indent` spaces, every value in rad or m with 17 significant digits: read back, the same.
std::string AsBuiltLegsYaml(const kin::AsBuiltErrors& errors, int indent);

}  // namespace spmtwin::io
