"""Input parsing with file:line errors, and atomic output writes.

Every reader raises InputError("<file>:<line>: <what>") on malformed input, so that the command line
can print one line and exit 1.
"""
import math
import os
import tempfile

import numpy as np


class InputError(Exception):
    """Malformed or missing input; the message names the file (and line when there is one)."""


def _open_text(path):
    try:
        return open(path, 'r', encoding='utf-8')
    except OSError as e:
        raise InputError('%s: cannot open: %s' % (path, e.strerror or e))


def _parse_float(path, line_no, name, text):
    try:
        value = float(text)
    except ValueError:
        raise InputError('%s:%d: %s: not a number: %r' % (path, line_no, name, text))
    if not math.isfinite(value):
        raise InputError('%s:%d: %s: not finite: %r' % (path, line_no, name, text))
    return value


class TumTrajectory:
    """Stamped poses of a TUM trajectory file ("t tx ty tz qx qy qz qw"): pose of the body in the
    world frame. stamps: (N,) seconds, strictly increasing; positions: (N, 3) metres;
    quaternions: (N, 4) as (qx, qy, qz, qw), normalized."""

    def __init__(self, stamps, positions, quaternions, path=''):
        self.stamps = np.asarray(stamps, dtype=float)
        self.positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        self.quaternions = np.asarray(quaternions, dtype=float).reshape(-1, 4)
        self.path = path

    def __len__(self):
        return len(self.stamps)

    def matrices(self):
        """(N, 4, 4) homogeneous transforms T_world_body."""
        out = np.zeros((len(self), 4, 4))
        out[:, :3, :3] = quaternions_to_rotations(self.quaternions)
        out[:, :3, 3] = self.positions
        out[:, 3, 3] = 1.0
        return out


def quaternions_to_rotations(q):
    """(N, 4) unit quaternions (qx, qy, qz, qw) -> (N, 3, 3) rotation matrices."""
    q = np.asarray(q, dtype=float).reshape(-1, 4)
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    r = np.empty((len(q), 3, 3))
    r[:, 0, 0] = 1 - 2 * (y * y + z * z)
    r[:, 0, 1] = 2 * (x * y - z * w)
    r[:, 0, 2] = 2 * (x * z + y * w)
    r[:, 1, 0] = 2 * (x * y + z * w)
    r[:, 1, 1] = 1 - 2 * (x * x + z * z)
    r[:, 1, 2] = 2 * (y * z - x * w)
    r[:, 2, 0] = 2 * (x * z - y * w)
    r[:, 2, 1] = 2 * (y * z + x * w)
    r[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return r


def load_tum(path):
    """Reads a TUM trajectory file. Fields are separated by spaces, tabs or commas; '#' lines and
    blank lines are skipped. Raises InputError on a line without 8 numbers, a non-finite value, a
    quaternion whose norm is off 1 by more than 1e-3, a time that does not increase, or no pose."""
    stamps, positions, quaternions = [], [], []
    names = ('t', 'tx', 'ty', 'tz', 'qx', 'qy', 'qz', 'qw')
    with _open_text(path) as f:
        for line_no, raw in enumerate(f, 1):
            line = raw.strip()
            if not line or line.startswith('#'):
                continue
            fields = line.replace(',', ' ').split()
            if len(fields) != 8:
                raise InputError('%s:%d: expected 8 fields "t tx ty tz qx qy qz qw", got %d' %
                                 (path, line_no, len(fields)))
            v = [_parse_float(path, line_no, n, s) for n, s in zip(names, fields)]
            norm = math.sqrt(sum(c * c for c in v[4:8]))
            if abs(norm - 1.0) > 1e-3:
                raise InputError('%s:%d: quaternion norm %.6g is not 1' % (path, line_no, norm))
            if stamps and v[0] <= stamps[-1]:
                raise InputError('%s:%d: time %.9f does not increase (previous %.9f)' %
                                 (path, line_no, v[0], stamps[-1]))
            stamps.append(v[0])
            positions.append(v[1:4])
            quaternions.append([c / norm for c in v[4:8]])
    if not stamps:
        raise InputError('%s: no pose in file' % path)
    return TumTrajectory(stamps, positions, quaternions, path)


class CsvTable:
    """A CSV file with a header line: columns by name, each row with its line number."""

    def __init__(self, path, header, rows, line_numbers):
        self.path = path
        self.header = header
        self.rows = rows
        self.line_numbers = line_numbers

    def __len__(self):
        return len(self.rows)

    def text(self, i, name):
        return self.rows[i][self.header.index(name)]

    def number(self, i, name):
        return _parse_float(self.path, self.line_numbers[i], name, self.text(i, name))

    def error(self, i, what):
        return InputError('%s:%d: %s' % (self.path, self.line_numbers[i], what))


def load_csv(path, required):
    """Reads a comma-separated file whose first non-blank line is the header. The header must name
    every column of `required` (extra columns are allowed, order is free); every row must have as
    many fields as the header. Blank lines are skipped."""
    header = None
    rows, line_numbers = [], []
    with _open_text(path) as f:
        for line_no, raw in enumerate(f, 1):
            line = raw.strip()
            if not line:
                continue
            fields = [s.strip() for s in line.split(',')]
            if header is None:
                header = fields
                missing = [c for c in required if c not in header]
                if missing:
                    raise InputError('%s:%d: header lacks column(s) %s (expected %s)' %
                                     (path, line_no, ','.join(missing), ','.join(required)))
                continue
            if len(fields) != len(header):
                raise InputError('%s:%d: expected %d fields, got %d' %
                                 (path, line_no, len(header), len(fields)))
            rows.append(fields)
            line_numbers.append(line_no)
    if header is None:
        raise InputError('%s: empty file (no header line)' % path)
    return CsvTable(path, header, rows, line_numbers)


def _atomic(path, write, mode):
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix='.' + os.path.basename(path) + '.', dir=directory)
    try:
        with os.fdopen(fd, mode) as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def write_text_atomically(path, text):
    """Writes `text` to a temporary file next to `path`, then renames it over `path`."""
    _atomic(path, lambda f: f.write(text.encode('utf-8')), 'wb')


def save_figure_atomically(fig, path, dpi=110):
    """Saves a matplotlib figure as PNG through a temporary file and a rename."""
    _atomic(path, lambda f: fig.savefig(f, format='png', dpi=dpi), 'wb')
