# Sourced by every make target: the one place that handles Debian's ROS 1 pitfalls.
# - /usr/bin first on PATH: the pyenv python3 cannot import rospy, and catkin's CMake would pick it.
# - neat-python (PyPI) lives in the project-local .pydeps/, seen by /usr/bin/python3 through PYTHONPATH.
# - ROS_HOME / ROS_LOG_DIR inside the workspace, so nothing is written to ~/.ros.
# - devel/setup.bash is not `set -u` safe: it is sourced with nounset switched off.
GL_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
# build/.ws: rosrun skips <package>/build/ and roslaunch skips hidden folders, so each finds every tool and
# launch file once, although the workspace links the package (its own parent) into build/.ws/src.
GL_WS="$GL_ROOT/build/.ws"
export GL_ROOT GL_WS
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
export PYENV_VERSION=system
export ROS_HOME="$GL_WS/ros_home"
export ROS_LOG_DIR="$ROS_HOME/log"
export PYTHONDONTWRITEBYTECODE=1
export MPLBACKEND=Agg
if [ -f "$GL_WS/devel/setup.bash" ]; then
  _gl_nounset=0; case $- in *u*) _gl_nounset=1; set +u;; esac
  # shellcheck disable=SC1091
  source "$GL_WS/devel/setup.bash"
  [ "$_gl_nounset" = 1 ] && set -u
  unset _gl_nounset
fi
export PYTHONPATH="$GL_ROOT/.pydeps${PYTHONPATH:+:$PYTHONPATH}"
# roswtf and roslib.manifest still read ROS_ROOT (KeyError where unset), the rosbuild-era folder of the `ros`
# package, which Debian does not ship (roswtf's fallback, /usr/share/ros, does not exist). They only need a folder
# named ros: /etc/ros, Debian's ROS configuration folder, which holds no package, so no package lookup changes.
[ -d "${ROS_ROOT:-}" ] || export ROS_ROOT=/etc/ros
# Bind the master and nodes to this host unless the user says otherwise (launch/README: more than one machine).
export ROS_IP="${ROS_IP:-127.0.0.1}"
