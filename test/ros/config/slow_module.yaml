# The default modules plus one that sleeps 9 ms every tenth cycle: a manager that really misses,
# whatever the machine. 6 ms did not always miss: the rest of an emulated cycle can take under
# 2 ms (no bus transfer takes wall time here, and on the OP3 it overlaps the sleep), so in one run
# of six under 1 % of the periods were late (p99 0.096 ms) and the verdict rightly passed it.
manager:
  enable_at_start: [slow_module]
  ini_pose_at_start: false   # the base module would take the slow module's joints
  motion_modules:
    - name: base_module
      module: op3_manager.modules.base:BaseModule
      params: {move_time: 1.0, profile: minimum_jerk}
    - name: slow_module
      module: op3_manager.modules.fault_injection:SlowModule
      params: {joints: [head_pan, head_tilt], sleep_s: 0.009, every: 10}
