"""Simulated LIDAR scans + odometry -> a CARMEN ROBOTLASER1 log, the input of amcl_offline.

scans.csv (sim_export): t,angle_min_rad,angle_increment_rad,ranges_m with the ranges separated by
spaces in the laser frame; no-returns are inf. The odometry (a TUM trajectory of base_link in the
odometry frame, e.g. the simulated wheel odometry) is interpolated at each scan's time and written in
the robot_pose fields (CARMEN semantics: the odometry of the line); laser_pose = robot_pose (+) the
laser's mount offset. Ranges that are not finite, or at or above max_range_m, are written as
max_range_m: a no-return for amcl_offline.
"""
import math

import numpy as np

from monitor_eval.io_utils import InputError, load_tum, write_text_atomically
from monitor_bringup import planar


def read_scans(path):
    """-> list of (t, angle_min, angle_increment, ranges ndarray)."""
    scans = []
    with open(path) as f:
        header = None
        for line_no, raw in enumerate(f, 1):
            line = raw.strip()
            if not line:
                continue
            fields = line.split(',')
            if header is None:
                header = [h.strip() for h in fields]
                need = ['t', 'angle_min_rad', 'angle_increment_rad', 'ranges_m']
                if header[:4] != need:
                    raise InputError('%s:%d: expected header %s' % (path, line_no, ','.join(need)))
                continue
            if len(fields) != 4:
                raise InputError('%s:%d: expected 4 fields, got %d' % (path, line_no, len(fields)))
            try:
                t, a0, inc = float(fields[0]), float(fields[1]), float(fields[2])
                ranges = np.array([float(r) for r in fields[3].split()], dtype=float)
            except ValueError as e:
                raise InputError('%s:%d: not a number (%s)' % (path, line_no, e))
            if not (math.isfinite(t) and math.isfinite(a0) and math.isfinite(inc)) or inc <= 0:
                raise InputError('%s:%d: bad time or angles' % (path, line_no))
            if len(ranges) == 0:
                raise InputError('%s:%d: no ranges' % (path, line_no))
            scans.append((t, a0, inc, ranges))
    if header is None:
        raise InputError('%s: empty file (no header line)' % path)
    return scans


def convert(scans_path, odom_path, out_path, laser_offset=(0.0, 0.0, 0.0), max_range_m=16.0):
    """Writes the log; returns the number of scans written (scans outside the odometry's time span
    are skipped)."""
    scans = read_scans(scans_path)
    odom = load_tum(odom_path)
    planar.check_increasing(odom_path, odom.stamps)
    poses = planar.planar_poses(odom)
    offset = np.array(laser_offset, dtype=float).reshape(1, 3)
    lines = ['# CARMEN ROBOTLASER1 log converted from %s with odometry %s' % (scans_path, odom_path)]
    written = 0
    for t, a0, inc, ranges in scans:
        if t < odom.stamps[0] or t > odom.stamps[-1]:
            continue
        robot = planar.interpolate(odom.stamps, poses, [t])
        laser = planar.compose(robot, offset)[0]
        robot = robot[0]
        r = np.where(np.isfinite(ranges) & (ranges < max_range_m), ranges, max_range_m)
        n = len(r)
        fields = ['ROBOTLASER1', '0', '%.9f' % a0, '%.9f' % (inc * (n - 1)), '%.9f' % inc,
                  '%.3f' % max_range_m, '0.01', '0', str(n)]
        fields += ['%.3f' % v for v in r]
        fields += ['0']  # no remissions
        fields += ['%.6f' % v for v in laser] + ['%.6f' % v for v in robot]
        fields += ['0', '0', '0.55', '0.375', '1000000', '%.6f' % t, 'sim', '%.6f' % t]
        lines.append(' '.join(fields))
        written += 1
    if written == 0:
        raise InputError('%s: no scan within the odometry time span of %s' % (scans_path, odom_path))
    write_text_atomically(out_path, '\n'.join(lines) + '\n')
    return written
