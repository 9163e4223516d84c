# Tests of the recognition part (gtest via gl_add_gtest, rostest via add_rostest / add_rostest_gtest).
gl_add_gtest(test_affinity test/cpp/test_affinity.cpp gesture_learning_recognition)
gl_add_gtest(test_recognition_model test/cpp/test_recognition_model.cpp gesture_learning_recognition)
target_compile_definitions(test_recognition_model PRIVATE GL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gl_add_gtest(test_classifier_kinds test/cpp/test_classifier_kinds.cpp gesture_learning_recognition)
gl_add_gtest(test_sequences test/cpp/test_sequences.cpp gesture_learning_recognition)
gl_add_gtest(test_pose_summary test/cpp/test_pose_summary.cpp gesture_learning_recognition)

add_rostest_gtest(test_recognition_nodelet test/rostest/recognition_nodelet.test
  test/rostest/test_recognition_nodelet.cpp)
add_dependencies(test_recognition_nodelet ${${PROJECT_NAME}_EXPORTED_TARGETS} gesture_learning_nodelets)
target_link_libraries(test_recognition_nodelet gesture_learning_recognition ${catkin_LIBRARIES})

# Simulator -> Perception -> Recognition in one manager: a gesture classified, the marker published, 0 image copies.
add_rostest_gtest(test_sim_recognition test/rostest/sim_recognition.test test/rostest/test_sim_recognition.cpp)
add_dependencies(test_sim_recognition ${${PROJECT_NAME}_EXPORTED_TARGETS} gesture_learning_nodelets)
target_link_libraries(test_sim_recognition ${catkin_LIBRARIES})
