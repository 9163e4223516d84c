# Tests of the integrated experiment: the closed loop under rostest (the ROS-free core is tested by pytest).
add_rostest(test/rostest/closed_loop.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
add_rostest(test/rostest/closed_loop_split_managers.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
add_rostest(test/rostest/experiment_faults.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
add_rostest(test/rostest/experiment_stuck_demonstrator.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
add_rostest(test/rostest/experiment_no_simulator.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
add_rostest(test/rostest/experiment_no_reactions.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
add_rostest(test/rostest/experiment_gesture_overrun.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
add_rostest(test/rostest/experiment_stall.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
