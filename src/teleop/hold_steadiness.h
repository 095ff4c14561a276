// Whether a force held in contact is steady, judged from its samples (issue 24: the ratio
// std / |mean| < 10 % passes a linear growth 0 -> 20 % (8.2 %), an exponential growth
// 2 -> 25 % (7.8 %), a +-15 % drift and a sustained +-13 % sine). Over the hold the force
// is fitted by a line (least squares in time); then
//   drift      = |the line's change over the hold| / |mean|       (growth, drift)
//   amplitude  = max |force - line| / |mean|                        (a limit cycle's half
//                                                                    peak to peak, a spike)
//   growth     = RMS of (force - line) over the last quarter / over the first quarter
//                                                                   (a growing envelope)
// and a hold is steady when each is within its limit. Pure: samples in, a verdict out.
#pragma once

#include <string>
#include <vector>

namespace spmtwin::kin {

struct HoldSteadinessLimits {
  double drift_percent = 10.0;
  double amplitude_percent = 10.0;
  double envelope_growth = 1.5;  // last quarter's residual RMS over the first quarter's
  // The growth counts only when the last quarter's residual RMS exceeds this (% of |mean|):
  // a hold quiet to rounding has no envelope to grow.
  double envelope_floor_percent = 1.0;
};

struct HoldVerdict {
  bool steady = false;
  int samples = 0;
  double mean = 0.0;               // the force's mean (its unit)
  double drift_percent = 0.0;      // of |mean|
  double amplitude_percent = 0.0;  // of |mean|
  double envelope_growth = 0.0;    // 1: as large at the end as at the start
  std::string reason;              // why not steady ("" when steady)
};

class HoldSteadiness {
 public:
  void Add(double time_s, double value);
  // Fewer than 8 samples, a mean of 0 or a sample that is not finite: not steady, with why.
  HoldVerdict Judge(const HoldSteadinessLimits& limits = {}) const;

 private:
  std::vector<double> time_s_, value_;
};

}  // namespace spmtwin::kin
