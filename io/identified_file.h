// An identified geometry (spmtwin calibrate's output): the geometry file's keys (the nominal
// device) and an `identified` section with what the identification found: each sensed
// joint's zero offset, encoder harmonic and play, the legs' angle errors, and the report
// (every parameter's value, std and observability, their correlations, the fit). Every
// command that takes --geometry reads it as a geometry file; `spmtwin fkm` also corrects its
// input readings with it and reads them through the identified legs.
#pragma once

#include <string>

#include "src/calibration/identification.h"
#include "src/core/joint_angles.h"
#include "src/master/as_built.h"
#include "src/master/master_geometry.h"

namespace spmtwin::io {

struct IdentifiedCalibration {
  bool present = false;             // the file has an `identified` section
  kin::JointCorrection correction;  // offsets, encoder harmonics, plays (kin::ReadingCorrector)
  kin::AsBuiltErrors leg_errors;
};

// The largest values an identified file may hold (rad): beyond them it is no calibration of
// this device. The reader refuses them; the writer's caller checks with IdentifiedValueProblem.
inline constexpr double kMaxIdentifiedOffsetRad = 0.5;
inline constexpr double kMaxIdentifiedHarmonicRad = 0.1;  // |(cos, sin)|
inline constexpr double kMaxIdentifiedPlayRad = 0.1;

// The first value of `result` beyond those limits, as "offset_t2B = 0.7 rad ...", or "".
std::string IdentifiedValueProblem(const kin::IdentificationResult& result);

// The `identified` section of a geometry file (none: present = false). Throws InputError
// naming file, line and key for a malformed section.
IdentifiedCalibration LoadIdentifiedCalibration(const std::string& path);

// The device an identified file describes: `nominal` with its leg errors (the nominal device
// itself when it has none). Throws InputError naming `path` and the key when those errors
// make no device.
kin::AsBuiltDevice IdentifiedDevice(const kin::MasterGeometry& nominal,
                                    const IdentifiedCalibration& calibration,
                                    const std::string& path);

// The identified-geometry YAML for `result` around `nominal`, with `source` (what it was
// identified from) in its header.
std::string IdentifiedGeometryYaml(const kin::MasterGeometryParams& nominal,
                                   const kin::IdentificationResult& result,
                                   const std::string& source);

}  // namespace spmtwin::io
