# Tests of the robot part (gtest via gl_add_gtest).
gl_add_gtest(test_trajectory_tracker test/cpp/test_trajectory_tracker.cpp gesture_learning_robot)
target_compile_definitions(test_trajectory_tracker PRIVATE GL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
