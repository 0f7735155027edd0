<launch>
  <!-- The OP3 manager with the simulated robot, and robot_state_publisher.
       gui: PyBullet window; realtime: false = lockstep (simulated time on /clock);
       control_cycle_ms: the manager's period; config: the manager YAML (modules, topics);
       overlay: a YAML loaded over it; duration: seconds of manager time, then exit (0: run on);
       summary_file: where the timing and balance summary (JSON) goes at the end. -->
  <arg name="gui" default="false"/>
  <arg name="realtime" default="false"/>
  <arg name="control_cycle_ms" default="8"/>
  <!-- lockstep paced at real time by default: a person can watch and talk to it at the robot's
       pace, and the physics stays deterministic; 0 = as fast as it can (the demo, the tests) -->
  <arg name="real_time_factor" default="1.0"/>
  <arg name="config" default="$(find op3_manager)/config/manager.yaml"/>
  <arg name="hardware_config" default="$(find op3_manager)/config/hardware.yaml"/>
  <arg name="overlay" default=""/>  <!-- a YAML loaded over the config (the demo's modules) -->
  <arg name="hardware_overlay" default=""/>  <!-- a YAML loaded over the hardware config (faults) -->
  <arg name="results_dir" default=""/>
  <arg name="duration" default="0"/>
  <arg name="summary_file" default=""/>
  <arg name="output" default="screen"/>
  <arg name="required" default="true"/>  <!-- the launch ends when the manager does -->

  <param name="use_sim_time" value="$(eval not realtime)"/>
  <param name="robot_description" command="rosrun op3_manager robot_description"/>

  <node pkg="op3_manager" type="op3_manager" name="op3_manager" output="$(arg output)" required="$(arg required)">
    <rosparam file="$(arg config)" command="load"/>
    <rosparam file="$(arg hardware_config)" command="load"/>
    <rosparam if="$(eval overlay != '')" file="$(arg overlay)" command="load"/>
    <rosparam if="$(eval hardware_overlay != '')" file="$(arg hardware_overlay)" command="load"/>
    <param name="results_dir" value="$(arg results_dir)"/>
    <param name="gui" value="$(arg gui)"/>
    <param name="realtime" value="$(arg realtime)"/>
    <param name="control_cycle_ms" value="$(arg control_cycle_ms)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="summary_file" value="$(arg summary_file)"/>
  </node>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="50"/>
  </node>
</launch>
