#!/bin/bash
# Installs everything gesture_learning needs on Debian 12, idempotently: what rosdep resolves package.xml's keys to
# (make test's rosdep check fails when this list falls behind; `rviz` resolves to rviz and librviz-dev), plus the
# tools of the make targets.
# Debian packages via apt-get (skipped when all are present); the one PyPI package
# (neat-python: Debian has none) into a project-local folder, .pydeps/, that
# /usr/bin/python3 sees through PYTHONPATH set by scripts/setup/env.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)

DEBIAN_PACKAGES=(
  build-essential cmake
  ros-core-dev ros-core-python-dev rosbash catkin-lint python3-rosdep2
  libnodeletlib-dev libnodeletlib-tools python3-nodelet pluginlib-dev libnodelet-topic-tools-dev
  librosbag-dev python3-rosbag librostest-dev python3-rostest
  libcv-bridge-dev python3-cv-bridge libimage-transport-dev image-transport-tools libcamera-info-manager-dev
  libactionlib-dev python3-actionlib libactionlib-msgs-dev python3-actionlib-msgs
  libdiagnostic-updater-dev python3-diagnostic-updater
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  libtf2-ros-dev python3-tf2-ros libtf2-eigen-dev python3-tf tf-tools
  libtrajectory-msgs-dev python3-trajectory-msgs
  liburdf-dev liburdfdom-dev liborocos-kdl-dev libkdl-parser-dev
  libbullet-dev libbullet-extras-dev libopencv-dev opencv-data libeigen3-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev
  python3-numpy python3-scipy python3-matplotlib python3-yaml python3-opencv python3-sklearn
  python3-distributed python3-threadpoolctl python3-tqdm python3-rospkg python3-hypothesis python3-pytest python3-pip
  rviz librviz-dev xvfb imagemagick x11-apps iproute2
)
NEAT_PYTHON_VERSION=${NEAT_PYTHON_VERSION:-2.0.0}

missing=()
for p in "${DEBIAN_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing ${#missing[@]} Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then echo "[setup] error: apt-get needs root (run as root or with sudo)" >&2; exit 1; fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "[setup] Debian packages: all present"
fi

pydeps="$here/.pydeps"
if ! PYTHONPATH="$pydeps" /usr/bin/python3 -c "import neat, sys; sys.exit(neat.__version__ != \"$NEAT_PYTHON_VERSION\")" 2>/dev/null; then
  echo "[setup] installing neat-python==$NEAT_PYTHON_VERSION into $pydeps"
  /usr/bin/python3 -m pip install --quiet --upgrade --no-deps --break-system-packages --target "$pydeps" "neat-python==$NEAT_PYTHON_VERSION"
else
  echo "[setup] neat-python: present in $pydeps"
fi
