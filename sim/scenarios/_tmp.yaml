control_rate_hz: 1000
controllers:
- builtin: fkm_monitor
  params:
    methods:
    - serial
- builtin: teleop
  params:
    clutch_s:
    - - 3.0
      - 3.8
    grip_scale: 2.0
    insertion_scale: 2.5
    max_insertion_speed_m_s: 0.2
    max_joint_speed_rad_s: 10
    method: serial
    rotation_scale: 1.0
    singularity_margin_deg: 5
    start_insertion_m: 0.08
duration_s: 10
hand:
  kind: random
  max_tilt_deg: 25
  max_torsion_deg: 40
  seed: 4
  segment_s: 2.0
  slider_m:
  - - 0
    - 0
  - - 4.5
    - 0
  - - 6
    - 0.025
  - - 7.5
    - 0.025
  - - 9
    - 0.005
  trigger_rad:
  - - 0
    - 0.15
  - - 6.2
    - 0.15
  - - 6.6
    - 0
  - - 7.6
    - 0
  - - 8
    - 0.3
model: ../../models/teleop.xml
name: teleop_default
output: out/teleop_default
physics_timestep_s: 0.0005
sensors:
  preset: realistic
  seed: 1
