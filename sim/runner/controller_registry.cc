#include "sim/runner/controller_registry.h"

#include <dlfcn.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "io/yaml_fields.h"
#include "sim/controllers/builtin_controllers.h"

namespace spmtwin::sim {
namespace {

// What makes `path` no plugin library, read from its file alone ("" when it is an ELF shared
// object): a missing file, or another kind of file.
std::string PluginFileProblem(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return fmt::format("no such file: {}", path);
  // The ELF header: magic, then (offset 16, little-endian on the machines spmtwin runs on)
  // the object's type, ET_DYN (3) for a shared object.
  std::ifstream in(path, std::ios::binary);
  unsigned char header[18] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  const bool elf = in.gcount() == sizeof header && header[0] == 0x7f && header[1] == 'E' &&
                   header[2] == 'L' && header[3] == 'F';
  if (!elf || header[16] != 3 || header[17] != 0)
    return fmt::format("{} is not a shared library (an ELF shared object)", path);
  return "";
}

// Loads a plugin library and reads its table entry; `fail` throws the located error.
template <typename Fail>
ResolvedController LoadPlugin(const std::string& path, Fail&& fail) {
  if (const std::string problem = PluginFileProblem(path); !problem.empty()) fail(problem);
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) fail(fmt::format("cannot load the library: {}", dlerror()));
  std::shared_ptr<void> library(handle, [](void* h) { dlclose(h); });
  using EntryFunction = const ControllerPlugin* (*)();
  const auto entry =
      reinterpret_cast<EntryFunction>(dlsym(handle, SPMTWIN_CONTROLLER_PLUGIN_SYMBOL));
  if (entry == nullptr) {
    fail(
        fmt::format("{} does not export {}() (write SPMTWIN_EXPORT_CONTROLLER_PLUGIN in it, see "
                    "sim/controller.h)",
                    path, SPMTWIN_CONTROLLER_PLUGIN_SYMBOL));
  }
  const ControllerPlugin* plugin = entry();
  if (plugin == nullptr)
    fail(fmt::format("{}: {}() returned no controller", path, SPMTWIN_CONTROLLER_PLUGIN_SYMBOL));
  if (plugin->abi_version != kControllerAbiVersion) {
    fail(
        fmt::format("{} was built for controller ABI version {}, this spmtwin has version {}: "
                    "rebuild it against "
                    "this spmtwin's sim/controller.h",
                    path, plugin->abi_version, kControllerAbiVersion));
  }
  if (plugin->create == nullptr || plugin->name == nullptr)
    fail(fmt::format("{}: the table entry has no create function or name", path));
  return {plugin, std::move(library)};
}

}  // namespace

ControllerRegistry::ControllerRegistry() {
  const auto builtins = BuiltinControllers();
  builtins_.assign(builtins.begin(), builtins.end());
}

std::string ControllerRegistry::BuiltinNames() const {
  std::string names;
  for (const ControllerPlugin* plugin : builtins_)
    names += (names.empty() ? "" : ", ") + std::string(plugin->name);
  return names;
}

void ControllerRegistry::CheckPluginFile(const std::string& scenario_path,
                                         const io::ControllerSpec& spec) const {
  const io::YamlMap entry(spec.entry, scenario_path, spec.where);
  if (const std::string problem = PluginFileProblem(spec.path); !problem.empty())
    entry.Fail("plugin", problem);
}

ResolvedController ControllerRegistry::Resolve(const std::string& scenario_path,
                                               const io::ControllerSpec& spec) {
  const io::YamlMap entry(spec.entry, scenario_path, spec.where);
  if (!spec.is_plugin) {
    for (const ControllerPlugin* plugin : builtins_) {
      if (spec.name == plugin->name) return {plugin, nullptr};
    }
    entry.Fail("builtin",
               fmt::format(
                   "unknown controller '{}' (built-in: {}; or `plugin: PATH` for a shared library)",
                   spec.name, BuiltinNames()));
  }
  if (const auto loaded = libraries_.find(spec.path); loaded != libraries_.end())
    return loaded->second;
  ResolvedController resolved =
      LoadPlugin(spec.path, [&](const std::string& what) { entry.Fail("plugin", what); });
  libraries_[spec.path] = resolved;
  return resolved;
}

}  // namespace spmtwin::sim
