// What calibration says of each sensed joint's reading, and its inverse applied to the
// readings of a run: a zero offset, an encoder's once-per-revolution harmonic and the play
// between link and sensor (src/sensors/sensor_model.h has the device's side of them).
#pragma once

#include <array>
#include <cstddef>

#include "src/core/joint_angles.h"

namespace spmtwin::kin {

// A joint's reading of its angle theta, when the link last pushed the sensor's shaft in
// direction d (+1 up, -1 down, 0 unknown):
//   shaft   = theta - d b / 2                       (b: the play's full width)
//   reading = shaft + offset + c cos(shaft) + s sin(shaft)
// (an encoder's error A sin(shaft + phase) = A sin(phase) cos + A cos(phase) sin).
struct JointCorrection {
  MasterJointArray offset_rad{}, harmonic_cos_rad{}, harmonic_sin_rad{}, backlash_rad{};
  double ReadingOf(std::size_t joint, double angle_rad, int direction = 0) const;
  // The shaft's angle whose reading this is (the inverse of the offset and harmonic, by
  // fixed point: |c|, |s| << 1); the play is the caller's (ReadingCorrector).
  double ShaftOf(std::size_t joint, double reading_rad) const;
};

// The direction the link last pushed a sensor's shaft through its play, from the readings'
// trend: it turns when a reading moves `threshold_rad` past the extreme reached since the
// last turn (the noise's excursions stay below it; the play shows as no motion at all).
// 0 until the readings first move that far.
class PlayDirection {
 public:
  PlayDirection() = default;
  // A threshold below 0 is 0; a non-finite one 1e-6 rad.
  explicit PlayDirection(double threshold_rad);
  // The direction after this reading (a non-finite reading changes nothing).
  int Update(double reading_rad);
  int direction() const { return direction_; }

 private:
  double threshold_ = 1e-6;
  int direction_ = 0;
  bool started_ = false;
  double low_ = 0.0, high_ = 0.0;  // the extremes since the last turn (or the start)
};

// The joint angles of a run's successive readings: each reading's offset and harmonic
// taken off, and, on a joint with play, the half play the link is ahead of its shaft in the
// direction it last pushed (PlayDirection, PlayThreshold).
class ReadingCorrector {
 public:
  // `reading_std_rad`: each joint's reading std (noise and quantisation), for the play's
  // direction; a joint with play and no std uses 1e-3 rad.
  ReadingCorrector(const JointCorrection& correction, const MasterJointArray& reading_std_rad);
  // The angles of this tick's readings (the order of MasterJoint).
  MasterJointArray Correct(const MasterJointArray& readings);
  const JointCorrection& correction() const { return correction_; }

 private:
  JointCorrection correction_;
  std::array<PlayDirection, kMasterJointCount> directions_;
};

// The play threshold of a joint whose readings have this std (rad): 6 std's, at least 1e-6
// (1e-6 for a non-finite std). 4 turn on noise and quantisation ~7 times more often while
// the link is still; with the realistic sensors a still link still reads as turning about
// once a second. On the paper's elbow sensor the threshold (0.24 deg) exceeds the play
// (0.16 deg): for that much travel after each reversal the correction is off by the play.
double PlayThreshold(double reading_std_rad);

}  // namespace spmtwin::kin
