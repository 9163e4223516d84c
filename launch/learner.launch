<!-- The learner node alone: learns gesture -> reaction from feedback lights (thesis chapter 7).
     Needs an ExecutePrimitive action server (the simulator) and gesture / feedback_light publishers. -->
<launch>
  <arg name="ns" default="learner"/>   <!-- the learner robot, as in experiment.launch -->
  <arg name="config" default="$(find gesture_learning)/config/learning.yaml"/>
  <group ns="$(arg ns)">
    <node pkg="gesture_learning" type="learner_node" name="learner" output="screen" required="false">
      <rosparam file="$(arg config)" command="load"/>
    </node>
  </group>
</launch>
