// RAII ownership of MuJoCo's model and data, loading with errors as exceptions, and a
// watch on MuJoCo's warnings (a diverging simulation must stop the run, not limp on).
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

namespace spmtwin::sim {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// MuJoCo refused a model or hit a fatal error.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads an MJCF file or string; throws MujocoError with MuJoCo's message (and the path).
ModelPtr LoadModelFile(const std::string& path);
ModelPtr LoadModelString(const std::string& xml, const std::string& name = "<string>");

// The MuJoCo library's version, e.g. "2.2.2" (mj_version() of the library loaded).
std::string MujocoVersion();

// Id of a named object; throws MujocoError when the model has none of that name.
int RequireId(const mjModel* m, mjtObj type, const std::string& name);

// The data of the model's custom text `name` (MJCF <custom><text>), if it has one.
std::optional<std::string> CustomText(const mjModel* m, const char* name);

// Installs handlers (once per process) so that MuJoCo's fatal errors throw MujocoError
// instead of exiting, and its warnings are kept for WarningText().
void InstallMujocoHandlers();

// The last warning MuJoCo printed through its handler ("" if none), then clears it.
std::string TakeLastWarning();

// How many warnings and errors MuJoCo has reported through the handlers in this process
// (any thread), and the text of the last one: a test fails when MuJoCo spoke during it.
long MujocoMessageCount();
std::string LastMujocoMessage();

// Total count of warnings recorded in d->warning (all kinds).
int WarningCount(const mjData* d);
// Names of the kinds with a non-zero count, e.g. "BADQACC x3".
std::string WarningSummary(const mjData* d);

}  // namespace spmtwin::sim
