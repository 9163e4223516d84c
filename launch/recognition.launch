<launch>
  <arg name="robot" default="learner" doc="the observing robot's namespace"/>
  <arg name="manager" default="/manager" doc="nodelet manager to load into"/>
  <arg name="standalone" default="false" doc="true: start the manager here as well"/>
  <arg name="detectors" default="" doc="detectors.yaml (docs/MODEL_FORMATS.md); empty = every segment answered valid=false"/>
  <arg name="classifier" default="" doc="classifier.yaml"/>
  <arg name="class_names" default="[]" doc="e.g. &quot;[hit, hug]&quot;: the model must list exactly these; [] = accept the model's"/>
  <arg name="marker_frame" default="demonstrator/base_footprint" doc="tf frame of the text marker: the observed robot"/>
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
