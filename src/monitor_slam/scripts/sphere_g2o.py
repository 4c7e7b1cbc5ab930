#!/usr/bin/env python3
"""Synthetic SE(3) pose graph (a sphere of rings, like the classic sphere2500) for benchmarks.

sphere_g2o.py OUT.g2o [--seed S] [--false-links N]: 25 rings of 40 poses on a 10 m sphere,
odometry links along the rings and loop closures to the same azimuth on the previous ring, noise
0.05 m / 0.01 rad per axis with the matching information (qvec std 0.005), vertices from dead
reckoning. --false-links N adds N links between random nodes >= 50 apart that claim they are
0.1 m apart with identical orientation.
"""
import argparse

import numpy as np
from scipy.spatial.transform import Rotation


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("out")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--false-links", type=int, default=0)
    a = p.parse_args()
    rng = np.random.default_rng(a.seed)
    rings, per, radius = 25, 40, 10.0
    poses = []
    for r in range(rings):
        el = -np.pi / 2 + np.pi * (r + 0.5) / rings
        for k in range(per):
            az = 2 * np.pi * k / per
            t = radius * np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
            poses.append((t, Rotation.from_euler("zyx", [az + np.pi / 2, 0, el])))

    def between(x, y):
        return x[1].inv().apply(y[0] - x[0]), x[1].inv() * y[1]

    def noisy(d):
        return d[0] + rng.normal(0, 0.05, 3), d[1] * Rotation.from_rotvec(rng.normal(0, 0.01, 3))

    info = np.diag([1 / 0.05**2] * 3 + [1 / 0.005**2] * 3)
    info_text = " ".join("%g" % info[i, j] for i in range(6) for j in range(i, 6))
    n = len(poses)
    edges = [(i - 1, i, noisy(between(poses[i - 1], poses[i]))) for i in range(1, n)]
    edges += [(i - per, i, noisy(between(poses[i - per], poses[i]))) for i in range(per, n)]
    estimate = [poses[0]]
    for i in range(1, n):
        t, R = estimate[-1]
        dt, dR = edges[i - 1][2]
        estimate.append((t + R.apply(dt), R * dR))
    added = 0
    while added < a.false_links:
        i, j = sorted(int(x) for x in rng.integers(0, n, 2))
        if j - i < 50:
            continue
        edges.append((i, j, (np.array([0.1, 0.0, 0.0]), Rotation.identity())))
        added += 1
    with open(a.out, "w") as f:
        for i, (t, R) in enumerate(estimate):
            f.write("VERTEX_SE3:QUAT %d %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n" % (i, *t, *R.as_quat()))
        for i, j, (t, R) in edges:
            f.write("EDGE_SE3:QUAT %d %d %.9f %.9f %.9f %.9f %.9f %.9f %.9f %s\n"
                    % (i, j, *t, *R.as_quat(), info_text))


if __name__ == "__main__":
    main()
