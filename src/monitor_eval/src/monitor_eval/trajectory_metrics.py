"""Absolute and relative trajectory errors as the TUM RGB-D benchmark defines them (Sturm et al.,
IROS 2012; its tools associate.py, evaluate_ate.py, evaluate_rpe.py).

ATE: the two trajectories are associated by timestamp (greedy, closest pairs first, each pose used
at most once, |t_gt - (t_est + offset)| < max_difference, 0.02 s by default); the estimated
positions are aligned to the ground-truth positions with the closed-form least-squares rigid
motion (Horn 1987, unit quaternions; no scale); the error of a pair is the distance between the
aligned estimated position and the ground-truth position.

RPE (fixed time delta): for every estimated pose i, j is the estimated pose whose time is closest
to t_i + delta (pairs whose j is the last pose are dropped, as in the TUM tool); each estimated time
is matched with the closest ground-truth time, and a pair is kept only when both matches are within
twice the median ground-truth sampling interval. The error of a pair is, as in the TUM tool, built
from the motions from pose j back to pose i, D = T_j^-1 T_i: E = D_est^-1 D_gt; its translation
norm [m] and rotation angle (arccos((trace(R) - 1) / 2)) are the pair's errors. (With the forward
motions T_i^-1 T_j the rotation errors are identical but the translation errors differ slightly;
the TUM reference values are only reproduced with the backward motions.)
"""
import bisect

import numpy as np


def _stats(values):
    v = np.asarray(values, dtype=float)
    return {
        'pairs': int(len(v)),
        'rmse': float(np.sqrt(np.dot(v, v) / len(v))),
        'mean': float(np.mean(v)),
        'median': float(np.median(v)),
        'std': float(np.std(v)),
        'min': float(np.min(v)),
        'max': float(np.max(v)),
    }


def closest_index(sorted_values, t):
    """Index of the element of the sorted sequence closest to t (the earlier one on a tie)."""
    k = bisect.bisect_left(sorted_values, t)
    if k == 0:
        return 0
    if k == len(sorted_values):
        return k - 1
    return k - 1 if t - sorted_values[k - 1] <= sorted_values[k] - t else k


def associate(stamps_a, stamps_b, offset=0.0, max_difference=0.02):
    """Greedy one-to-one association of two sorted stamp lists: all candidate pairs with
    |a - (b + offset)| < max_difference, taken by increasing difference (ties by a, then b), each
    stamp used at most once. Returns a list of index pairs (i in a, j in b) sorted by a."""
    a = np.asarray(stamps_a, dtype=float)
    b = np.asarray(stamps_b, dtype=float) + offset
    candidates = []
    for j, tb in enumerate(b):
        lo = bisect.bisect_left(a, tb - max_difference)
        hi = bisect.bisect_right(a, tb + max_difference)
        for i in range(lo, hi):
            d = abs(a[i] - tb)
            if d < max_difference:
                candidates.append((d, a[i], stamps_b[j], i, j))
    candidates.sort()
    used_a, used_b, matches = set(), set(), []
    for _, _, _, i, j in candidates:
        if i not in used_a and j not in used_b:
            used_a.add(i)
            used_b.add(j)
            matches.append((i, j))
    matches.sort()
    return matches


def horn_alignment(model, data):
    """Rigid motion (R, t) minimizing sum |R model_k + t - data_k|^2 over the (N, 3) point sets,
    in closed form with unit quaternions (Horn, JOSA A 4(4), 1987): the rotation is the eigenvector
    of the largest eigenvalue of the symmetric 4x4 matrix built from the cross-covariance."""
    model = np.asarray(model, dtype=float).reshape(-1, 3)
    data = np.asarray(data, dtype=float).reshape(-1, 3)
    if len(model) != len(data) or len(model) < 3:
        raise ValueError('horn_alignment needs the same number (>= 3) of model and data points')
    mu_m = model.mean(axis=0)
    mu_d = data.mean(axis=0)
    s = (model - mu_m).T @ (data - mu_d)  # s[a, b] = sum model_a * data_b
    sxx, sxy, sxz = s[0]
    syx, syy, syz = s[1]
    szx, szy, szz = s[2]
    n = np.array([
        [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
        [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
        [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
        [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
    ])
    eigenvalues, eigenvectors = np.linalg.eigh(n)
    w, x, y, z = eigenvectors[:, np.argmax(eigenvalues)]
    r = np.array([
        [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
    ])
    t = mu_d - r @ mu_m
    return r, t


def compute_ate(gt, est, offset=0.0, max_difference=0.02):
    """ATE of `est` against `gt` (TumTrajectory objects). Returns a dict with the statistics of the
    translational error [m] (pairs, rmse, mean, median, std, min, max), the alignment
    (rotation 3x3, translation 3) taking estimated positions into the ground-truth frame, and the
    per-pair arrays (stamps_gt, stamps_est, positions_gt, positions_est_aligned, errors)."""
    matches = associate(gt.stamps, est.stamps, offset, max_difference)
    if len(matches) < 3:
        raise ValueError('only %d timestamp pairs within %.3f s between %s and %s (need 3)' %
                         (len(matches), max_difference, gt.path, est.path))
    ig = np.array([m[0] for m in matches])
    ie = np.array([m[1] for m in matches])
    p_gt = gt.positions[ig]
    p_est = est.positions[ie]
    r, t = horn_alignment(p_est, p_gt)
    aligned = p_est @ r.T + t
    errors = np.linalg.norm(aligned - p_gt, axis=1)
    result = _stats(errors)
    result.update({
        'rotation': r, 'translation': t, 'stamps_gt': gt.stamps[ig], 'stamps_est': est.stamps[ie],
        'positions_gt': p_gt, 'positions_est_aligned': aligned, 'errors': errors,
    })
    return result


def _inverse(T):
    """Inverses of (N, 4, 4) rigid transforms."""
    out = np.zeros_like(T)
    r_t = np.transpose(T[:, :3, :3], (0, 2, 1))
    out[:, :3, :3] = r_t
    out[:, :3, 3] = -np.einsum('nij,nj->ni', r_t, T[:, :3, 3])
    out[:, 3, 3] = 1.0
    return out


def compute_rpe(gt, est, delta_s=1.0, offset=0.0):
    """RPE over a fixed time delta [s]. Returns a dict with 'translation' (stats in m) and
    'rotation_deg' (stats in degrees) and the per-pair arrays (stamps_est_0, stamps_est_1,
    trans_errors, rot_errors_deg)."""
    if len(gt) < 2 or len(est) < 2:
        raise ValueError('RPE needs at least 2 poses in each trajectory')
    stamps_gt = list(gt.stamps)
    stamps_est = list(est.stamps)
    T_gt = gt.matrices()
    T_est = est.matrices()
    n = len(stamps_est)
    pairs = []
    for i in range(n):
        j = closest_index(stamps_est, stamps_est[i] + delta_s)
        if j != n - 1:
            pairs.append((i, j))
    max_dt = 2.0 * float(np.median(np.diff(gt.stamps)))
    kept = []
    for i, j in pairs:
        g0 = closest_index(stamps_gt, stamps_est[i] + offset)
        g1 = closest_index(stamps_gt, stamps_est[j] + offset)
        if (abs(stamps_gt[g0] - (stamps_est[i] + offset)) <= max_dt and
                abs(stamps_gt[g1] - (stamps_est[j] + offset)) <= max_dt):
            kept.append((i, j, g0, g1))
    if not kept:
        raise ValueError('no pose pair %.3f s apart overlaps the ground truth (%s vs %s)' %
                         (delta_s, est.path, gt.path))
    i, j, g0, g1 = (np.array(c) for c in zip(*kept))
    d_est = _inverse(T_est[j]) @ T_est[i]
    d_gt = _inverse(T_gt[g1]) @ T_gt[g0]
    e = _inverse(d_est) @ d_gt
    trans = np.linalg.norm(e[:, :3, 3], axis=1)
    cos = np.clip((np.trace(e[:, :3, :3], axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    rot = np.degrees(np.arccos(cos))
    s0, s1 = est.stamps[i], est.stamps[j]
    return {
        'delta_s': delta_s,
        'translation': _stats(trans),
        'rotation_deg': _stats(rot),
        'stamps_est_0': s0, 'stamps_est_1': s1, 'trans_errors': trans, 'rot_errors_deg': rot,
    }
