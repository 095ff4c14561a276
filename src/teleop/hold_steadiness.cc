#include "src/teleop/hold_steadiness.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>

namespace spmtwin::kin {
namespace {

// The RMS of residual[begin, end).
double RmsOf(const std::vector<double>& residual, std::size_t begin, std::size_t end) {
  double sum = 0.0;
  for (std::size_t i = begin; i < end; ++i) sum += residual[i] * residual[i];
  return end > begin ? std::sqrt(sum / static_cast<double>(end - begin)) : 0.0;
}

std::string Percent(const char* what, double value, double limit) {
  std::ostringstream out;
  out.precision(3);
  out << what << " " << value << " % > " << limit << " %";
  return out.str();
}

}  // namespace

void HoldSteadiness::Add(double time_s, double value) {
  time_s_.push_back(time_s);
  value_.push_back(value);
}

HoldVerdict HoldSteadiness::Judge(const HoldSteadinessLimits& limits) const {
  HoldVerdict v;
  const std::size_t n = value_.size();
  v.samples = static_cast<int>(n);
  if (n < 8) {
    v.reason = "fewer than 8 samples in the hold";
    return v;
  }
  double t_mean = 0.0, f_mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(time_s_[i]) || !std::isfinite(value_[i])) {
      v.reason = "a sample that is not finite";
      return v;
    }
    t_mean += time_s_[i];
    f_mean += value_[i];
  }
  t_mean /= static_cast<double>(n);
  f_mean /= static_cast<double>(n);
  v.mean = f_mean;
  if (!(std::abs(f_mean) > 0.0)) {
    v.reason = "no force held (mean 0)";
    return v;
  }
  double stt = 0.0, stf = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    stt += (time_s_[i] - t_mean) * (time_s_[i] - t_mean);
    stf += (time_s_[i] - t_mean) * (value_[i] - f_mean);
  }
  const double slope = stt > 0.0 ? stf / stt : 0.0;
  std::vector<double> residual(n);
  double largest = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    residual[i] = value_[i] - (f_mean + slope * (time_s_[i] - t_mean));
    largest = std::max(largest, std::abs(residual[i]));
  }
  const double span_s = time_s_.back() - time_s_.front();
  v.drift_percent = 100.0 * std::abs(slope * span_s) / std::abs(f_mean);
  v.amplitude_percent = 100.0 * largest / std::abs(f_mean);
  const double first = RmsOf(residual, 0, n / 4), last = RmsOf(residual, n - n / 4, n);
  // A flat start (first 0) with anything at the end is growth; both 0 is none.
  v.envelope_growth = first > 0.0 ? last / first : (last > 0.0 ? INFINITY : 1.0);
  if (v.drift_percent > limits.drift_percent) {
    v.reason = Percent("drift", v.drift_percent, limits.drift_percent);
  } else if (v.amplitude_percent > limits.amplitude_percent) {
    v.reason = Percent("amplitude", v.amplitude_percent, limits.amplitude_percent);
  } else if (v.envelope_growth > limits.envelope_growth &&
             100.0 * last / std::abs(f_mean) > limits.envelope_floor_percent) {
    std::ostringstream out;
    out.precision(3);
    out << "envelope growth " << v.envelope_growth << " > " << limits.envelope_growth;
    v.reason = out.str();
  }
  v.steady = v.reason.empty();
  return v;
}

}  // namespace spmtwin::kin
