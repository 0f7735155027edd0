# The default modules plus one that sleeps 6 ms every tenth cycle (a manager that really misses).
manager:
  enable_at_start: [slow_module]
  ini_pose_at_start: false   # the base module would take the slow module's joints
  motion_modules:
    - name: base_module
      module: op3_manager.modules.base:BaseModule
      params: {move_time: 1.0, profile: minimum_jerk}
    - name: slow_module
      module: op3_manager.modules.fault_injection:SlowModule
      params: {joints: [head_pan, head_tilt], sleep_s: 0.006, every: 10}
