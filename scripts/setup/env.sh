# Sourced by every make target: the one place that handles Debian's ROS 1 pitfalls.
# - /usr/bin first on PATH: the pyenv python3 cannot import rospy, and catkin's CMake would pick it.
# - neat-python (PyPI) lives in the project-local .pydeps/, seen by /usr/bin/python3 through PYTHONPATH.
# - ROS_HOME / ROS_LOG_DIR inside the workspace, so nothing is written to ~/.ros.
# - devel/setup.bash is not `set -u` safe: it is sourced with nounset switched off.
GL_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
GL_WS="$GL_ROOT/build/ws"  # under build/: rosrun skips <package>/build/, so it finds each tool once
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
# Bind the master and nodes to this host unless the user says otherwise (launch/README: more than one machine).
export ROS_IP="${ROS_IP:-127.0.0.1}"
