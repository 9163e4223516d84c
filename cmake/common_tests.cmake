# gl_add_gtest(NAME SOURCE LIBRARIES...): a plain gtest of a ROS-free core library (catkin's gtest
# macro does not link gtest's main here, so it is added).
macro(gl_add_gtest name source)
  catkin_add_gtest(${name} ${source})
  target_link_libraries(${name} ${ARGN} ${GTEST_MAIN_LIBRARIES})
endmacro()

gl_add_gtest(test_dataset_io test/cpp/test_dataset_io.cpp gesture_learning_common)
gl_add_gtest(test_image_provenance test/cpp/test_image_provenance.cpp gesture_learning_common)
gl_add_gtest(test_decision_barrier test/cpp/test_decision_barrier.cpp gesture_learning_common)

add_rostest_gtest(test_zero_copy_wiring test/rostest/zero_copy_wiring.test test/rostest/test_copy_stats.cpp)
add_dependencies(test_zero_copy_wiring ${${PROJECT_NAME}_EXPORTED_TARGETS} gesture_learning_nodelets)
target_link_libraries(test_zero_copy_wiring ${catkin_LIBRARIES})
add_rostest(test/rostest/zero_copy_wiring_detects_copies.test DEPENDENCIES test_zero_copy_wiring)

# Every C++ file reader under a seeded mutation fuzzer (bounded: about 20 s; GL_FUZZ_SCALE scales it).
gl_add_gtest(test_fuzz_readers test/cpp/test_fuzz_readers.cpp
  gesture_learning_common gesture_learning_recognition gesture_learning_sim gesture_learning_vision)
target_compile_definitions(test_fuzz_readers PRIVATE GL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every settings group through its readers: shipped config files, misspelt keys, wrong types, the docs' tables.
gl_add_gtest(test_settings test/cpp/test_settings.cpp gesture_learning_ros
  gesture_learning_common gesture_learning_recognition gesture_learning_sim gesture_learning_vision)
target_compile_definitions(test_settings PRIVATE GL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The nodelets' ROS parameter reader, and every launch file's nodelet parameters as roslaunch would set them.
gl_add_gtest(test_settings_params test/cpp/test_settings_params.cpp gesture_learning_ros)
target_compile_definitions(test_settings_params PRIVATE GL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The ROS-side library on its own (no master): every message conversion, the image views of every encoding, the
# layering of a config file and <param>s, the package's paths (as cartographer_ros' msg_conversion_test).
gl_add_gtest(test_ros_adapters test/cpp/test_ros_adapters.cpp gesture_learning_ros)
target_compile_definitions(test_ros_adapters PRIVATE GL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
