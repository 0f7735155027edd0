<launch>
  <!-- Records any run (start it beside op3_manager.launch): the topics the report tool and
       playback.launch read. bag: the output file. -->
  <arg name="bag" default="$(env HOME)/op3_run.bag"/>
  <node pkg="op3_manager" type="record_run" name="recorder" output="log"
        args="-O $(arg bag) /clock /tf /tf_static /robotis/present_joint_states /robotis/goal_joint_states
              /joint_states /robotis/open_cr/imu /robotis/status /robotis/present_joint_ctrl_modules /diagnostics
              /op3/ground_truth/torso_pose /op3/ground_truth/zmp /op3/walking/zmp_reference /op3/walking/zmp_command
              /op3/walking/com_reference /op3/walking/phase /op3/ground_truth/com /op3/walking/footsteps /odom
              /op3/ground_truth/soles
              /op3/ground_truth/landings /op3/markers /op3/manager/cycle_time"/>
</launch>
