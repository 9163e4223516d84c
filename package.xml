<?xml version="1.0"?>
<package format="3">
  <name>gesture_learning</name>
  <version>0.1.0</version>
  <description>
    A humanoid robot learns, in real time and by vision alone, how to react to another robot's gestures:
    a Bullet-backed two-NAO simulator, perception and recognition nodelets (feature graphs, affinity matrices,
    HyperNEAT detectors, Rprop classifier) and confidence-table and bandit learners, after Mocialov (2016).
  </description>
  <maintainer email="gesture-learning@example.org">gesture_learning developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>tf2_ros</depend>
  <depend>urdf</depend>
  <depend>kdl_parser</depend>
  <depend>rosbag</depend>
  <depend>roslib</depend>
  <exec_depend>rosgraph</exec_depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>

  <build_depend>bullet</build_depend>
  <build_export_depend>bullet</build_export_depend>
  <exec_depend>bullet</exec_depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <exec_depend>opencv-data</exec_depend>
  <depend>yaml-cpp</depend>

  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-sklearn</exec_depend>
  <exec_depend>python3-distributed</exec_depend>
  <exec_depend>python3-threadpoolctl</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <!-- PyPI only (rosdep: pip); scripts/setup/install_deps.sh puts it in the checkout's .pydeps/ -->
  <exec_depend>python3-neat-python-pip</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>tf</test_depend>  <!-- its roswtf rules, run by test/rostest/test_sim_frames.py -->
  <test_depend>rosunit</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
