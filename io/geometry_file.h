// The master's geometry file (YAML, e.g. models/master_default.yaml): every parameter of
// docs/CONVENTIONS.md, angles as `<name>_deg` or `<name>_rad`, lengths in metres.
#pragma once

#include <string>

#include "src/master/master_geometry.h"

namespace spmtwin::io {

// Reads and validates a geometry file. Throws InputError naming the file, line and field
// for a missing or unknown key, a wrong type, an out-of-range value, or a device that
// cannot assemble at home.
kin::MasterGeometry LoadMasterGeometry(const std::string& path);

// The geometry from `path`, or the default device when `path` is empty.
kin::MasterGeometry MasterGeometryOrDefault(const std::string& path);

}  // namespace spmtwin::io
