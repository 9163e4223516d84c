#!/bin/bash
# roslaunch env-loader for <machine> tags (experiment.launch: $(find gesture_learning)/scripts/setup/env_loader.sh):
# a remote host runs nodes in the environment this package runs in here. Usage (by roslaunch): env_loader.sh COMMAND...
# - in a checkout (scripts/setup/env.sh beside it): the environment of the `make` targets; the checkout must exist at
#   the same path on every host;
# - installed (share/gesture_learning/scripts/setup/ of an install prefix, where env.sh is not installed: it points
#   ROS_HOME into a checkout's workspace): that prefix's setup.bash, as catkin's own <prefix>/env.sh does. An env-loader
#   runs before anything can find the package, so it finds the prefix from its own location.
here=$(cd "$(dirname "$0")" && pwd)
if [ -f "$here/env.sh" ]; then
  source "$here/env.sh"
else
  source "$here/../../../../setup.bash"
fi
exec "$@"
