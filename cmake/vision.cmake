# The vision part: its ROS-free core library, its nodelets (appended to GL_NODELET_SOURCES) and its tools.
add_library(gesture_learning_vision
  src/vision/feedback_light.cpp
  src/vision/limbs.cpp
  src/vision/motion.cpp
  src/vision/options.cpp
  src/vision/perception.cpp
  src/vision/segmenter.cpp
  src/vision/subject_detector.cpp
  src/vision/synthetic_figure.cpp)
target_link_libraries(gesture_learning_vision gesture_learning_common ${OpenCV_LIBRARIES} ${YAML_CPP_LIBRARIES})
install(TARGETS gesture_learning_vision
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

list(APPEND GL_NODELET_SOURCES src/nodelets/perception_nodelet.cpp)
list(APPEND GL_NODELET_LIBRARIES gesture_learning_vision)

# Tools: the same core over a video file; the NAO detector trainer; the perception benchmark.
add_executable(perception_video src/tools/perception_video.cpp)
target_link_libraries(perception_video gesture_learning_ros gesture_learning_vision ${OpenCV_LIBRARIES} opencv_videoio)
add_executable(train_subject_detector src/tools/train_subject_detector.cpp)
target_link_libraries(train_subject_detector gesture_learning_vision ${YAML_CPP_LIBRARIES})
add_executable(perception_bench src/tools/perception_bench.cpp)
target_link_libraries(perception_bench gesture_learning_vision)
install(TARGETS perception_bench perception_video train_subject_detector
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
