# Sourced by the project's scripts: the environment every build, test and run uses.
# pyenv's python3 comes first on PATH on these machines and has no ROS modules: use Debian's.
export PYENV_VERSION=system
export PATH="/usr/bin:/bin:$PATH"
MONITOR_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export MONITOR_ROOT
export MONITOR_DATA="${MONITOR_DATA:-$MONITOR_ROOT/../shared/data}"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/monitor-ccache}"
# Paths below the repo root are hashed relative to it, so a fresh clone elsewhere (CI) hits the cache.
export CCACHE_BASEDIR="$MONITOR_ROOT"
export CCACHE_NOHASHDIR=true
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-5G}"
export ROS_HOME="${ROS_HOME:-$MONITOR_ROOT/catkin_ws/build/ros_home}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$ROS_HOME/log}"
monitor_source_ws() {
  # setup.bash reads unset variables: source it without nounset.
  set +u
  # shellcheck disable=SC1091
  source "$MONITOR_ROOT/catkin_ws/devel/setup.bash"
  set -u
}
