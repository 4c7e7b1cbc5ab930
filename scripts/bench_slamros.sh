#!/usr/bin/env bash
# Benchmark of the mapping nodelet (docs/BENCHMARKS_slamros.md): a simulated mapping session
# (launch/sim_mapping_session.launch) on its own ROS master (a private roscore on --port, started
# and stopped by scripts/ros_bench_common.sh), then ~status, ~finish_session and ~save, and an
# evaluation of the saved grid and inventory against the simulator's ground truth.
#   scripts/bench_slamros.sh [--scenario A] [--rgbd true|false] [--port 11877] [--out DIR]
#                            [--end-clock 445] [--params-dir DIR]
# Prints the nodelet's ~status line (time per keyframe, appearance loops, cloud and OctoMap
# sizes), the final tag pass, and: the map -> world transform fitted to the tags (2D Horn), the
# tags' 3D error after it, and the occupied-cell IoU of the saved grid against the simulator's map
# (all occupied truth cells, and their surface: those with a free 4-neighbour; occupied map cells
# outside the truth grid count against), plus where the depth cloud's points between 0.05 and
# 1.8 m fall in the truth map. The route's end is detected on the sim clock (--end-clock, s; the
# clock starts at 100 s; shop A's three rounds end near 430 s). Uses the binaries of the sourced
# workspace (source a private workspace's devel/setup.bash after scripts/env.sh to bench it).
set -e
scenario=A; rgbd=true; port=11877; out=""; end_clock=445
root=$(cd "$(dirname "$0")/.." && pwd)
params_dir=$root/params
while [ $# -gt 0 ]; do
  case $1 in
    --scenario) scenario=$2; shift 2 ;;
    --rgbd) rgbd=$2; shift 2 ;;
    --port) port=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --end-clock) end_clock=$2; shift 2 ;;
    --params-dir) params_dir=$2; shift 2 ;;
    *) echo "usage: $0 [--scenario A] [--rgbd true|false] [--port N] [--out DIR] [--end-clock S] [--params-dir DIR]" >&2; exit 2 ;;
  esac
done
out=${out:-/tmp/bench_slamros_${scenario}_rgbd_${rgbd}}
mkdir -p "$out"
set +u
source "$root/scripts/env.sh"
rospack find monitor_slam_ros > /dev/null 2>&1 || monitor_source_ws
set +u
source "$root/scripts/ros_bench_common.sh"  # private roscore; stopped with the launch on exit
ros_bench_start_roscore "$port" "$out/roscore.log"
roslaunch "$root/launch/sim_mapping_session.launch" scenario:="$scenario" rgbd:="$rgbd" \
  params_dir:="$params_dir" database_file:="$out/map.db" inventory_file:="$out/tags.csv" \
  > "$out/launch.log" 2>&1 &
pid=$!
ros_bench_track $pid
start=$(date +%s)
sleep 20
until [ "$(timeout 10 rostopic echo -n 1 /clock/clock/secs 2>/dev/null | head -1)" -ge "$end_clock" ] 2>/dev/null; do
  sleep 10
  kill -0 $pid 2>/dev/null || { echo "bench_slamros: the launch died (see $out/launch.log)" >&2; exit 1; }
  [ $(( $(date +%s) - start )) -lt 3600 ] || { echo "bench_slamros: no end after 1 h" >&2; exit 1; }
done
echo "session: $(( $(date +%s) - start )) s wall to sim clock $end_clock s"
rosservice call /slam/finish_session | tee "$out/finish.txt"
rosservice call /slam/save | tee "$out/save.txt"
rosservice call /slam/status | tee "$out/status.txt"
ros_bench_stop
# Ground truth of the same scenario (the map and the tags do not depend on the run).
"$root/scripts/sim_export" --scenario "$params_dir/scenarios/shop_$scenario.yaml" \
  --out "$out/truth" --duration 1 --params "$params_dir/sim.yaml" --robot "$params_dir/robot.yaml" \
  > /dev/null
python3 - "$out" <<'PY'
import csv, math, os, struct, sys
out = sys.argv[1]

def read_map(yaml_path):
    d = os.path.dirname(yaml_path)
    kv = dict(l.split(':', 1) for l in open(yaml_path).read().splitlines() if ':' in l)
    res = float(kv['resolution']); org = [float(v) for v in kv['origin'].strip().strip('[]').split(',')]
    data = open(os.path.join(d, kv['image'].strip()), 'rb').read()
    parts, i = [], 0
    while len(parts) < 4:
        while data[i:i + 1].isspace(): i += 1
        if data[i:i + 1] == b'#':
            while data[i:i + 1] != b'\n': i += 1
            continue
        j = i
        while not data[j:j + 1].isspace(): j += 1
        parts.append(data[i:j]); i = j
    i += 1
    w, h = int(parts[1]), int(parts[2]); px = data[i:i + w * h]
    occ = [[px[(h - 1 - r) * w + c] < 50 for c in range(w)] for r in range(h)]
    return dict(w=w, h=h, res=res, ox=org[0], oy=org[1], occ=occ)

truth = read_map(out + '/truth/map.yaml')
m = read_map(out + '/map.db.yaml')
gt = {r['epc']: (float(r['x']), float(r['y']), float(r['z']))
      for r in csv.DictReader(open(out + '/truth/tags_ground_truth.csv'))}
est = [r for r in csv.DictReader(open(out + '/tags.csv')) if r['status'] == 'ok' and r['epc'] in gt]
P = [(float(r['x']), float(r['y'])) for r in est]; Q = [gt[r['epc']][:2] for r in est]
n = len(P)
pc = (sum(p[0] for p in P) / n, sum(p[1] for p in P) / n); qc = (sum(q[0] for q in Q) / n, sum(q[1] for q in Q) / n)
sxx = sum((p[0] - pc[0]) * (q[0] - qc[0]) + (p[1] - pc[1]) * (q[1] - qc[1]) for p, q in zip(P, Q))
sxy = sum((p[0] - pc[0]) * (q[1] - qc[1]) - (p[1] - pc[1]) * (q[0] - qc[0]) for p, q in zip(P, Q))
th = math.atan2(sxy, sxx); C, S = math.cos(th), math.sin(th)
tx = qc[0] - (C * pc[0] - S * pc[1]); ty = qc[1] - (S * pc[0] + C * pc[1])
m2w = lambda x, y: (C * x - S * y + tx, S * x + C * y + ty)
w2m = lambda x, y: (C * (x - tx) + S * (y - ty), -S * (x - tx) + C * (y - ty))
print('map -> world fitted to %d tags: x %.4f y %.4f yaw %.5f' % (n, tx, ty, th))
errs = sorted(math.dist(gt[r['epc']], (*m2w(float(r['x']), float(r['y'])), float(r['z']))) for r in est)
print('tags (status ok): %d, 3D error mean %.4f median %.4f max %.4f m' % (n, sum(errs) / n, errs[n // 2], errs[-1]))
def cell(g, x, y):
    ix, iy = int(math.floor((x - g['ox']) / g['res'])), int(math.floor((y - g['oy']) / g['res']))
    return (ix, iy) if 0 <= ix < g['w'] and 0 <= iy < g['h'] else None
A, allocc, surf = set(), set(), set()
for iy in range(truth['h']):
    for ix in range(truth['w']):
        x, y = truth['ox'] + (ix + .5) * truth['res'], truth['oy'] + (iy + .5) * truth['res']
        c = cell(m, *w2m(x, y))
        if c and m['occ'][c[1]][c[0]]: A.add((ix, iy))
        if truth['occ'][iy][ix]:
            allocc.add((ix, iy))
            if any(0 <= ix + dx < truth['w'] and 0 <= iy + dy < truth['h'] and not truth['occ'][iy + dy][ix + dx]
                   for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))): surf.add((ix, iy))
outside = sum(1 for iy in range(m['h']) for ix in range(m['w']) if m['occ'][iy][ix] and
              cell(truth, *m2w(m['ox'] + (ix + .5) * m['res'], m['oy'] + (iy + .5) * m['res'])) is None)
for name, B in (('all', allocc), ('surface', surf)):
    Am = A - (allocc - B)
    print('grid IoU (%s): %.3f (map %d, truth %d, both %d, map outside the truth grid %d)' %
          (name, len(Am & B) / (len(Am | B) + outside), len(Am), len(B), len(Am & B), outside))
if os.path.exists(out + '/map.db.pcd'):
    data = open(out + '/map.db.pcd', 'rb').read()
    hdr = data.index(b'DATA binary\n') + 12
    npts = int([l for l in data[:hdr].decode().splitlines() if l.startswith('POINTS')][0].split()[1])
    pts = struct.unpack('<%df' % (3 * npts), data[hdr:hdr + 12 * npts])
    band = inocc = near = outs = 0
    for i in range(npts):
        x, y, z = pts[3 * i:3 * i + 3]
        if not 0.05 <= z <= 1.8: continue
        band += 1
        c = cell(truth, *m2w(x, y))
        if c is None: outs += 1; continue
        ix, iy = c
        if truth['occ'][iy][ix]: inocc += 1
        elif any(0 <= ix + dx < truth['w'] and 0 <= iy + dy < truth['h'] and truth['occ'][iy + dy][ix + dx]
                 for dx in (-1, 0, 1) for dy in (-1, 0, 1)): near += 1
    print('cloud: %d points, %d between 0.05 and 1.8 m: %d in occupied truth cells, %d within one cell, '
          '%d outside the truth grid, %d elsewhere' % (npts, band, inocc, near, outs, band - inocc - near - outs))
PY
