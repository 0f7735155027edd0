"""sequencer_module: the pre-programmed demonstration, driving the other modules through the
manager's ownership interface (it owns no joint; an enabled module runs all the same).

Times (s since the sequencer was enabled, from the ``sequencer`` section of its config):
t_start: ask stand_module to stand; t_stand: ask walking_module to start; t_walk: ask
sit_module to sit (once the walk has finished; a late walk delays the sit and says so);
t_sit: the sequence is complete. Each transition is reported on /robotis/status.
"""
from op3_manager.errors import ConfigError
from op3_manager.framework.module import STATUS_INFO, STATUS_WARN, MotionModule
from op3_manager.modules.config_params import load_module_config


class SequencerModule(MotionModule):
    def __init__(self, name, config='walking.yaml', overrides=None, stand='stand_module', walk='walking_module',
                 sit='sit_module'):
        super().__init__(name)
        times = load_module_config(config, overrides)['sequencer']
        self.times = {k: float(times[k]) for k in ('t_start', 't_stand', 't_walk', 't_sit')}
        if not self.times['t_start'] <= self.times['t_stand'] <= self.times['t_walk'] <= self.times['t_sit']:
            raise ConfigError('sequencer times must be in order: %s' % self.times)
        self.names = {'stand': stand, 'walk': walk, 'sit': sit}
        self.t = 0.0
        self.stage = 'wait'
        self.complete = False

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        self.result = {}

    def on_module_enable(self):
        self.t = 0.0
        self.stage = 'wait'
        self.complete = False
        times = tuple(self.times[k] for k in ('t_start', 't_stand', 't_walk', 't_sit'))
        self.publish_status(STATUS_INFO, 'sequence: wait until %.1f s, stand until %.1f s, walk until %.1f s, '
                            'sit until %.1f s' % times)

    def is_running(self):
        return not self.complete and self.stage != 'wait'

    def _go(self, stage, module_key, command):
        self.request_enable(self.names[module_key])
        self.send_command(self.names[module_key], command)
        self.stage = stage
        self.publish_status(STATUS_INFO, 'sequence: %s at %.2f s' % (stage, self.t))

    def process(self, dxls, sensors):
        self.t += self.control_cycle
        t = self.t
        if self.stage == 'wait' and t >= self.times['t_start']:
            self._go('stand', 'stand', 'stand')
        elif self.stage == 'stand' and t >= self.times['t_stand']:
            self._go('walk', 'walk', 'start')
        elif self.stage == 'walk' and t >= self.times['t_walk']:
            walker = self.walker_running()
            if walker:
                if not getattr(self, '_late_reported', False):
                    self.publish_status(STATUS_WARN, 'sequence: the walk is still running at %.2f s; the sit waits' % t)
                    self._late_reported = True
                return
            self._go('sit', 'sit', 'sit')
        elif self.stage == 'sit' and t >= self.times['t_sit'] and not self.complete:
            self.complete = True
            self.publish_status(STATUS_INFO, 'sequence: complete at %.2f s' % t)

    def walker_running(self):
        """Whether the walking module still walks."""
        return self.peer_running(self.names['walk'])
