"""The package's own files and executables, found the way ROS finds them: rospkg for the package folder (the source
tree in a devel space, share/gesture_learning in an install space), roslib for the executables (what rosrun runs:
devel/lib/gesture_learning or lib/gesture_learning). Never relative to this module or to a build folder, so an
installed package reads its config and models from its share folder like the source tree does (C++:
gesture_learning::packagePath, include/gesture_learning/ros/settings_params.h)."""
import functools
import os

PACKAGE = 'gesture_learning'


class NotFound(FileNotFoundError):
    """The package or one of its executables cannot be found in the sourced workspaces."""


@functools.lru_cache(maxsize=None)
def root() -> str:
    """The package folder as ROS finds it (ROS_PACKAGE_PATH, set by the workspace's setup.bash)."""
    import rospkg   # a plain library (no ROS master, no rospy): the ROS-free core may use it
    try:
        return rospkg.RosPack().get_path(PACKAGE)
    except rospkg.ResourceNotFound:
        raise NotFound(f'ROS cannot find the package {PACKAGE} (ROS_PACKAGE_PATH='
                       f'{os.environ.get("ROS_PACKAGE_PATH", "")!r}): source the setup.bash of its devel or install '
                       'space, or give the file explicitly') from None


def path(relative: str) -> str:
    """The package's own file `relative` ('config/evolution.yaml'); it need not exist."""
    return os.path.join(root(), relative)


def tool(name: str) -> str:
    """The package's executable `name` as rosrun finds it."""
    import roslib.packages
    import rospkg
    try:
        found = roslib.packages.find_node(PACKAGE, name)
    except rospkg.ResourceNotFound:
        found = []
    if not found:
        raise NotFound(f'{name}: no such executable of {PACKAGE} in the sourced workspaces (make build, then '
                       'source its setup.bash)')
    return found[0]
