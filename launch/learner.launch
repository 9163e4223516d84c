<!-- The learner node alone: learns gesture -> reaction from feedback lights (thesis chapter 7).
     Needs an ExecutePrimitive action server (the simulator) and gesture / feedback_light publishers. -->
<launch>
  <arg name="ns" default="learner" doc="the learner robot's namespace, as in experiment.launch"/>
  <arg name="config" default="$(find gesture_learning)/config/learning.yaml" doc="learning settings (only what differs from the declared defaults)"/>
  <arg name="gesture_set" default="two" doc="config/gesture_sets/NAME.yaml: the table's rows and columns"/>
  <group ns="$(arg ns)">
    <node pkg="gesture_learning" type="learner_node" name="learner" output="screen" required="false">
      <rosparam file="$(arg config)" command="load"/>
      <rosparam file="$(find gesture_learning)/config/gesture_sets/$(arg gesture_set).yaml" command="load"/>
    </node>
  </group>
</launch>
