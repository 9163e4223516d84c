#!/bin/bash
# loopback_only.sh CMD [ARGS...]: runs CMD in a network namespace of its own that has nothing but the loopback.
# Why: roscpp's XML-RPC and TCPROS servers listen on 0.0.0.0 whatever ROS_IP says (a roscpp property; rospy does
# bind to ROS_IP), so while a test or the demo runs, any host on the network could call `shutdown` on the nodelet
# manager or publish into the loop. In a namespace of its own no other host can reach it. This needs root (or
# CAP_SYS_ADMIN); without it CMD runs as it is, with a note. GL_LOOPBACK_ONLY=0 turns it off.
# GL_IN_LOOPBACK_NS tells a script that re-runs itself through this one that it has been here (1: isolated)
if [ "${GL_LOOPBACK_ONLY:-1}" != 1 ] || [ -n "${GL_IN_LOOPBACK_NS:-}" ]; then
  GL_IN_LOOPBACK_NS=${GL_IN_LOOPBACK_NS:-off} exec "$@"
fi
if unshare --net true 2>/dev/null && command -v ip > /dev/null; then
  # only lo exists in there: a ROS_IP or ROS_HOSTNAME exported for another machine could not be bound
  exec unshare --net env -u ROS_HOSTNAME GL_IN_LOOPBACK_NS=1 ROS_IP=127.0.0.1 \
    bash -c 'ip link set lo up && exec "$@"' loopback_only "$@"
fi
echo "[loopback] note: no network namespace could be made (needs root and iproute2): ROS listens on every interface" >&2
GL_IN_LOOPBACK_NS=none exec "$@"
