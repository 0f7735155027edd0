# Stand, walk and sit: every figure of the motion modules.
kinematic_control:
  sigma: 0.001               # damping of the pseudo-inverse
  gains: {com: 60.0, torso: 40.0, swing_position: 60.0, swing_orientation: 40.0}   # 1/s
  integrate_from: commanded  # q_cmd = q_cmd + delta qdot; or measured: q_meas + delta qdot (the seed)
  task_error_from: commanded # task error of the commanded joints; or measured
  max_joint_rate: 4.8        # rad/s: the XM430-W350's no-load speed
  deflection_compensation:
    enabled: true            # add tau / k to each leg goal: the servo's give under the load it carries (see docs/design-notes.md, "Landing accuracy")
    stiffness: 37.74         # N.m/rad of the legs' P loop: P 1600 -> (1600/128) PWM per tick / 885 * 4.1 N.m / 0.001534 rad
    gravity: 9.81            # m/s^2 of the weight the legs carry
    joints: [hip_roll, hip_pitch, knee, ank_pitch, ank_roll]
    acceleration: true       # the ground's push is m (g + a), a the LIP's CoM acceleration (not the weight alone)
    centre_of_pressure: true # in single support it pushes at the MPC's ZMP (not at the sole's centre)
    swing_leg: false         # the swing leg's own weight (off: it made the steps land short)
  velocity_lead:
    time: 0.03               # s: the swing leg's goals lead by time x qdot (a P-D servo follows a ramp behind
                             # by about its damping over its stiffness, 0.044 s at P 1600 / D 3000); 0 = off
    swing_only: true         # only the swing leg in single support (the stance leg moves slowly)
servo_gains:
  # position P/I/D gains (Dynamixel units) the stand, walk and sit modules ask of the leg servos;
  # the OP3's init file has P 800, I 0, D 0 (about 19 N.m/rad: the legs sag under the body's
  # weight and the swing leg lags its cubic by some 70 ms). P 1600 doubles the stiffness, D 3000
  # adds about 0.57 N.m.s/rad of damping to the back-EMF's 0.85 (see docs/design-notes.md, "Landing accuracy").
  # deflection_compensation's stiffness must follow p (test_walking_maths checks it).
  legs: {p: 1600, i: 0, d: 3000}
  walking: {d: 2000}         # the walking module's own over legs: with the ankle ZMP control the demonstration's
                             # ZMP tracking 1.49 -> 1.30 cm (the D buzz) and the walking pushes bisected as well or
                             # better; the stand keeps 3000 once disturbed (its backward push needs it; design-notes.md)
posture:
  stand_duration: 3.0        # s, CoM from the squat to the walking height
  sit_duration: 3.0          # s, back down to the init pose's CoM
  settle_time: 0.6           # s, the sit's final blend into the init pose
  com_x_offset: 0.0          # m, CoM ahead of the soles' middle when standing
  quiet_hold:                # the stand and sit modules (motion and hold): the legs' D lowered while the IMU is calm
    d: 2000                  # Dynamixel units (servo_gains.legs.d otherwise): D 3000 on single-tick flips
                             # of the encoders makes the servos buzz at 500 Hz (docs/design-notes.md)
    gyro_threshold: 0.3      # rad/s, the gyro's norm above which the hold is disturbed (calm: under 0.12)
    disturbed_time: 2.0      # s, servo_gains.legs.d from the last disturbed reading for this long
  counterweight:             # the stand and sit modules (swing_counterweight.StandingCounterweight): a sideways push
    enabled: true            # rolls the robot onto one sole's edge; the other leg's hip roll is abducted against the
                             # torso's roll (IMU): standing pushed sideways 2.20 -> 2.45 N s survived (design-notes.md)
    dead_zone_deg: 1.5       # deg of roll (standing still: under 0.1)
    gain: 40.0               # rad of hip roll per rad of roll beyond it
    max_angle: 0.7           # rad
    release_time: 0.15       # s
  arm_counterweight:         # the stand and sit modules (swing_counterweight.arm_counterweight_angle): pushed forward or
    enabled: true            # backward the robot rocks on its toes or heels; the arms' shoulder pitch turns with the
                             # torso's pitch (IMU), their mass behind the edge (design-notes.md)
    dead_zone_deg: 1.5       # deg of pitch (standing still: under 0.1)
    gain: 20.0               # rad of shoulder pitch per rad of pitch beyond it
    max_angle: 1.5           # rad
walking:
  lip_height: 0.231          # m, CoM height of the LIP (eta = sqrt(g / h))
  gravity: 9.81
  horizon: 100               # MPC horizon in control cycles (0.8 s)
  mpc_blocks: [1, 1, 1, 1, 2, 3, 4, 5]   # cycles of each ZMP block, the last repeated: 25 ZMP values an axis (lip_mpc.py)
  mpc_warm_up:               # straight walks the MPC solves at start-up (lip_mpc.LipMpc.warm_up): each working set
                             # of its active set met then is not solved for the first time in a walk (the same
                             # solutions to the bit); each entry overrides steps_in_place, steps_forward, v_x
    - {steps_in_place: 2, steps_forward: 8, v_x: 0.06}
    - {steps_in_place: 6, steps_forward: 0, v_x: 0.09375}
    - {steps_in_place: 1, steps_forward: 10, v_x: 0.12}
  beta: 100.0                # weight of the ZMP rate in the cost
  zmp_box: [0.025, 0.025]    # m, half sizes of the ZMP box around the foot centre (x, y)
  mpc_state: prediction      # prediction (the MPC's own), measured (kinematics + IMU; docs/design-notes.md) or
                             # estimated (measured less its slow bias against the prediction)
  measured_gain: 1.0         # with measured/estimated: the share of the measurement blended into the prediction
  measured_velocity_filter: 0.3  # with measured/estimated: low-pass factor of the CoM velocity difference
  bias_time_constant: 1.0    # s, with estimated: the bias follows (measured - predicted) this slowly
  observer:                  # the disturbance the step adaptation follows (modules/disturbance_observer.py)
    lag_cycles: 6            # the measured CoM follows the command this many cycles (and the call's own) late: 56 ms
    velocity_filter: 0.3     # low-pass factor of the measured CoM's velocity
    bias_time_constant: 1.0  # s: the bias (the servos' steady give) follows the disturbance this slowly
  step_adaptation:           # modules/step_adaptation.py: the landing under way moved by the observer's disturbance
    enabled: true
    dead_zone: [0.025, 0.012] # m of the disturbance's DCM (forward, sideways) that changes nothing (undisturbed:
                             # up to 2.2 and 0.9-1.0 cm, walking by velocity at 0.15 m/s)
    gain: 2.0                # m of landing per m of DCM beyond the dead zone
    until: 0.95              # share of the single support after which the landing stays
    late_from: 0.7           # after this share, only a landing not moved yet, for a push still arriving: the
    late_rate: 0.45          # sideways DCM's size growing faster than this (m/s) over late_rate_cycles (a push
    late_rate_cycles: 3      # late in a swing: 0.7 m/s; a moderate one seen late, 0.28 m/s, is caught as planned)
    max_forward: 0.04        # m
    max_backward: 0.04       # m
    max_outward: 0.06        # m (inward: down to the planner's min_spacing; 0.08 tilts a 1.0 N s push 8 deg)
    max_turn: 0.05           # rad: turning steps are not moved (the soles' slip in yaw shows as 1.5 cm of DCM)
    rest_steps: 1            # steps after a moved landing that are not moved (the DCM swinging back from it)
    early_touchdown_moved: 0.01    # m: in a step the adaptation moved this far at least,
    early_touchdown_from: 0.5      # from this share of the single support on (the
                                   # descent; before it, a sole lagging its goal at lift-off looks the same)
    early_touchdown_height: 0.005  # m: a swing sole measured (leg chain + IMU) within this of the support sole's
    early_touchdown_below_plan: 0.005  # height and this far below its plan has touched down early: it is held
                                   # (8 mm missed the touch-down of a 1.0 N s push, measured 6.8 mm below)
    early_touchdown_cycles: 3      # when measured so this many cycles in a row (one glitch is not a touch-down)
  dcm_stabilizer:            # modules/dcm_stabilizer.py: the CoM target moved along the observer's DCM (an
    enabled: false           # admittance). Off: it lowered the tilt under a 1 N s push and the largest push
                             # survived in several cases (docs/design-notes.md, "The DCM stabilizer"); with
                             # the late landings it raises that tilt (5.99 -> 6.67 deg); it follows the
                             # observer's DCM, with or without step_adaptation
    gain: [0.8, 0.8]         # m of CoM target per m of DCM beyond the dead zone (forward, sideways)
    dead_zone: [0.02, 0.005] # m (forward, sideways): undisturbed walks reach 1.5-2.2 cm forward
    time_constant: 0.3       # s
    max_offset: [0.005, 0.005]  # m (forward, sideways)
  ankle_zmp_control:         # modules/ankle_zmp_control.py: the stance ankles' goals turned so that the centre of
    enabled: true            # pressure follows the MPC's ZMP, on the ZMP estimated from the IMU and the measured CoM
                             # (the demonstration's tracking 1.74 -> 1.30 cm with the walk's D 2000; design-notes.md)
    gain: [2.5, 0.3]         # m of centre-of-pressure shift per m of ZMP error (forward, sideways)
    time_constant: 0.08      # s, the error's low-pass
    max_shift: [0.03, 0.03]  # m (forward, sideways)
    double_support: true     # both soles in double support, each by its share of the weight
  torso_levelling:           # modules/torso_levelling.py: the torso's target turned back against the support
    enabled: true            # sole's tilt (IMU and leg chain): the worst tilt of a 1.0 N s sideways push while
                             # walking 7.11 -> 6.66 deg; undisturbed walks never reach its dead zone
                             # (docs/design-notes.md, "Levelling against the support sole's measured tilt")
    gain: 0.5                # of the tilt beyond the dead zone
    dead_zone_deg: 1.0
    cap_deg: 1.0
  swing_counterweight:       # modules/swing_counterweight.py: the swing leg's hip roll abducted against a push
    enabled: true            # toward the support foot (the DCM outward of the support sole, which no landing can
                             # catch): walking, pushed toward the support foot at 30 % of a support, 1.45 -> 1.60 N s
                             # survived (docs/design-notes.md, "The swing leg as a counterweight")
    dead_zone: 0.012         # m of the disturbance's DCM outward of the support sole (undisturbed: up to 1.0 cm)
    gain: 20.0               # rad of hip roll per m beyond it
    max_angle: 0.5           # rad
    release_time: 0.15       # s: the abduction's decay once the push no longer asks for it
  slip_observer:             # modules/slip_observer.py: odometry follows a support sole sliding on the floor
    enabled: true            # (the IMU's acceleration against the leg chain, while walking)
    acc_noise: 0.05          # m/s^2 a cycle: the accelerometer and gravity leaking through its tilt
    slip_speed: 0.05         # m/s: a sole's sliding speed (standard deviation)
    slip_time: 0.1           # s: a slide ends this quickly
    window: 0.8              # s after a push (a landing moved, a sole down early) in which a sole may slide
    tilt_trigger_deg: 4.0    # the torso (IMU) tilted this far is a push too (undisturbed walking: up to 2.8)
    chain_noise: 0.002       # m: the leg chain's IMU-to-sole vector
  gyro_damping:              # modules/gyro_damping.py: leg goals offset against the torso's rotation (IMU)
    enabled: true
    gains: {hip_roll: 0.0175, knee: 0.0, ank_pitch: 0.045, ank_roll: 0.035}   # rad per rad/s (ROBOTIS': 0.05 x 0.35, 0.9, 0.7)
  t_ss: 0.40                 # s single support
  t_ds: 0.24                 # s double support
  t_initial_ds: 0.64         # s before the first step
  t_final_ds: 0.64           # s after the last step
  v_x: 0.09375               # m/s: stride L_x = v_x (t_ss + t_ds) = 0.06 m
  steps_in_place: 3
  steps_forward: 6
  closing_step: true
  first_support: right       # the left foot swings first
  swing_height: 0.032        # m
  swing_lead: 0.0            # s: the swing's horizontal motion ends this much before touch-down
  mpc_max_iter: 200          # proxsuite iterations (outer) when the active set does not settle: a bound for the 8 ms cycle
  mpc_max_iter_inner: 50
  landing_measure_at: 0.5    # odometry places a landed sole through the leg chain until this fraction of the double support
  footstep_feedback: planned   # the controller's feet: the plan's, or 'measured' (odometry's landings; docs/walking.md)
  arm_swing: {offset: 0.1, amplitude: 0.15}   # rad, shoulder pitch, at the gait frequency
  settle_time: 0.5           # s of standing after the last step before the walk reports done
sequencer:
  # the pre-programmed motion modes, in seconds since the manager started
  t_start: 4.6               # wait (the base module moves to the init pose from 0.5 s to 4.5 s)
  t_stand: 8.0               # stand until then
  t_walk: 16.6               # walk until then
  t_sit: 21.0                # sit until then
planner:
  # footstep limits of goal-directed walking (a step is relative to the support foot)
  forward: 0.06              # m
  backward: 0.04             # m
  sideways: 0.03             # m beyond the nominal spacing
  turn: 0.175               # rad per step (10 deg)
  foot_spacing: 0.095        # m between the sole centres, feet side by side
  min_spacing: 0.085         # m, never closer (sideways, in the support foot's frame)
  max_distance: 3.0          # m, the farthest goal accepted
  no_go_margin: 0.005        # m: a move smaller than this is not stepped
  step_shape: ellipsoid      # a step combining forward, sideways and turning stays inside the ellipsoid
                             # of the three limits ('box': each to its own limit at once)
velocity_walking:
  # walking by velocity (/cmd_vel, ROBOTIS' /robotis/walking/*): footsteps generated online
  # (modules/velocity_walk.py). Quicker steps than the goal walks' (measured: 1 m at these
  # timings and strides, ZMP inside 99.9 %, tilt 4-5 deg; docs/walking.md, "Walking by velocity")
  t_ss: 0.30                 # s single support
  t_ds: 0.12                 # s double support (a step of 0.42 s)
  t_initial_ds: 0.48         # s before the first step
  t_final_ds: 0.64           # s after the closing step
  timeout: 0.5               # s: no command for this long (robot time) stops a /cmd_vel walk
  heading_hold: {p: 1.0, i: 0.5}   # 1/s, 1/s^2: while no turn is commanded the heading is held against
                             # the IMU's yaw. The stance sole slips in yaw: 20 s at 0.15 m/s turned the
                             # torso 69 deg without it, -7..+7 deg with it (p alone: a steady -5 deg)
  stride_feedback:           # the steps land short of their plan (0.156 m/s walked for 0.179 planned):
    min_step: 0.02           # m: steps shorter than this do not count
    max_gain: 1.3            # the forward velocity is scaled by planned / measured (odometry's landings)
    filter: 0.5              # share of a step's ratio taken in
  limits:                    # per step, relative to the support foot (the rest: the planner's)
    forward: 0.075           # m: 0.179 m/s at 0.42 s a step
    backward: 0.04           # m: 0.095 m/s
    sideways: 0.045          # m beyond the spacing, for the leading foot: 0.054 m/s
    turn: 0.29               # rad for the leading foot, half that for the other: 0.52 rad/s
navigation:
  # walking to a goal (the navigator module): when the walk ends, odometry's stance against the goal
  position_tolerance: 0.02   # m: a correcting step shorter than this lands no better (see docs/design-notes.md, "Landing accuracy")
  yaw_tolerance_deg: 1.0    # a side walk can end 1.9 deg turned: one short turn in place corrects it
  max_corrections: 2         # short correcting walks when the stance is beyond the tolerances
fall_guard:                  # modules/fall_guard.py: a fall, from the IMU alone, and the safe stop
  tilt_deg: 30.0             # degrees of torso tilt (the IMU's z axis from the vertical) that is a fall
                             # (the largest pushes the robot survives tilt it 11-16 degrees)
  safe_gains: {p: 100, i: 0, d: 0}   # every servo holds where it is with an eighth of the init file's
                                     # stiffness: compliant on the ground, still holding, torque on
  settle_time: 0.1           # s after a reset during which the IMU is not judged (its readings, one
                             # cycle late over the bus, are still the fallen pose's)
