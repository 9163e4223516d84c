cmake_minimum_required(VERSION 3.10)
project(gesture_learning)
# The libraries are named gesture_learning_<part> literally, as catkin_package exports them and other packages and
# the docs name them: ${PROJECT_NAME}_<part> would hide every use from grep.
#catkin_lint: ignore literal_project_name

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # the simulator renders and the pipeline runs per frame: -O2 matters
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# sorted (catkin_lint -W2), as every list below
set(GL_CATKIN_COMPONENTS
  actionlib actionlib_msgs cv_bridge diagnostic_updater dynamic_reconfigure geometry_msgs image_transport kdl_parser
  nodelet pluginlib rosbag rosgraph_msgs roscpp roslib rospy sensor_msgs std_msgs tf2_ros trajectory_msgs urdf
  visualization_msgs)
set(GL_CATKIN_BUILD_COMPONENTS ${GL_CATKIN_COMPONENTS} message_generation)
list(SORT GL_CATKIN_BUILD_COMPONENTS)
find_package(catkin REQUIRED COMPONENTS ${GL_CATKIN_BUILD_COMPONENTS})
find_package(Bullet REQUIRED)   # CMake's FindBullet: absolute paths (Bullet's own config has relative ones)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs objdetect ml video)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_python_setup()

add_message_files(FILES
  ConfidenceTable.msg CopyStats.msg FeatureEdge.msg FeatureGraph.msg FeatureVertex.msg FeedbackLight.msg
  GestureClassification.msg GestureSegment.msg Interaction.msg LedState.msg PendingDecisions.msg PrimitiveEvent.msg)
add_service_files(FILES Decide.srv SetLeds.srv)
add_action_files(FILES ExecutePrimitive.action)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs sensor_msgs std_msgs)
# Live tuning: each .cfg makes its parameters from the settings' one declaration (gesture_learning.tuning);
# PerceptionTuning.cfg reads the table the settings_declarations tool writes (cmake/vision.cmake).
generate_dynamic_reconfigure_options(cfg/LearnerTuning.cfg cfg/PerceptionTuning.cfg)

set(GL_CATKIN_EXPORTED_COMPONENTS ${GL_CATKIN_COMPONENTS} message_runtime)
list(SORT GL_CATKIN_EXPORTED_COMPONENTS)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES gesture_learning_common gesture_learning_sim gesture_learning_robot gesture_learning_vision
    gesture_learning_recognition
    gesture_learning_ros gesture_learning_nodelets
  CATKIN_DEPENDS ${GL_CATKIN_EXPORTED_COMPONENTS}
  DEPENDS BULLET EIGEN3 OpenCV YAML_CPP)

include_directories(include ${catkin_INCLUDE_DIRS} ${BULLET_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS}
  ${EIGEN3_INCLUDE_DIR} ${YAML_CPP_INCLUDE_DIR})

# One file per part of the architecture: each adds its ROS-free core library, its nodelets (to
# gesture_learning_nodelets), its tools and its tests. The order follows the data flow.
set(GL_NODELET_SOURCES "")
set(GL_NODELET_LIBRARIES "")
include(cmake/common.cmake)
include(cmake/sim.cmake)
include(cmake/robot.cmake)
include(cmake/vision.cmake)
include(cmake/recognition.cmake)

# The ROS side shared by the nodelets and the offline tools (extract_dataset): message conversions, image views,
# parameter reading and layering, package paths (include/gesture_learning/ros/). Defined after the parts because
# it converts all of their core types.
add_library(gesture_learning_ros src/ros/msg_conversion.cpp src/ros/settings_params.cpp src/ros/tool_perception.cpp
            src/ros/tuning.cpp src/ros/wiring_settings.cpp)
add_dependencies(gesture_learning_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(gesture_learning_ros gesture_learning_common gesture_learning_sim gesture_learning_robot
  gesture_learning_vision
  gesture_learning_recognition ${catkin_LIBRARIES})

list(SORT GL_NODELET_SOURCES)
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
  scripts/record_bag
  scripts/sweep
  scripts/train_nao_detector
  test/rostest/test_closed_loop.py
  test/rostest/test_diagnostics_tuning.py
  test/rostest/test_experiment_deterministic.py
  test/rostest/test_experiment_faults.py
  test/rostest/test_experiment_stuck.py
  test/rostest/test_sim_diagnostics.py)
include(cmake/learning.cmake)
catkin_install_python(PROGRAMS ${GL_PYTHON_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS gesture_learning_common gesture_learning_nodelets gesture_learning_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# roslaunch <machine env-loader=...>: launch files name it as $(find gesture_learning)/scripts/setup/env_loader.sh,
# so it goes where that resolves in an install (share/); installed, it sources the prefix's setup.bash. env.sh is a
# checkout's own (its ROS_HOME is in the checkout's workspace): not installed.
#catkin_lint: ignore_once wrong_bin_install_destination
install(PROGRAMS scripts/setup/env_loader.sh DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts/setup)
install(DIRECTORY config launch models rviz urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  include(cmake/common_tests.cmake)
  include(cmake/sim_tests.cmake)
  include(cmake/robot_tests.cmake)
  include(cmake/vision_tests.cmake)
  include(cmake/recognition_tests.cmake)
  include(cmake/learning_tests.cmake)
  include(cmake/experiment_tests.cmake)
  include(cmake/python_tests.cmake)
endif()
