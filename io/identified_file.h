// An identified geometry (spmtwin calibrate's output): the geometry file's keys (the nominal
// device) and an `identified` section with what the identification found: each sensed
// joint's zero offset, the legs' angle errors, and the report (every parameter's value, std
// and observability, their correlations, the fit). Every command that takes --geometry
// reads it as a geometry file; `spmtwin fkm` also takes the offsets off its input readings.
#pragma once

#include <string>

#include "src/calibration/identification.h"
#include "src/core/joint_angles.h"
#include "src/master/as_built.h"
#include "src/master/master_geometry.h"

namespace spmtwin::io {

struct IdentifiedCalibration {
  bool present = false;             // the file has an `identified` section
  kin::JointCorrection correction;  // offsets and encoder harmonics (AngleOf: the angle read)
  kin::AsBuiltErrors leg_errors;
};

// The `identified` section of a geometry file (none: present = false). Throws InputError
// naming file, line and key for a malformed section.
IdentifiedCalibration LoadIdentifiedCalibration(const std::string& path);

// The identified-geometry YAML for `result` around `nominal`, with `source` (what it was
// identified from) in its header.
std::string IdentifiedGeometryYaml(const kin::MasterGeometryParams& nominal,
                                   const kin::IdentificationResult& result,
                                   const std::string& source);

}  // namespace spmtwin::io
