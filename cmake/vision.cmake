# The vision part: its ROS-free core library, its nodelets (appended to GL_NODELET_SOURCES) and its tools.
add_library(gesture_learning_vision
  src/vision/options.cpp
  src/vision/synthetic_figure.cpp
  src/vision/subject_detector.cpp
  src/vision/motion.cpp
  src/vision/limbs.cpp
  src/vision/segmenter.cpp
  src/vision/feedback_light.cpp
  src/vision/perception.cpp)
target_link_libraries(gesture_learning_vision gesture_learning_common ${OpenCV_LIBRARIES} ${YAML_CPP_LIBRARIES})
install(TARGETS gesture_learning_vision
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
