// summary.json's `teleop` object: the run's tracking and events, with force feedback the
// rendered wrench's fidelity and the channel's energies, with a window the stability verdict.
// Every key and its unit: docs/outputs.md.
#pragma once

#include "sim/controller.h"
#include "sim/controllers/teleop_params.h"
#include "src/teleop/teleop_stats.h"

namespace spmtwin::sim {

// The passivity layer's energies over the run (J).
struct TeleopChannelEnergies {
  double dissipated_J = 0.0;  // by the layer: the TDPN's controllers or the waves' damper
  double master_observer_min_J = 0.0, slave_observer_min_J = 0.0;  // < 0: the channel was active
};

// The old criterion, the tissue force's std within this of its mean (percent), reported beside
// the verdict as ratio_below_10_percent; the verdict is the holds' (teleop_summary.cc).
inline constexpr double kStableOscillationPercent = 10.0;

void WriteTeleopSummary(const TeleopOptions& options, const kin::TeleopSummary& summary,
                        const TeleopChannelEnergies& energies, bool feedback, SummaryWriter& out);

}  // namespace spmtwin::sim
