<!-- The simulator and one Perception nodelet per robot, all in one manager: camera images reach perception
     without a copy. Each robot's perception sees the other robot:
       /learner/features, /learner/segment, /learner/feedback_light, /learner/debug_image  (the learner watching)
       /demonstrator/...                                                                  (the demonstrator watching)
     roslaunch gesture_learning sim_perception.launch [randomise:=true] [segmenter_mode:=oracle] -->
<launch>
  <arg name="manager" default="sim_manager" doc="nodelet manager of the simulator and both perceptions"/>
  <arg name="seed" default="1" doc="seed of the domain randomisation"/>
  <arg name="distance" default="1.0" doc="m between the two robots' torsos"/>
  <arg name="randomise" default="false" doc="domain randomisation of the rendering"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s; 0 = as fast as possible"/>
  <arg name="segmenter_mode" default="motion" doc="motion | oracle"/>
  <arg name="detector_file" default="$(find gesture_learning)/models/nao_detector.yaml" doc="the trained subject detector"/>
  <include file="$(find gesture_learning)/launch/sim.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="distance" value="$(arg distance)"/>
    <arg name="randomise" value="$(arg randomise)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>
  <group ns="learner">
    <remap from="primitive_events" to="/primitive_events"/>  <!-- ground truth for segmenter_mode:=oracle -->
    <include file="$(find gesture_learning)/launch/perception.launch">
      <arg name="manager" value="/$(arg manager)"/>
      <arg name="detector_file" value="$(arg detector_file)"/>
      <arg name="segmenter_mode" value="$(arg segmenter_mode)"/>
    </include>
    <param name="perception/segmenter/oracle_robot" value="demonstrator"/>
  </group>
  <group ns="demonstrator">
    <remap from="primitive_events" to="/primitive_events"/>
    <include file="$(find gesture_learning)/launch/perception.launch">
      <arg name="manager" value="/$(arg manager)"/>
      <arg name="detector_file" value="$(arg detector_file)"/>
      <arg name="segmenter_mode" value="$(arg segmenter_mode)"/>
    </include>
    <param name="perception/segmenter/oracle_robot" value="learner"/>
  </group>
</launch>
