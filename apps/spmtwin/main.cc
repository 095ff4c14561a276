// spmtwin: the command line of the digital twin. One executable, one subcommand per job;
// `spmtwin --help` and `spmtwin <command> --help` document each.
#include <CLI/CLI.hpp>

#include "apps/spmtwin/kinematics_commands.h"
#include "apps/spmtwin/sim_commands.h"
#include "apps/spmtwin/study_commands.h"
#include "io/build_info.h"
#include "io/stop_request.h"
#include "sim/mujoco_model.h"

int main(int argc, char** argv) {
  CLI::App app{
      "spmtwin: a physics-simulated digital twin of a special spherical parallel master\n"
      "(Saafi et al. 2020) tele-operating an RCM surgical slave. Angles in rad, lengths in m."};
  const spmtwin::io::BuildInfoData& build = spmtwin::io::BuildInfo();
  app.set_version_flag("--version", "spmtwin " + build.version + " (commit " + build.commit +
                                        "), MuJoCo " + spmtwin::sim::MujocoVersion() + ", " +
                                        build.compiler);
  app.require_subcommand(1);
  spmtwin::io::InstallStopHandlers();
  int exit_code = 0;
  spmtwin::app::AddKinematicsCommands(app, exit_code);
  spmtwin::app::AddSimCommands(app, exit_code);
  spmtwin::app::AddStudyCommands(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;
  }
  return exit_code;
}
