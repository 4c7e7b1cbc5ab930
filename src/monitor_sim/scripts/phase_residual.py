#!/usr/bin/python3
"""Phase residual to the direct-path model, for simulated runs and for the real ADARF rail data.

usage: phase_residual.py [--sim DIR ...] [--adarf DATA_DIR]
For every read: residual = phase - 4 pi d / lambda (d from the antenna position to the tag's ground
truth), with one fitted offset (circular mean) per tag, antenna and channel, wrapped to (-pi, pi].
Prints, per input, the number of reads, the rms and the median |residual| [rad]. A sim DIR is a
sim_export output folder (reads.csv, antenna_poses.csv, tags_ground_truth.csv); DATA_DIR is
$MONITOR_DATA/adarf_rfid_sar (dataset 1: one antenna on a 1 m rail, tags 0.45-0.90 m away).
"""
import argparse
import collections
import csv
import glob
import gzip
import math
import os

import numpy as np


def residuals(groups):
    out = []
    for g in groups.values():
        z = np.exp(1j * np.array(g))
        out.append(np.angle(z * np.exp(-1j * np.angle(z.mean()))))
    return np.concatenate(out) if out else np.zeros(0)


def sim_groups(folder):
    with open(os.path.join(folder, "tags_ground_truth.csv")) as f:
        gt = {r["epc"]: np.array([float(r["x"]), float(r["y"]), float(r["z"])])
              for r in csv.DictReader(f)}
    poses = collections.defaultdict(list)
    with open(os.path.join(folder, "antenna_poses.csv")) as f:
        for r in csv.DictReader(f):
            poses[int(r["antenna"])].append(
                (float(r["t"]), float(r["x"]), float(r["y"]), float(r["z"])))
    poses = {k: np.array(v) for k, v in poses.items()}
    groups = collections.defaultdict(list)
    with open(os.path.join(folder, "reads.csv")) as f:
        for r in csv.DictReader(f):
            a, t = int(r["antenna"]), float(r["t"])
            p = poses[a]
            pos = np.array([np.interp(t, p[:, 0], p[:, i]) for i in (1, 2, 3)])
            lam = 299792458.0 / float(r["frequency_hz"])
            d = np.linalg.norm(gt[r["epc"]] - pos)
            groups[(r["epc"], a, r["frequency_hz"])].append(
                float(r["phase_rad"]) - 4 * math.pi * d / lam)
    return groups


def adarf_groups(data_dir):
    gt = collections.defaultdict(dict)
    with open(os.path.join(data_dir, "ground_truth_tags.csv")) as f:
        for r in csv.DictReader(f):
            gt[r["experiment"]][r["epc"]] = (float(r["x_m"]), float(r["y_m"]))
    groups = collections.defaultdict(list)
    for path in sorted(glob.glob(os.path.join(data_dir, "dataset", "1", "*", "*.csv.gz"))):
        exp = os.path.basename(path)[:-len(".csv.gz")]
        if exp not in gt:
            continue
        with gzip.open(path, "rt") as f:
            for r in csv.DictReader(f):
                if r["epc"] not in gt[exp]:
                    continue
                xt, yt = gt[exp][r["epc"]]
                d = math.hypot(float(r["x"]) - xt, yt)
                lam = 299792458.0 / float(r["frequency"])
                groups[(exp, r["epc"], r["frequency"])].append(
                    float(r["phase"]) - 4 * math.pi * d / lam)
    return groups


def report(label, res):
    if res.size == 0:
        print("%s: no reads" % label)
        return
    print("%s: %d reads, residual rms %.3f rad, median |residual| %.3f rad"
          % (label, res.size, math.sqrt(float((res ** 2).mean())), float(np.median(np.abs(res)))))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim", action="append", default=[])
    ap.add_argument("--adarf", default="")
    args = ap.parse_args()
    if not args.sim and not args.adarf:
        ap.error("give --sim DIR and/or --adarf DATA_DIR")
    for d in args.sim:
        report(d, residuals(sim_groups(d)))
    if args.adarf:
        report(args.adarf, residuals(adarf_groups(args.adarf)))


if __name__ == "__main__":
    main()
