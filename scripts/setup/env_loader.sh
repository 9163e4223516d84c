#!/bin/bash
# roslaunch env-loader for <machine> tags: a remote host runs nodes in the same environment as `make` targets.
# Usage (by roslaunch): env_loader.sh COMMAND...   The checkout must exist at the same path on every host.
source "$(dirname "$0")/env.sh"
exec "$@"
