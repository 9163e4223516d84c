<!-- Perception of one robot's camera, loaded into an existing nodelet manager (so images arrive zero-copy).
     Topics (relative to the namespace): image in; features, segment, feedback_light, copy_stats, debug_image out. -->
<launch>
  <arg name="manager" doc="nodelet manager to load into (the camera's, for zero-copy images)"/>
  <arg name="image" default="camera/image_raw" doc="sensor_msgs/Image topic of the camera"/>
  <arg name="config" default="$(find gesture_learning)/config/perception.yaml" doc="perception settings (only what differs from the declared defaults)"/>
  <arg name="detector_file" default="$(find gesture_learning)/models/nao_detector.yaml" doc="the trained subject detector (train_subject_detector)"/>
  <arg name="detector_type" default="hog_svm" doc="hog_svm (the NAO detector) | haar (stock cascades, people)"/>
  <arg name="segmenter_mode" default="motion" doc="motion | oracle (PrimitiveEvents on primitive_events; ablation only)"/>
  <arg name="own_robot" default="" doc="the robot whose camera this is: its own primitives freeze the background; empty = unknown"/>
  <node pkg="nodelet" type="nodelet" name="perception" args="load gesture_learning/Perception $(arg manager)">
    <rosparam command="load" file="$(arg config)"/>
    <param name="detector/hog_svm_file" value="$(arg detector_file)"/>
    <param name="detector/type" value="$(arg detector_type)"/>
    <param name="segmenter/mode" value="$(arg segmenter_mode)"/>
    <param name="motion/own_robot" value="$(arg own_robot)"/>
    <remap from="image" to="$(arg image)"/>
  </node>
</launch>
