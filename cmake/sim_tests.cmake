# Tests of the sim part (gtest via gl_add_gtest, rostest via add_rostest / add_rostest_gtest).
gl_add_gtest(test_sim_core test/cpp/test_sim_core.cpp gesture_learning_sim)
target_compile_definitions(test_sim_core PRIVATE GL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_rostest(test/rostest/sim_zero_copy.test DEPENDENCIES test_zero_copy_wiring gesture_learning_nodelets)
add_rostest(test/rostest/sim_primitives.test DEPENDENCIES gesture_learning_nodelets)
gl_add_gtest(test_primitive_trajectory test/cpp/test_primitive_trajectory.cpp gesture_learning_sim)
target_compile_definitions(test_primitive_trajectory PRIVATE GL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_rostest(test/rostest/sim_frames.test DEPENDENCIES gesture_learning_nodelets)
