"""Glue between the ROS-free core and rospy: the only place in this package that imports rospy."""
