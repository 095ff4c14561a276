#include "src/calibration/joint_correction.h"

#include <algorithm>
#include <cmath>

#include "src/math/rotation.h"

namespace spmtwin::kin {

double JointCorrection::ReadingOf(std::size_t j, double angle, int direction) const {
  const double shaft = angle - 0.5 * direction * backlash_rad[j];
  return shaft + offset_rad[j] + harmonic_cos_rad[j] * std::cos(shaft) +
         harmonic_sin_rad[j] * std::sin(shaft);
}

double JointCorrection::ShaftOf(std::size_t j, double reading) const {
  double shaft = reading - offset_rad[j];
  if (harmonic_cos_rad[j] == 0.0 && harmonic_sin_rad[j] == 0.0) return shaft;
  // Contracts by |(c, s)| a step: a few steps reach rounding (it runs on every reading).
  for (int it = 0; it < 20; ++it) {
    const double next = reading - offset_rad[j] - harmonic_cos_rad[j] * std::cos(shaft) -
                        harmonic_sin_rad[j] * std::sin(shaft);
    const bool converged = std::abs(next - shaft) <= 1e-15;
    shaft = next;
    if (converged) break;
  }
  return shaft;
}

int PlayDirection::Update(double reading) {
  if (!std::isfinite(reading)) return direction_;
  if (!started_) {
    low_ = high_ = reading;
    started_ = true;
    return direction_;
  }
  // Differences wrapped: a joint read across +-pi moves by the short way.
  const double above_low = WrapAngle(reading - low_), below_high = WrapAngle(high_ - reading);
  if (direction_ >= 0 && below_high > threshold_) {  // down from the highest: turned (or began)
    direction_ = -1;
    low_ = high_ = reading;
  } else if (direction_ <= 0 && above_low > threshold_) {  // up from the lowest
    direction_ = +1;
    low_ = high_ = reading;
  } else {
    if (above_low < 0.0) low_ = reading;
    if (below_high < 0.0) high_ = reading;
  }
  return direction_;
}

double PlayThreshold(double reading_std_rad) {
  return std::isfinite(reading_std_rad) ? std::max(6.0 * reading_std_rad, 1e-6) : 1e-6;
}

PlayDirection::PlayDirection(double threshold_rad)
    : threshold_(std::isfinite(threshold_rad) ? std::max(threshold_rad, 0.0) : 1e-6) {}

ReadingCorrector::ReadingCorrector(const JointCorrection& correction,
                                   const MasterJointArray& reading_std_rad)
    : correction_(correction) {
  for (std::size_t j = 0; j < kMasterJointCount; ++j) {
    const double s = reading_std_rad[j];
    directions_[j] = PlayDirection(std::isfinite(s) && s > 0.0 ? PlayThreshold(s) : 1e-3);
  }
}

MasterJointArray ReadingCorrector::Correct(const MasterJointArray& readings) {
  MasterJointArray angles;
  for (std::size_t j = 0; j < kMasterJointCount; ++j) {
    angles[j] = correction_.ShaftOf(j, readings[j]);
    if (correction_.backlash_rad[j] > 0.0)
      angles[j] += 0.5 * directions_[j].Update(readings[j]) * correction_.backlash_rad[j];
  }
  return angles;
}

}  // namespace spmtwin::kin
