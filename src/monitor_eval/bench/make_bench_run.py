#!/usr/bin/env python3
"""Writes a synthetic run folder for the monitor_eval benchmark (fixed seed): N tags on shelves,
R reads over D seconds, tag estimates with ~15 cm noise, a 100 Hz ground-truth trajectory and a
30 Hz noisy estimate. Usage: make_bench_run.py DIR [--tags N] [--reads R] [--duration D]"""
import argparse
import math
import os

import numpy as np


def main():
    p = argparse.ArgumentParser()
    p.add_argument('dir')
    p.add_argument('--tags', type=int, default=1000)
    p.add_argument('--reads', type=int, default=100000)
    p.add_argument('--duration', type=float, default=600.0)
    a = p.parse_args()
    rng = np.random.default_rng(1)
    os.makedirs(a.dir, exist_ok=True)
    epcs = ['E2801170%016X' % k for k in range(a.tags)]
    truth = np.stack([rng.uniform(0, 30, a.tags), rng.choice([-1.0, 1.0], a.tags),
                      rng.uniform(0.8, 1.9, a.tags)], axis=1)
    with open(os.path.join(a.dir, 'tags_ground_truth.csv'), 'w') as f:
        f.write('epc,x,y,z,class,target\n')
        for k, e in enumerate(epcs):
            f.write('%s,%.4f,%.4f,%.4f,%s,1\n' % ((e,) + tuple(truth[k]) +
                                                 ('shelf' if k % 3 else 'clothing',)))
    est = truth + rng.normal(0, 0.09, truth.shape)
    with open(os.path.join(a.dir, 'tags.csv'), 'w') as f:
        f.write('epc,x,y,z,quality,n_reads,n_antennas,aperture_x,aperture_y,aperture_z,'
                'sigma_x,sigma_y,sigma_z,status\n')
        for k, e in enumerate(epcs):
            f.write('%s,%.4f,%.4f,%.4f,0.9,100,2,1.2,0.2,0.5,0.05,0.05,0.05,ok\n' %
                    ((e,) + tuple(est[k])))
    t = np.sort(rng.uniform(0, a.duration, a.reads))
    tag = rng.integers(0, a.tags, a.reads)
    with open(os.path.join(a.dir, 'reads.csv'), 'w') as f:
        f.write('t,epc,antenna,frequency_hz,phase_rad,rssi_dbm\n')
        for k in range(a.reads):
            f.write('%.6f,%s,%d,866900000,%.4f,%.1f\n' % (t[k], epcs[tag[k]], 1 + k % 4,
                                                         rng.uniform(0, 2 * math.pi),
                                                         rng.uniform(-75, -45)))
    for name, rate, noise in (('groundtruth.txt', 100.0, 0.0), ('estimated.txt', 30.0, 0.02)):
        ts = np.arange(0, a.duration, 1.0 / rate)
        with open(os.path.join(a.dir, name), 'w') as f:
            f.write('# t tx ty tz qx qy qz qw\n')
            for s in ts:
                yaw = 0.01 * s
                x, y = 0.05 * s + rng.normal(0, noise + 1e-12), rng.normal(0, noise + 1e-12)
                f.write('%.4f %.5f %.5f 0 0 0 %.6f %.6f\n' % (s, x, y, math.sin(yaw / 2),
                                                             math.cos(yaw / 2)))
    with open(os.path.join(a.dir, 'run.yaml'), 'w') as f:
        f.write('scenario: benchmark_synthetic\nantennas: rotating\nrounds: 1\nseed: 1\n'
                'trajectory_source: synthetic\n')


if __name__ == '__main__':
    main()
