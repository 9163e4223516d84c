# Tests of the vision part (gtest via gl_add_gtest, rostest via add_rostest / add_rostest_gtest).
gl_add_gtest(test_vision_stages test/cpp/test_vision_stages.cpp gesture_learning_vision)
target_compile_definitions(test_vision_stages PRIVATE GL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
gl_add_gtest(test_vision_pipeline test/cpp/test_vision_pipeline.cpp gesture_learning_vision)
target_compile_definitions(test_vision_pipeline PRIVATE GL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_rostest_gtest(test_perception_wiring test/rostest/perception_wiring.test test/rostest/test_perception_wiring.cpp)
add_dependencies(test_perception_wiring ${${PROJECT_NAME}_EXPORTED_TARGETS} gesture_learning_nodelets)
target_link_libraries(test_perception_wiring ${catkin_LIBRARIES})
gl_add_gtest(test_vision_ego_motion test/cpp/test_vision_ego_motion.cpp gesture_learning_vision)
add_rostest(test/rostest/sim_perception.test DEPENDENCIES test_perception_wiring)
add_rostest(test/rostest/sim_lockstep.test DEPENDENCIES test_perception_wiring)  # the simulator never outruns perception
# Issue #20 (6): mono8, bgra8 and 16UC1 frames in an rgb8 stream; the manager must survive (it used to SIGSEGV)
add_rostest(test/rostest/perception_mixed_encodings.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
add_rostest(test/rostest/perception_standalone.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
# Issue #20 (6): a Perception nodelet with a wrong-type setting is refused; the manager and its other nodelets run on
add_rostest(test/rostest/perception_bad_settings.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
# Issue #25 (3, 4): /diagnostics (a broken model file is an ERROR naming it) and dynamic_reconfigure of perception
add_rostest(test/rostest/diagnostics_tuning.test DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
