# How fast must the tele-operation chain run? The kinematic chain of teleop_default
# (master sensors -> serial FKM -> mapping -> slave IKM) at four control rates, 5 seeds
# (hands) a point. (With the haptic chain, issue 11, the same sweep over the communication
# delay.)
name: teleop_control_rate
scenario: ../sim/scenarios/teleop_default.yaml
seeds: 5
grid:
  control_rate_hz: [125, 250, 500, 1000, 2000]
