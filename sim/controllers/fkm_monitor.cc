#include "sim/controllers/fkm_monitor.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "src/core/units.h"
#include "src/math/rotation.h"
#include "src/math/statistics.h"
#include "src/sensors/sensor_model.h"

namespace spmtwin::sim {
namespace {

std::unique_ptr<Controller> CreateFkmMonitor(const ControllerContext& context) {
  FkmMonitorOptions options = ParseFkmMonitorParams(*context.params, context.joint_reading_std_rad);
  options.log_solve_time = context.log_wall_clock;
  if (options.fused_covariance_with_calibration && context.calibration_prior != nullptr)
    options.fused.calibration_prior = *context.calibration_prior;
  return std::make_unique<FkmMonitor>(*context.master_model, context.model, context.joint_readings,
                                      options);
}

}  // namespace

const ControllerPlugin kFkmMonitorPlugin = {
    kControllerAbiVersion, "fkm_monitor",
    "the forward models on the master's sensors, compared with the simulated ground truth",
    CreateFkmMonitor};

FkmMonitorOptions ParseFkmMonitorParams(ControllerParams& params,
                                        const kin::MasterJointArray* reading_std_rad) {
  FkmMonitorOptions options;
  const std::vector<std::string> names = params.Strings("methods");
  if (params.Has("methods")) {
    options.methods.clear();
    for (const std::string& name : names) {
      const std::optional<kin::FkmMethod> method = kin::ParseFkmMethod(name);
      if (!method)
        params.Fail("methods", "unknown method '" + name + "' (" + kin::FkmMethodNames() + ")");
      if (std::find(options.methods.begin(), options.methods.end(), *method) !=
          options.methods.end()) {
        params.Fail("methods", "'" + name + "' is listed twice");
      }
      options.methods.push_back(*method);
    }
    if (options.methods.empty())
      params.Fail("methods", "expected a list, e.g. [classic, improved, serial]");
  }
  options.classic_tracking = params.Boolean("classic_tracking", options.classic_tracking);
  const std::string covariance = params.String("fused_covariance", "calibration");
  if (covariance == "noise") {
    options.fused_covariance_with_calibration = false;
  } else if (covariance != "calibration") {
    params.Fail("fused_covariance",
                "expected calibration (the readings' noise and what calibration leaves) or noise "
                "(the noise alone)");
  }
  const std::string reference = params.String("phi_reference", "truth");
  if (reference == "zero") {
    options.phi_reference = PhiReference::kZero;
  } else if (reference != "truth") {
    params.Fail("phi_reference",
                "expected truth (the platform's phi) or zero (the paper's pinned measure)");
  }
  const double min_theta_deg =
      params.Number("phi_min_theta_deg", kPhiMinNutationRad * kin::kRadToDeg);
  if (!(min_theta_deg >= 0.0 && min_theta_deg <= 90.0))
    params.Fail("phi_min_theta_deg", "must be in [0, 90] deg");
  options.phi_min_theta_rad = min_theta_deg * kin::kDegToRad;
  // The fused method's joints, each weighted by its sensor's random error.
  const kin::MasterJointArray realistic_std_rad = kin::RealisticReadingStds();
  std::vector<std::string> fused_names = params.Strings("fused_joints");
  if (!params.Has("fused_joints")) fused_names = {"t1A", "t1B", "t1C", "t2B", "t3B"};
  options.fused.reading_std_rad.fill(0.0);
  for (const std::string& name : fused_names) {
    const auto column =
        std::find(kin::kMasterJointColumns.begin(), kin::kMasterJointColumns.end(), name);
    if (column == kin::kMasterJointColumns.end() || name == "t2A" || name == "t3A" ||
        name == "t4A" || name == "t5A") {
      params.Fail("fused_joints", "'" + name +
                                      "' is not a joint the fused method can use (t1A, t1B, t2B, "
                                      "t3B, t1C, t2C, t3C)");
    }
    const std::size_t j = static_cast<std::size_t>(column - kin::kMasterJointColumns.begin());
    if (options.fused.reading_std_rad[j] > 0.0)
      params.Fail("fused_joints", "'" + name + "' is listed twice");
    const double sensed = reading_std_rad != nullptr ? (*reading_std_rad)[j] : 0.0;
    options.fused.reading_std_rad[j] = sensed > 0.0 ? sensed : realistic_std_rad[j];
  }
  if (fused_names.size() < 3) params.Fail("fused_joints", "needs at least 3 joints");
  return options;
}

FkmMonitor::FkmMonitor(const kin::AsBuiltDevice& master_model, const mjModel* model,
                       const kin::MasterJointAngles* joint_readings, FkmMonitorOptions options)
    : binding_(model),
      joint_readings_(joint_readings),
      options_(std::move(options)),
      latest_(options_.methods.size()),
      stats_(options_.methods.size()) {
  kin::FkmSolverOptions solver_options;
  solver_options.tracking = options_.classic_tracking;
  solver_options.fused = options_.fused;
  for (kin::FkmMethod method : options_.methods) {
    solvers_.emplace_back(master_model, method, solver_options);
    const std::string m(kin::MethodName(method));
    columns_.push_back({m + "_status", m + "_qw", m + "_qx", m + "_qy", m + "_qz", m + "_phi_rad",
                        m + "_error_rad", m + "_solve_ns"});
  }
}

void FkmMonitor::Update(const ControlTick& /*tick*/, ActuatorCommands& /*commands*/) {
  for (std::size_t i = 0; i < solvers_.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    const kin::FkmResult result = solvers_[i].Solve(*joint_readings_);
    const auto stop = std::chrono::steady_clock::now();
    FkmSample& sample = latest_[i];
    sample.status = result.status;
    sample.solve_ns = std::chrono::duration<double, std::nano>(stop - start).count();
    sample.residual = result.residual;
    sample.fell_back = solvers_[i].fell_back();
    if (kin::HasValue(result.status)) sample.orientation = kin::CanonicalQuaternion(result.R_0E);
    sample.covariance_rad2 = result.covariance_rad2;
  }
}

void FkmMonitor::Record(const ControlTick& tick, LogRow& row) {
  const Eigen::Quaterniond truth = binding_.PlatformQuaternion(tick.data);
  const kin::EulerZXZ truth_euler = kin::EulerFromRotation(truth.toRotationMatrix());
  const bool phi_counted = truth_euler.theta >= options_.phi_min_theta_rad;
  const double phi_reference =
      options_.phi_reference == PhiReference::kZero ? 0.0 : truth_euler.phi;
  if (phi_counted) truth_phi_rad_.Add(truth_euler.phi);
  for (std::size_t i = 0; i < latest_.size(); ++i) {
    const FkmSample& sample = latest_[i];
    Stats& st = stats_[i];
    const ColumnNames& c = columns_[i];
    const bool has_value = kin::HasValue(sample.status);
    const double error = has_value ? kin::RotationAngleBetween(sample.orientation, truth) : NAN;
    const double phi =
        has_value ? kin::EulerFromRotation(sample.orientation.toRotationMatrix()).phi : NAN;
    if (has_value && phi_counted) st.phi_error_rad.Add(kin::WrapAngle(phi - phi_reference));
    for (std::size_t cut = 0; cut < kPhiCutsDeg.size(); ++cut) {
      if (has_value && truth_euler.theta >= kPhiCutsDeg[cut] * kin::kDegToRad)
        st.phi_error_by_cut_rad[cut].Add(kin::WrapAngle(phi - phi_reference));
    }
    if (has_value)
      st.error_rad.Add(error);
    else
      ++st.failures;
    st.near_singular += sample.status == kin::SolveStatus::kNearSingular;
    st.ambiguous += sample.status == kin::SolveStatus::kAmbiguous;
    st.fallbacks += sample.fell_back;
    st.solve_ns.push_back(sample.solve_ns);

    const Eigen::Quaterniond& q = sample.orientation;
    row.Text(c.status, kin::ToString(sample.status));
    row.Number(c.qw, has_value ? q.w() : NAN);
    row.Number(c.qx, has_value ? q.x() : NAN);
    row.Number(c.qy, has_value ? q.y() : NAN);
    row.Number(c.qz, has_value ? q.z() : NAN);
    row.Number(c.phi, phi);
    row.Number(c.error, error);
    if (options_.log_solve_time) row.Integer(c.solve_ns, std::llround(sample.solve_ns));
    if (options_.methods[i] == kin::FkmMethod::kClassic)
      row.Integer("classic_fell_back", sample.fell_back ? 1 : 0);
    if (options_.methods[i] == kin::FkmMethod::kFused) {
      double nees = NAN;
      if (has_value) {  // e: the rotation vector from the answer to the truth, base frame
        const Eigen::Vector3d e = kin::RotationVectorBetween(q, truth);
        nees = e.dot(sample.covariance_rad2.ldlt().solve(e));
        if (std::isfinite(nees)) st.nees.Add(nees);
      }
      row.Number("fused_nees", nees);
    }
  }
}

void FkmMonitor::Summarize(SummaryWriter& summary) const {
  summary.BeginObject("phi");
  summary.Text("reference", options_.phi_reference == PhiReference::kZero ? "zero" : "truth");
  summary.Number("min_theta_deg", options_.phi_min_theta_rad * kin::kRadToDeg);
  const kin::RunningStats& truth = truth_phi_rad_;  // the platform's own phi, counted ticks
  summary.Number("truth_mean_rad", truth.mean());
  summary.Number("truth_std_rad", truth.std());
  summary.Number("truth_max_abs_rad", std::max(std::abs(truth.min()), std::abs(truth.max())));
  summary.Integer("ticks", truth.count());
  summary.EndObject();
  summary.BeginObject("methods");
  for (std::size_t i = 0; i < stats_.size(); ++i) {
    const Stats& st = stats_[i];
    const double phi_mean = st.phi_error_rad.mean(), phi_std = st.phi_error_rad.std();
    summary.BeginObject(kin::MethodName(options_.methods[i]));
    summary.Number("max_error_rad", st.error_rad.max());
    summary.Number("mean_error_rad", st.error_rad.mean());
    summary.Number("rms_error_rad", st.error_rad.rms());
    summary.Integer("failures", st.failures);
    summary.Integer("near_singular", st.near_singular);
    summary.Integer("ambiguous", st.ambiguous);
    summary.Integer("fallbacks", st.fallbacks);
    summary.Number("phi_error_mean_rad", phi_mean);
    summary.Number("phi_error_std_rad", phi_std);
    summary.Number("phi_error_mean_deg", phi_mean * kin::kRadToDeg);
    summary.Number("phi_error_std_deg", phi_std * kin::kRadToDeg);
    summary.Integer("phi_ticks", st.phi_error_rad.count());
    summary.BeginObject("phi_error_by_min_theta_deg");
    for (std::size_t c = 0; c < kPhiCutsDeg.size(); ++c) {
      const kin::RunningStats& by_cut = st.phi_error_by_cut_rad[c];
      summary.BeginObject(fmt::format("{:g}", kPhiCutsDeg[c]));
      summary.Number("mean_deg", by_cut.mean() * kin::kRadToDeg);
      summary.Number("std_deg", by_cut.std() * kin::kRadToDeg);
      summary.Integer("ticks", by_cut.count());
      summary.EndObject();
    }
    summary.EndObject();
    if (options_.methods[i] == kin::FkmMethod::kFused) {
      // Its own covariance against its error: 3 on average when honest (ticks are not
      // independent: a run's mean is not a Monte Carlo's).
      summary.Number("nees_mean", st.nees.count() > 0 ? st.nees.mean() : NAN);
    }
    summary.Number("median_solve_ns", kin::Median(st.solve_ns));
    summary.Number("max_solve_ns", st.solve_ns.empty()
                                       ? 0.0
                                       : *std::max_element(st.solve_ns.begin(), st.solve_ns.end()));
    summary.EndObject();
  }
  summary.EndObject();
}

}  // namespace spmtwin::sim
