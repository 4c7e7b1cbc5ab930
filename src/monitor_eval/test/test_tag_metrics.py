"""Tag error statistics and the `tags` command on hand-made files."""
import json
import math
import os
import unittest

import numpy as np

from eval_test_utils import TempDirTest
from monitor_eval import tag_metrics as tm

GT = """epc,x,y,z,class,target
A1,1.0,2.0,1.0,shelf,1
A2,2.0,2.0,1.2,shelf,1
B1,3.0,2.5,1.5,clothing,1
B2,4.0,2.5,0.9,clothing,1
R0,0.0,0.0,0.0,shelf,0
M1,5.0,5.0,1.0,clothing,1
N1,6.0,5.0,1.0,clothing,1
"""
EST_HEADER = ('epc,x,y,z,quality,n_reads,n_antennas,aperture_x,aperture_y,aperture_z,'
              'sigma_x,sigma_y,sigma_z,status\n')


def est_line(epc, x, y, z, status='ok'):
    return '%s,%s,%s,%s,0.9,200,2,1.0,0.2,0.5,0.05,0.05,0.05,%s\n' % (epc, x, y, z, status)


# Errors (estimate - truth): A1 (0.1, 0, 0), A2 (0, -0.2, 0), B1 (0, 0, 0.3), B2 (0.3, 0.4, 0)
# -> 3D errors 0.1, 0.2, 0.3, 0.5. R0 is not a target; M1 has no position; N1 no estimate;
# X9 is not in the ground truth.
EST = (EST_HEADER + est_line('A1', 1.1, 2.0, 1.0) + est_line('A2', 2.0, 1.8, 1.2) +
       est_line('B1', 3.0, 2.5, 1.8) + est_line('B2', 4.3, 2.9, 0.9) +
       est_line('R0', 9.0, 9.0, 9.0) + est_line('M1', 'nan', 'nan', 'nan', 'failed') +
       est_line('X9', 1.0, 1.0, 1.0))


class TagErrorsTest(TempDirTest):
    def setUp(self):
        super().setUp()
        self.gt_path = self.write('tags_ground_truth.csv', GT)
        self.est_path = self.write('tags.csv', EST)

    def compute(self, **kwargs):
        return tm.compute_tag_errors(tm.load_ground_truth_tags(self.gt_path),
                                     tm.load_tag_estimates(self.est_path), **kwargs)

    def test_counts(self):
        res = self.compute()
        self.assertEqual(res['scored'], 6)
        self.assertEqual(res['localized'], 4)
        self.assertEqual(res['not_localized'], 1)
        self.assertEqual(res['missing'], 1)
        self.assertEqual(res['unknown_epcs'], 1)
        self.assertEqual(res['status_counts'], {'ok': 6, 'failed': 1})

    def test_statistics(self):
        s = self.compute()['stats']
        d = np.array([0.1, 0.2, 0.3, 0.5])
        self.assertAlmostEqual(s['mean_x'], 0.1, places=9)
        self.assertAlmostEqual(s['mean_y'], 0.05, places=9)
        self.assertAlmostEqual(s['mean_z'], 0.075, places=9)
        self.assertAlmostEqual(s['std_x'], np.std([0.1, 0, 0, 0.3], ddof=1), places=9)
        self.assertAlmostEqual(s['std_y'], np.std([0, -0.2, 0, 0.4], ddof=1), places=9)
        self.assertAlmostEqual(s['mean_3d'], 0.275, places=9)
        self.assertAlmostEqual(s['median_3d'], 0.25, places=9)
        self.assertAlmostEqual(s['max_3d'], 0.5, places=9)
        # Linear interpolation between order statistics: 85 % of the way is at rank 2.55.
        self.assertAlmostEqual(s['p85_3d'], 0.3 + 0.55 * 0.2, places=9)
        self.assertAlmostEqual(s['p95_3d'], np.percentile(d, 95), places=9)
        self.assertAlmostEqual(s['share_under_threshold'], 0.75, places=9)

    def test_threshold_and_all_tags(self):
        self.assertAlmostEqual(self.compute(threshold_m=0.15)['stats']['share_under_threshold'],
                               0.25)
        res = self.compute(targets_only=False)
        self.assertEqual(res['scored'], 7)
        self.assertEqual(res['localized'], 5)
        self.assertAlmostEqual(res['stats']['max_3d'], math.sqrt(3 * 81), places=9)

    def test_per_class(self):
        per = self.compute()['per_class']
        self.assertEqual(sorted(per), ['clothing', 'shelf'])
        self.assertEqual(per['shelf']['count'], 2)
        self.assertAlmostEqual(per['shelf']['mean_3d'], 0.15, places=9)
        self.assertAlmostEqual(per['clothing']['mean_3d'], 0.4, places=9)

    def test_single_and_no_tag(self):
        s = tm.error_stats([[0.3, 0.0, 0.4]])
        self.assertEqual(s['std_x'], 0.0)
        self.assertAlmostEqual(s['mean_3d'], 0.5)
        s = tm.error_stats(np.zeros((0, 3)))
        self.assertEqual(s['count'], 0)
        self.assertTrue(math.isnan(s['mean_3d']))

    def test_command_two_runs(self):
        est2 = self.write('tags_fixed.csv', EST_HEADER + est_line('A1', 1.0, 2.0, 1.6))
        out = os.path.join(self.dir, 'out')
        status, stdout, err = self.run_cli('tags', '--gt', self.gt_path, '--est', self.est_path,
                                           '--est2', est2, '--labels', 'rotating,fixed',
                                           '--out', out)
        self.assertEqual(status, 0, err)
        self.assertEqual(len(stdout.strip().splitlines()), 1)
        self.assertIn('rotating: 4/6 tags localized, 3D error mean 0.275 m', stdout)
        self.assertIn('fixed: 1/6 tags localized, 3D error mean 0.600 m', stdout)
        for name in ('tag_error_cdf.png', 'tag_error_boxplot.png', 'tag_error_histograms.png'):
            self.assertGreater(os.path.getsize(os.path.join(out, name)), 1000, name)
        with open(os.path.join(out, 'tag_stats.json')) as f:
            stats = json.load(f)
        self.assertEqual(sorted(stats), ['fixed', 'rotating'])
        self.assertAlmostEqual(stats['rotating']['stats']['p85_3d'], 0.41, places=6)
        with open(os.path.join(out, 'tag_errors.csv')) as f:
            lines = f.read().splitlines()
        self.assertEqual(lines[0], 'label,epc,class,error_x,error_y,error_z,error_3d')
        self.assertEqual(len(lines), 1 + 4 + 1)
        with open(os.path.join(out, 'tag_stats.md')) as f:
            md = f.read()
        self.assertIn('| 3D error 85th percentile | 41.0 cm | 60.0 cm |', md)
        self.assertEqual([n for n in os.listdir(out) if n.startswith('.')], [])

    def test_labels_must_match_runs(self):
        status, _, err = self.run_cli('tags', '--gt', self.gt_path, '--est', self.est_path,
                                      '--labels', 'a,b', '--out', os.path.join(self.dir, 'o'))
        self.assertEqual(status, 2)
        self.assertIn('--labels', err)


if __name__ == '__main__':
    unittest.main()
