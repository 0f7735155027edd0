# The manager: its cycle, clock and the modules it runs. Adding a module is an entry here.
manager:
  control_cycle_ms: 8
  realtime: false            # false: lockstep (simulated time, /clock); true: absolute deadlines
  real_time_factor: 0.0      # lockstep pacing: 0 = as fast as possible, 1.0 = watchable
  realtime_clock:
    spin: 0.001              # s of busy-wait before each deadline (absorbs a wake-up up to this late)
    overrun_threshold: 0.0001  # s late that counts as an overrun (ROBOTIS: 0.1 ms)
    overrun_reset: 0.003     # s: the next deadline after an overrun is now + this (ROBOTIS: 3 ms)
    min_period: 0.0034       # s: no period shorter than the bus's transfer of one cycle (20 servos
                             # and the OpenCR at 2 Mbps: sync write, bulk read, status packets)
  hardware_process: true     # run the simulated hardware in its own process (overlaps physics)
  ownership_timeout: 3.0     # s to wait for modules that keep running after stop()
  bus_loss_report:           # lost status packets: counted, reported once a window (/robotis/status, /diagnostics)
    window: 1.0              # s of manager time per report
    change_ratio: 0.5        # a new STATUS_WARN when the rate moves by more than this fraction of the last one
  ini_pose_at_start: true    # publish ini_pose once after start, as op3_manager does
  ini_pose_delay: 0.5        # s after start
  sensor_modules: []
  enable_at_start: []         # modules enabled when the manager starts (the demo: the sequencer)
  motion_modules:
    - name: base_module
      module: op3_manager.modules.base:BaseModule
      params: {move_time: 4.0, profile: minimum_jerk}
    - name: stand_module
      module: op3_manager.modules.posture:StandModule
      params: {config: walking.yaml}
    - name: sit_module
      module: op3_manager.modules.posture:SitModule
      params: {config: walking.yaml}
    - name: walking_module
      module: op3_manager.modules.walking:WalkingModule
      params: {config: walking.yaml}
    - name: fall_guard
      module: op3_manager.modules.fall_guard:FallGuardModule
      params: {config: walking.yaml}
    - name: navigator
      module: op3_manager.modules.navigator:NavigatorModule
      params: {config: walking.yaml}
ros:
  diagnostics_period: 1.0    # s (of the manager's clock) between /diagnostics messages
  command_timeout: 2.0       # s a service call waits for the loop to run its request
  frame_id: body_link
  imu_frame_id: imu_link
  world_frame_id: world
  odom_frame_id: odom
  ground_truth_every: 2      # cycles between odometry, ground-truth, walking-reference and tf messages (62.5 Hz)
  clock_every: 2             # lockstep: cycles between /clock messages (62.5 Hz of simulated time; each message
                             # wakes every node that uses simulated time; the stamps still advance a cycle at a time)
  markers_every: 5           # ground-truth publications between MarkerArray messages (12.5 Hz)
  simulation:                # only the simulated robot has these (pushes: hardware.world.disturbances)
    apply_body_wrench: /op3/sim/apply_body_wrench   # op3_manager/ApplyBodyWrench (Gazebo's fields)
    pushes_topic: /op3/sim/pushes                   # op3_manager/Push, latched: every push accepted
    markers_topic: /op3/markers                     # an arrow for each push
    reset: /op3/sim/reset                           # std_srvs/Empty: back at the start in the init pose
    fall_guard: fall_guard                          # the module that lets go of the joints at a reset
  navigation:
    action: /op3/walk_to       # op3_manager/WalkTo
    goal_topic: /move_base_simple/goal   # rviz's 2D Nav Goal: the same behaviour, no feedback
    odom_topic: /odom          # nav_msgs/Odometry, the walking module's estimate (tf odom -> body_link)
    move_base_action: /move_base   # move_base_msgs/MoveBase: the same goals for navigation-stack clients
    transform_timeout: 1.0     # s to wait for tf to place a goal given in another frame into odom
    feedback_period: 0.1       # s (manager time) between the action's feedback messages
    goal_timeout: 300.0        # s (manager time): a goal still running then is cancelled
    navigator: navigator       # the modules the navigation interface drives and reads
    walker: walking_module
  modules:                     # the motion modules the node's own commands go to
    base: base_module          # /robotis/base/ini_pose
    posture: {stand: stand_module, sit: sit_module}   # /robotis/posture/command
  judge:                       # how the judge tells what the robot is doing (ros/truth_publisher.py)
    leg_joint: l_knee          # who owns this joint drives the legs
    activities:                # module: [label while it runs, label once it has stopped]
      stand_module: [stand, standing]
      walking_module: [walk, standing]
      sit_module: [sit, sitting]
  publish_synchronously: true  # per-cycle topics without rospy's sender threads (ros/publishers.py)
  topics:
    enable_ctrl_module: /robotis/enable_ctrl_module
    set_joint_ctrl_modules: /robotis/set_joint_ctrl_modules
    set_control_mode: /robotis/set_control_mode
    set_joint_states: /robotis/set_joint_states
    sync_write_item: /robotis/sync_write_item
    write_control_table: /robotis/write_control_table
    enable_offset: /robotis/enable_offset
    ini_pose: /robotis/base/ini_pose
    walking_command: /robotis/walking/command       # ROBOTIS' walking interface (ros/walking_interface.py)
    walking_set_params: /robotis/walking/set_params
    walking_get_params: /robotis/walking/get_params
    cmd_vel: /cmd_vel                                # geometry_msgs/Twist in base_footprint
    posture_command: /robotis/posture/command
    present_joint_states: /robotis/present_joint_states
    goal_joint_states: /robotis/goal_joint_states
    joint_states: /joint_states
    present_joint_ctrl_modules: /robotis/present_joint_ctrl_modules
    status: /robotis/status
    imu: /robotis/open_cr/imu
    diagnostics: /diagnostics
    get_present_joint_ctrl_modules: /robotis/get_present_joint_ctrl_modules
    set_present_joint_ctrl_modules: /robotis/set_present_joint_ctrl_modules
    set_present_ctrl_modules: /robotis/set_present_ctrl_modules
    load_offset: /robotis/load_offset
    clock: /clock
    tf: /tf                                          # the odometry's transforms (odom -> body_link, world -> odom)
    truth_torso_pose: /op3/ground_truth/torso_pose   # the ground truth (world frame)
    truth_zmp: /op3/ground_truth/zmp
    truth_com: /op3/ground_truth/com
    truth_soles: /op3/ground_truth/soles
    truth_landings: /op3/ground_truth/landings
    truth_balance: /op3/ground_truth/balance
    walking_zmp_reference: /op3/walking/zmp_reference   # the walk's references (odom frame)
    walking_zmp_command: /op3/walking/zmp_command
    walking_com_reference: /op3/walking/com_reference
    walking_phase: /op3/walking/phase
    walking_footsteps: /op3/walking/footsteps
    markers: /op3/markers
    cycle_time: /op3/manager/cycle_time
