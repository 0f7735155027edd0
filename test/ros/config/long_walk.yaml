# Thirty steps at the seed's stride (1 in place, 28 forward, 1 closing), then sit.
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
      params: {config: walking.yaml, overrides: {walking: {steps_in_place: 1, steps_forward: 28}}}
    - name: fall_guard
      module: op3_manager.modules.fall_guard:FallGuardModule
      params: {config: walking.yaml}
    - name: sequencer
      module: op3_manager.modules.sequencer:SequencerModule
      params: {config: walking.yaml, overrides: {sequencer: {t_start: 4.6, t_stand: 8.0, t_walk: 29.0, t_sit: 33.0}}}
