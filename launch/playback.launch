<launch>
  <!-- Replays a recorded run (bag:=FILE) on its own simulated time, with robot_state_publisher
       and rviz: watch a run later, on a machine without the simulator. rate: playback speed. -->
  <arg name="bag"/>
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="true"/>
  <arg name="loop" default="false"/>
  <arg name="loop_flag" value="$(eval '--loop' if loop else '')"/>
  <param name="use_sim_time" value="true"/>
  <param name="robot_description" command="rosrun op3_manager robot_description"/>
  <node pkg="rosbag" type="play" name="player" required="true"
        args="--clock --rate=$(arg rate) $(arg loop_flag) $(arg bag) --topics /tf /tf_static /joint_states /op3/markers /op3/ground_truth/torso_pose /op3/ground_truth/zmp /op3/ground_truth/com /op3/walking/zmp_reference /op3/walking/com_reference /op3/walking/footsteps /op3/ground_truth/landings /op3/walking/phase /robotis/status"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <include if="$(arg rviz)" file="$(find op3_manager)/launch/rviz.launch"/>
</launch>
