# The paper's experiment (Saafi et al. 2020, section 5, Table 2) on a population of devices as
# the parts allow: every error source a distribution whose width comes from a datasheet or a
# standard (docs/as_built.md, "What real parts have"), nothing fitted to Table 2. Each seed
# draws another device and another trial; scripts/paper_population.py runs 400 and says where
# the paper's six figures fall among them (docs/paper.md, "Table 2 predicted"):
#   /usr/bin/python3 scripts/paper_population.py --out out/paper_population
name: paper_population
duration_s: 20
physics_timestep_s: 0.0005
control_rate_hz: 1000
device:
  model: master_pinned           # Z5A sealed: phi = 0 by construction
  pin_stiffness_Nm_per_rad: 1000  # an ISO 8752 spring pin in an aluminium hub (our estimate)
  tolerances:
    link_angle_std_deg: 0.111    # ISO 2768-1 class m, +-20' for 50-120 mm parts, as 3 sigma
    axis_offset_std_m: 5.0e-6    # bores made in one set-up, 0.015 mm as 3 sigma
    leg_A_length_std_m: 6.7e-5   # ISO 2768-1 class m, +-0.2 mm for 30-120 mm, as 3 sigma
hand:
  kind: random
  seed: 1
  segment_s: 1.5
  zero_self_rotation: true       # psi and theta move, phi stays 0 all the way
  max_tilt_deg: 30
  max_torsion_deg: 50
controllers:
  - builtin: fkm_monitor
    params:
      methods: [classic, improved, serial, fused]
      phi_reference: zero        # the paper's measure: phi should be 0, any phi is error
      phi_min_theta_deg: 5       # phi is undefined at theta = 0 (docs/paper.md)
sensors:
  preset: realistic              # 2^17-count optical encoders on the base motors, 12-bit magnetic ones on the passive joints
  seed: 1
  # the capstan: ISO 2768-2 run-out class K-L on a 40 mm drum, 0.14-0.36 deg: the middle; the
  # cable's stretch under the pulleys' friction, 0.01-0.03 deg: the middle; the bearings'
  # clearance after calibration, ISO 5753-1 group N across a 10 mm pair, 0.01-0.08 deg: the middle
  base: {harmonic_deg: 0.25, backlash_deg: 0.02, residual_offset_std_deg: 0.045}
  # the magnetic encoders, all alike: AS5045 datasheet, +-0.5 deg with the magnet centred; the
  # coupling's play, ISO 286 H7/g6 on a 1-3 mm shaft, 10 um of the 2-18 um clearance at a set
  # screw (18 um: 0.7 deg): 0.39 deg; the same bearings' residual
  passive: {harmonic_deg: 0.5, backlash_deg: 0.39, residual_offset_std_deg: 0.045}
calibration:
  reference: {psi_deg: 0, theta_deg: 0, phi_deg: 0}  # the platform blocked at home
  fixture_error_std_deg: 0.1     # a block held by hand, 0.1-0.2 deg: its better end
  samples: 200
output: out/paper_population
