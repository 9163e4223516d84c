<launch>
  <!-- The Recognition nodelet of one robot, loaded into an existing nodelet manager (the one that runs that robot's
       perception, so feature graphs travel as shared pointers). Topics, relative to the robot's namespace:
       in  features (FeatureGraph), segment (GestureSegment);
       out gesture (GestureClassification), gesture_marker (Marker), affinity_image (mono8, only when subscribed). -->
  <arg name="robot" default="learner"/>
  <arg name="manager" default="/manager"/>
  <arg name="standalone" default="false"/>  <!-- true: start the manager $(arg manager) here as well -->
  <arg name="detectors" default=""/>    <!-- detectors.yaml (docs/MODEL_FORMATS.md); "" = reports valid=false -->
  <arg name="classifier" default=""/>   <!-- classifier.yaml -->
  <arg name="class_names" default="[]"/>  <!-- e.g. "[hit, hug]": the model must list exactly these -->
  <arg name="marker_frame" default="demonstrator/base_footprint"/>  <!-- the observed robot's frame -->
  <node if="$(arg standalone)" pkg="nodelet" type="nodelet" name="$(eval arg('manager').strip('/'))" args="manager"
        output="screen"/>
  <group ns="$(arg robot)">
    <node pkg="nodelet" type="nodelet" name="recognition" args="load gesture_learning/Recognition $(arg manager)"
          output="screen">
      <rosparam command="load" file="$(find gesture_learning)/config/recognition.yaml"/>
      <param name="nodelet/detectors_file" value="$(arg detectors)"/>
      <param name="nodelet/classifier_file" value="$(arg classifier)"/>
      <rosparam param="nodelet/expected_class_names" subst_value="true">$(arg class_names)</rosparam>
      <param name="nodelet/marker_frame" value="$(arg marker_frame)"/>
    </node>
  </group>
</launch>
