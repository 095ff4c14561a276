# Haptic palpation with a long hold (issue 24: a verdict from holds of at least 10 s): the
# palpation of haptic_palpation.yaml, the press held 11.5 s instead of 1.5 s and judged over
# 11 s (4.3-15.3 s), so that a slow growth or drift has the time to show. Otherwise the same:
# the surgeon tilts the handle 8 deg, pushes the grip to press the instrument ~1 cm into soft
# tissue (500 N/m), feels it through the master's motors, holds, and lets go. The master's
# motors hold it against gravity and render the tissue's moment
# about the RCM (through J^T) and its push along the instrument (the grip's slider motor);
# realistic master sensors; the passivity controller on.
name: haptic_hold_10s
duration_s: 18
physics_timestep_s: 0.0005
control_rate_hz: 1000
model: ../../models/teleop.xml
tissue: {stiffness_N_per_m: 500, damping_Ns_per_m: 2}   # a soft organ
hand:
  kind: waypoints
  waypoints:
    - {time_s: 0.0, q: [1, 0, 0, 0]}
    - {time_s: 1.0, q: [1, 0, 0, 0]}
    - {time_s: 2.0, psi_deg: 0, theta_deg: 8, phi_deg: 0}
    - {time_s: 18.0, psi_deg: 0, theta_deg: 8, phi_deg: 0}
  slider_m: [[0, 0], [2.0, 0], [4.0, 0.016], [15.5, 0.016], [17.0, 0]]   # press, hold, release
  trigger_rad: [[0, 0], [18, 0]]
sensors: {preset: realistic, seed: 1}
controllers:
  - builtin: gravity_compensation   # the handle stays where the hand leaves it
  - builtin: teleop
    params:
      method: classic   # base encoders only: serial reads the 12-bit passive encoders, whose
                        # noise makes the instrument chatter on the tissue (46 % force
                        # oscillation against 0.2 %, docs/haptics.md)
      insertion_scale: 2.5          # 2 cm of grip travel: 5 cm of insertion
      start_insertion_m: 0.08       # the jaws 3.4 cm above the tissue
      force_feedback: {source: sensor, scale: 1.0}   # 1: the slave's wrench, power for power
      delay_s: 0.0
      passivity: {enabled: true}    # tdpn: no delay here. Under delay use {method: wave}: wave
                                    # variables hold 2000 N/m at 50 ms where the TDPN chatters
                                    # (docs/haptics.md, "Delay and passivity")
      follow_error_deg: 10
      stability_window_s: [[4.3, 15.3]]  # the hand holds still, pressing: the verdict
      command_filter_hz: 20         # the realistic sensors' noise kept off the slave
snapshots:
  times_s: [10]
  cameras: [instrument]
output: out/haptic_hold_10s
