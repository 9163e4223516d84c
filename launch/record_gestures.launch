<!-- Records a gesture dataset from the simulator: one robot performs every gesture of a set, the other robot's
     camera and the ground-truth events are recorded into a bag (input of extract_dataset).
     roslaunch gesture_learning record_gestures.launch gesture_set:=two trials:=20 seed:=1 randomise:=true bag:=/tmp/two.bag
     perform:=reactions records the learner performing the set's reactions, seen by the demonstrator (the
     demonstrator's reaction recogniser is trained on those). -->
<launch>
  <arg name="gesture_set" default="two" doc="config/gesture_sets/NAME.yaml"/>
  <arg name="trials" default="20" doc="executions of each gesture (or reaction)"/>
  <arg name="seed" default="1" doc="seeds the order and the perturbations of the executions and the rendering"/>
  <arg name="randomise" default="true" doc="domain randomisation of the rendering"/>
  <arg name="perform" default="gestures" doc="gestures: the demonstrator performs; reactions: the learner"/>
  <!-- in ROS_HOME (~/.ros where it is unset), which roslaunch's log folder makes sure exists; never in the package -->
  <arg name="bag" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/record_' + arg('gesture_set') + '_' + arg('perform') + '_seed' + str(arg('seed')) + '.bag')" doc="the bag written"/>
  <arg name="real_time_factor" default="2" doc="simulated s per wall s; the recorder is another process, so do not outrun it (2 is safe)"/>
  <arg name="pause" default="1.5" doc="s (simulated) of stillness between executions"/>
  <arg name="first_start" default="8.0" doc="s (simulated) at which the first execution starts: a fixed start repeats a recording frame for frame"/>
  <arg name="primitives_file" default="$(find gesture_learning)/config/primitives.yaml" doc="what the simulator runs"/>
  <arg name="server_timeout_s" default="20.0" doc="s (wall): the simulator's action server must be up by then, else the recording ends"/>
  <arg name="longest_primitive_s" default="15.0" doc="s (simulated): a primitive of the set taking longer is refused at start"/>
  <arg name="primitive_overrun_s" default="5.0" doc="s (simulated): an execution running this long past its expected end is cancelled"/>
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
  <node pkg="gesture_learning" type="record_bag" name="recorder" output="log"
        args="--lz4 -O $(arg bag) /tf /tf_static /learner/joint_states /demonstrator/joint_states /$(arg observer)/camera/image_raw /$(arg observer)/camera/camera_info /primitive_events /clock /demonstrator/leds /learner/leds"/>
</launch>
