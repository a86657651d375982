#!/usr/bin/env python3
"""Writes the shipped reference trajectories of koopman-cli control (docs/control.md).

REF.csv as CONTRACT.md asks: a header `t,<output names>` and one row per sample at the
virtual rigs' Ts = 0.1 s. Every reference holds its first value for the first 10 s (the
default settle time: the arm starts at rest, away from it) and stays inside what an
excitation run of its arm covers (`koopman-cli simulate soft2d|soft3d`, seed 0: soft2d's
angle 0.5...97.8 deg, 5-95 % of samples in 6...85 deg; soft3d's tip within 71 mm of the axis,
median 42 mm, every direction covered beyond 25 mm). Run it here to regenerate the files.
"""
import math

TS = 0.1
SETTLE = 10.0


def write(name, header, duration, value):
    samples = int(round(duration / TS))
    with open(name, "w") as f:
        f.write(",".join(["t"] + header) + "\n")
        for k in range(samples):
            t = k * TS
            f.write(",".join(["%.10g" % t] + ["%.10g" % v for v in value(t)]) + "\n")


def steps(levels, hold):
    def value(t):
        return levels[min(int(max(t - SETTLE, 0.0) // hold) + (1 if t >= SETTLE else 0),
                          len(levels) - 1)]
    return value


# soft2d: the finger's bend angle (deg).
write("soft2d-steps.csv", ["angle"], SETTLE + 6 * 12.0,
      lambda t: [steps([30.0, 60.0, 20.0, 75.0, 45.0, 65.0, 35.0], 12.0)(t)])
write("soft2d-sine.csv", ["angle"], SETTLE + 60.0,
      lambda t: [45.0 + 25.0 * math.sin(2 * math.pi * max(t - SETTLE, 0.0) / 12.0)])

# soft3d: the tip (mm), camera frame. Radius 30 mm: well inside the covered disc.
R = 30.0
corners = [(0.0, 0.0)] + [(R * math.cos(math.radians(a)), R * math.sin(math.radians(a)))
                          for a in (0, 120, 240, 60, 180, 300)] + [(0.0, 0.0)]
write("soft3d-steps.csv", ["tip_x", "tip_y"], SETTLE + 7 * 12.0,
      lambda t: list(steps(corners, 12.0)(t)))
write("soft3d-circle.csv", ["tip_x", "tip_y"], SETTLE + 60.0,
      lambda t: [R * math.cos(2 * math.pi * max(t - SETTLE, 0.0) / 20.0),
                 R * math.sin(2 * math.pi * max(t - SETTLE, 0.0) / 20.0)])
write("soft3d-figure8.csv", ["tip_x", "tip_y"], SETTLE + 72.0,
      lambda t: [R * math.sin(2 * math.pi * max(t - SETTLE, 0.0) / 24.0),
                 20.0 * math.sin(4 * math.pi * max(t - SETTLE, 0.0) / 24.0)])
