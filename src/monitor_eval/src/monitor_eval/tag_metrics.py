"""Tag localization errors against the ground truth (the paper's Table III, Figs. 12-14).

Ground truth CSV: epc,x,y,z,class,target (class e.g. shelf / clothing; target 1 = a tag to be
localized, 0 = any other tag, e.g. a reference tag). Estimates CSV (sarfid_offline's T.csv):
  epc,x,y,z,quality,n_reads,n_antennas,aperture_x,aperture_y,aperture_z,
  sigma_x,sigma_y,sigma_z,status
only epc, x, y, z and status are used here. An estimate whose x, y or z is nan (or empty) is a tag
that was read but not localized.
"""
import math

import numpy as np

from .io_utils import InputError, load_csv

GT_COLUMNS = ('epc', 'x', 'y', 'z', 'class', 'target')
EST_COLUMNS = ('epc', 'x', 'y', 'z')
DEFAULT_THRESHOLD_M = 0.40


class GroundTruthTag:
    def __init__(self, epc, position, tag_class, target):
        self.epc = epc
        self.position = position  # (3,) metres, map frame
        self.tag_class = tag_class
        self.target = target  # bool


def load_ground_truth_tags(path):
    """Returns {epc: GroundTruthTag} in file order. Raises InputError on a bad number, an empty
    EPC, a target other than 0/1, a duplicate EPC or a file without tags."""
    table = load_csv(path, GT_COLUMNS)
    tags = {}
    for i in range(len(table)):
        epc = table.text(i, 'epc')
        if not epc:
            raise table.error(i, 'empty epc')
        if epc in tags:
            raise table.error(i, 'duplicate epc %s' % epc)
        p = np.array([table.number(i, c) for c in ('x', 'y', 'z')])
        target = table.text(i, 'target')
        if target not in ('0', '1'):
            raise table.error(i, 'target: expected 1 or 0, got %r' % target)
        tags[epc] = GroundTruthTag(epc, p, table.text(i, 'class') or 'unknown', target == '1')
    if not tags:
        raise InputError('%s: no tag in file' % path)
    return tags


def load_tag_estimates(path):
    """Returns {epc: (position (3,) or None when not localized, status string)}. Raises InputError
    on a bad number, an empty or duplicate EPC."""
    table = load_csv(path, EST_COLUMNS)
    has_status = 'status' in table.header
    out = {}
    for i in range(len(table)):
        epc = table.text(i, 'epc')
        if not epc:
            raise table.error(i, 'empty epc')
        if epc in out:
            raise table.error(i, 'duplicate epc %s' % epc)
        values = []
        for c in ('x', 'y', 'z'):
            text = table.text(i, c)
            if text.lower() in ('', 'nan'):
                values.append(math.nan)
                continue
            try:
                v = float(text)
            except ValueError:
                raise table.error(i, '%s: not a number: %r' % (c, text))
            if math.isinf(v):
                raise table.error(i, '%s: not finite: %r' % (c, text))
            values.append(v)
        position = None if any(math.isnan(v) for v in values) else np.array(values)
        out[epc] = (position, table.text(i, 'status') if has_status else '')
    return out


def _percentile(v, q):
    return float(np.percentile(v, q)) if len(v) else math.nan


def error_stats(errors_xyz, threshold_m=DEFAULT_THRESHOLD_M):
    """Statistics of (N, 3) signed errors (estimate - truth) [m]: per-axis mean and sample std
    (ddof 1; 0 for a single tag), 3D error mean, median, 85th and 95th percentile (linear
    interpolation), max, and the share of tags with a 3D error under threshold_m."""
    e = np.asarray(errors_xyz, dtype=float).reshape(-1, 3)
    n = len(e)
    d = np.linalg.norm(e, axis=1)
    nan = math.nan
    stats = {'count': n, 'threshold_m': threshold_m}
    for k, axis in enumerate('xyz'):
        stats['mean_' + axis] = float(np.mean(e[:, k])) if n else nan
        stats['std_' + axis] = float(np.std(e[:, k], ddof=1)) if n > 1 else (0.0 if n else nan)
    stats.update({
        'mean_3d': float(np.mean(d)) if n else nan,
        'median_3d': float(np.median(d)) if n else nan,
        'p85_3d': _percentile(d, 85),
        'p95_3d': _percentile(d, 95),
        'max_3d': float(np.max(d)) if n else nan,
        'share_under_threshold': float(np.mean(d < threshold_m)) if n else nan,
    })
    return stats


def compute_tag_errors(gt_tags, estimates, threshold_m=DEFAULT_THRESHOLD_M, targets_only=True):
    """Matches estimates to ground-truth tags by EPC. Scored tags are the target tags (all tags
    when targets_only is False). Returns a dict: 'rows' (per localized scored tag: epc, class,
    error (3,), error_3d), 'stats' (error_stats over all of them), 'per_class' ({class: stats}),
    and the counts scored, localized, not_localized (estimate without position), missing
    (no estimate), unknown_epcs (estimates of EPCs not in the ground truth), status_counts."""
    scored = [t for t in gt_tags.values() if t.target or not targets_only]
    rows = []
    not_localized = missing = 0
    for tag in scored:
        if tag.epc not in estimates:
            missing += 1
            continue
        position, _ = estimates[tag.epc]
        if position is None:
            not_localized += 1
            continue
        err = position - tag.position
        rows.append({'epc': tag.epc, 'class': tag.tag_class, 'error': err,
                     'error_3d': float(np.linalg.norm(err))})
    errors = np.array([r['error'] for r in rows]).reshape(-1, 3)
    per_class = {}
    for c in sorted({r['class'] for r in rows}):
        per_class[c] = error_stats([r['error'] for r in rows if r['class'] == c], threshold_m)
    status_counts = {}
    for _, status in estimates.values():
        status_counts[status] = status_counts.get(status, 0) + 1
    return {
        'rows': rows,
        'stats': error_stats(errors, threshold_m),
        'per_class': per_class,
        'scored': len(scored),
        'localized': len(rows),
        'not_localized': not_localized,
        'missing': missing,
        'unknown_epcs': sum(1 for epc in estimates if epc not in gt_tags),
        'status_counts': status_counts,
        'targets_only': targets_only,
    }
