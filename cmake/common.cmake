# Shared core: dataset I/O (C++ side of the dataset format), the image-provenance registry that proves zero-copy
# image hops and the settings declarations every part's config uses (yaml-cpp); plus the wiring nodelets every
# later part copies and the nodelets' ROS parameter reader of those settings.
add_library(gesture_learning_common
  src/common/dataset.cpp
  src/common/decision_barrier.cpp
  src/common/feature_graph.cpp
  src/common/image_provenance.cpp
  src/common/legacy_yaml.cpp
  src/common/settings.cpp
  src/common/settings_yaml.cpp
  src/common/text_file.cpp
  src/common/yaml_file.cpp)
target_link_libraries(gesture_learning_common ${OpenCV_LIBRARIES} ${YAML_CPP_LIBRARIES})

list(APPEND GL_NODELET_SOURCES
  src/nodelets/test_pattern_nodelet.cpp
  src/nodelets/image_copy_check_nodelet.cpp)
list(APPEND GL_NODELET_LIBRARIES gesture_learning_common gesture_learning_ros)

add_executable(dataset_info src/tools/dataset_info.cpp)
target_link_libraries(dataset_info gesture_learning_common)
install(TARGETS dataset_info RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
