# The recognition part: its ROS-free core library, its nodelets (appended to GL_NODELET_SOURCES) and its tools.
add_library(gesture_learning_recognition
  src/recognition/affinity.cpp
  src/recognition/classifier.cpp
  src/recognition/config.cpp
  src/recognition/dtw_kernel.cpp
  src/recognition/model.cpp
  src/recognition/pose_summary.cpp
  src/recognition/segment_buffer.cpp
  src/recognition/sequences.cpp
  src/recognition/synthetic.cpp)
target_link_libraries(gesture_learning_recognition gesture_learning_common ${OpenCV_LIBRARIES} ${YAML_CPP_LIBRARIES})

list(APPEND GL_NODELET_SOURCES src/nodelets/recognition_nodelet.cpp)
list(APPEND GL_NODELET_LIBRARIES gesture_learning_recognition)

# DTW-1NN baseline over a dataset's feature-graph sequences; the recognition latency benchmark.
add_executable(dtw_baseline src/tools/dtw_baseline.cpp)
target_link_libraries(dtw_baseline gesture_learning_recognition)
add_executable(recognition_bench src/tools/recognition_bench.cpp)
target_link_libraries(recognition_bench gesture_learning_recognition)
add_executable(synthetic_dataset src/tools/synthetic_dataset.cpp)
target_link_libraries(synthetic_dataset gesture_learning_recognition)
add_executable(classify_dataset src/tools/classify_dataset.cpp)
target_link_libraries(classify_dataset gesture_learning_recognition)
add_executable(check_files src/tools/check_files.cpp)
target_link_libraries(check_files gesture_learning_recognition)
install(TARGETS check_files classify_dataset dtw_baseline gesture_learning_recognition recognition_bench synthetic_dataset
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Recorded gestures (rosbags or a video) -> dataset folder, through the vision core the Perception nodelet runs.
# Its ROS side (image views, parameter layering, package paths) is gesture_learning_ros, the nodelets' own.
add_executable(extract_dataset src/tools/extract_dataset.cpp)
add_dependencies(extract_dataset ${${PROJECT_NAME}_EXPORTED_TARGETS})
target_link_libraries(extract_dataset gesture_learning_ros gesture_learning_recognition gesture_learning_vision
  ${catkin_LIBRARIES} ${OpenCV_LIBRARIES} opencv_videoio)
install(TARGETS extract_dataset RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
