// Plugins that go wrong in each way the loader must report, built from this one file with
// TEST_PLUGIN_MODE set to one of the modes below (tests/CMakeLists.txt).
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "sim/controller.h"

#define MODE_NO_SYMBOL 1
#define MODE_WRONG_ABI 2
#define MODE_THROWS_AT_BUILD 3
#define MODE_THROWS_AT_TICK 4
#define MODE_MARKS_ITS_LOADING 5  // a constructor writes $SPMTWIN_TEST_PLUGIN_MARKER at dlopen

#if TEST_PLUGIN_MODE == MODE_MARKS_ITS_LOADING
// Runs when the library is loaded, before anything spmtwin asks of it: what a scenario's
// plugin can do, and what a validation must never let happen.
__attribute__((constructor)) static void MarkLoading() {
  if (const char* marker = std::getenv("SPMTWIN_TEST_PLUGIN_MARKER")) {
    if (std::FILE* f = std::fopen(marker, "a")) {
      std::fputs("loaded\n", f);
      std::fclose(f);
    }
  }
}
#endif

namespace {

class Faulty final : public spmtwin::sim::Controller {
 public:
  void Update(const spmtwin::sim::ControlTick& tick, spmtwin::sim::ActuatorCommands&) override {
    if (TEST_PLUGIN_MODE == MODE_THROWS_AT_TICK && tick.index == 100)
      throw std::runtime_error("sensor cable cut");
  }
  void Record(const spmtwin::sim::ControlTick& tick, spmtwin::sim::LogRow& row) override {
    row.Integer("faulty_tick", tick.index);
  }
};

std::unique_ptr<spmtwin::sim::Controller> Create(const spmtwin::sim::ControllerContext&) {
  if (TEST_PLUGIN_MODE == MODE_THROWS_AT_BUILD) throw std::runtime_error("no motor here");
  return std::make_unique<Faulty>();
}

const spmtwin::sim::ControllerPlugin kPlugin = {TEST_PLUGIN_MODE == MODE_WRONG_ABI
                                                    ? spmtwin::sim::kControllerAbiVersion + 41
                                                    : spmtwin::sim::kControllerAbiVersion,
                                                "faulty", "a plugin that fails on purpose", Create};

}  // namespace

#if TEST_PLUGIN_MODE != MODE_NO_SYMBOL
SPMTWIN_EXPORT_CONTROLLER_PLUGIN(kPlugin)
#else
// The entry exists but is not exported under the expected name.
extern "C" __attribute__((visibility("default"))) const spmtwin::sim::ControllerPlugin*
some_other_name() {
  return &kPlugin;
}
#endif
