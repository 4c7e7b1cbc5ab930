#!/usr/bin/env python3
"""Checks of test/sim_inventory_round.test: AMCL against the simulator's ground truth, the fused
odometry, the RFID reads and the antenna frames in the map frame."""
import bisect
import math
import unittest

import rospy
import rostest
import tf2_ros
from monitor_msgs.msg import RfidReadArray
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry


class SimInventoryRoundCheck(unittest.TestCase):
    def test_localization_and_streams(self):
        duration = rospy.get_param('~duration_s', 45.0)
        converge = rospy.get_param('~converge_s', 10.0)
        tolerance = rospy.get_param('~tolerance_m', 0.10)
        truth_t, truth_xy = [], []
        amcl = []
        counts = {'odom': 0, 'reads': 0}

        def on_truth(msg):
            truth_t.append(msg.header.stamp.to_sec())
            truth_xy.append((msg.pose.pose.position.x, msg.pose.pose.position.y))

        def on_amcl(msg):
            amcl.append((msg.header.stamp.to_sec(), msg.pose.pose.position.x,
                         msg.pose.pose.position.y))

        def on_odom(msg):
            counts['odom'] += 1

        def on_reads(msg):
            counts['reads'] += len(msg.reads)
            for r in msg.reads:
                self.assertTrue(r.header.frame_id.startswith('antenna_'), r.header.frame_id)

        rospy.Subscriber('/ground_truth/odom', Odometry, on_truth, queue_size=200)
        rospy.Subscriber('/amcl_pose', PoseWithCovarianceStamped, on_amcl, queue_size=50)
        rospy.Subscriber('/odom', Odometry, on_odom, queue_size=200)
        rospy.Subscriber('/rfid/reads', RfidReadArray, on_reads, queue_size=200)
        buffer = tf2_ros.Buffer(rospy.Duration(30.0))
        tf2_ros.TransformListener(buffer)

        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < 1.0:
            rospy.sleep(0.1)
        start = rospy.Time.now().to_sec()
        antenna_ok = False
        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < start + duration:
            rospy.sleep(0.5)
            if not antenna_ok:
                try:
                    buffer.lookup_transform('map', 'antenna_1', rospy.Time(0), rospy.Duration(0.1))
                    antenna_ok = True
                except tf2_ros.TransformException:
                    pass
        self.assertTrue(antenna_ok, 'no tf map -> antenna_1')
        self.assertGreater(counts['odom'], 100, 'too few /odom messages')
        self.assertGreater(counts['reads'], 100, 'too few RFID reads')
        self.assertGreater(len(amcl), 5, 'too few /amcl_pose updates')
        errors = []
        for t, x, y in amcl:
            if t < start + converge:
                continue
            i = bisect.bisect_left(truth_t, t)
            if i == 0 or i >= len(truth_t):
                continue
            j = i if abs(truth_t[i] - t) < abs(truth_t[i - 1] - t) else i - 1
            tx, ty = truth_xy[j]
            errors.append(math.hypot(x - tx, y - ty))
        self.assertGreater(len(errors), 3, 'no AMCL pose after convergence')
        self.assertLess(max(errors), tolerance, 'AMCL errors after %.0f s: %s' % (converge, errors))


if __name__ == '__main__':
    rospy.init_node('sim_inventory_round_check')
    rostest.rosrun('monitor_bringup', 'sim_inventory_round', SimInventoryRoundCheck)
