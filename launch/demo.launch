<launch>
  <!-- The headless demonstration: wait, stand up, walk ten steps (IS-MPC), sit down, on the
       sequencer's timeline (config/walking.yaml), in lockstep. Writes to results_dir: the bag
       of the run (demo.bag) and the summary (summary.json; the demo command adds summary.txt). -->
  <arg name="results_dir" default="$(env HOME)/op3_results"/>
  <arg name="duration" default="22"/>
  <arg name="record" default="true"/>
  <arg name="full_bag" default="false"/>  <!-- record.launch's full: the topics the report and playback do not read too -->
  <arg name="gui" default="false"/>
  <arg name="overlay" default="$(find op3_manager)/config/demo.yaml"/>
  <arg name="hardware_overlay" default=""/>
  <arg name="required" default="true"/>
  <arg name="real_time_factor" default="0"/>  <!-- as fast as it can; 1 = at the robot's pace -->
  <arg name="output" default="screen"/>
  <include file="$(find op3_manager)/launch/op3_manager.launch">
    <arg name="gui" value="$(arg gui)"/>
    <arg name="overlay" value="$(arg overlay)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="hardware_overlay" value="$(arg hardware_overlay)"/>
    <arg name="required" value="$(arg required)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="results_dir" value="$(arg results_dir)"/>
    <arg name="summary_file" value="$(arg results_dir)/summary.json"/>
  </include>
  <include if="$(arg record)" file="$(find op3_manager)/launch/record.launch">
    <arg name="bag" value="$(arg results_dir)/demo.bag"/>
    <arg name="full" value="$(arg full_bag)"/>
  </include>
</launch>
