#!/usr/bin/env python3
"""A typo or an invalid value in the reader's or the replay's params, or a malformed reads CSV,
stops the nodelet at start with one line naming the key (or the file and line)."""
import os
import subprocess
import tempfile
import unittest

import rostest


def run_nodelet(kind, name, params):
    cmd = ["rosrun", "nodelet", "nodelet", "standalone", "monitor_rfid_reader_ros/" + kind,
           "__name:=" + name]
    cmd += ["_%s:=%s" % (k, v) for k, v in params.items()]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=30,
                          universal_newlines=True)
    return proc.stdout


class BadInputTest(unittest.TestCase):
    def test_unknown_key(self):
        out = run_nodelet("RfidReaderNodelet", "reader_typo", {"base_uri": "http://127.0.0.1:1"})
        self.assertIn("invalid parameters", out)
        self.assertIn("unknown key 'base_uri'", out)

    def test_invalid_session(self):
        out = run_nodelet("RfidReaderNodelet", "reader_session", {"inventory_session": "7"})
        self.assertIn("inventory_session: must be in [0, 3] (got 7)", out)

    def test_invalid_backoff(self):
        out = run_nodelet("RfidReaderNodelet", "reader_backoff",
                          {"reconnect/backoff_factor": "0.5"})
        self.assertIn("reconnect.backoff_factor", out)

    def test_replay_without_csv(self):
        out = run_nodelet("RfidReplayNodelet", "replay_nocsv", {})
        self.assertIn("reads_csv: must not be empty", out)

    def test_replay_bad_csv_names_file_and_line(self):
        with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
            f.write("t,epc,antenna,frequency_hz,phase_rad,rssi_dbm\n")
            f.write("1.0,AB01,1,865700000,1.0,-50\n")
            f.write("1.1,AB01,9,865700000,1.0,-50\n")
            path = f.name
        try:
            out = run_nodelet("RfidReplayNodelet", "replay_badcsv", {"reads_csv": path})
            self.assertIn(path + ":3: antenna: port 9 is not configured", out)
        finally:
            os.unlink(path)


if __name__ == "__main__":
    rostest.rosrun("monitor_rfid_reader_ros", "bad_input", BadInputTest)
