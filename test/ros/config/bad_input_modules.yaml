# The default modules plus one that raises in process() a few cycles after it is enabled.
manager:
  motion_modules:
    - name: base_module
      module: op3_manager.modules.base:BaseModule
      params: {move_time: 1.0, profile: minimum_jerk}
    - name: fault_injection_module
      module: op3_manager.modules.fault_injection:FaultInjectionModule
      params: {joints: [head_pan, head_tilt], fail_after: 5}
