<!-- The wiring pattern every pipeline of this package follows: producer and consumer nodelets in one manager,
     so images travel as shared pointers. copy_images:=true makes the consumer copy (to see the check fail). -->
<launch>
  <arg name="manager" default="wiring_manager" doc="nodelet manager of the two wiring nodelets"/>
  <arg name="rate" default="30" doc="TestPattern frames per second (wall)"/>
  <arg name="copy_images" default="false" doc="true: the consumer copies each image (to see the check catch it)"/>
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <param name="num_worker_threads" value="2"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="test_pattern" args="load gesture_learning/TestPattern $(arg manager)">
    <remap from="image" to="camera/image_raw"/>
    <param name="rate" value="$(arg rate)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="image_copy_check" args="load gesture_learning/ImageCopyCheck $(arg manager)">
    <remap from="image" to="camera/image_raw"/>
    <param name="copy_images" value="$(arg copy_images)"/>
  </node>
</launch>
