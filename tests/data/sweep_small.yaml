# A small sweep for the tests: 2 x 2 points x 2 seeds of a 0.3 s run.
name: small
scenario: sweep_small_scenario.yaml
seeds: {first: 3, count: 2}
grid:
  sensors.passive.noise_deg: [0.01, 0.1]
  controllers[0].params.phi_min_theta_deg: [0, 5]
