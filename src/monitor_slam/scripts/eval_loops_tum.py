#!/usr/bin/env python3
"""Precision and recall of loop_closure_offline's CSV on a TUM RGB-D sequence.

A (query, match) pair is a true loop closure when the ground-truth camera poses (interpolated at
the colour frame times) are closer than --max-dist metres and their optical axes closer than
--max-angle degrees. A query has a true earlier place when any frame more than --gap frames before
it (the detector's recent_exclusion) is such a pair. Prints the precision/recall of the accepted closures, and the recall at 100 %
precision of the best hypothesis per query thresholded on its score alone.
"""
import argparse
import sys

import numpy as np


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("sequence", help="TUM folder with rgb.txt and groundtruth.txt")
    p.add_argument("csv", help="loop_closure_offline output")
    p.add_argument("--gap", type=int, default=10, help="recent_exclusion of the run [frames]")
    p.add_argument("--max-dist", type=float, default=0.3)
    p.add_argument("--max-angle", type=float, default=15.0)
    a = p.parse_args()

    def rows_of(path):
        return [l.split() for l in open(path) if l.strip() and not l.startswith("#")]

    stamps = [float(r[0]) for r in rows_of(a.sequence + "/rgb.txt")]
    gt = np.array([[float(x) for x in r] for r in rows_of(a.sequence + "/groundtruth.txt")])

    def optical_axis(q):
        x, y, z, w = q
        return np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])

    pos, axis = [], []
    for t in stamps:
        k = min(max(int(np.searchsorted(gt[:, 0], t)), 1), len(gt) - 1)
        lo, hi = gt[k - 1], gt[k]
        s = (t - lo[0]) / (hi[0] - lo[0]) if hi[0] > lo[0] else 0.0
        pos.append(lo[1:4] + s * (hi[1:4] - lo[1:4]))
        axis.append(optical_axis(lo[4:8] if s < 0.5 else hi[4:8]))
    pos, axis = np.array(pos), np.array(axis)
    max_angle = np.radians(a.max_angle)

    def same_place(i, j):
        angle = np.arccos(np.clip(axis[i] @ axis[j], -1.0, 1.0))
        return np.linalg.norm(pos[i] - pos[j]) < a.max_dist and angle < max_angle

    n = len(stamps)
    positives = sum(any(same_place(i, j) for j in range(0, i - a.gap)) for i in range(n))
    tp = fp = 0
    best = {}
    for line in open(a.csv).readlines()[1:]:
        q, m, score, accepted = line.strip().split(",")
        q, m, score = int(q), int(m), float(score)
        best.setdefault(q, (m, score))
        if accepted == "1":
            if same_place(q, m):
                tp += 1
            else:
                fp += 1
    print(f"{a.sequence}: {n} frames, {positives} with a true earlier place "
          f"(> {a.gap} frames back, < {a.max_dist:g} m, < {a.max_angle:g} deg)")
    print(f"  accepted: {tp} true, {fp} false -> precision {tp / max(1, tp + fp):.3f}, "
          f"recall {tp / max(1, positives):.3f}")
    best_recall, best_t = 0.0, None
    for t in np.arange(0.0, 1.0001, 0.005):
        t_tp = sum(1 for q, (m, s) in best.items() if s >= t and same_place(q, m))
        t_fp = sum(1 for q, (m, s) in best.items() if s >= t and not same_place(q, m))
        if t_fp == 0 and t_tp / max(1, positives) > best_recall:
            best_recall, best_t = t_tp / max(1, positives), t
    suffix = f" (score >= {best_t:.3f})" if best_t is not None else ""
    print(f"  score only, best hypothesis per query: recall at 100 % precision "
          f"{best_recall:.3f}{suffix}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
