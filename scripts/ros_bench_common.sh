# Sourced by the ROS benchmarks (scripts/bench_sarfid_ros.sh, scripts/bench_slamros.sh): a private
# ROS master for the bench, so that it neither uses nor disturbs another master on the machine.
#   ros_bench_free_port              prints a free TCP port of localhost
#   ros_bench_start_roscore PORT LOG exports ROS_MASTER_URI=http://localhost:PORT, starts
#                                    `roscore -p PORT` in the background (stdout and stderr to LOG)
#                                    and waits until it answers (`rosparam list`, up to 100 tries
#                                    0.2 s apart); returns 1 with a message if it never does
#   ros_bench_track PID              a process of the bench (a node, a roslaunch) to stop before the
#                                    master
#   ros_bench_stop                   SIGINT to the tracked processes (the last tracked first), then
#                                    to the master, waiting for each; nothing left to stop after it
# Sourcing it sets an EXIT trap that calls ros_bench_stop, so nothing outlives the bench. The caller
# has sourced scripts/env.sh (Debian's python3, ROS_HOME) and a workspace.

ros_bench_core_pid=""
ros_bench_pids=()

ros_bench_free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])'
}

ros_bench_start_roscore() {
  local port=$1 log=$2
  export ROS_MASTER_URI=http://localhost:$port
  roscore -p "$port" > "$log" 2>&1 &
  ros_bench_core_pid=$!
  local _
  for _ in $(seq 100); do
    rosparam list > /dev/null 2>&1 && return 0
    sleep 0.2
  done
  echo "ros_bench: the roscore on port $port does not answer after 20 s (see $log)" >&2
  return 1
}

ros_bench_track() {
  ros_bench_pids+=("$1")
}

ros_bench_stop() {
  local i pid
  for (( i = ${#ros_bench_pids[@]} - 1; i >= 0; i-- )); do
    pid=${ros_bench_pids[i]}
    kill -INT "$pid" 2>/dev/null && wait "$pid" 2>/dev/null || true
  done
  ros_bench_pids=()
  if [ -n "$ros_bench_core_pid" ]; then
    kill -INT "$ros_bench_core_pid" 2>/dev/null && wait "$ros_bench_core_pid" 2>/dev/null || true
  fi
  ros_bench_core_pid=""
}

trap ros_bench_stop EXIT
