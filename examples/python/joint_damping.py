"""A controller written in Python: joint-space damping on the master's three motors (the same
law as examples/joint_damping/, the C++ plugin), stepped through spmtwin.Twin.

    PYTHONPATH=build/python python3 examples/python/joint_damping.py [scenario.yaml]

At each control tick the twin pauses after the scenario's own controllers; this script reads
the motor angles the sensors gave (t1A, t1B, t1C), estimates their speed by finite difference
and adds tau = -b * speed to their torques for the tick's control period.
"""
import sys
import time

import numpy as np

import spmtwin

DAMPING_NMS_PER_RAD = 0.01
MOTOR_JOINTS = ("t1A", "t1B", "t1C")


def main():
    scenario = sys.argv[1] if len(sys.argv) > 1 else "sim/scenarios/default.yaml"
    twin = spmtwin.Twin(scenario)
    motors = [next(i for i, name in enumerate(twin.actuators) if name.endswith(j[1:]))
              for j in MOTOR_JOINTS]
    dt = twin.control_period_s
    obs = twin.observation()
    previous = np.array([obs[j] for j in MOTOR_JOINTS])
    ctrl = np.zeros(len(twin.actuators))
    worst_rad = 0.0
    start = time.perf_counter()
    while not twin.done:
        angles = np.array([obs[j] for j in MOTOR_JOINTS])
        ctrl[motors] = -DAMPING_NMS_PER_RAD * (angles - previous) / dt
        previous = angles
        obs = twin.step(ctrl)
        if "classic_error_rad" in obs and np.isfinite(obs["classic_error_rad"]):
            worst_rad = max(worst_rad, obs["classic_error_rad"])
    wall_s = time.perf_counter() - start
    print(f"{twin.status} after {twin.time_s:.3f} s simulated, {twin.tick + 1} ticks in "
          f"{wall_s:.2f} s ({twin.time_s / wall_s:.1f}x real time); classic error max "
          f"{worst_rad:.3g} rad")
    return 0 if twin.status == "ok" else 1


if __name__ == "__main__":
    sys.exit(main())
