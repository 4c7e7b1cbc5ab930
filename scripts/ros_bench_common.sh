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
#                                    to the master, waiting for each; nothing left to stop after it.
#                                    A process still there 20 s after SIGINT gets SIGTERM, 5 s
#                                    later SIGKILL: a node started in the background of this
#                                    non-interactive shell ignores SIGINT until ros::init installs
#                                    its handler, so a SIGINT sent during its start-up (the bench
#                                    failed at once, e.g. on a bad argument) was lost and the wait
#                                    never ended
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

# True while the process runs (not gone, not a zombie).
ros_bench_alive() {
  local stat
  stat=$(ps -o stat= -p "$1" 2>/dev/null) && [ "${stat#Z}" = "$stat" ]
}

# Stops one child process: SIGINT, then SIGTERM after 20 s, SIGKILL 5 s later; waits for it.
ros_bench_stop_pid() {
  local pid=$1 sig tries _
  for sig in INT TERM KILL; do
    kill -"$sig" "$pid" 2>/dev/null || break  # already gone
    [ "$sig" = INT ] && tries=100 || tries=25
    for _ in $(seq "$tries"); do
      ros_bench_alive "$pid" || break 2
      sleep 0.2
    done
  done
  wait "$pid" 2>/dev/null || true
}

ros_bench_stop() {
  local i
  for (( i = ${#ros_bench_pids[@]} - 1; i >= 0; i-- )); do
    ros_bench_stop_pid "${ros_bench_pids[i]}"
  done
  ros_bench_pids=()
  if [ -n "$ros_bench_core_pid" ]; then ros_bench_stop_pid "$ros_bench_core_pid"; fi
  ros_bench_core_pid=""
}

trap ros_bench_stop EXIT
