# rosdep keys of gesture_learning's package.xml that Debian's own rosdep data (python3-rosdep2:
# /usr/share/python3-rosdep2/debian.yaml, ROS packages only) does not define: the system libraries and Python modules,
# named as rosdep keys usually are (the library's or the Debian package's name; a PyPI-only module: python3-NAME-pip).
# Debian 12 (bookworm).
# Use it (README.md, "As an installed ROS package"): a sources line
#   yaml file:///PATH/TO/gesture_learning/rosdep/gesture_learning.yaml
# in /etc/ros/rosdep/sources.list.d/30-gesture_learning.list, then `rosdep update`.
bullet:
  debian: [libbullet-dev]
eigen:
  debian: [libeigen3-dev]
gtest:
  debian: [libgtest-dev]
libopencv-dev:
  debian: [libopencv-dev]
opencv-data:      # the Haar cascades of perception's detector_type haar (/usr/share/opencv4/haarcascades)
  debian: [opencv-data]
yaml-cpp:
  debian: [libyaml-cpp-dev]
python3-distributed:
  debian: [python3-distributed]
python3-hypothesis:
  debian: [python3-hypothesis]
python3-matplotlib:
  debian: [python3-matplotlib]
python3-numpy:
  debian: [python3-numpy]
python3-opencv:
  debian: [python3-opencv]
python3-pytest:
  debian: [python3-pytest]
python3-rospkg:
  debian: [python3-rospkg]
python3-scipy:
  debian: [python3-scipy]
python3-sklearn:
  debian: [python3-sklearn]
python3-threadpoolctl:
  debian: [python3-threadpoolctl]
python3-tqdm:
  debian: [python3-tqdm]
python3-yaml:
  debian: [python3-yaml]
# Debian has no neat-python: pip (scripts/setup/install_deps.sh installs it into the checkout's .pydeps/ instead)
python3-neat-python-pip:
  debian:
    pip:
      packages: [neat-python]
