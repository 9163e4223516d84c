<!-- Perception and recognition on a recorded bag (record_gestures.launch), in one nodelet manager, on the bag's
     clock; playback_monitor prints each classification next to the ground truth and the accuracy at the end.
     roslaunch gesture_learning playback.launch bag:=/tmp/two.bag detectors:=D.yaml classifier:=C.yaml class_names:="[hit, hug]"
     For reaction bags (perform:=reactions): robot:=demonstrator performer:=learner.
     An experiment's bag (experiment.launch record:=true) also holds the robot's classifications made during the run:
     they are played on <robot>/recorded_gesture and the monitor says how many the playback reproduces. -->
<launch>
  <arg name="bag" doc="the recorded bag (record_gestures.launch or experiment.launch record:=true)"/>
  <arg name="robot" default="learner" doc="the observer: its camera was recorded"/>
  <arg name="performer" default="demonstrator" doc="whose PrimitiveEvents are the ground truth"/>
  <arg name="detectors" default="" doc="detectors.yaml (docs/MODEL_FORMATS.md)"/>
  <arg name="classifier" default="" doc="classifier.yaml"/>
  <arg name="class_names" default="[]" doc="e.g. &quot;[hit, hug]&quot;; [] = accept the model's names"/>
  <arg name="detector_file" default="$(find gesture_learning)/models/nao_detector.yaml" doc="the trained subject detector"/>
  <arg name="detector_type" default="hog_svm" doc="hog_svm | haar"/>
  <arg name="segmenter_mode" default="motion" doc="motion | oracle (from the bag's /primitive_events)"/>
  <arg name="rate" default="1.0" doc="rosbag play rate; perception must keep up (about 1 on 2 cores)"/>
  <arg name="delay" default="2.0" doc="s before playing, so that the nodelets subscribe first"/>
  <arg name="manager" default="playback_manager" doc="nodelet manager started here"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <param name="num_worker_threads" value="2"/>
  </node>
  <group ns="$(arg robot)">
    <!-- oracle segmentation reads the global ground-truth topic -->
    <remap from="/$(arg robot)/primitive_events" to="/primitive_events"/>
    <include file="$(find gesture_learning)/launch/perception.launch">
      <arg name="manager" value="/$(arg manager)"/>
      <arg name="detector_file" value="$(arg detector_file)"/>
      <arg name="detector_type" value="$(arg detector_type)"/>
      <arg name="segmenter_mode" value="$(arg segmenter_mode)"/>
      <!-- as in the experiment: the observer's own primitives (in the bag's /primitive_events) freeze its
           background model; a gesture bag has none, its observer stands still -->
      <arg name="own_robot" value="$(arg robot)"/>
    </include>
    <param name="perception/segmenter/oracle_robot" value="$(arg performer)"/>
  </group>
  <include file="$(find gesture_learning)/launch/recognition.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="manager" value="/$(arg manager)"/>
    <arg name="detectors" value="$(arg detectors)"/>
    <arg name="classifier" value="$(arg classifier)"/>
    <arg name="class_names" value="$(arg class_names)"/>
    <arg name="marker_frame" value="$(arg performer)/base_footprint"/>
  </include>
  <!-- Only the camera, the ground truth and the recorded classifications (experiment bags): the bag's own /clock
       would fight rosbag play's, and its classifications must not look like the playback's own. -->
  <node pkg="rosbag" type="play" name="player" output="log"
        args="--clock -d $(arg delay) -r $(arg rate) $(arg bag) --topics /$(arg robot)/camera/image_raw /primitive_events /$(arg robot)/gesture">
    <remap from="/$(arg robot)/gesture" to="/$(arg robot)/recorded_gesture"/>
  </node>
  <node pkg="gesture_learning" type="playback_monitor" name="playback_monitor" ns="$(arg robot)" output="screen"
        required="true">
    <param name="performer" value="$(arg performer)"/>
  </node>
</launch>
