#!/usr/bin/env python3
"""Writes the template's example data (data/anchors.csv, data/anchor_table.csv, data/ranges.csv): a 2-D
constant-velocity target (q = 0.1 m^2/s^3, dt = 1 s, 60 epochs) ranged from 4 anchors with
sigma = 1 m; about one range in six is missing (an empty cell). Standard library only, fixed
seed, so the files are reproducible: python3 data/make_example_data.py"""
import math
import random

random.seed(2024)
anchors = [(-50.0, -50.0), (150.0, -50.0), (150.0, 150.0), (-50.0, 150.0)]
q, dt, sigma, epochs = 0.1, 1.0, 1.0, 60
with open("data/anchors.csv", "w") as f:
    f.write("# anchor positions a_x, a_y [m]; row k is anchor k (the id of its ranges)\n")
    for a in anchors:
        f.write(f"{a[0]:.1f}, {a[1]:.1f}\n")
with open("data/anchor_table.csv", "w") as f:  # the same anchors as a table keyed by id
    f.write("id,a_x,a_y\n")
    for k, a in enumerate(reversed(anchors)):
        f.write(f"{len(anchors) - 1 - k},{a[0]:.1f},{a[1]:.1f}\n")
x = [0.0, 0.0, 1.0, 0.5]
# Exact discretization of white-noise acceleration: per axis [[dt^3/3, dt^2/2], [dt^2/2, dt]] q.
l11 = math.sqrt(q * dt**3 / 3)
l21 = (q * dt**2 / 2) / l11
l22 = math.sqrt(q * dt - l21**2)
with open("data/ranges.csv", "w") as f:
    f.write("time,r0,r1,r2,r3,p_x,p_y,v_x,v_y\n")
    f.write("0,,,,," + ",".join(f"{v:.6f}" for v in x) + "\n")
    for t in range(1, epochs + 1):
        for axis in range(2):
            z1, z2 = random.gauss(0, 1), random.gauss(0, 1)
            x[axis] += dt * x[axis + 2] + l11 * z1
            x[axis + 2] += l21 * z1 + l22 * z2
        cells = []
        for a in anchors:
            r = math.hypot(x[0] - a[0], x[1] - a[1]) + random.gauss(0, sigma)
            cells.append("" if random.random() < 1 / 6 else f"{r:.4f}")
        f.write(f"{t * dt:g}," + ",".join(cells) + "," + ",".join(f"{v:.6f}" for v in x) + "\n")
