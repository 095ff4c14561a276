# What encoder does leg B's elbow need? The serial method reads theta2B (with theta1B and
# theta3B); this sweep runs the paper_device preset (sim/scenarios/paper_table2.yaml, the
# Table 2 experiment on the device as built) with theta2B's encoder resolution and noise
# swept, 10 seeds a point. The paper's device: 4096 counts, 0.03 deg.
#   build/apps/spmtwin sweep sweeps/theta2B_encoder.yaml --jobs 2 --out out/theta2B_encoder
#   build/apps/spmtwin merge out/theta2B_encoder/sweep_*_of_*.csv --out out/theta2B_encoder.json
#   scripts/plot_sweep.py out/theta2B_encoder.json out/theta2B_encoder_plots
name: theta2B_encoder
scenario: ../sim/scenarios/paper_table2.yaml   # relative to this file
seeds: 10                                      # per point: seeds 1..10 (or {first: 1, count: 10})
grid:                                          # every combination, the last key fastest
  sensors.joints.theta2B.counts_per_rev: [1024, 4096, 16384, 65536]
  sensors.joints.theta2B.noise_deg: [0.003, 0.03, 0.1]
