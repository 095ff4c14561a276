// One scenario over many seeds (sweeps, Monte Carlo): the scenario's random parts drawn again
// for each run's seed.
#pragma once

#include <cstdint>

#include "io/scenario_file.h"

namespace spmtwin::sim {

// What a campaign's seed draws again: the device and the trial (kBoth: another device per
// seed), or the trial alone (kTrial: the scenario's own device held, its as-built errors, its
// sensors' offsets, harmonic phases and plays, its fixture error and bench procedures; only
// the hand and the readings' noise drawn again).
enum class SeedDraws { kBoth, kTrial };

// The scenario with its random draws (random hand, sensor noise, and with kBoth the sensors'
// errors, the random fixture error, a device drawn from tolerances) made from `seed` instead;
// throws io::InputError, naming the scenario file and the seed, if the new hand leaves the
// master's reach. A scenario whose device is a device file (`device: {file: ...}`) holds it
// with either kind: only its trial is drawn again.
io::Scenario WithSeed(const io::Scenario& scenario, std::uint32_t seed,
                      SeedDraws draws = SeedDraws::kBoth);

}  // namespace spmtwin::sim
