#include "sim/runner/scenario_seed.h"

#include <fmt/format.h>

#include "io/input_error.h"
#include "src/trajectory/hand_reach.h"

namespace spmtwin::sim {

io::Scenario WithSeed(const io::Scenario& scenario, std::uint32_t seed, SeedDraws draws) {
  io::Scenario s = scenario;
  if (s.random_hand.enabled) {
    s.random_hand.seed = seed;
    s.hand = s.random_hand.Draw(s.duration_s);
    s.hand_description = s.random_hand.Description();
    if (const auto problem = kin::UnreachablePart(s.hand, s.geometry, s.duration_s)) {
      throw io::InputError(fmt::format("{}: hand with seed {}: {}", s.source, seed, *problem));
    }
  }
  // A device file's device is that device whatever the seed: held as with kTrial.
  if (draws == SeedDraws::kTrial || !s.device.device_file_path.empty()) {
    s.sensors.device_seed = scenario.sensors.DeviceSeed();  // the device as the file has it
    s.sensors.seed = seed;
    return s;
  }
  s.sensors.seed = seed;
  if (s.sensors.device_seed) s.sensors.device_seed = seed;
  s.device.seed = seed;
  return s;
}

}  // namespace spmtwin::sim
