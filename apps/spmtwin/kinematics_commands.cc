#include "apps/spmtwin/kinematics_commands.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "apps/spmtwin/io_streams.h"
#include "io/csv_table.h"
#include "io/geometry_file.h"
#include "io/identified_file.h"
#include "io/input_error.h"
#include "src/calibration/identification.h"
#include "src/fkm/fkm_solver.h"
#include "src/master/master_ikm.h"
#include "src/master/master_jacobian.h"
#include "src/math/rotation.h"
#include "src/sensors/sensor_model.h"

namespace spmtwin::app {
namespace {

using kin::FkmResult;
using kin::SolveStatus;

struct FkmCommandOptions {
  std::string method;
  std::string leg = "B";
  bool track = false;
  bool details = false;
  std::string geometry, in, out;
};

// Writes status, quaternion (w >= 0), Euler angles; NaN values when the status failed.
void WritePose(io::CsvWriter& csv, SolveStatus status, const Eigen::Matrix3d& R_0E) {
  csv.Text(kin::ToString(status));
  if (kin::HasValue(status)) {
    const Eigen::Quaterniond q = kin::CanonicalQuaternion(R_0E);
    const kin::EulerZXZ e = kin::EulerFromRotation(R_0E);
    csv.Number(q.w()).Number(q.x()).Number(q.y()).Number(q.z());
    csv.Number(e.psi).Number(e.theta).Number(e.phi);
  } else {
    for (int i = 0; i < 7; ++i) csv.Number(NAN);
  }
}

int RunFkm(const FkmCommandOptions& options) {
  RefuseOutputOverInputs(options.out, {options.in, options.geometry});
  const kin::MasterGeometry geometry = io::MasterGeometryOrDefault(options.geometry);
  // An identified geometry's zero offsets and harmonics come off the readings.
  const io::IdentifiedCalibration identified =
      options.geometry.empty() ? io::IdentifiedCalibration{}
                               : io::LoadIdentifiedCalibration(options.geometry);
  const kin::FkmMethod method = kin::ParseFkmMethod(options.method).value();  // checked by CLI11
  kin::FkmSolverOptions solver_options;
  solver_options.tracking = options.track;
  solver_options.serial_leg = options.leg == "C" ? kin::Leg::kC : kin::Leg::kB;
  // ... and its legs' errors make the device the readings are read through.
  const kin::AsBuiltDevice model = io::IdentifiedDevice(geometry, identified, options.geometry);
  kin::FkmSolver solver(model, method, solver_options);
  // The rows are a time series: a play's direction is read from their order (the realistic
  // sensors' reading std sets its threshold).
  kin::ReadingCorrector corrector(identified.correction, kin::RealisticReadingStds());
  InputStream input(options.in);
  io::CsvReader reader(input.stream(), input.name());
  const int id_column = reader.Column("id");
  const std::span<const kin::MasterJoint> inputs =
      kin::FkmInputs(method, solver_options.serial_leg);
  std::vector<int> columns;
  for (kin::MasterJoint joint : inputs)
    columns.push_back(reader.RequireColumn(kin::kMasterJointColumns[kin::Index(joint)]));

  io::OutputFile output(options.out, io::OutputFile::Mode::kReplace);
  io::CsvWriter csv(&output);
  WriteThenCommit(output, [&] {
    std::vector<std::string> header;
    if (id_column >= 0) header.push_back("id");
    for (const char* name : {"status", "qw", "qx", "qy", "qz", "psi", "theta", "phi", "roots"}) {
      header.push_back(name);
    }
    const bool covariance = options.details && method == kin::FkmMethod::kFused;
    if (options.details) {
      for (const char* name : {"residual", "conditioning", "t2B", "t3B"}) header.push_back(name);
    }
    if (covariance) {  // the fused answer's covariance (rad^2, rotation vector, base frame)
      for (const char* name : {"cov_xx", "cov_xy", "cov_xz", "cov_yy", "cov_yz", "cov_zz"})
        header.push_back(name);
    }
    csv.Header(header);

    while (reader.Next()) {
      if (io::StopRequested())
        throw Interruption(fmt::format("at line {} of {}", reader.line(), input.name()));
      kin::MasterJointArray q{};
      for (std::size_t i = 0; i < inputs.size(); ++i)
        q[kin::Index(inputs[i])] = reader.Number(columns[i]);
      const FkmResult result = solver.Solve(kin::FromArray(corrector.Correct(q)));
      if (id_column >= 0) csv.Text(reader.Text(id_column));
      WritePose(csv, result.status, result.R_0E);
      csv.Integer(result.roots);
      if (options.details) {
        csv.Number(result.residual).Number(result.conditioning);
        csv.Number(result.chain_angles.theta2).Number(result.chain_angles.theta3);
      }
      if (covariance) {
        const Eigen::Matrix3d& P = result.covariance_rad2;
        csv.Number(P(0, 0)).Number(P(0, 1)).Number(P(0, 2)).Number(P(1, 1)).Number(P(1, 2));
        csv.Number(P(2, 2));
      }
      csv.EndRow();
    }
  });
  return 0;
}

struct CalibrateCommandOptions {
  std::string in, out, geometry, parameters;
  double jig_std_deg = 0.0;
  double leg_tolerance_deg = 0.0;
};

// The bench file of `spmtwin calibrate`: the sensed joints' columns (their std the realistic
// sensors'), and per row the readings (and the jig's pose when qw, qx, qy, qz are there).
struct BenchFile {
  kin::BenchData data;
  kin::MasterJointArray reading_std_rad{};
  std::vector<std::size_t> sensed;  // joint indices, in MasterJoint order
  std::vector<int> lines;           // each pose's line in the file
  bool jig = false;
};

BenchFile ReadBenchFile(InputStream& input, double jig_std_deg) {
  io::CsvReader reader(input.stream(), input.name());
  BenchFile bench;
  // The sensed joints: the columns present (leg A's passive joints are never used).
  const kin::MasterJointArray realistic_std_rad = kin::RealisticReadingStds();
  std::vector<std::pair<std::size_t, int>> columns;
  for (kin::MasterJoint joint :
       {kin::MasterJoint::k1A, kin::MasterJoint::k1B, kin::MasterJoint::k2B, kin::MasterJoint::k3B,
        kin::MasterJoint::k1C, kin::MasterJoint::k2C, kin::MasterJoint::k3C}) {
    const std::size_t j = kin::Index(joint);
    const int column = reader.Column(kin::kMasterJointColumns[j]);
    if (column < 0) continue;
    columns.emplace_back(j, column);
    bench.sensed.push_back(j);
    bench.reading_std_rad[j] = realistic_std_rad[j];
  }
  for (const char* needed : {"t1B", "t2B", "t3B"}) reader.RequireColumn(needed);
  const int qw = reader.Column("qw"), qx = reader.Column("qx"), qy = reader.Column("qy"),
            qz = reader.Column("qz");
  bench.jig = qw >= 0 && qx >= 0 && qy >= 0 && qz >= 0;
  if (bench.jig && !(jig_std_deg > 0.0)) {
    throw io::InputError(input.name() +
                         ": the file has jig poses (qw, qx, qy, qz): give the "
                         "jig's accuracy with --jig-std-deg");
  }
  if (!bench.jig && jig_std_deg > 0.0)
    throw io::InputError(input.name() + ": --jig-std-deg needs jig poses (columns qw, qx, qy, qz)");
  bench.data.jig_std_rad = jig_std_deg * kin::kDegToRad;
  while (reader.Next()) {
    kin::MasterJointArray q{};
    for (const auto& [j, column] : columns) q[j] = reader.Number(column);
    bench.data.readings.push_back(kin::FromArray(q));
    bench.lines.push_back(reader.line());
    if (!bench.jig) continue;
    const Eigen::Quaterniond quat(reader.Number(qw), reader.Number(qx), reader.Number(qy),
                                  reader.Number(qz));
    if (!std::isfinite(quat.norm()) || std::abs(quat.norm() - 1.0) > 1e-3) {
      throw io::InputError(fmt::format("{}:{}: qw, qx, qy, qz is not a unit quaternion",
                                       input.name(), reader.line()));
    }
    bench.data.jig_poses.push_back(quat.normalized().toRotationMatrix());
  }
  return bench;
}

// An identification's failure as the file's error: "pose i" of the data is a line of the file.
[[noreturn]] void ThrowIdentificationFailure(const std::string& file, const BenchFile& bench,
                                             std::string message) {
  if (message.find("pose ") == 0) {
    const int pose = std::atoi(message.c_str() + 5);
    if (pose >= 1 && pose <= static_cast<int>(bench.lines.size()))
      message = fmt::format("line {}{}", bench.lines[static_cast<std::size_t>(pose - 1)],
                            message.substr(message.find(':')));
  }
  throw io::InputError(fmt::format("{}: {}", file, message));
}

void PrintIdentification(const kin::IdentificationResult& result, bool jig) {
  for (const kin::IdentifiedParameter& p : result.parameters) {
    if (p.observable) {
      fmt::print(stderr, "spmtwin calibrate: {:<11} {:+.6e} rad  (std {:.2e} rad)\n", p.name,
                 p.value, p.std);
    } else if (p.from_prior) {
      fmt::print(stderr,
                 "spmtwin calibrate: {:<11} {:+.6e} rad  (std {:.2e} rad) unobservable from "
                 "these data: held by the legs' tolerance\n",
                 p.name, p.value, p.std);
    } else {
      fmt::print(stderr, "spmtwin calibrate: {:<11} unobservable from these data: kept nominal\n",
                 p.name);
    }
  }
  fmt::print(stderr,
             "spmtwin calibrate: {} poses ({} distinct), {} procedure; weighted RMS residual "
             "{:.3f} (about 1 when the model fits)\n",
             result.poses, result.distinct_poses, jig ? "fixture" : "redundancy",
             result.rms_weighted_residual);
  fmt::print(stderr,
             "spmtwin calibrate: the data's Jacobian determines {} of the {} parameters' "
             "directions; condition number of the observable ones {:.3g}\n",
             result.data_rank, result.parameters.size(), result.condition_number);
}

// `spmtwin calibrate`: bench readings (the fkm input's columns; qw,qx,qy,qz per row for a
// jig) -> an identified-geometry YAML.
int RunCalibrate(const CalibrateCommandOptions& options) {
  RefuseOutputOverInputs(options.out, {options.in, options.geometry});
  const kin::MasterGeometry geometry = io::MasterGeometryOrDefault(options.geometry);
  InputStream input(options.in);
  const BenchFile bench = ReadBenchFile(input, options.jig_std_deg);
  kin::IdentificationOptions id;
  id.reading_std_rad = bench.reading_std_rad;
  // The parameters: those asked, else every sensed joint's zero offset.
  if (options.parameters.empty()) {
    for (std::size_t j : bench.sensed)
      id.parameters.push_back(std::string("offset_") + kin::kMasterJointColumns[j]);
  } else {
    std::stringstream names(options.parameters);
    for (std::string name; std::getline(names, name, ',');) id.parameters.push_back(name);
  }
  id.leg_error_prior_std_rad = options.leg_tolerance_deg * kin::kDegToRad;
  const kin::IdentificationResult result = kin::Identify(geometry, bench.data, id);
  if (result.status != SolveStatus::kOk)
    ThrowIdentificationFailure(input.name(), bench, result.message);
  PrintIdentification(result, bench.jig);
  if (const std::string problem = io::IdentifiedValueProblem(result); !problem.empty()) {
    throw io::InputError(fmt::format(
        "{}: the identification found {}: these are no bench data of this device (no file "
        "written)",
        input.name(), problem));
  }
  io::OutputFile output(options.out, io::OutputFile::Mode::kReplace);
  WriteThenCommit(output, [&] {
    output.Write(io::IdentifiedGeometryYaml(geometry.params(), result, input.name()));
  });
  return 0;
}

struct IkCommandOptions {
  bool details = false;
  std::string geometry, in, out;
};

int RunIk(const IkCommandOptions& options) {
  RefuseOutputOverInputs(options.out, {options.in, options.geometry});
  const kin::MasterGeometry geometry = io::MasterGeometryOrDefault(options.geometry);
  InputStream input(options.in);
  io::CsvReader reader(input.stream(), input.name());
  const int id_column = reader.Column("id");
  const int qw = reader.RequireColumn("qw"), qx = reader.RequireColumn("qx"),
            qy = reader.RequireColumn("qy"), qz = reader.RequireColumn("qz");

  io::OutputFile output(options.out, io::OutputFile::Mode::kReplace);
  io::CsvWriter csv(&output);
  WriteThenCommit(output, [&] {
    std::vector<std::string> header;
    if (id_column >= 0) header.push_back("id");
    for (const char* name :
         {"status", "t1A", "t1B", "t2B", "t3B", "t1C", "t2C", "t3C", "dexterity", "det_A"}) {
      header.push_back(name);
    }
    if (options.details) {
      for (const char* name : {"t2A", "t3A", "t4A", "t5A"}) header.push_back(name);
    }
    csv.Header(header);

    // A quaternion farther than this from unit norm is a mistake in the file, not rounding.
    constexpr double kQuaternionNormTolerance = 1e-3;
    while (reader.Next()) {
      if (io::StopRequested())
        throw Interruption(fmt::format("at line {} of {}", reader.line(), input.name()));
      const Eigen::Quaterniond q(reader.Number(qw), reader.Number(qx), reader.Number(qy),
                                 reader.Number(qz));
      kin::IkmResult ik;
      ik.status = SolveStatus::kInvalidInput;
      ik.q = kin::InverseKinematics(geometry, Eigen::Matrix3d::Constant(NAN)).q;  // NaN angles
      kin::MasterJacobian jac;
      if (std::isfinite(q.norm()) && std::abs(q.norm() - 1.0) <= kQuaternionNormTolerance) {
        const Eigen::Matrix3d R_0E = q.normalized().toRotationMatrix();
        ik = kin::InverseKinematics(geometry, R_0E);
        if (kin::HasValue(ik.status))
          jac = kin::ComputeJacobian(geometry, R_0E, kin::BaseAnglesOf(ik.q));
      }
      if (id_column >= 0) csv.Text(reader.Text(id_column));
      csv.Text(kin::ToString(ik.status));
      const kin::MasterJointAngles& a = ik.q;
      for (double value : {a.leg_A.theta1, a.leg_B.theta1, a.leg_B.theta2, a.leg_B.theta3,
                           a.leg_C.theta1, a.leg_C.theta2, a.leg_C.theta3}) {
        csv.Number(value);
      }
      const bool has_jacobian = kin::HasValue(ik.status);
      csv.Number(has_jacobian ? jac.dexterity : NAN).Number(has_jacobian ? jac.det_A : NAN);
      if (options.details) {
        for (double value : {a.leg_A.theta2, a.leg_A.theta3, a.leg_A.theta4, a.leg_A.theta5}) {
          csv.Number(value);
        }
      }
      csv.EndRow();
    }
  });
  return 0;
}

void AddFkmCommand(CLI::App& app, int& exit_code) {
  auto fkm_options = std::make_shared<FkmCommandOptions>();
  CLI::App* fkm = app.add_subcommand(
      "fkm",
      "Forward kinematics: platform orientation from joint angles (CSV in, CSV out).\n"
      "Input columns (model angles, rad) by method: classic t1A,t1B,t1C; improved\n"
      "t1A,t1B,t1C,t3B; serial t1B,t2B,t3B (or t1C,t2C,t3C with --leg C); fused\n"
      "t1A,t1B,t2B,t3B,t1C (weighted by the realistic sensors' reading std). An `id` column\n"
      "is copied through, others are ignored. Output: id,status,qw,qx,qy,qz,psi,theta,phi,\n"
      "roots (roots: physical assemblies found). A row that cannot be solved gets its\n"
      "status (no_real_root, near_singular, invalid_input) and NaN values; a malformed\n"
      "file stops the run with exit code 2.");
  std::vector<std::string> method_names;
  for (kin::FkmMethod method : kin::AllFkmMethods())
    method_names.emplace_back(kin::MethodName(method));
  fkm->add_option("--method", fkm_options->method, kin::FkmMethodNames())
      ->required()
      ->check(CLI::IsMember(method_names));
  fkm->add_flag("--track", fkm_options->track,
                "Classic, fused: seed each row with the previous rows' answer (Newton or "
                "Gauss-Newton, falling back to a full solve). No effect on improved and serial, "
                "whose answer is unique.");
  fkm->add_option("--leg", fkm_options->leg, "Serial: the RRR leg carrying the sensors (B or C)")
      ->check(CLI::IsMember({"B", "C"}))
      ->default_str("B");
  fkm->add_flag("--details", fkm_options->details,
                "Also write residual, conditioning and the leg-B passive angles t2B, t3B; "
                "fused: and its covariance cov_xx, cov_xy, cov_xz, cov_yy, cov_yz, cov_zz "
                "(rad^2, the rotation vector in the base frame)");
  fkm->add_option("--geometry", fkm_options->geometry,
                  "Master geometry YAML (default: the device of docs/CONVENTIONS.md, as in "
                  "models/master_default.yaml); an identified one (spmtwin calibrate) also "
                  "corrects the readings (offsets, harmonics, plays: the rows read as a time "
                  "series) and reads them through its legs' errors");
  fkm->add_option("--in", fkm_options->in, "Input CSV (default: standard input)");
  fkm->add_option("--out", fkm_options->out, "Output CSV (default: standard output)");
  fkm->callback(
      [fkm_options, &exit_code] { exit_code = Guarded([&] { return RunFkm(*fkm_options); }); });
}

void AddCalibrateCommand(CLI::App& app, int& exit_code) {
  auto calibrate_options = std::make_shared<CalibrateCommandOptions>();
  CLI::App* calibrate = app.add_subcommand(
      "calibrate",
      "Kinematic identification from bench data: the sensed joints' zero offsets and, when\n"
      "asked, encoder harmonics, plays and the legs' angle errors\n"
      "(src/calibration/identification.h). Input: a CSV with the columns spmtwin fkm reads\n"
      "(t1A, t1B, t2B, t3B, t1C, and t2C, t3C if sensed; model angles, rad: a run's log.csv\n"
      "is one), one row per pose in the order visited. Without qw,qx,qy,qz columns: the\n"
      "redundancy procedure (the poses unknown); with them: the fixture procedure (each\n"
      "row's jig pose, --jig-std-deg its accuracy). Readings are weighted by the realistic\n"
      "sensors' std. Output: an identified-geometry YAML (the geometry file's keys plus\n"
      "`identified`: offsets, harmonics, plays, leg errors, each parameter's std, their\n"
      "correlations), which --geometry takes (spmtwin fkm then corrects its readings and\n"
      "reads them through the identified legs); parameters the data cannot separate are\n"
      "reported unobservable and kept nominal (or, with --leg-tolerance-deg, held by the\n"
      "tolerance). Exit 2 for a malformed file, a NaN reading, too few poses, an unknown\n"
      "parameter or an identified value no device of this kind has.");
  calibrate->add_option("--in", calibrate_options->in, "Bench CSV (default: standard input)");
  calibrate->add_option("--out", calibrate_options->out,
                        "Identified-geometry YAML (default: standard output)");
  calibrate->add_option("--geometry", calibrate_options->geometry,
                        "The nominal geometry YAML (default: docs/CONVENTIONS.md)");
  calibrate->add_option("--parameters", calibrate_options->parameters,
                        "Comma-separated, of: offset_t1A, offset_t1B, offset_t2B, offset_t3B, "
                        "offset_t1C, offset_t2C, offset_t3C, harmonic_<joint>.cos and .sin (an "
                        "encoder's once-per-revolution error), backlash_<joint> (the play "
                        "between link and sensor), B.alpha, B.beta, B.gamma, B.beta1, "
                        "B.eta, B.zeta (C.* too), A.gamma, A.zeta (default: the sensed joints' "
                        "offsets)");
  calibrate
      ->add_option("--jig-std-deg", calibrate_options->jig_std_deg,
                   "The jig's accuracy per axis (deg), for a file with jig poses")
      ->check(CLI::PositiveNumber);
  calibrate
      ->add_option("--leg-tolerance-deg", calibrate_options->leg_tolerance_deg,
                   "The legs' manufacturing tolerance (deg, one std of every leg angle): a "
                   "prior on the leg errors asked, so that what the data cannot see (the "
                   "frames' gauge) takes the least-error device (default 0: none; the "
                   "parameters found dependent are kept nominal)")
      ->check(CLI::Range(0.0, 1.0));
  calibrate->callback([calibrate_options, &exit_code] {
    exit_code = Guarded([&] { return RunCalibrate(*calibrate_options); });
  });
}

void AddIkCommand(CLI::App& app, int& exit_code) {
  auto ik_options = std::make_shared<IkCommandOptions>();
  CLI::App* ik = app.add_subcommand(
      "ik",
      "Inverse kinematics: joint angles from platform orientations (CSV in, CSV out).\n"
      "Input columns qw,qx,qy,qz (unit quaternion of R_0E, w first) and an optional id.\n"
      "Output: id,status,t1A,t1B,t2B,t3B,t1C,t2C,t3C,dexterity,det_A (angles in rad, in\n"
      "the device's working modes). Status unreachable when a leg cannot reach the pose;\n"
      "invalid_input when the quaternion is not finite or its norm is off 1 by > 1e-3.");
  ik->add_flag("--details", ik_options->details, "Also write leg A's inner angles t2A..t5A");
  ik->add_option("--geometry", ik_options->geometry,
                 "Master geometry YAML (default: docs/CONVENTIONS.md)");
  ik->add_option("--in", ik_options->in, "Input CSV (default: standard input)");
  ik->add_option("--out", ik_options->out, "Output CSV (default: standard output)");
  ik->callback(
      [ik_options, &exit_code] { exit_code = Guarded([&] { return RunIk(*ik_options); }); });
}

}  // namespace

void AddKinematicsCommands(CLI::App& app, int& exit_code) {
  AddFkmCommand(app, exit_code);
  AddCalibrateCommand(app, exit_code);
  AddIkCommand(app, exit_code);
}

}  // namespace spmtwin::app
