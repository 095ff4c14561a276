# The sweep machinery's own cost: 1,000 short runs (100 random points x 10 seeds, 1 s
# simulated each: the default scenario cut to 1 s, the three forward models on realistic
# sensors). At the end spmtwin sweep prints the wall time, the runs' own CPU time (each
# run's `cpu_s` row in the shard CSV), wall / (CPU / jobs) and the overhead per run:
#   build/apps/spmtwin sweep sweeps/overhead_1000_runs.yaml --jobs 2 --out out/overhead
name: overhead_1000_runs
scenario: ../sim/scenarios/default.yaml
seeds: 10
set:                       # every point: 1 s, no snapshots
  duration_s: 1
  snapshots.times_s: []
random:
  points: 100
  seed: 3
  keys:
    sensors.passive.noise_deg: {uniform: [0.0, 0.1]}
