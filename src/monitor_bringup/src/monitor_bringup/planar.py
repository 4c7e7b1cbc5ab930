"""Planar (x, y, yaw) poses of TUM trajectories: interpolation and composition.

The simulated robot is a ground robot: its trajectories are planar (z = 0, rotation about z only).
Arrays are (N, 3) of x [m], y [m], yaw [rad].
"""
import numpy as np

from monitor_eval.io_utils import InputError, write_text_atomically


def yaw_from_quaternions(q):
    """(N, 4) quaternions (qx, qy, qz, qw) -> (N,) yaw [rad]."""
    q = np.asarray(q, dtype=float).reshape(-1, 4)
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def planar_poses(traj):
    """TumTrajectory -> (N, 3) x, y, yaw."""
    return np.column_stack([traj.positions[:, 0], traj.positions[:, 1],
                            yaw_from_quaternions(traj.quaternions)])


def wrap(a):
    return (np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi


def interpolate(stamps, poses, t):
    """Poses at times t (linear in x, y; shortest-arc in yaw); t is clipped to the stamps' span."""
    stamps = np.asarray(stamps, dtype=float)
    t = np.clip(np.asarray(t, dtype=float), stamps[0], stamps[-1])
    yaw = np.unwrap(poses[:, 2])
    return np.column_stack([np.interp(t, stamps, poses[:, 0]), np.interp(t, stamps, poses[:, 1]),
                            wrap(np.interp(t, stamps, yaw))])


def compose(a, b):
    """a (+) b for (N, 3) arrays (or broadcastable)."""
    a = np.atleast_2d(a)
    b = np.atleast_2d(b)
    c, s = np.cos(a[:, 2]), np.sin(a[:, 2])
    return np.column_stack([a[:, 0] + c * b[:, 0] - s * b[:, 1],
                            a[:, 1] + s * b[:, 0] + c * b[:, 1], wrap(a[:, 2] + b[:, 2])])


def inverse(a):
    a = np.atleast_2d(a)
    c, s = np.cos(a[:, 2]), np.sin(a[:, 2])
    return np.column_stack([-c * a[:, 0] - s * a[:, 1], s * a[:, 0] - c * a[:, 1], -a[:, 2]])


def write_tum(path, stamps, poses, header='t tx ty tz qx qy qz qw'):
    """Writes planar poses as a TUM trajectory (z = 0), atomically."""
    half = 0.5 * poses[:, 2]
    lines = ['# ' + header]
    for t, (x, y, _), qz, qw in zip(stamps, poses, np.sin(half), np.cos(half)):
        lines.append('%.6f %.6f %.6f 0.000000 0.000000000 0.000000000 %.9f %.9f' % (t, x, y, qz, qw))
    write_text_atomically(path, '\n'.join(lines) + '\n')


def check_increasing(path, stamps):
    if len(stamps) < 2:
        raise InputError('%s: needs at least two poses' % path)
    if np.any(np.diff(stamps) <= 0):
        raise InputError('%s: times do not increase' % path)
