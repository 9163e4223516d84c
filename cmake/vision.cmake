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
# The live perception settings as YAML, for cfg/PerceptionTuning.cfg: the dynamic_reconfigure header is generated
# after it, so a changed declaration changes the parameters (no second list to keep in step).
add_executable(settings_declarations src/tools/settings_declarations.cpp)
target_link_libraries(settings_declarations gesture_learning_vision)
set(GL_PERCEPTION_LIVE ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/settings/perception_live.yaml)
add_custom_command(OUTPUT ${GL_PERCEPTION_LIVE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/settings
  COMMAND settings_declarations perception > ${GL_PERCEPTION_LIVE}
  DEPENDS settings_declarations
  COMMENT "Writing the live perception settings for cfg/PerceptionTuning.cfg")
add_custom_command(OUTPUT ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_INCLUDE_DESTINATION}/PerceptionTuningConfig.h
  APPEND DEPENDS ${GL_PERCEPTION_LIVE})
target_link_libraries(perception_bench gesture_learning_vision)
install(TARGETS perception_bench perception_video settings_declarations train_subject_detector
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
