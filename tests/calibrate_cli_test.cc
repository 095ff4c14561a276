// `spmtwin calibrate` end to end: bench readings of a device with known zero offsets give an
// identified geometry with those offsets, which `spmtwin fkm --geometry` then takes off the
// readings; the fixture procedure; and bad bench files refused with exit code 2 and the line.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/csv_table.h"
#include "io/identified_file.h"
#include "src/calibration/identification.h"
#include "src/master/workspace.h"
#include "src/math/rotation.h"
#include "tests/test_support.h"

namespace spmtwin {
namespace {

namespace fs = std::filesystem;
using kin::MasterJoint;
const std::string kCli = SPMTWIN_CLI_PATH;

kin::MasterJointArray Offsets() {
  kin::MasterJointArray o{};
  o[kin::Index(MasterJoint::k1A)] = 0.0031;
  o[kin::Index(MasterJoint::k1B)] = -0.0022;
  o[kin::Index(MasterJoint::k2B)] = 0.0047;
  o[kin::Index(MasterJoint::k3B)] = -0.0013;
  o[kin::Index(MasterJoint::k1C)] = 0.0009;
  return o;
}

// Bench readings of the nominal device with Offsets() at `poses` workspace poses; with
// `jig`, each row's pose too.
std::string BenchCsv(const fs::path& file, int poses, bool jig,
                     std::vector<Eigen::Matrix3d>* truth = nullptr) {
  const kin::AsBuiltDevice device = kin::AsBuiltDevice::Nominal(kin::MasterGeometry::Default());
  std::ofstream out(file);
  out << "t1A,t1B,t2B,t3B,t1C" << (jig ? ",qw,qx,qy,qz" : "") << "\n";
  for (const Eigen::Matrix3d& R : kin::SampleWorkspace(poses, 17)) {
    const kin::MasterJointAngles q = *kin::DeviceReadings(device, Offsets(), R);
    out << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", q.leg_A.theta1, q.leg_B.theta1,
                       q.leg_B.theta2, q.leg_B.theta3, q.leg_C.theta1);
    if (jig) {
      const Eigen::Quaterniond quat(R);
      out << fmt::format(",{:.17g},{:.17g},{:.17g},{:.17g}", quat.w(), quat.x(), quat.y(),
                         quat.z());
    }
    out << "\n";
    if (truth != nullptr) truth->push_back(R);
  }
  return file.string();
}

// `spmtwin fkm --method METHOD --geometry IDENTIFIED --in BENCH`: the largest angle between
// its poses and `truth`, row by row (infinite when it fails, gives fewer rows or a NaN pose).
double WorstFkmError(const std::string& method, const std::string& identified,
                     const std::string& bench, const std::vector<Eigen::Matrix3d>& truth) {
  const testing::CommandRun fkm = testing::RunCommand(
      kCli + " fkm --method " + method + " --geometry " + identified + " --in " + bench);
  EXPECT_EQ(fkm.exit_code, 0) << fkm.err;
  std::istringstream out(fkm.out);
  io::CsvReader csv(out, "fkm output");
  double worst = 0.0;
  for (const Eigen::Matrix3d& R : truth) {
    if (fkm.exit_code != 0 || !csv.Next()) return INFINITY;
    const Eigen::Quaterniond q(csv.Number(csv.Column("qw")), csv.Number(csv.Column("qx")),
                               csv.Number(csv.Column("qy")), csv.Number(csv.Column("qz")));
    const double error = kin::RotationAngleBetween(q.toRotationMatrix(), R);
    if (!std::isfinite(error)) return INFINITY;  // a failed row (NaN pose)
    worst = std::max(worst, error);
  }
  return worst;
}

TEST(Calibrate, TheIdentifiedOffsetsComeOffTheReadingsInFkm) {
  const fs::path dir = testing::FreshTestDir();
  std::vector<Eigen::Matrix3d> truth;
  const std::string bench = BenchCsv(dir / "bench.csv", 40, false, &truth);
  const std::string identified = (dir / "identified.yaml").string();
  const testing::CommandRun run =
      testing::RunCommand(kCli + " calibrate --in " + bench + " --out " + identified);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("redundancy procedure"), std::string::npos) << run.err;
  const io::IdentifiedCalibration c = io::LoadIdentifiedCalibration(identified);
  ASSERT_TRUE(c.present);
  for (MasterJoint joint :
       {MasterJoint::k1A, MasterJoint::k1B, MasterJoint::k2B, MasterJoint::k3B, MasterJoint::k1C}) {
    EXPECT_NEAR(c.correction.offset_rad[kin::Index(joint)], Offsets()[kin::Index(joint)], 1e-9);
  }
  for (const char* method : {"serial", "classic", "fused"})
    EXPECT_LE(WorstFkmError(method, identified, bench, truth), 1e-8) << method;
}

// A device as built (two leg errors) with play on t2B, on a jig: calibrate identifies the
// offsets, the legs and the play, and spmtwin fkm, reading the rows in order (the play's
// direction from their trend) through the identified legs, gives every method's pose back.
// Jig bench readings of `device` at SampleWorkspace(60, 23), t2B's sensor behind a play of
// `play_rad` (its shaft follows the link only when pushed; it starts mid-play).
std::string PlayBenchCsv(const fs::path& file, const kin::AsBuiltDevice& device, double play_rad,
                         std::vector<Eigen::Matrix3d>& truth) {
  const std::size_t t2B = kin::Index(MasterJoint::k2B);
  truth = kin::SampleWorkspace(60, 23);
  std::ofstream out(file);
  out << "t1A,t1B,t2B,t3B,t1C,qw,qx,qy,qz\n";
  double shaft = NAN;
  for (const Eigen::Matrix3d& R : truth) {
    kin::MasterJointArray q = kin::ToArray(*kin::DeviceReadings(device, Offsets(), R));
    const double link = q[t2B];
    shaft =
        std::isfinite(shaft) ? std::clamp(shaft, link - play_rad / 2, link + play_rad / 2) : link;
    q[t2B] = shaft;
    const Eigen::Quaterniond quat(R);
    out << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
                       q[kin::Index(MasterJoint::k1A)], q[kin::Index(MasterJoint::k1B)], q[t2B],
                       q[kin::Index(MasterJoint::k3B)], q[kin::Index(MasterJoint::k1C)], quat.w(),
                       quat.x(), quat.y(), quat.z());
  }
  return file.string();
}

const std::string kPlayParameters =
    " --parameters offset_t1A,offset_t1B,offset_t2B,offset_t3B,offset_t1C,backlash_t2B,B.alpha,"
    "C.beta";

// A device as built (two leg errors) with play on t2B, on a jig: calibrate identifies the
// offsets, the legs and the play, and spmtwin fkm, reading the rows in order (the play's
// direction from their trend) through the identified legs, gives every method's pose back.
TEST(Calibrate, IdentifiedLegsAndPlayAreReadBackByFkm) {
  const fs::path dir = testing::FreshTestDir();
  kin::AsBuiltErrors errors;
  errors.B.alpha_rad = 0.0021;
  errors.C.beta_rad = -0.0017;
  const kin::AsBuiltDevice device(kin::MasterGeometry::Default(), errors);
  constexpr double kPlay = 0.003;  // rad, full width
  const std::size_t t2B = kin::Index(MasterJoint::k2B);
  std::vector<Eigen::Matrix3d> truth;
  const std::string bench = PlayBenchCsv(dir / "bench.csv", device, kPlay, truth);
  const std::string identified = (dir / "identified.yaml").string();
  const testing::CommandRun run =
      testing::RunCommand(kCli + " calibrate --in " + bench + " --out " + identified +
                          " --jig-std-deg 1e-6" + kPlayParameters);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const io::IdentifiedCalibration c = io::LoadIdentifiedCalibration(identified);
  EXPECT_NEAR(c.correction.backlash_rad[t2B], kPlay, 1e-9);
  EXPECT_NEAR(c.leg_errors.B.alpha_rad, errors.B.alpha_rad, 1e-9);
  EXPECT_NEAR(c.leg_errors.C.beta_rad, errors.C.beta_rad, 1e-9);
  for (const char* method : {"serial", "classic", "improved", "fused"})
    EXPECT_LE(WorstFkmError(method, identified, bench, truth), 1e-8) << method;
}

// What no device of this kind has (a play beyond the identified file's 0.1 rad) is refused,
// exit 2, and no file is written that the readers would refuse.
TEST(Calibrate, AnIdentifiedValueBeyondTheFilesLimitsIsRefused) {
  const fs::path dir = testing::FreshTestDir();
  std::vector<Eigen::Matrix3d> truth;
  const std::string bench = PlayBenchCsv(
      dir / "bench.csv", kin::AsBuiltDevice::Nominal(kin::MasterGeometry::Default()), 0.15, truth);
  const fs::path identified = dir / "identified.yaml";
  const testing::CommandRun run =
      testing::RunCommand(kCli + " calibrate --in " + bench + " --out " + identified.string() +
                          " --jig-std-deg 1e-6" + kPlayParameters);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  // (0.13 rad, not 0.15: with so wide a play some moves between poses stay inside it.)
  EXPECT_NE(run.err.find("the identification found backlash_t2B = "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(" rad is beyond 0.1 rad"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(identified));
}

TEST(Calibrate, TheFixtureProcedureNeedsTheJigsAccuracy) {
  const fs::path dir = testing::FreshTestDir();
  const std::string bench = BenchCsv(dir / "jig.csv", 6, true);
  const testing::CommandRun without = testing::RunCommand(kCli + " calibrate --in " + bench);
  EXPECT_EQ(without.exit_code, 2);
  EXPECT_NE(without.err.find("--jig-std-deg"), std::string::npos) << without.err;
  const testing::CommandRun run =
      testing::RunCommand(kCli + " calibrate --in " + bench +
                          " --jig-std-deg 0.001 --parameters "
                          "offset_t1A,offset_t1B,offset_t2B,offset_t3B,offset_t1C,B.alpha --out " +
                          (dir / "id.yaml").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("fixture procedure"), std::string::npos) << run.err;
  const io::IdentifiedCalibration c = io::LoadIdentifiedCalibration((dir / "id.yaml").string());
  EXPECT_NEAR(c.correction.offset_rad[kin::Index(MasterJoint::k2B)],
              Offsets()[kin::Index(MasterJoint::k2B)], 1e-9);
  EXPECT_NEAR(c.leg_errors.B.alpha_rad, 0.0, 1e-9);
}

TEST(Calibrate, BadBenchFilesAreRefusedNamingTheLine) {
  const fs::path dir = testing::FreshTestDir();
  const std::string good = BenchCsv(dir / "good.csv", 20, false);
  std::vector<std::string> lines;
  {
    std::ifstream in(good);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  const auto write = [&](const std::string& name, std::vector<std::string> rows) {
    std::ofstream out(dir / name);
    for (const std::string& row : rows) out << row << "\n";
    return (dir / name).string();
  };
  std::vector<std::string> nan_rows = lines;
  nan_rows[7] = "0.1,0.2,nan,0.3,0.4";
  std::vector<std::string> short_rows = lines;
  short_rows[5] = "0.1,0.2";
  const struct {
    std::string arguments, expected;
  } cases[] = {
      {"--in " + write("nan.csv", nan_rows),
       "nan.csv:8:3: column 't2B': 'nan' is not a finite number"},
      {"--in " + write("short.csv", short_rows), "short.csv:6"},
      {"--in " + write("two.csv", {lines[0], lines[1], lines[2]}),
       "more distinct poses are needed"},
      {"--in " + good + " --parameters offset_t9Z", "unknown parameter 'offset_t9Z'"},
      {"--in " + write("no_leg_B.csv", {"t1A,t1B,t1C", "0,0,0"}), "t2B"},
  };
  for (const auto& c : cases) {
    const testing::CommandRun run = testing::RunCommand(kCli + " calibrate " + c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments << ": " << run.err;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << c.arguments << ": " << run.err;
  }
}

}  // namespace
}  // namespace spmtwin
