# The robot part: the ROS-free core of the robot bridge (include/gesture_learning/robot/): whether a robot that was
# sent a primitive's joint trajectory follows it, from its joint_states. Built on the sim core's trajectories.
add_library(gesture_learning_robot src/robot/trajectory_tracker.cpp)
target_link_libraries(gesture_learning_robot gesture_learning_sim)
install(TARGETS gesture_learning_robot
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
