# The learning part is pure Python (src/gesture_learning/learning/ ROS-free, src/gesture_learning/ros/ glue):
# it only adds its executables (installed with catkin_install_python so that rosrun/rostest use /usr/bin/python3).
list(APPEND GL_PYTHON_SCRIPTS
  scripts/emulate_learning
  scripts/learner_node
  test/rostest/test_learner_node.py)
