"""The integrated two-robot experiment: the demonstrator's logic and the experiment report (ROS-free)."""
