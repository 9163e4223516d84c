"""Recognition helpers in Python (ROS-free): matching classifications to the simulator's ground truth."""
