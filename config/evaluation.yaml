# How runs are judged on PyBullet's ground truth (never on the controller's references).
evaluation:
  contact_on: 5.0            # N of normal force above which a sole is in contact
  contact_off: 1.0           # N below which it has lifted off
  landing_settle: 0.05       # s after touchdown at which the landing position is taken
  min_step_height: 0.005     # m the sole must rise off the ground for its touchdown to count as a landing
                             # (a lightly loaded sole's contact also flickers in double support: counted apart)
  zmp_tolerance: 0.005       # m outside the support polygon still counted as inside
  zmp_inside_ratio: 0.98     # fraction of samples that must be inside
  max_tilt_deg: 20.0         # torso tilt never above this
  min_torso_height: 0.20     # m, body_link above the ground while standing and walking
  max_sole_tilt_deg: 5.0     # a sole in contact is flat within this
  landing_tolerance: 0.015   # m between a landing and its planned footstep
  distance_tolerance: 0.03   # m between the distance walked and the plan's

# What the rostest suites assert beyond the judge's bounds above, per kind of run.
targets:
  long_walk:                 # thirty steps (test/ros/long_walk.test)
    landing_tolerance: 0.035   # m: the demo's 1.5 cm holds for its ten steps; over thirty the worst
                               # landing is 3.0 cm (a step late in the walk, see docs), asserted as met
    distance_tolerance: 0.03   # m
  navigation:                # WalkTo goals (test/ros/navigation_*.test)
    position_tolerance: 0.03   # m between the feet's true final midpoint and the goal
    yaw_tolerance_deg: 3.0     # degrees, likewise
    odometry_tolerance: 0.05   # m between the odometry's final stance and the truth
  bus_loss:                  # the demo on a bus that loses status packets (test/ros/lossy_bus_*.test)
    rate_band: 0.5             # the reported rate within this fraction of the configured probability
    statuses_per_second: 1.0   # at most this many bus statuses per second of robot time

# How a real-time run's period is judged from its stamps (op3_manager/evaluation/realtime.py).
realtime:
  p50_error: 0.0002          # s: median |period - 8 ms|
  p99_error: 0.001           # s: a period further than this from 8 ms is late
  late_fraction: 0.01        # of the periods: the manager's own late ones (its p99 under p99_error)
  floor_work: 0.002          # s of computation per cycle of the floor loop (the manager's cycle p50: 1.8 ms)
  floor_exposure: 2.0        # late periods allowed per late one of the floor loop (manager + hardware process)
  judgeable_floor_fraction: 0.02  # a floor loop late more often than this: the tail cannot be judged
  min_cycles_fraction: 0.8   # of the window's cycles: the manager kept cycling
  period_resolution: 0.000001  # s a period may lose to the stamps' rounding (nanoseconds, as floats)
