<!-- Records a gesture dataset from the simulator: one robot performs every gesture of a set, the other robot's
     camera and the ground-truth events are recorded into a bag (input of extract_dataset).
     roslaunch gesture_learning record_gestures.launch gesture_set:=two trials:=20 seed:=1 randomise:=true bag:=/tmp/two.bag
     perform:=reactions records the learner performing the set's reactions, seen by the demonstrator (the
     demonstrator's reaction recogniser is trained on those). -->
<launch>
  <arg name="gesture_set" default="two"/>   <!-- config/gesture_sets/<name>.yaml -->
  <arg name="trials" default="20"/>
  <arg name="seed" default="1"/>
  <arg name="randomise" default="true"/>
  <arg name="perform" default="gestures"/>   <!-- gestures: the demonstrator performs; reactions: the learner -->
  <arg name="bag" default="$(find gesture_learning)/results/record_$(arg gesture_set)_$(arg perform)_seed$(arg seed).bag"/>
  <!-- the recorder is another process: every image is serialised to it, so do not outrun it (2 is safe here) -->
  <arg name="real_time_factor" default="2"/>
  <arg name="pause" default="1.5"/>          <!-- s (simulated) of stillness between executions -->
  <!-- s (simulated): when the first execution starts, if the recorder listens by then; a fixed start makes a
       recording of the same seed repeat frame for frame -->
  <arg name="first_start" default="8.0"/>
  <arg name="primitives_file" default="$(find gesture_learning)/config/primitives.yaml"/>  <!-- what the simulator runs -->
  <!-- s (wall), > 0: the simulator's action server must be up this long after start-up, else the recording ends -->
  <arg name="server_timeout_s" default="20.0"/>
  <!-- s (simulated), > 0: a primitive of the set taking longer (last waypoint + return) is refused at start -->
  <arg name="longest_primitive_s" default="15.0"/>
  <!-- s (simulated), > 0: an execution still running this long past its expected duration is cancelled (failed) -->
  <arg name="primitive_overrun_s" default="5.0"/>
  <arg name="performer" value="$(eval 'demonstrator' if perform == 'gestures' else 'learner')"/>
  <arg name="observer" value="$(eval 'learner' if perform == 'gestures' else 'demonstrator')"/>

  <include file="$(find gesture_learning)/launch/sim.launch">
    <arg name="seed" value="$(arg seed)"/>
    <arg name="randomise" value="$(arg randomise)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="primitives_file" value="$(arg primitives_file)"/>
  </include>
  <node pkg="gesture_learning" type="perform_gestures" name="performer" ns="$(arg performer)" output="screen" required="true">
    <param name="gesture_set_file" value="$(find gesture_learning)/config/gesture_sets/$(arg gesture_set).yaml"/>
    <param name="perform" value="$(arg perform)"/>
    <param name="trials" value="$(arg trials)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="pause" value="$(arg pause)"/>
    <param name="first_start" value="$(arg first_start)"/>
    <param name="wait_for_subscriber" value="/$(arg observer)/camera/image_raw"/>
    <param name="primitives_file" value="$(arg primitives_file)"/>
    <param name="server_timeout_s" value="$(arg server_timeout_s)"/>
    <param name="longest_primitive_s" value="$(arg longest_primitive_s)"/>
    <param name="primitive_overrun_s" value="$(arg primitive_overrun_s)"/>
  </node>
  <node pkg="rosbag" type="record" name="recorder" output="log"
        args="--lz4 -O $(arg bag) /$(arg observer)/camera/image_raw /$(arg observer)/camera/camera_info /primitive_events /clock /demonstrator/leds /learner/leds"/>
</launch>
