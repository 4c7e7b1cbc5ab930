#!/usr/bin/env python3
"""A typo or an invalid value in the arm joint publisher's params stops it at start with one line
naming the key (no silent defaults)."""
import subprocess
import unittest

import rostest


def run_nodelet(name, params):
    cmd = ["rosrun", "nodelet", "nodelet", "standalone",
           "monitor_description/ArmJointPublisherNodelet", "__name:=" + name]
    cmd += ["_%s:=%s" % (k, v) for k, v in params.items()]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=30,
                          universal_newlines=True)
    return proc.stdout


class BadParamsTest(unittest.TestCase):
    def test_unknown_key(self):
        out = run_nodelet("arm_typo", {"publish_rate": "50"})
        self.assertIn("invalid parameters", out)
        self.assertIn("unknown key 'publish_rate'", out)

    def test_unknown_mode(self):
        out = run_nodelet("arm_mode", {"motion/mode": "spinning"})
        self.assertIn("motion.mode: must be one of rotating|fixed|encoder (got 'spinning')", out)

    def test_zero_rate(self):
        out = run_nodelet("arm_rate", {"publish_rate_hz": "0.0"})
        self.assertIn("publish_rate_hz: must be in [1, 1000] (got 0)", out)


if __name__ == "__main__":
    rostest.rosrun("monitor_description", "bad_params", BadParamsTest)
