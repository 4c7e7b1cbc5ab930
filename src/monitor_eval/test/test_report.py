"""The `report` command on a generated run folder (layout of docs/evaluation.md)."""
import json
import math
import os
import unittest

import numpy as np

from eval_test_utils import TempDirTest, tum_text

SECTIONS = ('# MONITOR inventory round report', '## Run parameters', '## Robot trajectory',
            '## Inventory', '## Tag localization', "## The paper's figures")


class ReportTest(TempDirTest):
    def make_run(self, with_ground_truth=True, name='run', antennas='rotating', reads_per_tag=5):
        rng = np.random.default_rng(3)
        run = os.path.join(self.dir, name)
        self.write(name + '/run.yaml', 'scenario: shop_c\nantennas: %s\nrounds: 1\nseed: 42\n'
                   'trajectory_source: wheel_odom\nduration_s: 60.0\n' % antennas)
        gt_lines, est_lines, read_lines = ['epc,x,y,z,class,target'], ['epc,x,y,z,status'], []
        for k in range(20):
            epc = 'E%04d' % k
            p = np.array([0.5 * k, 1.0, 0.9 + 0.05 * k])
            cls = 'shelf' if k % 2 else 'clothing'
            gt_lines.append('%s,%.3f,%.3f,%.3f,%s,1' % ((epc,) + tuple(p) + (cls,)))
            e = p + rng.normal(0, 0.1, 3)
            est_lines.append('%s,%.4f,%.4f,%.4f,ok' % ((epc,) + tuple(e)))
            for r in range(reads_per_tag + k):
                read_lines.append('%.3f,%s,%d,866300000,%.3f,-60' % (0.1 * (k + r), epc,
                                                                      1 + r % 4, r * 0.1))
        self.write(name + '/tags_ground_truth.csv', '\n'.join(gt_lines) + '\n')
        self.write(name + '/tags.csv', '\n'.join(est_lines) + '\n')
        read_lines.sort(key=lambda s: float(s.split(',')[0]))
        self.write(name + '/reads.csv', 't,epc,antenna,frequency_hz,phase_rad,rssi_dbm\n' +
                   '\n'.join(read_lines) + '\n')
        if with_ground_truth:
            t = np.arange(0, 20, 0.05)
            p = np.stack([0.1 * t, np.zeros_like(t), np.zeros_like(t)], axis=1)
            q = [(0, 0, math.sin(0.01 * s), math.cos(0.01 * s)) for s in t]
            self.write(name + '/groundtruth.txt', tum_text(t, p, q))
            drift = p + np.stack([np.zeros_like(t), 0.001 * t * t, np.zeros_like(t)], axis=1)
            self.write(name + '/wheel_odom.txt', tum_text(t, drift, q))
            self.write(name + '/estimated.txt', tum_text(t, p + rng.normal(0, 0.01, p.shape), q))
        return run

    def read(self, *parts):
        with open(os.path.join(*parts)) as f:
            return f.read()

    def test_full_report(self):
        run = self.make_run()
        out = os.path.join(self.dir, 'report')
        status, stdout, err = self.run_cli('report', '--run', run, '--out', out)
        self.assertEqual(status, 0, err)
        self.assertEqual(len(stdout.strip().splitlines()), 1)
        self.assertIn('trajectory source wheel_odom', stdout)
        self.assertIn('20/20 tags detected', stdout)
        md = self.read(out, 'report.md')
        positions = [md.find(s) for s in SECTIONS]
        self.assertTrue(all(p >= 0 for p in positions), positions)
        self.assertEqual(positions, sorted(positions))
        for text in ('| scenario | shop_c |', '| trajectory_source | wheel_odom |',
                     '| duration_s | 60.0 |', 'stack estimate', 'wheel odometry',
                     '| detected / total tags | 20 / 20 (100.0 %) | 99-100 % |',
                     '| reads per tag (mean, min, max) | 14.5, 5, 24 | 170-250 |',
                     '| 3D error mean |', '15-24 cm', '![CDF of the 3D error (paper Fig. 14)]'
                     '(tag_error_cdf.png)', '(ate.png)', '130-220 reads/s'):
            self.assertIn(text, md)
        html = self.read(out, 'report.html')
        self.assertTrue(html.startswith('<!DOCTYPE html>'))
        for s in ('<h2>Inventory</h2>', '<img src="tag_error_boxplot.png"', '<td>shop_c</td>',
                  '<h2>The paper&#x27;s figures</h2>'):
            self.assertIn(s, html)
        for name in ('ate.png', 'tag_error_cdf.png', 'tag_error_boxplot.png',
                     'tag_error_histograms.png'):
            with open(os.path.join(out, name), 'rb') as f:
                self.assertEqual(f.read(8), b'\x89PNG\r\n\x1a\n', name)
        summary = json.loads(self.read(out, 'summary.json'))
        wheel = summary['trajectories']['wheel_odom.txt']
        # The wheel odometry drifts sideways by 1 mm/s^2 t^2 (a curve no rigid motion removes).
        status, stdout, err = self.run_cli('ate', '--gt', os.path.join(run, 'groundtruth.txt'),
                                           '--est', os.path.join(run, 'wheel_odom.txt'))
        self.assertEqual(status, 0, err)
        self.assertIn('rmse %.6f m' % wheel['ate_rmse_m'], stdout)
        self.assertGreater(wheel['ate_rmse_m'], 0.01)
        self.assertEqual(wheel['ate_pairs'], 400)
        self.assertLess(summary['trajectories']['estimated.txt']['ate_rmse_m'], 0.025)
        tags = summary['tags']['rotating']
        self.assertEqual(tags['localized'], 20)
        self.assertGreater(tags['stats']['mean_3d'], 0.05)
        self.assertLess(tags['stats']['mean_3d'], 0.4)
        self.assertEqual([n for n in os.listdir(out) if n.startswith('.')], [])

    def test_report_without_ground_truth_trajectory_and_second_run(self):
        run = self.make_run(with_ground_truth=False)
        tags2 = self.write('fixed.csv', 'epc,x,y,z\nE0001,0.5,1.0,1.5\n')
        out = os.path.join(self.dir, 'report')
        status, _, err = self.run_cli('report', '--run', run, '--out', out, '--tags2', tags2,
                                      '--labels', 'rotating,fixed', '--trajectory-source',
                                      'rgbd_odometry')
        self.assertEqual(status, 0, err)
        md = self.read(out, 'report.md')
        self.assertIn('No ground-truth trajectory (groundtruth.txt): ATE not computed.', md)
        self.assertIn('Trajectory source used to localize the tags: rgbd_odometry.', md)
        self.assertIn('| tags scored / localized | 20 / 20 | 20 / 1 | - |', md)
        self.assertFalse(os.path.exists(os.path.join(out, 'ate.png')))

    def test_second_run_side_by_side(self):
        run = self.make_run()
        run2 = self.make_run(with_ground_truth=False, name='run_fixed', antennas='fixed',
                             reads_per_tag=1)
        out = os.path.join(self.dir, 'report')
        status, stdout, err = self.run_cli('report', '--run', run, '--run2', run2, '--out', out)
        self.assertEqual(status, 0, err)
        self.assertIn('rotating mean 3D error', stdout)
        self.assertIn('fixed mean 3D error', stdout)
        md = self.read(out, 'report.md')
        self.assertIn('| metric | rotating | fixed | paper (Table II) |', md)
        # 20 tags, k + 5 reads (rotating) and k + 1 reads (fixed) for tag k.
        self.assertIn('| total reads | 290 | 210 | - |', md)
        self.assertIn('| metric | rotating | fixed | paper (rotating) |', md)
        summary = json.loads(self.read(out, 'summary.json'))
        self.assertEqual(summary['inventory2']['total_reads'], 210)
        self.assertEqual(sorted(summary['tags']), ['fixed', 'rotating'])
        status, _, err = self.run_cli('report', '--run', run, '--run2', run2, '--out', out,
                                      '--labels', 'only_one')
        self.assertEqual(status, 2)
        self.assertIn('--labels', err)

    def test_empty_run_folder_still_has_every_section(self):
        run = os.path.join(self.dir, 'empty_run')
        os.makedirs(run)
        out = os.path.join(self.dir, 'report')
        status, _, err = self.run_cli('report', '--run', run, '--out', out)
        self.assertEqual(status, 0, err)
        md = self.read(out, 'report.md')
        for s in SECTIONS:
            self.assertIn(s, md)
        self.assertIn('No run.yaml', md)

    def test_missing_run_folder(self):
        status, _, err = self.run_cli('report', '--run', os.path.join(self.dir, 'nope'), '--out',
                                      os.path.join(self.dir, 'r'))
        self.assertEqual(status, 1)
        self.assertIn('no such run folder', err)


if __name__ == '__main__':
    unittest.main()
