// Where a scenario's controllers come from: the built-ins by name, plugins by loading their
// shared library (dlopen) and checking the table entry it exports.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/scenario_file.h"
#include "sim/controller.h"

namespace spmtwin::sim {

// A controller's table entry, and the library it lives in (null for a built-in): keep it
// as long as anything the entry created lives.
struct ResolvedController {
  const ControllerPlugin* plugin = nullptr;
  std::shared_ptr<void> library;
};

class ControllerRegistry {
 public:
  // The registry of the built-in controllers.
  ControllerRegistry();

  // The entry `spec` names. Throws io::InputError located at the spec for an unknown
  // built-in, a library that is missing or cannot be loaded, one that does not export
  // spmtwin_controller_plugin, or one built for another controller ABI.
  ResolvedController Resolve(const std::string& scenario_path, const io::ControllerSpec& spec);

  // A plugin's library checked without loading it (no code of it runs): the file exists and
  // is an ELF shared object. Throws io::InputError located at the spec otherwise. What the
  // library exports, its ABI version and its params are checked only when it is loaded.
  void CheckPluginFile(const std::string& scenario_path, const io::ControllerSpec& spec) const;

  // "fkm_monitor, teleop", for messages.
  std::string BuiltinNames() const;

 private:
  std::vector<const ControllerPlugin*> builtins_;
  std::map<std::string, ResolvedController> libraries_;  // loaded plugins by path
};

}  // namespace spmtwin::sim
