<launch>
  <!-- Records any run (start it beside op3_manager.launch): the topics the report tool and
       playback.launch read, at the rates they are published (playback makes its own /clock from
       the bag's times). bag: the output file. full: also the topics the report and the playback
       do not read: the ROBOTIS present and goal joint states and the IMU, /clock, /odom and the
       soles' true poses (562 messages a second of simulated time more, each one a write the loop
       makes to the recorder; docs/interface.md says what they cost). -->
  <arg name="bag" default="$(env HOME)/op3_run.bag"/>
  <arg name="full" default="false"/>
  <arg name="more_topics" value="$(eval ('/robotis/present_joint_states /robotis/goal_joint_states /robotis/open_cr/imu /clock /odom /op3/ground_truth/soles') if full else '')"/>
  <node pkg="op3_manager" type="record_run" name="recorder" output="log"
        args="-O $(arg bag) /tf /tf_static /joint_states /robotis/status /robotis/present_joint_ctrl_modules
              /diagnostics /op3/ground_truth/torso_pose /op3/ground_truth/zmp /op3/walking/zmp_reference
              /op3/walking/zmp_command /op3/walking/com_reference /op3/walking/phase /op3/ground_truth/com
              /op3/walking/footsteps /op3/ground_truth/landings /op3/markers
              /op3/manager/cycle_time /op3/sim/pushes $(arg more_topics)"/>
</launch>
