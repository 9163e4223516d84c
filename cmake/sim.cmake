# The sim part: its ROS-free core library, its nodelets (appended to GL_NODELET_SOURCES) and its tools.
# Core: urdfdom + kdl_parser (robot model), Bullet (collision world), own renderer, yaml-cpp (config, primitives).
# kdl_parser links roscpp libraries transitively, but the core code calls no ROS API.
add_library(gesture_learning_sim
  src/sim/config.cpp
  src/sim/ik.cpp
  src/sim/primitives.cpp
  src/sim/renderer.cpp
  src/sim/robot_model.cpp
  src/sim/trajectory.cpp
  src/sim/world.cpp)
target_link_libraries(gesture_learning_sim gesture_learning_common kdl_parser orocos-kdl urdfdom_model ${BULLET_LIBRARIES} ${YAML_CPP_LIBRARIES})

add_executable(render_views src/tools/render_views.cpp)
target_link_libraries(render_views gesture_learning_sim gesture_learning_ros ${OpenCV_LIBRARIES} ${YAML_CPP_LIBRARIES})
install(TARGETS render_views RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS gesture_learning_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

add_executable(sim_bench src/tools/sim_bench.cpp)
target_link_libraries(sim_bench gesture_learning_sim gesture_learning_ros)
install(TARGETS sim_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

list(APPEND GL_NODELET_SOURCES src/nodelets/simulator_nodelet.cpp)
list(APPEND GL_NODELET_LIBRARIES gesture_learning_sim)

add_executable(sim_workspace src/tools/sim_workspace.cpp)
target_link_libraries(sim_workspace gesture_learning_sim gesture_learning_ros)
install(TARGETS sim_workspace RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

add_executable(export_primitive src/tools/export_primitive.cpp)
target_link_libraries(export_primitive gesture_learning_sim gesture_learning_ros ${YAML_CPP_LIBRARIES})
install(TARGETS export_primitive RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
