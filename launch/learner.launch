<!-- The learner node alone: learns gesture -> reaction from feedback lights (thesis chapter 7).
     Needs an ExecutePrimitive action server (the simulator) and gesture / feedback_light publishers. -->
<launch>
  <arg name="ns" default="learner"/>   <!-- the learner robot, as in experiment.launch -->
  <arg name="config" default="$(find gesture_learning)/config/learning.yaml"/>
  <!-- config/gesture_sets/<name>.yaml: the table's rows (gestures) and columns (reactions) -->
  <arg name="gesture_set" default="two"/>
  <group ns="$(arg ns)">
    <node pkg="gesture_learning" type="learner_node" name="learner" output="screen" required="false">
      <rosparam file="$(arg config)" command="load"/>
      <rosparam file="$(find gesture_learning)/config/gesture_sets/$(arg gesture_set).yaml" command="load"/>
    </node>
  </group>
</launch>
