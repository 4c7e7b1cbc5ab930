#!/usr/bin/env python3
"""Converts one AdaRF experiment (shared/data/adarf_rfid_sar) to sarfid_offline's R.csv and P.csv.

AdaRF has one antenna (port 1) stopped at 50 positions x on a 1 m rail (y = z = 0); its "time"
column is not valid. Assumptions, stated in docs/sarfid.md:
  - the antenna boresight is +y (towards the tags), so its frame is the world frame rotated by
    +90 deg about z (frame +x = world +y);
  - stop i lasts [i, i + 0.99] s; the k-th of the stop's n reads gets t = i + 0.99 k / n, and the
    antenna pose is constant during the stop (two pose rows per stop, at i and i + 0.99).
Usage: adarf_to_sarfid.py EXPERIMENT.csv.gz OUT_DIR  (writes OUT_DIR/R.csv and OUT_DIR/P.csv)
"""
import csv
import gzip
import math
import os
import sys


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    src, out_dir = sys.argv[1], sys.argv[2]
    os.makedirs(out_dir, exist_ok=True)
    stops = {}
    with gzip.open(src, "rt") as f:
        for row in csv.DictReader(f):
            stops.setdefault(int(row["aperture_index"]), []).append(row)
    q = (0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4))  # qx qy qz qw: +90 deg about z
    reads_tmp = os.path.join(out_dir, "R.csv.tmp")
    poses_tmp = os.path.join(out_dir, "P.csv.tmp")
    with open(reads_tmp, "w") as r, open(poses_tmp, "w") as p:
        r.write("t,epc,antenna,frequency_hz,phase_rad,rssi_dbm\n")
        p.write("t,antenna,x,y,z,qx,qy,qz,qw\n")
        for i in sorted(stops):
            rows = stops[i]
            x = float(rows[0]["x"])
            for t in (i, i + 0.99):
                p.write("%.6f,1,%.6f,0,0,%.9f,%.9f,%.9f,%.9f\n" % ((t, x) + q))
            for k, row in enumerate(rows):
                r.write("%.6f,%s,1,%s,%s,%s\n" % (i + 0.99 * k / len(rows), row["epc"],
                                                  row["frequency"], row["phase"], row["RSSI"]))
    os.replace(reads_tmp, os.path.join(out_dir, "R.csv"))
    os.replace(poses_tmp, os.path.join(out_dir, "P.csv"))
    print("adarf_to_sarfid: %d stops -> %s/R.csv, P.csv" % (len(stops), out_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main())
