# The demonstration: the manager's modules plus the sequencer, enabled at start.
manager:
  enable_at_start: [sequencer]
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
    - name: sequencer
      module: op3_manager.modules.sequencer:SequencerModule
      params: {config: walking.yaml}
