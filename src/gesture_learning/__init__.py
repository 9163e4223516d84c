"""gesture_learning: real-time, vision-based gesture-reaction learning between two robots (Mocialov 2016).

ROS-free core modules live here (datasets, evolution, learning, reports); rospy is only used in
``gesture_learning.ros`` and in the package's ``scripts/``.
"""
