#include "sim/controllers/teleop_summary.h"

#include <cmath>

namespace spmtwin::sim {
namespace {

constexpr double kDeg = kin::kRadToDeg;

void WriteTracking(const TeleopOptions& options, const kin::TeleopSummary& t, SummaryWriter& out) {
  out.Text("method", kin::MethodName(options.method));
  out.Number("tracking_rms_rad", t.tracking_rad.rms());
  out.Number("tracking_rms_deg", t.tracking_rad.rms() * kDeg);
  out.Number("tracking_max_rad", t.tracking_rad.max());
  out.Number("tracking_max_deg", t.tracking_rad.max() * kDeg);
  out.Number("tip_tracking_rms_m", t.tip_error_m.rms());
  out.Integer("engagements", t.engage_jump_rad.count());
  out.Number("engage_jump_max_rad", t.engage_jump_rad.max());
  out.Number("engage_jump_max_deg", t.engage_jump_rad.max() * kDeg);
  out.Number("command_step_max_rad", t.command_step_rad.max());
}

void WriteEvents(const TeleopOptions& options, const kin::TeleopSummary& t, SummaryWriter& out) {
  const kin::TeleopEventCounts& n = t.ticks;
  out.Integer("clutched_ticks", n.clutched);
  out.Integer("fkm_hold_ticks", n.fkm_hold);
  out.Integer("limited_ticks", n.limited);
  out.Integer("rate_limited_ticks", n.rate_limited);
  out.Integer("unreachable_ticks", n.unreachable);
  out.Integer("margin_held_ticks", n.margin_held);
  out.Number("singularity_margin_min_rad", t.singularity_margin_rad.min());
  out.Number("singularity_margin_min_deg", t.singularity_margin_rad.min() * kDeg);
  out.Integer("tissue_contact_ticks", n.tissue_contact);
  out.Number("free_tracking_rms_deg", t.free_tracking_rad.rms() * kDeg);
  out.Number("contact_tracking_rms_deg", t.contact_tracking_rad.rms() * kDeg);
  out.Number("free_tip_rms_m", t.free_tip_error_m.rms());
  out.Number("contact_tip_rms_m", t.contact_tip_error_m.rms());
  out.Integer("fault_ticks", n.fault);
  out.Number("fault_time_s", t.fault_time_s);
  out.Number("delay_s", options.haptics.delay_s);
  out.Integer("alignment_refused_ticks", n.alignment_refused);
  out.Integer("insertion_floored_ticks", n.insertion_floored);
  out.Number("clutch_offset_change_max_deg", t.clutch_offset_change_rad.max() * kDeg);
}

double PercentOf(double part, double whole) { return whole > 0.0 ? 100.0 * part / whole : 0.0; }

void WriteForceFeedback(const HapticOptions& h, const kin::TeleopSummary& t,
                        const TeleopChannelEnergies& energies, SummaryWriter& out) {
  out.BeginObject("force_feedback");
  out.Number("scale", h.feedback_scale);
  const double moment_peak = t.environment_moment_Nm.max(),
               axial_peak = t.environment_axial_N.max();
  out.Number("environment_moment_peak_Nm", moment_peak);
  out.Number("moment_rms_error_Nm", t.moment_error_Nm.rms());
  out.Number("moment_rms_error_percent_of_peak", PercentOf(t.moment_error_Nm.rms(), moment_peak));
  out.Number("environment_axial_peak_N", axial_peak);
  out.Number("axial_rms_error_N", t.axial_error_N.rms());
  out.Number("axial_rms_error_percent_of_peak", PercentOf(t.axial_error_N.rms(), axial_peak));
  out.Integer("saturated_ticks", t.ticks.feedback_saturated);
  out.Integer("passivity_controller", h.passivity);
  out.Text("passivity_method", !h.passivity ? "off" : h.wave() ? "wave" : "tdpn");
  out.Number("passivity_dissipated_J", energies.dissipated_J);
  out.Number("master_observer_min_J", energies.master_observer_min_J);
  out.Number("slave_observer_min_J", energies.slave_observer_min_J);
  out.Integer("master_pc_ticks", t.ticks.master_pc);
  out.Integer("slave_pc_ticks", t.ticks.slave_pc);
  if (h.wave()) {
    out.Number("wave_compliance_max_deg", t.wave_compliance_rad.max() * kDeg);
    out.Number("wave_compliance_max_m", t.wave_compliance_m.max());
  }
  out.EndObject();
}

void WriteHold(const char* name, const kin::HoldVerdict& v, SummaryWriter& out) {
  out.BeginObject(name);
  out.Integer("steady", v.steady ? 1 : 0);
  out.Number("drift_percent", v.drift_percent);
  out.Number("amplitude_percent", v.amplitude_percent);
  out.Number("envelope_growth", v.envelope_growth);
  out.Text("reason", v.reason);
  out.EndObject();
}

void WriteStability(const HapticOptions& h, const kin::TeleopSummary& t, SummaryWriter& out) {
  // std over |mean| in percent (100 without a mean: no force held is no verdict of stability)
  const auto oscillation = [](const kin::RunningStats& force) {
    return std::abs(force.mean()) > 0.0 ? 100.0 * force.population_std() / std::abs(force.mean())
                                        : 100.0;
  };
  const double oscillation_percent = oscillation(t.window_tissue_force_N);
  out.BeginObject("stability");
  out.Number("window_start_s", h.stability_window_s.first);
  out.Number("window_end_s", h.stability_window_s.second);
  out.Number("tissue_force_mean_N", t.window_tissue_force_N.mean());
  out.Number("tissue_force_std_N", t.window_tissue_force_N.population_std());
  out.Number("oscillation_percent", oscillation_percent);
  out.Integer("left_tissue_ticks", t.window_left_tissue_ticks);
  out.Number("contact_force_mean_N", t.window_contact_force_N.mean());
  out.Number("contact_force_std_N", t.window_contact_force_N.population_std());
  out.Number("contact_oscillation_percent", oscillation(t.window_contact_force_N));
  out.Integer("contact_lost_ticks", t.window_contact_lost_ticks);
  // The verdict, from the samples of both forces (drift, amplitude, envelope growth:
  // src/teleop/hold_steadiness.h): the tissue model's, which its damper smooths, and the
  // contact's, which it does not; the ratio above is a figure beside it, not the verdict (it
  // passes growths, drifts and limit cycles: issue 24).
  const kin::HoldVerdict tissue = t.window_tissue_hold.Judge();
  const kin::HoldVerdict contact = t.window_contact_hold.Judge();
  WriteHold("tissue_hold", tissue, out);
  WriteHold("contact_hold", contact, out);
  const bool stable = tissue.steady && contact.steady && t.window_left_tissue_ticks == 0;
  out.Integer("stable", stable);
  out.Text("unstable_because", stable                           ? ""
                               : t.window_left_tissue_ticks > 0 ? "the instrument left the tissue"
                               : !tissue.steady                 ? "tissue force: " + tissue.reason
                                                : "contact force: " + contact.reason);
  out.Integer("ratio_below_10_percent", oscillation_percent < kStableOscillationPercent);
  out.EndObject();
}

}  // namespace

void WriteTeleopSummary(const TeleopOptions& options, const kin::TeleopSummary& summary,
                        const TeleopChannelEnergies& energies, bool feedback, SummaryWriter& out) {
  out.BeginObject("teleop");
  WriteTracking(options, summary, out);
  WriteEvents(options, summary, out);
  if (feedback) WriteForceFeedback(options.haptics, summary, energies, out);
  if (options.haptics.has_stability_window()) WriteStability(options.haptics, summary, out);
  out.EndObject();
}

}  // namespace spmtwin::sim
