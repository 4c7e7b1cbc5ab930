"""Inventory figures (Table II) on hand-made reads."""
import json
import os
import unittest

from eval_test_utils import TempDirTest
from monitor_eval import inventory as inv
from monitor_eval import tag_metrics as tm

GT = """epc,x,y,z,class,target
A,1,2,1,shelf,1
B,2,2,1,shelf,1
C,3,2,1,clothing,1
D,4,2,1,clothing,0
"""


def reads_text(rows):
    return 't,epc,antenna,frequency_hz,phase_rad,rssi_dbm\n' + ''.join(
        '%.3f,%s,%d,866300000,1.25,-55.5\n' % r for r in rows)


class InventoryTest(TempDirTest):
    def setUp(self):
        super().setUp()
        # A read 3 times, B once, D twice, Z (unknown) once; C never. First read 10 s, last 20 s.
        rows = [(10.0, 'A', 1), (11.0, 'A', 2), (12.0, 'B', 1), (13.0, 'A', 3), (15.0, 'D', 4),
                (18.0, 'Z', 1), (20.0, 'D', 4)]
        self.gt_path = self.write('tags_ground_truth.csv', GT)
        self.reads_path = self.write('reads.csv', reads_text(rows))

    def test_figures(self):
        res = inv.compute_inventory(tm.load_ground_truth_tags(self.gt_path),
                                    inv.load_reads(self.reads_path))
        self.assertEqual(res['total_tags'], 4)
        self.assertEqual(res['target_tags'], 3)
        self.assertEqual(res['detected'], 3)
        self.assertEqual(res['detected_targets'], 2)
        self.assertAlmostEqual(res['detected_share'], 0.75)
        self.assertEqual(res['total_reads'], 7)
        self.assertEqual(res['unknown_reads'], 1)
        self.assertAlmostEqual(res['reads_per_tag_mean'], 2.0)
        self.assertEqual(res['reads_per_tag_min'], 1)
        self.assertEqual(res['reads_per_tag_max'], 3)
        self.assertAlmostEqual(res['duration_s'], 10.0)
        self.assertAlmostEqual(res['reads_per_s'], 0.7)
        self.assertEqual(res['reads_per_antenna'], {1: 3, 2: 1, 3: 1, 4: 2})
        self.assertNotIn('localized', res)

    def test_no_reads(self):
        path = self.write('empty_reads.csv', reads_text([]))
        res = inv.compute_inventory(tm.load_ground_truth_tags(self.gt_path), inv.load_reads(path))
        self.assertEqual(res['detected'], 0)
        self.assertEqual(res['total_reads'], 0)
        self.assertEqual(res['duration_s'], 0.0)

    def test_command_with_estimates(self):
        est = self.write('tags.csv', 'epc,x,y,z,status\nA,1,2,1,ok\nB,nan,nan,nan,failed\n'
                                     'D,4,2,1,ok\nZ,0,0,0,ok\n')
        js = os.path.join(self.dir, 'inv.json')
        md = os.path.join(self.dir, 'inv.md')
        status, out, err = self.run_cli('inventory', '--gt', self.gt_path, '--reads',
                                        self.reads_path, '--est', est, '--json', js,
                                        '--markdown', md)
        self.assertEqual(status, 0, err)
        self.assertEqual(out.strip(), 'monitor_eval inventory: 3/4 tags detected (75.0 %), 7 '
                         'reads, reads per tag mean 2.0 min 1 max 3, duration 10.0 s, 0.7 '
                         'reads/s, 2 tags localized')
        with open(js) as f:
            data = json.load(f)
        self.assertEqual(data['localized'], 2)
        self.assertEqual(data['localized_targets'], 1)
        with open(md) as f:
            self.assertIn('| reads per second | 0.7 | 130-220 |', f.read())


if __name__ == '__main__':
    unittest.main()
