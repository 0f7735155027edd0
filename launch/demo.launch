<launch>
  <!-- The headless demo: the manager in lockstep for a fixed simulated time, its summary
       written to results_dir. -->
  <arg name="results_dir" default="$(env HOME)/op3_results"/>
  <arg name="duration" default="8"/>
  <include file="$(find op3_manager)/launch/op3_manager.launch">
    <arg name="duration" value="$(arg duration)"/>
    <arg name="summary_file" value="$(arg results_dir)/manager_summary.json"/>
  </include>
</launch>
