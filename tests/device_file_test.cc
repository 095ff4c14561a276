// The device file (io/device_file.h): a run's device.yaml reloaded is that device again, bit
// for bit, and a device file that does not fit its scenario is refused at its key.
#include "io/device_file.h"

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "io/input_error.h"
#include "sim/runner/scenario_runner.h"
#include "sim/runner/scenario_seed.h"
#include "tests/mujoco_fixture.h"
#include "tests/test_support.h"

namespace spmtwin::sim {
namespace {

namespace fs = std::filesystem;
using io::Scenario;

class DeviceFile : public testing::MujocoTest {};

std::string Write(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
  return file.string();
}

// A device with every random part: drawn link angles, axis offsets and leg A lengths, its
// sensors' harmonic phases, plays and residual offsets, its fixture's error; its own seed (7)
// apart from the trial's (3).
const std::string kDeviceDrawn =
    "device: {model: master, seed: 7, tolerances: {link_angle_std_deg: 0.05, "
    "axis_offset_std_m: 1e-4, leg_A_length_std_m: 2e-4}}\n";
std::string Trial(const std::string& device, const std::string& sensors_extra = "") {
  return "duration_s: 1\nlog_solve_time: false\n" + device +
         "hand: {kind: random, seed: 3, segment_s: 0.5}\n"
         "sensors:\n  preset: realistic\n  seed: 3\n"
         "  base: {harmonic_deg: 0.2, residual_offset_std_deg: 0.03}\n"
         "  passive: {residual_offset_std_deg: 0.03}\n"
         "  joints: {theta2B: {backlash_deg: 0.16, harmonic_deg: 1.3}" +
         sensors_extra +
         "}\n"
         "calibration: {reference: {psi_deg: 0, theta_deg: 0, phi_deg: 0}, "
         "fixture_error_std_deg: 0.07, samples: 20}\n";
}

// The first line that differs, for a readable failure.
std::string FirstDifference(const std::string& a, const std::string& b) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i] != b[i]) return "line " + std::to_string(line);
    if (a[i] == '\n') ++line;
  }
  return a.size() == b.size() ? "none" : "the ends (sizes differ)";
}

TEST_F(DeviceFile, ADeviceReloadedIsTheSameRunBitForBit) {
  const fs::path dir = testing::FreshTestDir();
  const Scenario drawn = LoadScenario(Write(dir / "drawn.yaml", Trial(kDeviceDrawn)));
  const RunSummary first = RunScenario(drawn, (dir / "first").string(), nullptr);
  ASSERT_EQ(first.status, RunStatus::kOk) << first.message;
  const fs::path device_file = dir / "first" / "device.yaml";
  ASSERT_TRUE(fs::is_regular_file(device_file));

  const Scenario reloaded = LoadScenario(
      Write(dir / "reloaded.yaml", Trial("device: {model: master, file: first/device.yaml}\n")));
  EXPECT_EQ(reloaded.device.Errors().B.alpha_rad, drawn.device.Errors().B.alpha_rad);
  EXPECT_TRUE(reloaded.device.Errors().A.axis_offset_m[1] ==
              drawn.device.Errors().A.axis_offset_m[1]);
  EXPECT_EQ(reloaded.sensors.DeviceSeed(), 7u);
  const RunSummary second = RunScenario(reloaded, (dir / "second").string(), nullptr);
  ASSERT_EQ(second.status, RunStatus::kOk) << second.message;
  const std::string log_first = testing::ReadFile(dir / "first" / "log.csv");
  const std::string log_second = testing::ReadFile(dir / "second" / "log.csv");
  ASSERT_FALSE(log_first.empty());
  EXPECT_TRUE(log_first == log_second)
      << "first difference: " << FirstDifference(log_first, log_second);
  // The reloaded run's device file is the same device (its written_by line aside).
  const std::regex written_by("(^|\n)(# One master as|written_by:)[^\n]*");
  EXPECT_EQ(std::regex_replace(testing::ReadFile(dir / "second" / "device.yaml"), written_by, ""),
            std::regex_replace(testing::ReadFile(device_file), written_by, ""));

  // A campaign's seed draws the trial again, never the device of a file.
  const Scenario reseeded = WithSeed(reloaded, 11, SeedDraws::kBoth);
  EXPECT_EQ(reseeded.device.Errors().C.beta_rad, drawn.device.Errors().C.beta_rad);
  EXPECT_EQ(reseeded.sensors.DeviceSeed(), 7u);
  EXPECT_EQ(reseeded.sensors.seed, 11u);
  // While the drawn device is another one with another seed.
  EXPECT_NE(WithSeed(drawn, 11, SeedDraws::kBoth).device.Errors().C.beta_rad,
            drawn.device.Errors().C.beta_rad);
}

// The error of loading `scenario` with the device file `device_text` ("" when it loads).
std::string ErrorOf(const std::string& device_text, const std::string& scenario) {
  const fs::path dir = testing::FreshTestDir();
  Write(dir / "device.yaml", device_text);
  try {
    LoadScenario(Write(dir / "scenario.yaml", scenario));
    return "";
  } catch (const io::InputError& error) {
    return error.what();
  }
}

// `text` with the first match of `pattern` replaced.
std::string Edit(const std::string& text, const std::string& pattern, const std::string& with) {
  return std::regex_replace(text, std::regex(pattern), with,
                            std::regex_constants::format_first_only);
}

TEST_F(DeviceFile, ADeviceThatDoesNotFitItsScenarioIsRefusedAtItsKey) {
  const fs::path dir = testing::FreshTestDir();
  const Scenario drawn = LoadScenario(Write(dir / "drawn.yaml", Trial(kDeviceDrawn)));
  const std::string device = io::DeviceFileText(io::DeviceRecordOf(drawn), "device_file_test");
  const std::string reload = Trial("device: {file: device.yaml}\n");
  ASSERT_EQ(ErrorOf(device, reload), "");

  const auto expect_refused = [&](const std::string& text, const std::string& scenario,
                                  const std::string& key, const std::string& why) {
    const std::string error = ErrorOf(text, scenario);
    EXPECT_NE(error.find("device.yaml"), std::string::npos) << error;
    EXPECT_NE(error.find(key), std::string::npos) << "expected the key " << key << ": " << error;
    EXPECT_NE(error.find(why), std::string::npos) << "expected '" << why << "': " << error;
  };
  // Another nominal geometry, another sensor of the same joint: another device.
  expect_refused(Edit(device, "alpha_rad: [^\n]*", "alpha_rad: 0.8"), reload, "geometry.alpha_rad",
                 "another device");
  expect_refused(device, Trial("device: {file: device.yaml}\n", ", theta3B: {backlash_deg: 0.2}"),
                 "sensors.theta3B.backlash_rad", "another device");
  // The scenario without the sensors or the bench calibration the device had.
  const std::string no_sensors =
      "duration_s: 1\ndevice: {file: device.yaml}\nhand: {kind: random, seed: 3, segment_s: 0.5}\n";
  expect_refused(device, no_sensors, "sensors", "no `sensors` section");
  // A play position outside the play; an unknown key; a number that is not one.
  expect_refused(Edit(device, "play_at_fixture_rad: [^,]*", "play_at_fixture_rad: 0.1"), reload,
                 "play_at_fixture_rad", "");
  expect_refused(device + "temperature_K: 300\n", reload, "temperature_K", "");
  expect_refused(Edit(device, "device_seed: [0-9]+", "device_seed: seven"), reload, "device_seed",
                 "");
  expect_refused(Edit(device, "format: [^\n]*", "format: something else"), reload, "format",
                 "spmtwin device 1");
  // A device file gives the whole device: no seed or tolerances beside it (the scenario's
  // key is refused, in the scenario's file).
  const std::string error = ErrorOf(device, Trial("device: {file: device.yaml, seed: 4}\n"));
  EXPECT_NE(error.find("scenario.yaml:3"), std::string::npos) << error;
  EXPECT_NE(error.find("device.seed: the device file gives the whole device"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace spmtwin::sim
