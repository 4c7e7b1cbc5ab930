"""Inventory figures of a round (the paper's Table II): detected / total tags, total reads, reads
per tag, duration and read rate.

reads.csv: t,epc,antenna,frequency_hz,phase_rad,rssi_dbm (t in seconds).
"""
import math

import numpy as np

from .io_utils import load_csv

READ_COLUMNS = ('t', 'epc', 'antenna', 'frequency_hz', 'phase_rad', 'rssi_dbm')


class Reads:
    def __init__(self, stamps, epcs, antennas):
        self.stamps = stamps  # (N,) seconds
        self.epcs = epcs  # list of N strings
        self.antennas = antennas  # list of N ints

    def __len__(self):
        return len(self.epcs)


def load_reads(path):
    """Reads reads.csv; every numeric column is checked. Raises InputError naming file and line."""
    table = load_csv(path, READ_COLUMNS)
    col = {c: table.header.index(c) for c in READ_COLUMNS}
    stamps = np.empty(len(table))
    epcs, antennas = [], []
    for i, row in enumerate(table.rows):
        stamps[i] = table.number(i, 't')
        for c in ('frequency_hz', 'phase_rad', 'rssi_dbm'):
            table.number(i, c)
        epc = row[col['epc']]
        if not epc:
            raise table.error(i, 'empty epc')
        try:
            antenna = int(row[col['antenna']])
        except ValueError:
            raise table.error(i, 'antenna: not an integer: %r' % row[col['antenna']])
        epcs.append(epc)
        antennas.append(antenna)
    return Reads(stamps, epcs, antennas)


def compute_inventory(gt_tags, reads, estimates=None):
    """gt_tags: {epc: GroundTruthTag}; reads: Reads; estimates: optional {epc: (position, status)}.
    Returns a dict: total_tags, target_tags, detected (ground-truth tags read at least once),
    detected_targets, detected_share, total_reads, unknown_reads (reads of EPCs not in the ground
    truth), reads_per_tag_mean/min/max (over detected tags), duration_s (last - first read),
    reads_per_s, reads_per_antenna {port: n}; with estimates also localized (ground-truth tags
    with a position estimate) and localized_targets."""
    counts = {}
    for epc in reads.epcs:
        counts[epc] = counts.get(epc, 0) + 1
    per_tag = [counts[epc] for epc in gt_tags if epc in counts]
    n = len(reads)
    duration = float(reads.stamps.max() - reads.stamps.min()) if n else 0.0
    per_antenna = {}
    for a in reads.antennas:
        per_antenna[a] = per_antenna.get(a, 0) + 1
    nan = math.nan
    result = {
        'total_tags': len(gt_tags),
        'target_tags': sum(1 for t in gt_tags.values() if t.target),
        'detected': len(per_tag),
        'detected_targets': sum(1 for t in gt_tags.values() if t.target and t.epc in counts),
        'detected_share': len(per_tag) / len(gt_tags) if gt_tags else nan,
        'total_reads': n,
        'unknown_reads': sum(c for epc, c in counts.items() if epc not in gt_tags),
        'reads_per_tag_mean': float(np.mean(per_tag)) if per_tag else nan,
        'reads_per_tag_min': int(min(per_tag)) if per_tag else 0,
        'reads_per_tag_max': int(max(per_tag)) if per_tag else 0,
        'duration_s': duration,
        'reads_per_s': n / duration if duration > 0 else nan,
        'reads_per_antenna': dict(sorted(per_antenna.items())),
    }
    if estimates is not None:
        located = [epc for epc, (p, _) in estimates.items() if p is not None and epc in gt_tags]
        result['localized'] = len(located)
        result['localized_targets'] = sum(1 for epc in located if gt_tags[epc].target)
    return result
