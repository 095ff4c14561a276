#include "sim/mujoco_model.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <mutex>

#include <fmt/format.h>

namespace spmtwin::sim {
namespace {

thread_local std::string last_warning;
std::atomic<long> message_count{0};
std::mutex last_message_mutex;
std::string last_message;

void Count(const char* message) {
  ++message_count;
  const std::lock_guard<std::mutex> lock(last_message_mutex);
  last_message = message;
}
// MuJoCo 2.2.2's XML loader keeps global state (the last model, for mj_saveLastXML):
// one load at a time.
std::mutex load_mutex;

void ThrowOnError(const char* message) {
  Count(message);
  throw MujocoError(std::string("MuJoCo error: ") + message);
}
void KeepWarning(const char* message) {
  Count(message);
  last_warning = message;
}

constexpr std::array<const char*, mjNWARNING> kWarningNames = {
    "INERTIA", "CONTACTFULL", "CNSTRFULL", "VGEOMFULL", "BADQPOS", "BADQVEL", "BADQACC", "BADCTRL"};

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowOnError;
    mju_user_warning = KeepWarning;
  });
}

long MujocoMessageCount() { return message_count.load(); }

std::string LastMujocoMessage() {
  const std::lock_guard<std::mutex> lock(last_message_mutex);
  return last_message;
}

std::string TakeLastWarning() {
  std::string warning;
  warning.swap(last_warning);
  return warning;
}

ModelPtr LoadModelFile(const std::string& path) {
  InstallMujocoHandlers();
  char error[1000] = "";
  const std::lock_guard<std::mutex> lock(load_mutex);
  ModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  if (!model) throw MujocoError(fmt::format("{}: MuJoCo cannot load the model: {}", path, error));
  return model;
}

ModelPtr LoadModelString(const std::string& xml, const std::string& name) {
  InstallMujocoHandlers();
  // MuJoCo 2.2.2 reads models from files or a virtual file system.
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const std::string file = "model.xml";
  mj_makeEmptyFileVFS(&vfs, file.c_str(), static_cast<int>(xml.size()));
  const int index = mj_findFileVFS(&vfs, file.c_str());
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs.filedata[index]));
  char error[1000] = "";
  const std::lock_guard<std::mutex> lock(load_mutex);
  ModelPtr model(mj_loadXML(file.c_str(), &vfs, error, sizeof error));
  mj_deleteVFS(&vfs);
  if (!model) throw MujocoError(fmt::format("{}: MuJoCo cannot load the model: {}", name, error));
  return model;
}

std::optional<std::string> CustomText(const mjModel* m, const char* name) {
  const int id = mj_name2id(m, mjOBJ_TEXT, name);
  if (id < 0) return std::nullopt;
  // text_size counts the terminating 0.
  return std::string(m->text_data + m->text_adr[id],
                     static_cast<std::size_t>(std::max(0, m->text_size[id] - 1)));
}

int RequireId(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    throw MujocoError(fmt::format("the model has no {} named '{}'", mju_type2Str(type), name));
  }
  return id;
}

int WarningCount(const mjData* d) {
  int count = 0;
  for (int i = 0; i < mjNWARNING; ++i) count += d->warning[i].number;
  return count;
}

std::string WarningSummary(const mjData* d) {
  std::string summary;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number == 0) continue;
    if (!summary.empty()) summary += ", ";
    summary +=
        fmt::format("{} x{}", kWarningNames[static_cast<std::size_t>(i)], d->warning[i].number);
  }
  return summary;
}

std::string MujocoVersion() {
  const int v = mj_version();  // 222 for 2.2.2
  return fmt::format("{}.{}.{}", v / 100, (v / 10) % 10, v % 10);
}

}  // namespace spmtwin::sim
