// What calibration leaves on each sensed joint's reading, as the fused model's prior
// (FusedCalibrationPrior, src/fkm/fused_fkm.h): the fused covariance then carries the errors of
// the device's calibration as well as the readings' noise (issue 23: honest uncertainty).
#pragma once

#include "src/calibration/identification.h"
#include "src/fkm/fused_fkm.h"
#include "src/master/master_geometry.h"
#include "src/sensors/sensor_model.h"

namespace spmtwin::kin {

// After the one-pose zeroing (`calibration` at its reference pose, through `geometry`): each
// joint's residual offset (its std), its encoder harmonic (a random phase: A^2 / 2 on each
// coefficient, zeroed at the joint's reference angle), its play (not corrected: the play at the
// fixture and the push's half play, b^2 / 3) and the fixture's rotation (its std per axis).
// After an identification (`identified`, not null), each parameter it solved (observable or
// from the prior) replaces its prior: an offset and a harmonic's coefficients by their stds
// (not zeroed), with their correlations across joints and with the legs' angle errors it
// solved (each stepped by its std on the identified device, its share taken through the
// readings' change at every answer), a play by the corrected play's (std / 2)^2. The fixture's
// rotation is in the offsets the zeroing set: a solved offset no longer carries it (either
// procedure: the redundancy's closure over many poses fixes the offsets as the jig does, and
// their covariance carries what is left), and an answer that reads no other gets none of it.
// Throws GeometryError when an identified leg error, stepped by its std, makes no device.
FusedCalibrationPrior CalibrationPriorOf(const MasterSensorSpec& sensors,
                                         const BenchCalibration& calibration,
                                         const MasterGeometry& geometry,
                                         const IdentificationResult* identified);

}  // namespace spmtwin::kin
