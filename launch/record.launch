<launch>
  <!-- Records any run (start it beside op3_manager.launch): the topics the report tool and
       playback.launch read, at the rates they are published. bag: the output file. robotis:
       also the ROBOTIS per-cycle topics the report and the playback do not read (present and goal
       joint states, the IMU; 375 messages a second of simulated time more, each one a write the
       loop makes to the recorder: the demo runs 3.5x real time with them, see docs/measurements.md). -->
  <arg name="bag" default="$(env HOME)/op3_run.bag"/>
  <arg name="robotis" default="false"/>
  <arg name="robotis_topics" value="$(eval '/robotis/present_joint_states /robotis/goal_joint_states /robotis/open_cr/imu' if robotis else '')"/>
  <node pkg="op3_manager" type="record_run" name="recorder" output="log"
        args="-O $(arg bag) /clock /tf /tf_static /joint_states /robotis/status /robotis/present_joint_ctrl_modules
              /diagnostics /op3/ground_truth/torso_pose /op3/ground_truth/zmp /op3/walking/zmp_reference
              /op3/walking/zmp_command /op3/walking/com_reference /op3/walking/phase /op3/ground_truth/com
              /op3/walking/footsteps /odom /op3/ground_truth/soles /op3/ground_truth/landings /op3/markers
              /op3/manager/cycle_time /op3/sim/pushes $(arg robotis_topics)"/>
</launch>
