# The simulated hardware: servo physics, the Dynamixel bus and the PyBullet world.
hardware:
  servo:
    device: xm430_w350.yaml
    # per-joint overrides of the control table at power-up (the OP3's dxl_init file)
    init_items: {operating_mode: 3, position_p_gain: 800, position_i_gain: 0, position_d_gain: 0,
                 return_delay_time: 1}
    init_overrides:
      r_sho_pitch: {shutdown: 56}
      l_sho_pitch: {shutdown: 56}
      r_sho_roll: {shutdown: 56}
      l_sho_roll: {shutdown: 56}
      r_el: {shutdown: 56}
      l_el: {shutdown: 56}
    torque_on_at_start: true
    # the gearbox and motor in the joint (MuJoCo Menagerie's OP3: damping 1.084, armature 0.045,
    # frictionloss 0.03; our damping is the motor's back-EMF, tau_stall / w_no_load = 0.85,
    # plus the viscous part below)
    viscous_friction: 0.23      # N.m.s/rad
    coulomb_friction: 0.03      # N.m
    coulomb_smoothing_speed: 0.01  # rad/s: friction = coulomb * tanh(w / this), stable at 1 kHz
    armature: 0.01              # kg.m^2, reflected rotor inertia (see docs/architecture.md: how it is modelled)
    backlash: 0.0               # rad of slop (about 0.0044 on the real servo); 0 = off
    overload_time: 1.0          # s at the torque limit before the overload error trips
    overload_margin: 0.98       # fraction of the available torque that counts as "at the limit"
  bus:
    baudrate: 2000000
    bits_per_byte: 10
    # protocol 2.0 packet sizes, bytes: header 4 + id 1 + length 2 + instruction 1 + crc 2
    packet_overhead: 10
    status_overhead: 11         # a status packet also carries an error byte
    return_delay_unit: 2.0e-6   # s per return_delay_time unit
    # what the bulk read asks of every servo; the OP3's bus file reads the position and the
    # position gains (add present_velocity, present_current to read those too)
    read_items: [present_position, position_p_gain, position_i_gain, position_d_gain]
    opencr_status_bytes: 32     # the OpenCR's status packet (IMU, buttons, voltage), bytes
    faults:
      read_loss_probability: 0.0
      silent_joints: []         # joints that never answer
      overloaded_joints: []     # joints that report an overload error
      seed: 7
  process:
    nice: 5                   # the hardware process's niceness in real-time mode (manager.hardware_process): the
                              # manager's loop gets the CPU first when it wakes at its deadline
    lockstep_nice: -10        # and in lockstep, where the physics sets the pace: ahead of the node's readers
                              # (robot_state_publisher, listeners) on a busy machine. Lowering a niceness needs
                              # the privilege (root, CAP_SYS_NICE or RLIMIT_NICE): without it the process stays
                              # at the node's, and the node logs it
  world:
    gui: false
    physics_dt: 0.001           # s, 1 kHz; the servo loops run at this rate
    gravity: 9.81
    ground_friction: 1.0        # sole-ground lateral friction coefficient
    spinning_friction: 0.0      # m: torsional friction of a contact (torque = this x normal force)
    self_collision: true
    solver_iterations: 50
    compiled_substeps: true     # the firmware, torques, step and contact sums of a substep through PyBullet's C API
                                # (hardware/pybullet_c_api.py: the same physics to the bit, 3x less per substep);
                                # false, the GUI, or a PyBullet build without its symbol table: through the pybullet module
    spawn_clearance: 0.0        # m between the soles and the ground at spawn (0: resting)
    fall_height: 0.12           # m: a torso below this counts as fallen
    disturbances:               # pushes (/op3/sim/apply_body_wrench): what a request may ask
      max_force: 100.0          # N
      max_torque: 20.0          # N.m
      max_duration: 5.0         # s
    imu:
      gyro_noise: 0.0           # rad/s, standard deviation
      gyro_bias: [0.0, 0.0, 0.0]
      acc_noise: 0.0            # m/s^2
      seed: 11
