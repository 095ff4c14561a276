// Cost per call of the four forward models on random workspace poses, and of a baseline
// classic solve that finds the same polynomial's roots with Eigen's companion-matrix
// PolynomialSolver. Run: `cmake --build build --target bench`, or
//   build/bench/fkm_benchmark --benchmark_repetitions=5
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>
#include <unsupported/Eigen/Polynomials>

#include "src/fkm/classic_fkm.h"
#include "src/fkm/fkm_solver.h"
#include "src/fkm/fused_fkm.h"
#include "src/fkm/improved_fkm.h"
#include "src/fkm/serial_fkm.h"
#include "src/master/master_ikm.h"
#include "src/master/workspace.h"

namespace spmtwin::kin {
namespace {

constexpr std::size_t kPoses = 4096;  // a power of two: the index wraps with a mask

// Joint angles of kPoses random workspace poses.
const std::vector<MasterJointAngles>& RandomInputs() {
  static const std::vector<MasterJointAngles> inputs = [] {
    std::vector<MasterJointAngles> q;
    for (const Eigen::Matrix3d& R : SampleWorkspace(kPoses, 1234)) {
      q.push_back(InverseKinematics(MasterGeometry::Default(), R).q);
    }
    return q;
  }();
  return inputs;
}

// Joint angles along a smooth path sampled at 1 kHz, for the tracking mode.
const std::vector<MasterJointAngles>& PathInputs() {
  static const std::vector<MasterJointAngles> inputs = [] {
    std::vector<MasterJointAngles> q;
    for (const Eigen::Matrix3d& R : SmoothWorkspacePath(kPoses, 1e-3, 99)) {
      q.push_back(InverseKinematics(MasterGeometry::Default(), R).q);
    }
    return q;
  }();
  return inputs;
}

void BM_SerialFkm(benchmark::State& state) {
  const MasterGeometry& geometry = MasterGeometry::Default();
  const auto& inputs = RandomInputs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(SerialFkm(geometry, inputs[i].leg_B));
    i = (i + 1) & (kPoses - 1);
  }
}
BENCHMARK(BM_SerialFkm);

void BM_ImprovedFkm(benchmark::State& state) {
  const MasterGeometry& geometry = MasterGeometry::Default();
  const auto& inputs = RandomInputs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        ImprovedFkm(geometry, BaseAnglesOf(inputs[i]), inputs[i].leg_B.theta3));
    i = (i + 1) & (kPoses - 1);
  }
}
BENCHMARK(BM_ImprovedFkm);

void BM_ClassicFkmFull(benchmark::State& state) {
  const MasterGeometry& geometry = MasterGeometry::Default();
  const auto& inputs = RandomInputs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ClassicFkm(geometry, BaseAnglesOf(inputs[i])));
    i = (i + 1) & (kPoses - 1);
  }
}
BENCHMARK(BM_ClassicFkmFull);

void BM_ClassicFkmTracking(benchmark::State& state) {
  const MasterGeometry& geometry = MasterGeometry::Default();
  const auto& inputs = PathInputs();
  FkmResult previous = ClassicFkm(geometry, BaseAnglesOf(inputs[0]));
  std::size_t i = 1;
  int fallbacks = 0;
  std::int64_t iterations = 0;
  for (auto _ : state) {
    const ClassicFkmResult result = ClassicFkmTrack(geometry, BaseAnglesOf(inputs[i]), previous);
    fallbacks += result.fell_back;
    iterations += result.newton_iterations;
    previous = result;
    if (++i == inputs.size()) {  // restart the path from a full solve, outside the timing
      state.PauseTiming();
      i = 1;
      previous = ClassicFkm(geometry, BaseAnglesOf(inputs[0]));
      state.ResumeTiming();
    }
  }
  state.counters["fallbacks"] = fallbacks;
  state.counters["newton_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ClassicFkmTracking);

// Tracking through the one entry point along the same path: classic (Newton from the
// previous answer) and fused (Gauss-Newton from the previous answer extrapolated), side by
// side (the fused model's target: at most 2x classic).
void BM_SolverTracking(benchmark::State& state) {
  const FkmMethod method = static_cast<FkmMethod>(state.range(0));
  const auto& inputs = PathInputs();
  FkmSolver solver(MasterGeometry::Default(), method, {.tracking = true});
  solver.Solve(inputs[0]);
  std::size_t i = 1;
  int fallbacks = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.Solve(inputs[i]));
    fallbacks += solver.fell_back();
    if (++i == inputs.size()) {  // restart the path, outside the timing
      state.PauseTiming();
      i = 1;
      solver.Reset();
      solver.Solve(inputs[0]);
      state.ResumeTiming();
    }
  }
  state.counters["fallbacks"] = fallbacks;
  state.SetLabel(std::string(MethodName(method)));
}
BENCHMARK(BM_SolverTracking)->Arg(0)->Arg(3);

// The fused model tracking along the path, its covariance the readings' noise alone (0) or
// also what a one-pose calibration leaves (1: the paper device's residual offsets, harmonics,
// play and fixture, src/calibration/calibration_prior.h): the prior's cost.
void BM_FusedTrackingCalibrationPrior(benchmark::State& state) {
  const auto& inputs = PathInputs();
  const MasterGeometry geometry = MasterGeometry::Default();
  FusedFkmOptions options;
  if (state.range(0) == 1) {
    FusedCalibrationPrior& prior = options.calibration_prior;
    const double deg = M_PI / 180.0;
    for (std::size_t j = 0; j < kMasterJointCount; ++j) {
      const double harmonic = (j == Index(MasterJoint::k2B) ? 1.31 : 0.191) * deg;
      prior.offset_harmonic_rad2[j].diagonal() << std::pow(0.032 * deg, 2), harmonic * harmonic / 2,
          harmonic * harmonic / 2;
      prior.zeroed[j] = true;
    }
    prior.play_var_rad2[Index(MasterJoint::k2B)] = std::pow(0.159 * deg, 2) / 3.0;
    prior.rotation_rad2 = std::pow(0.072 * deg, 2) * Eigen::Matrix3d::Identity();
  }
  FusedFkmResult previous = FusedFkm(geometry, inputs[0], nullptr, {}, options);
  std::size_t i = 1;
  for (auto _ : state) {
    previous = FusedFkm(geometry, inputs[i], &previous, {}, options);
    benchmark::DoNotOptimize(previous.covariance_rad2);
    if (++i == inputs.size()) i = 1;
  }
  state.SetLabel(state.range(0) == 1 ? "with the calibration prior" : "noise only");
}
BENCHMARK(BM_FusedTrackingCalibrationPrior)->Arg(0)->Arg(1);

// The one entry point (FkmSolver: input checks, status, the method), as a program or the
// Python bindings call it, and the rotation turned into a quaternion as the bindings return
// it: what python/bench_fkm.py compares spmtwin.fkm with.
void BM_FkmSolver(benchmark::State& state) {
  const FkmMethod method = static_cast<FkmMethod>(state.range(0));
  FkmSolver solver(MasterGeometry::Default(), method, {.tracking = false});  // as bench_fkm.py
  const auto& inputs = RandomInputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const FkmResult result = solver.Solve(inputs[i]);
    Eigen::Quaterniond q(result.R_0E);
    benchmark::DoNotOptimize(q);
    i = (i + 1) & (kPoses - 1);
  }
  state.SetLabel(std::string(MethodName(method)));
}
BENCHMARK(BM_FkmSolver)->Arg(0)->Arg(1)->Arg(2)->Arg(3);

// Baseline: the same polynomial, its roots from the eigenvalues of the companion matrix.
ClassicFkmResult ClassicFkmEigenBaseline(const MasterGeometry& geometry, const BaseAngles& base) {
  const classic_detail::ClassicPolynomial polynomial =
      classic_detail::BuildClassicPolynomial(geometry, base);
  const std::array<double, 9>& p = polynomial.coefficients;
  std::array<double, 8> xi_roots;
  int n = 0;
  int degree = 8;
  if (std::abs(p[8]) < 1e-13) {  // a root at x = infinity: xi = pi
    xi_roots[n++] = M_PI;
    degree = 7;
  }
  std::vector<double> real_roots;
  if (degree == 8) {
    Eigen::PolynomialSolver<double, 8> solver(
        Eigen::Map<const Eigen::Matrix<double, 9, 1>>(p.data()));
    solver.realRoots(real_roots, 1e-8);
  } else {
    Eigen::PolynomialSolver<double, 7> solver(
        Eigen::Map<const Eigen::Matrix<double, 8, 1>>(p.data()));
    solver.realRoots(real_roots, 1e-8);
  }
  for (double x : real_roots) xi_roots[n++] = 2.0 * std::atan(x);
  return classic_detail::AssembleFromRoots(geometry, polynomial.closure,
                                           std::span<const double>(xi_roots.data(), n),
                                           std::nullopt, FkmOptions{});
}

void BM_ClassicFkmEigenBaseline(benchmark::State& state) {
  const MasterGeometry& geometry = MasterGeometry::Default();
  const auto& inputs = RandomInputs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ClassicFkmEigenBaseline(geometry, BaseAnglesOf(inputs[i])));
    i = (i + 1) & (kPoses - 1);
  }
}
BENCHMARK(BM_ClassicFkmEigenBaseline);

// The console output, plus the classic model's speed-up over the Eigen baseline from the
// same run (medians when repeated, else the single runs).
class SpeedUpReporter : public benchmark::ConsoleReporter {
 public:
  SpeedUpReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const bool usable =
          run.run_type == Run::RT_Aggregate ? run.aggregate_name == "median" : run.repetitions <= 1;
      if (!usable) continue;
      const std::string name = run.run_name.function_name;
      if (name == "BM_ClassicFkmFull") classic_ns_ = run.GetAdjustedRealTime();
      if (name == "BM_ClassicFkmEigenBaseline") baseline_ns_ = run.GetAdjustedRealTime();
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    if (classic_ns_ > 0.0 && baseline_ns_ > 0.0) {
      std::printf(
          "classic FKM speed-up over the Eigen companion-matrix baseline: %.2fx "
          "(%.0f ns vs %.0f ns; target >= 4x)\n",
          baseline_ns_ / classic_ns_, classic_ns_, baseline_ns_);
    }
  }

 private:
  double classic_ns_ = 0.0, baseline_ns_ = 0.0;
};

}  // namespace
}  // namespace spmtwin::kin

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  spmtwin::kin::SpeedUpReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
