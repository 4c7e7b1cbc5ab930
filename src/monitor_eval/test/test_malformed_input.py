"""Malformed inputs: one line "monitor_eval: <file>:<line>: <what>" on stderr, exit 1; wrong usage
exits 2. The last test runs the installed script itself in a subprocess."""
import os
import subprocess
import sys
import unittest

from eval_test_utils import SCRIPT, TempDirTest

TUM_OK = '# t tx ty tz qx qy qz qw\n0.0 0 0 0 0 0 0 1\n1.0 1 0 0 0 0 0 1\n2.0 2 0 0 0 0 0 1\n'
GT_OK = 'epc,x,y,z,class,target\nA,1,2,1,shelf,1\n'
READS_OK = 't,epc,antenna,frequency_hz,phase_rad,rssi_dbm\n1.0,A,1,866300000,1.0,-50\n'


class MalformedInputTest(TempDirTest):
    def assert_input_error(self, argv, where, what):
        status, out, err = self.run_cli(*argv)
        self.assertEqual(status, 1, err)
        self.assertEqual(out, '')
        self.assertEqual(len(err.strip().splitlines()), 1, err)
        self.assertTrue(err.startswith('monitor_eval: %s' % where), err)
        self.assertIn(what, err)

    def tum_case(self, text, line, what):
        bad = self.write('bad.txt', text)
        good = self.write('good.txt', TUM_OK)
        self.assert_input_error(['ate', '--gt', good, '--est', bad], '%s:%d: ' % (bad, line), what)
        self.assert_input_error(['rpe', '--gt', bad, '--est', good], '%s:%d: ' % (bad, line), what)

    def test_tum_wrong_field_count(self):
        self.tum_case(TUM_OK + '3.0 1 2 3 0 0 0\n', 5, 'expected 8 fields')

    def test_tum_not_a_number(self):
        self.tum_case(TUM_OK.replace('1.0 1 0 0', '1.0 1 abc 0'), 3, "ty: not a number: 'abc'")

    def test_tum_nan(self):
        self.tum_case(TUM_OK.replace('2.0 2 0 0', '2.0 nan 0 0'), 4, 'tx: not finite')

    def test_tum_time_not_increasing(self):
        self.tum_case(TUM_OK + '2.0 3 0 0 0 0 0 1\n', 5, 'does not increase')

    def test_tum_bad_quaternion(self):
        self.tum_case(TUM_OK.replace('1.0 1 0 0 0 0 0 1', '1.0 1 0 0 0 0 0 0.5'), 3,
                      'quaternion norm')

    def test_tum_empty_and_missing(self):
        empty = self.write('empty.txt', '# nothing\n')
        good = self.write('good.txt', TUM_OK)
        self.assert_input_error(['ate', '--gt', empty, '--est', good], empty, 'no pose')
        missing = os.path.join(self.dir, 'missing.txt')
        self.assert_input_error(['ate', '--gt', missing, '--est', good], missing, 'cannot open')

    def test_trajectories_without_overlap(self):
        a = self.write('a.txt', TUM_OK)
        b = self.write('b.txt', TUM_OK.replace('0.0 0', '100.0 0').replace('1.0 1', '101.0 1')
                       .replace('2.0 2', '102.0 2'))
        status, _, err = self.run_cli('ate', '--gt', a, '--est', b)
        self.assertEqual(status, 1)
        self.assertIn('only 0 timestamp pairs', err)

    def test_ground_truth_tags(self):
        est = self.write('tags.csv', 'epc,x,y,z\nA,1,2,1\n')
        out = os.path.join(self.dir, 'out')
        cases = [
            ('epc,x,y,z,class\nA,1,2,1,shelf\n', 1, 'header lacks column(s) target'),
            (GT_OK + 'B,1,2\n', 3, 'expected 6 fields, got 3'),
            (GT_OK + 'B,1,two,1,shelf,1\n', 3, "y: not a number: 'two'"),
            (GT_OK + 'B,1,2,1,shelf,yes\n', 3, 'target: expected 1 or 0'),
            (GT_OK + 'A,1,2,1,shelf,1\n', 3, 'duplicate epc A'),
            (GT_OK + ',1,2,1,shelf,1\n', 3, 'empty epc'),
        ]
        for text, line, what in cases:
            with self.subTest(what=what):
                gt = self.write('gt.csv', text)
                self.assert_input_error(['tags', '--gt', gt, '--est', est, '--out', out],
                                        '%s:%d: ' % (gt, line), what)
        self.assertFalse(os.path.exists(out))
        gt = self.write('gt_empty.csv', '')
        self.assert_input_error(['tags', '--gt', gt, '--est', est, '--out', out], gt,
                                'no header line')

    def test_estimates(self):
        gt = self.write('gt.csv', GT_OK)
        out = os.path.join(self.dir, 'out')
        cases = [
            ('epc,x,y\nA,1,2\n', 1, 'header lacks column(s) z'),
            ('epc,x,y,z\nA,1,2,inf\n', 2, 'z: not finite'),
            ('epc,x,y,z\nA,1,2,1\nA,1,2,1\n', 3, 'duplicate epc A'),
            ('epc,x,y,z\nA,1,2,1\n\nB,1,x,1\n', 4, "y: not a number: 'x'"),
        ]
        for text, line, what in cases:
            with self.subTest(what=what):
                est = self.write('est.csv', text)
                self.assert_input_error(['tags', '--gt', gt, '--est', est, '--out', out],
                                        '%s:%d: ' % (est, line), what)

    def test_reads(self):
        gt = self.write('gt.csv', GT_OK)
        cases = [
            (READS_OK + '2.0,A,one,866300000,1.0,-50\n', 3, "antenna: not an integer: 'one'"),
            (READS_OK + '2.0,A,1,866300000,1.0\n', 3, 'expected 6 fields, got 5'),
            (READS_OK + 'x,A,1,866300000,1.0,-50\n', 3, "t: not a number: 'x'"),
            (READS_OK + '2.0,A,1,866300000,phase,-50\n', 3, "phase_rad: not a number"),
            ('t,epc,antenna,phase_rad,rssi_dbm\n', 1, 'header lacks column(s) frequency_hz'),
        ]
        for text, line, what in cases:
            with self.subTest(what=what):
                reads = self.write('reads.csv', text)
                self.assert_input_error(['inventory', '--gt', gt, '--reads', reads],
                                        '%s:%d: ' % (reads, line), what)

    def test_run_yaml(self):
        run = os.path.join(self.dir, 'run')
        self.write('run/run.yaml', 'scenario: shop\nseed: [1, 2\n')
        status, _, err = self.run_cli('report', '--run', run, '--out', os.path.join(self.dir, 'r'))
        self.assertEqual(status, 1)
        self.assertEqual(len(err.strip().splitlines()), 1, err)
        self.assertIn(os.path.join(run, 'run.yaml') + ':', err)
        self.assertIn('invalid YAML', err)
        self.write('run/run.yaml', '- a list\n')
        status, _, err = self.run_cli('report', '--run', run, '--out', os.path.join(self.dir, 'r'))
        self.assertEqual(status, 1)
        self.assertIn('run.yaml:1: expected a mapping', err)

    def test_usage_errors_exit_2(self):
        good = self.write('good.txt', TUM_OK)
        cases = (['ate', '--gt', good], ['frobnicate'], [],
                 ['rpe', '--gt', good, '--est', good, '--delta', '0'],
                 ['rpe', '--gt', good, '--est', good, '--delta', 'x'], ['report', '--out', 'x'])
        for argv in cases:
            with self.subTest(argv=argv):
                status, out, _ = self.run_cli(*argv)
                self.assertEqual(status, 2)
                self.assertEqual(out, '')

    def test_script_in_subprocess(self):
        bad = self.write('bad.txt', TUM_OK + 'oops\n')
        env = dict(os.environ, PYENV_VERSION='system')
        p = subprocess.run([sys.executable, SCRIPT, 'ate', '--gt', bad, '--est', bad], env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertEqual(p.stderr, 'monitor_eval: %s:5: expected 8 fields "t tx ty tz qx qy qz '
                         'qw", got 1\n' % bad)
        self.assertTrue(os.access(SCRIPT, os.X_OK))
        with open(SCRIPT) as f:
            self.assertEqual(f.readline().strip(), '#!/usr/bin/env python3')


if __name__ == '__main__':
    unittest.main()
