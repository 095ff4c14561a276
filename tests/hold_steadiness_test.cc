// The hold's steadiness judged from its samples: the signals that std / |mean| < 10 % passed
// (issue 24: a linear growth 0 -> 20 %, a growing oscillation 2 -> 25 %, a +-15 % drift, a
// sustained +-13 % sine) each fail, with the reason; a quiet hold and a small steady ripple
// pass. Synthetic signals over a 1.2 s hold at 1 kHz, the window the haptic scenarios use.
#include "src/teleop/hold_steadiness.h"

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "src/math/statistics.h"

namespace spmtwin::kin {
namespace {

constexpr double kHold_s = 1.2, kRate_Hz = 1000.0, kForce_N = 2.0;
constexpr double kPi = std::numbers::pi;

struct Judged {
  HoldVerdict verdict;
  double old_ratio_percent;  // the criterion this replaces: population std / |mean|
};

Judged JudgeSignal(const std::function<double(double)>& force_of_time) {
  HoldSteadiness hold;
  RunningStats stats;
  for (int i = 0; i < static_cast<int>(kHold_s * kRate_Hz); ++i) {
    const double t = i / kRate_Hz;
    hold.Add(t, force_of_time(t));
    stats.Add(force_of_time(t));
  }
  return {hold.Judge(), 100.0 * stats.population_std() / std::abs(stats.mean())};
}

TEST(HoldSteadiness, ALinearGrowthOfTwentyPercentFailsOnDrift) {
  const Judged j = JudgeSignal([](double t) { return kForce_N * (1.0 + 0.2 * t / kHold_s); });
  EXPECT_LT(j.old_ratio_percent, 10.0);  // what the old criterion passed
  EXPECT_FALSE(j.verdict.steady);
  EXPECT_NE(j.verdict.reason.find("drift"), std::string::npos) << j.verdict.reason;
  EXPECT_NEAR(j.verdict.drift_percent, 100.0 * 0.2 / 1.1, 0.5);
}

TEST(HoldSteadiness, AnOscillationGrowingFromTwoToTwentyFivePercentFails) {
  const double rate = std::log(25.0 / 2.0) / kHold_s;
  const Judged j = JudgeSignal([&](double t) {
    return kForce_N * (1.0 + 0.02 * std::exp(rate * t) * std::sin(2.0 * kPi * 8.0 * t));
  });
  EXPECT_LT(j.old_ratio_percent, 10.0);
  EXPECT_FALSE(j.verdict.steady) << j.verdict.reason;
  EXPECT_GT(j.verdict.amplitude_percent, 20.0);
  EXPECT_GT(j.verdict.envelope_growth, 5.0);
}

TEST(HoldSteadiness, AGrowingOscillationStillSmallFailsOnItsEnvelope) {
  // 1 % -> 6 %: within the amplitude limit, but growing.
  const double rate = std::log(6.0) / kHold_s;
  const Judged j = JudgeSignal([&](double t) {
    return kForce_N * (1.0 + 0.01 * std::exp(rate * t) * std::sin(2.0 * kPi * 8.0 * t));
  });
  EXPECT_FALSE(j.verdict.steady);
  EXPECT_NE(j.verdict.reason.find("envelope growth"), std::string::npos) << j.verdict.reason;
}

TEST(HoldSteadiness, AFifteenPercentDriftFails) {
  // A slow wander of +-15 %, its period three holds: the hold sees it rise by 13 %.
  const Judged j = JudgeSignal(
      [](double t) { return kForce_N * (1.0 + 0.15 * std::sin(2.0 * kPi * t / (3.0 * kHold_s))); });
  EXPECT_LT(j.old_ratio_percent, 10.0);
  EXPECT_FALSE(j.verdict.steady);
  EXPECT_NE(j.verdict.reason.find("drift"), std::string::npos) << j.verdict.reason;
}

TEST(HoldSteadiness, ASustainedThirteenPercentLimitCycleFailsOnAmplitude) {
  const Judged j = JudgeSignal(
      [](double t) { return kForce_N * (1.0 + 0.13 * std::sin(2.0 * kPi * 12.0 * t)); });
  EXPECT_LT(j.old_ratio_percent, 10.0);
  EXPECT_FALSE(j.verdict.steady);
  EXPECT_NE(j.verdict.reason.find("amplitude"), std::string::npos) << j.verdict.reason;
  // 14.4 periods in the hold: the line fitted tilts a little with the part period.
  EXPECT_NEAR(j.verdict.amplitude_percent, 13.0, 0.5);
  EXPECT_NEAR(j.verdict.envelope_growth, 1.0, 0.1);
}

TEST(HoldSteadiness, AQuietHoldAndASmallSteadyRipplePass) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01 * kForce_N);  // 1 % sensor noise
  const Judged quiet = JudgeSignal([&](double) { return kForce_N + noise(rng); });
  EXPECT_TRUE(quiet.verdict.steady) << quiet.verdict.reason;
  const Judged exact = JudgeSignal([](double) { return kForce_N; });
  EXPECT_TRUE(exact.verdict.steady) << exact.verdict.reason;
  const Judged ripple = JudgeSignal(
      [](double t) { return kForce_N * (1.0 + 0.05 * std::sin(2.0 * kPi * 30.0 * t)); });
  EXPECT_TRUE(ripple.verdict.steady) << ripple.verdict.reason;
  EXPECT_NEAR(ripple.verdict.amplitude_percent, 5.0, 0.2);
}

TEST(HoldSteadiness, NoForceOrTooFewSamplesIsNoVerdictOfSteadiness) {
  HoldSteadiness none;
  for (int i = 0; i < 100; ++i) none.Add(i * 1e-3, 0.0);
  EXPECT_FALSE(none.Judge().steady);
  EXPECT_NE(none.Judge().reason.find("mean 0"), std::string::npos);
  HoldSteadiness few;
  for (int i = 0; i < 5; ++i) few.Add(i * 1e-3, 1.0);
  EXPECT_FALSE(few.Judge().steady);
  HoldSteadiness nan;
  for (int i = 0; i < 20; ++i) nan.Add(i * 1e-3, i == 7 ? NAN : 1.0);
  EXPECT_FALSE(nan.Judge().steady);
  EXPECT_NE(nan.Judge().reason.find("not finite"), std::string::npos);
}

}  // namespace
}  // namespace spmtwin::kin
