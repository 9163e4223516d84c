<!-- The integrated two-robot experiment (thesis §4.1): the demonstrator shows emotional states by gestures, the
     learner recognises them by vision and learns which reaction fits from green and red lights.
     roslaunch gesture_learning experiment.launch [gesture_set:=two] [learner:=bayes] [interactions:=20] [seed:=1]
         [gui:=false] [real_time_factor:=0] [models:=DIR] [record:=false] [reaction_perception:=vision]
     Everything runs on simulated time; real_time_factor 0 = as fast as the machine goes.
     More than one machine: learner_host / demonstrator_host name the hosts (one ROS master), and
     demonstrator_manager:=demonstrator_manager gives the demonstrator's pipeline a manager of its own there
     (its camera images then cross the network; on one host everything shares one manager, zero-copy). -->
<launch>
  <arg name="gesture_set" default="two" doc="config/gesture_sets/NAME.yaml: the states, gestures and reactions of the run"/>
  <arg name="learner" default="bayes" doc="learner kind: bayes, confidence_table, thompson, elimination (docs/LEARNING.md)"/>
  <arg name="interactions" default="20" doc="interactions before the monitor writes the report and the run ends"/>
  <arg name="seed" default="1" doc="seeds the simulator, the demonstrator and the learner"/>
  <arg name="gui" default="false" doc="true: rviz with the robots, the recognised gestures and the feedback lights"/>
  <arg name="real_time_factor" default="0" doc="simulated s per wall s; 0 = as fast as the lockstep allows"/>
  <arg name="models" default="$(find gesture_learning)/models" doc="folder of the models: NAME/ and NAME_reactions/ for each gesture set, nao_detector.yaml"/>
  <arg name="record" default="false" doc="true: rosbag (lz4) of the cameras, tf, joint states, classifications, table and events into results_dir"/>
  <arg name="reaction_perception" default="vision" doc="how the demonstrator sees the reaction: vision | oracle | noisy:P"/>
  <arg name="segmentation" default="motion" doc="motion (from the images) | oracle (the simulator's events; ablation only)"/>
  <!-- results and state under ROS_HOME, or ~/.ros where it is unset (roslaunch's own fallback), never in the package
       (an install's share folder is not the user's): $(env ROS_HOME) would refuse to start where it is unset -->
  <arg name="results_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/gesture_learning/results')" doc="where the run folder (report, figures, interactions.jsonl) is written"/>
  <arg name="run" default="" doc="name of the run folder; empty = date, time, gesture set and seed"/>
  <arg name="state_file" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/gesture_learning/learner_state_'
                                         + str(arg('gesture_set')) + '_seed' + str(arg('seed')) + '.json')" doc="the learner's persisted state: it resumes from it when restarted (delete it for a fresh table)"/>
  <arg name="randomise" default="true" doc="domain randomisation of the rendering (lighting, colours, noise, camera jitter)"/>
  <arg name="primitives_file" default="$(find gesture_learning)/config/primitives.yaml" doc="what the simulator runs; checked to hold the set's gestures and reactions"/>
  <arg name="required" default="true" doc="true: the run ends when the demonstrator and the monitor end"/>
  <arg name="manager" default="experiment_manager" doc="nodelet manager of the simulator, perceptions and recognisers"/>
  <arg name="demonstrator_manager" default="$(arg manager)" doc="a manager of its own for the demonstrator's pipeline (another host); default: manager"/>
  <arg name="learner_host" default="localhost" doc="machine of the learner node (one ROS master)"/>
  <arg name="demonstrator_host" default="localhost" doc="machine of the demonstrator node"/>

  <machine name="learner_host" address="$(arg learner_host)" env-loader="$(find gesture_learning)/scripts/setup/env_loader.sh"/>
  <machine name="demonstrator_host" address="$(arg demonstrator_host)" env-loader="$(find gesture_learning)/scripts/setup/env_loader.sh"/>

  <include file="$(find gesture_learning)/launch/sim.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="randomise" value="$(arg randomise)"/>
    <arg name="primitives_file" value="$(arg primitives_file)"/>
  </include>
  <!-- the run's simulated timeline starts when both perceptions watch, not when start-up happens to end -->
  <param name="/simulator/start_when_watched" value="true"/>
  <!-- and every node acts at simulated times the simulator has not passed: same seed, same run, however loaded -->
  <param name="/simulator/hold_for_decisions" value="true"/>
  <node if="$(eval demonstrator_manager != manager)" machine="demonstrator_host" pkg="nodelet" type="nodelet"
        name="$(arg demonstrator_manager)" args="manager" output="screen">
    <param name="num_worker_threads" value="2"/>
  </node>

  <!-- the learner: sees the demonstrator, recognises its gesture, reacts, learns -->
  <group ns="learner">
    <!-- its own primitives (and, for segmentation:=oracle, the other's) -->
    <remap from="primitive_events" to="/primitive_events"/>
    <include file="$(find gesture_learning)/launch/perception.launch">
      <arg name="manager" value="/$(arg manager)"/>
      <arg name="detector_file" value="$(arg models)/nao_detector.yaml"/>
      <arg name="segmenter_mode" value="$(arg segmentation)"/>
      <arg name="own_robot" value="learner"/>
    </include>
    <param name="perception/segmenter/oracle_robot" value="demonstrator"/>  <!-- segmentation:=oracle: the other's primitives -->
    <node pkg="nodelet" type="nodelet" name="recognition" args="load gesture_learning/Recognition /$(arg manager)" output="screen">
      <rosparam command="load" file="$(find gesture_learning)/config/recognition.yaml"/>
      <param name="nodelet/detectors_file" value="$(arg models)/$(arg gesture_set)/detectors.yaml"/>
      <param name="nodelet/classifier_file" value="$(arg models)/$(arg gesture_set)/classifier.yaml"/>
      <param name="nodelet/marker_frame" value="demonstrator/base_link"/>
    </node>
    <!-- respawned when it dies: it resumes from state_file, and the monitor reports the restart -->
    <node machine="learner_host" pkg="gesture_learning" type="learner_node" name="learner" output="screen"
          respawn="true" respawn_delay="1">
      <rosparam command="load" file="$(find gesture_learning)/config/learning.yaml"/>
      <!-- rows and columns (and the set's learner settings); the learner node never reads the states (the mapping) -->
      <rosparam command="load" file="$(find gesture_learning)/config/gesture_sets/$(arg gesture_set).yaml"/>
      <param name="learner/kind" value="$(arg learner)"/>
      <param name="learner/seed" value="$(arg seed)"/>
      <param name="persistence/path" value="$(arg state_file)"/>
    </node>
  </group>

  <!-- the demonstrator: shows gestures, sees the learner's reaction, lights green or red -->
  <group ns="demonstrator">
    <!-- its own primitives (and, for segmentation:=oracle, the other's) -->
    <remap from="primitive_events" to="/primitive_events"/>
    <include file="$(find gesture_learning)/launch/perception.launch">
      <arg name="manager" value="/$(arg demonstrator_manager)"/>
      <arg name="detector_file" value="$(arg models)/nao_detector.yaml"/>
      <arg name="segmenter_mode" value="$(arg segmentation)"/>
      <arg name="own_robot" value="demonstrator"/>
    </include>
    <param name="perception/segmenter/oracle_robot" value="learner"/>  <!-- segmentation:=oracle: the other's primitives -->
    <node pkg="nodelet" type="nodelet" name="recognition" args="load gesture_learning/Recognition /$(arg demonstrator_manager)" output="screen">
      <rosparam command="load" file="$(find gesture_learning)/config/recognition.yaml"/>
      <param name="nodelet/detectors_file" value="$(arg models)/$(arg gesture_set)_reactions/detectors.yaml"/>
      <param name="nodelet/classifier_file" value="$(arg models)/$(arg gesture_set)_reactions/classifier.yaml"/>
      <param name="nodelet/marker_frame" value="learner/base_link"/>
    </node>
    <node machine="demonstrator_host" pkg="gesture_learning" type="demonstrator_node" name="demonstrator" output="screen" required="$(arg required)">
      <rosparam command="load" file="$(find gesture_learning)/config/experiment.yaml"/>
      <rosparam command="load" file="$(find gesture_learning)/config/gesture_sets/$(arg gesture_set).yaml" ns="gesture_set_spec"/>
      <param name="experiment/gesture_set" value="$(arg gesture_set)"/>
      <param name="experiment/interactions" value="$(arg interactions)"/>
      <param name="experiment/seed" value="$(arg seed)"/>
      <param name="experiment/reaction_perception" value="$(arg reaction_perception)"/>
      <param name="primitives_file" value="$(arg primitives_file)"/>
    </node>
  </group>

  <node pkg="gesture_learning" type="experiment_monitor" name="experiment_monitor" output="screen" required="$(arg required)">
    <rosparam command="load" file="$(find gesture_learning)/config/experiment.yaml"/>
    <rosparam command="load" file="$(find gesture_learning)/config/gesture_sets/$(arg gesture_set).yaml" ns="gesture_set_spec"/>
    <param name="experiment/gesture_set" value="$(arg gesture_set)"/>
    <param name="experiment/interactions" value="$(arg interactions)"/>
    <param name="experiment/seed" value="$(arg seed)"/>
    <param name="experiment/reaction_perception" value="$(arg reaction_perception)"/>
    <param name="learner_kind" value="$(arg learner)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
    <param name="run" value="$(arg run)"/>
    <param name="primitives_file" value="$(arg primitives_file)"/>
  </node>

  <node if="$(arg record)" pkg="gesture_learning" type="record_bag" name="recorder"
        args="--lz4 -O $(arg results_dir)/experiment_$(arg gesture_set)_seed$(arg seed).bag /tf /tf_static /learner/joint_states /demonstrator/joint_states /learner/camera/camera_info /demonstrator/camera/camera_info /learner/camera/image_raw /demonstrator/camera/image_raw /learner/gesture /demonstrator/gesture /learner/confidence_table /primitive_events /experiment/interaction /clock /demonstrator/leds /learner/feedback_light"/>
  <node if="$(arg gui)" pkg="rviz" type="rviz" name="experiment_rviz" args="-d $(find gesture_learning)/rviz/experiment.rviz"/>
</launch>
