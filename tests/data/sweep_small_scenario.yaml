# The scenario of tests/data/sweep_small.yaml: a short noisy run of the master.
name: sweep_small
duration_s: 0.3
model: ../../models/master.xml
hand: {kind: random, seed: 1, segment_s: 0.3}
controllers:
  - builtin: fkm_monitor
    params: {methods: [classic, serial], phi_min_theta_deg: 5}
sensors: {preset: realistic, seed: 1}
