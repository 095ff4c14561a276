# The haptic chain's verdicts over the operator (issue 24): the long-hold palpation of
# sim/scenarios/haptic_hold_10s.yaml (judged over 11 s) with the hand as an impedance (hand.operator: the
# relaxed, firm and tense presets of src/teleop/operator_impedance.h) in place of the model's
# stiff weld, at two delays and two tissue stiffnesses, with each passivity layer. A cell's
# verdict holds only when it holds for every operator (docs/haptics.md, "The operator").
#   build/apps/spmtwin sweep sweeps/haptic_operator_sweep.yaml --jobs 2
#   build/apps/spmtwin merge out/haptic_operator_sweep/sweep_*_of_1.csv --out out/haptic_operator.json
#   scripts/verdict_over_operators.py out/haptic_operator.json out/haptic_operator_verdict
name: haptic_operator_sweep
scenario: ../sim/scenarios/haptic_hold_10s.yaml
seeds: 1
set:
  snapshots.times_s: []
grid:
  hand.operator: [relaxed, firm, tense]
  tissue.stiffness_N_per_m: [500, 2000]
  controllers[1].params.delay_s: [0, 0.05]
  controllers[1].params.passivity: [{enabled: false}, {method: tdpn}, {method: wave}]
