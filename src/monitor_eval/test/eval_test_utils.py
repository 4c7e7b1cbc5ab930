"""Helpers of the monitor_eval tests: temporary folders, files, and running the command line."""
import contextlib
import io
import os
import shutil
import tempfile
import unittest

from monitor_eval import cli

PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
REPO_DIR = os.path.dirname(os.path.dirname(PACKAGE_DIR))
SCRIPT = os.path.join(PACKAGE_DIR, 'scripts', 'monitor_eval')


def data_dir():
    """$MONITOR_DATA, else <repo>/../shared/data."""
    return os.environ.get('MONITOR_DATA') or os.path.join(os.path.dirname(REPO_DIR), 'shared',
                                                          'data')


class TempDirTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='monitor_eval_test_')

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, 'w') as f:
            f.write(text)
        return path

    def run_cli(self, *argv):
        """Runs monitor_eval in-process; returns (exit status, stdout, stderr)."""
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = cli.main([str(a) for a in argv])
            except SystemExit as e:
                status = e.code
        return status, out.getvalue(), err.getvalue()


def tum_text(stamps, positions, quaternions=None):
    lines = ['# timestamp tx ty tz qx qy qz qw']
    for k, t in enumerate(stamps):
        q = quaternions[k] if quaternions is not None else (0.0, 0.0, 0.0, 1.0)
        lines.append('%.6f %.9f %.9f %.9f %.12f %.12f %.12f %.12f' %
                     ((t,) + tuple(positions[k]) + tuple(q)))
    return '\n'.join(lines) + '\n'
