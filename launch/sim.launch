<!-- The two-NAO simulator, headless by default. Other nodelets (perception, recognition) join the same manager
     (arg manager) to receive the camera images without a copy.
     roslaunch gesture_learning sim.launch [gui:=true] [seed:=1] [distance:=1.0] [real_time_factor:=1.0] -->
<launch>
  <arg name="gui" default="false" doc="true: rviz with both robots and their LEDs"/>
  <arg name="seed" default="1" doc="seed of the domain randomisation"/>
  <arg name="distance" default="1.0" doc="m between the two robots' torsos"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s; 0 = as fast as possible"/>
  <arg name="randomise" default="false" doc="domain randomisation of the rendering"/>
  <arg name="manager" default="sim_manager" doc="nodelet manager of the simulator"/>
  <arg name="start_manager" default="true" doc="false: load into a manager someone else started"/>
  <arg name="render_unsubscribed" default="false" doc="true: render the cameras even when nobody subscribes"/>
  <arg name="primitives_file" default="$(find gesture_learning)/config/primitives.yaml" doc="the primitives, re-read when edited"/>

  <!-- The simulator owns the clock: everything runs on simulated time. -->
  <param name="/use_sim_time" value="true"/>
  <!-- A stall is not a death: bondcpp breaks a nodelet's bond after 4 s without a heartbeat, and then the loader
       exits and the manager unloads the nodelet, so a 5 s stop of the manager (a loaded machine, a debugger) used to
       remove perception for the rest of the run. Without the timeout a loader that is shut down still unloads its
       nodelet, and the experiment monitor notices a manager that really died (test/rostest/experiment_stall.test). -->
  <param name="/bond_disable_heartbeat_timeout" value="true"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <param name="num_worker_threads" value="2"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="simulator" args="load gesture_learning/Simulator $(arg manager)" output="screen">
    <rosparam file="$(find gesture_learning)/config/sim.yaml" command="load"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="distance" value="$(arg distance)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="randomise" value="$(arg randomise)"/>
    <param name="render_unsubscribed" value="$(arg render_unsubscribed)"/>
    <param name="urdf_file" value="$(find gesture_learning)/urdf/nao.urdf"/>
    <param name="primitives_file" value="$(arg primitives_file)"/>
  </node>
  <node if="$(arg gui)" pkg="rviz" type="rviz" name="sim_rviz" args="-d $(find gesture_learning)/rviz/sim.rviz"/>
</launch>
