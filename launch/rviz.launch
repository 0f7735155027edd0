<launch>
  <!-- rviz on a live run: the robot (robot_state_publisher's tf under world), the walking
       markers on /op3/markers. Start op3_manager.launch (or demo.launch) beside it. -->
  <arg name="config" default="$(find op3_manager)/rviz/op3.rviz"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)"/>
</launch>
