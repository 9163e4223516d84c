"""Helpers the pytest files share (imported by name: pytest puts test/python on sys.path)."""
import pytest


def find_tool(name):
    """The package's built executable `name` as rosrun finds it (roslib.packages.find_node: the libexec folders of
    the sourced workspaces, i.e. devel/lib/gesture_learning, or an install space), never a build-folder path; None
    when it is not built or no workspace is sourced."""
    try:
        import roslib.packages
        import rospkg
    except ImportError:
        return None
    try:
        found = roslib.packages.find_node('gesture_learning', name)
    except rospkg.ResourceNotFound:
        return None
    return found[0] if found else None


def built_tool(name):
    """find_tool(name), or the calling test is skipped with the reason."""
    tool = find_tool(name)
    if tool is None:
        pytest.skip(f'{name} is not built or its workspace is not sourced (make build; source scripts/setup/env.sh)')
    return tool
