<!-- Perception of one robot's camera, loaded into an existing nodelet manager (so images arrive zero-copy), or,
     with no manager given, into one of its own: any camera driver works as is
       roslaunch gesture_learning perception.launch image:=/usb_cam/image_raw
     (its images then cross a process boundary once, serialised as between any two ROS nodes).
     Topics (relative to the namespace): image in; features, segment, feedback_light, copy_stats, debug_image out. -->
<launch>
  <arg name="manager" default="" doc="nodelet manager to load into (the camera's, for zero-copy images); empty = start one of its own, perception_manager"/>
  <arg name="own_manager" value="$(eval manager == '')"/>
  <arg name="manager_used" value="$(eval 'perception_manager' if manager == '' else manager)"/>
  <arg name="image" default="camera/image_raw" doc="sensor_msgs/Image topic of the camera"/>
  <arg name="config" default="$(find gesture_learning)/config/perception.yaml" doc="perception settings (only what differs from the declared defaults)"/>
  <arg name="detector_file" default="$(find gesture_learning)/models/nao_detector.yaml" doc="the trained subject detector (train_subject_detector)"/>
  <arg name="detector_type" default="hog_svm" doc="hog_svm (the NAO detector) | haar (stock cascades, people)"/>
  <arg name="segmenter_mode" default="motion" doc="motion | oracle (PrimitiveEvents on primitive_events; ablation only)"/>
  <arg name="own_robot" default="" doc="the robot whose camera this is: its own primitives freeze the background; empty = unknown"/>
  <node if="$(arg own_manager)" pkg="nodelet" type="nodelet" name="perception_manager" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="perception" args="load gesture_learning/Perception $(arg manager_used)">
    <rosparam command="load" file="$(arg config)"/>
    <param name="detector/hog_svm_file" value="$(arg detector_file)"/>
    <param name="detector/type" value="$(arg detector_type)"/>
    <param name="segmenter/mode" value="$(arg segmenter_mode)"/>
    <param name="motion/own_robot" value="$(arg own_robot)"/>
    <remap from="image" to="$(arg image)"/>
  </node>
</launch>
