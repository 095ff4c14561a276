# The default scenario (the main job of README.md): 10 s of a surgeon's hand moving the master
# over its whole workspace, the three forward models run on the simulated sensors at
# 1 kHz and compared with the simulated ground truth.
# Paths of inputs are relative to this file; the output folder to the working directory.
name: default
duration_s: 10
physics_timestep_s: 0.0005  # the model's own step (see models/master.xml)
control_rate_hz: 1000
model: ../../models/master.xml          # generated from this geometry (a model of another is refused)
geometry: ../../models/master_default.yaml
# Instead of `model`, a `device` section generates the model in memory, as built (docs/as_built.md,
# "The as-built device"); see sim/scenarios/paper_table2.yaml:
# device:
#   model: master                 # master | master_pinned (Z5A sealed)
#   pin_stiffness_Nm_per_rad: 0   # master_pinned: 0 a rigid seal, > 0 an elastic pin
#   as_built: ../../models/as_built/example.yaml   # one device's errors, or instead:
#   tolerances: {link_angle_std_deg: 0.05, axis_offset_std_m: 2e-5, leg_A_length_std_m: 5e-5}  # drawn per seed
hand:
  kind: random          # random | waypoints | csv
  seed: 1
  segment_s: 1.25       # one random waypoint every 1.25 s, minimum jerk between them
  max_tilt_deg: 30      # the workspace of docs/CONVENTIONS.md
  max_torsion_deg: 50
# The controllers, in the order they run at each control tick: built-ins by name
# (fkm_monitor, teleop) or a plugin by path (`plugin: lib.so`, see examples/), each with its
# `params`. Without this section: one fkm_monitor with its defaults.
controllers:
  - builtin: fkm_monitor     # the forward models on the sensors vs the simulated ground truth
    params:
      methods: [classic, improved, serial]
      classic_tracking: true # classic: Newton from the previous tick, polynomial as fallback
log_solve_time: true    # false: no wall-clock columns, same seed -> same log.csv bit for bit
snapshots:
  times_s: [0, 2.5, 5, 7.5, 10]
  cameras: [oblique, front]
  width: 640
  height: 480
# A video (one H.264 MP4 per camera, ffmpeg; docs/rendering.md): uncomment to have one. It costs
# ~25 ms of CPU per 640x480 frame and camera, drawn off the simulation's thread.
# video: {fps: 30, cameras: [oblique], size: [640, 480]}
# What pictures cost and look like (docs/rendering.md, "Quality"): draft | normal | high.
# render: {quality: normal}
output: out/default
