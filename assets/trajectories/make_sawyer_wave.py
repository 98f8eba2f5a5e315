#!/usr/bin/env python3
"""Writes sawyer_wave.csv: a smooth 10 s joint trajectory for the Sawyer of the
bed_bathing scene, sampled every 22 ms (the AMI servo period). It starts and
ends at the scene's initial pose with zero velocity, lifts the arm away from
the person and waves the shoulder and wrist joints. Run from this folder:
    python3 make_sawyer_wave.py > sawyer_wave.csv
"""
import math

Q0 = [-0.4698, -0.728, 0.7895, 1.7044, -0.7323, 0.9152, -2.3446]  # bed_bathing.json
NAMES = ["right_j%d" % i for i in range(7)]
PERIOD = 0.022   # s
DURATION = 10.0  # s


def smoothstep(x):
    x = min(1.0, max(0.0, x))
    return x * x * x * (x * (6 * x - 15) + 10)  # C2: zero velocity and acceleration at the ends


def envelope(t):
    return smoothstep(t / 2.0) * smoothstep((DURATION - t) / 2.0)


def sample(t):
    e = envelope(t)
    q = list(Q0)
    q[1] += -0.35 * e                                   # shoulder up, away from the person
    q[3] += -0.30 * e                                   # elbow opens a little
    q[0] += 0.30 * e * math.sin(2 * math.pi * 0.25 * t)  # sweep sideways
    q[5] += 0.35 * e * math.sin(2 * math.pi * 0.5 * t)   # wrist wave
    q[6] += 0.50 * e * math.sin(2 * math.pi * 0.5 * t)
    return q


def main():
    print("t," + ",".join(NAMES))
    n = int(round(DURATION / PERIOD))
    for k in range(n + 1):
        t = k * PERIOD
        print("%.3f," % t + ",".join("%.6f" % v for v in sample(t)))


if __name__ == "__main__":
    main()
