cmake_minimum_required(VERSION 3.10)
project(gesture_learning)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # the simulator renders and the pipeline runs per frame: -O2 matters
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

set(GL_CATKIN_COMPONENTS
  roscpp rospy nodelet pluginlib std_msgs std_srvs sensor_msgs geometry_msgs visualization_msgs
  rosgraph_msgs actionlib actionlib_msgs cv_bridge image_transport tf2_ros urdf kdl_parser rosbag roslib)
find_package(catkin REQUIRED COMPONENTS ${GL_CATKIN_COMPONENTS} message_generation)
find_package(Bullet REQUIRED)   # CMake's FindBullet: absolute paths (Bullet's own config has relative ones)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs objdetect ml video)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_python_setup()

add_message_files(FILES
  FeatureVertex.msg FeatureEdge.msg FeatureGraph.msg GestureSegment.msg GestureClassification.msg
  FeedbackLight.msg LedState.msg PrimitiveEvent.msg ConfidenceTable.msg CopyStats.msg Interaction.msg)
add_service_files(FILES SetLeds.srv)
add_action_files(FILES ExecutePrimitive.action)
generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs actionlib_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES gesture_learning_common gesture_learning_sim gesture_learning_vision gesture_learning_recognition
    gesture_learning_ros gesture_learning_nodelets
  CATKIN_DEPENDS ${GL_CATKIN_COMPONENTS} message_runtime
  DEPENDS BULLET OpenCV EIGEN3 YAML_CPP)

include_directories(include ${catkin_INCLUDE_DIRS} ${BULLET_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS}
  ${EIGEN3_INCLUDE_DIR} ${YAML_CPP_INCLUDE_DIR})

# One file per part of the architecture: each adds its ROS-free core library, its nodelets (to
# gesture_learning_nodelets), its tools and its tests. The order follows the data flow.
set(GL_NODELET_SOURCES "")
set(GL_NODELET_LIBRARIES "")
include(cmake/common.cmake)
include(cmake/sim.cmake)
include(cmake/vision.cmake)
include(cmake/recognition.cmake)

# The ROS side shared by the nodelets and the offline tools (extract_dataset): message conversions, image views,
# parameter reading and layering, package paths (include/gesture_learning/ros/). Defined after the parts because
# it converts all of their core types.
add_library(gesture_learning_ros src/ros/msg_conversion.cpp src/ros/settings_params.cpp src/ros/tool_perception.cpp
            src/ros/wiring_settings.cpp)
add_dependencies(gesture_learning_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(gesture_learning_ros gesture_learning_common gesture_learning_sim gesture_learning_vision
  gesture_learning_recognition ${catkin_LIBRARIES})

add_library(gesture_learning_nodelets ${GL_NODELET_SOURCES})
add_dependencies(gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(gesture_learning_nodelets ${GL_NODELET_LIBRARIES} ${catkin_LIBRARIES})

# Python executables (thin mains over src/gesture_learning); each part appends its own.
set(GL_PYTHON_SCRIPTS
  scripts/check_dataset
  scripts/demonstrator_node
  scripts/evaluate_dataset
  scripts/evolve_detectors
  scripts/experiment_monitor
  scripts/export_detector_frames
  scripts/generate_nao_urdf
  scripts/make_digits_dataset
  scripts/perform_gestures
  scripts/playback_monitor
  scripts/sweep
  scripts/train_nao_detector
  test/rostest/test_closed_loop.py
  test/rostest/test_experiment_faults.py
  test/rostest/test_experiment_stuck.py)
include(cmake/learning.cmake)
catkin_install_python(PROGRAMS ${GL_PYTHON_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS gesture_learning_common gesture_learning_ros gesture_learning_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# roslaunch <machine env-loader=...>: remote hosts run nodes in the environment of scripts/setup/env.sh
install(PROGRAMS scripts/setup/env_loader.sh DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES scripts/setup/env.sh DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch config urdf rviz models DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  include(cmake/common_tests.cmake)
  include(cmake/sim_tests.cmake)
  include(cmake/vision_tests.cmake)
  include(cmake/recognition_tests.cmake)
  include(cmake/learning_tests.cmake)
  include(cmake/experiment_tests.cmake)
endif()
