"""The walking module's parameters: the ``walking`` section of config/walking.yaml, parsed once
into frozen dataclasses. The YAML is the only source of the values: a missing or an unknown key
is a ConfigError at start-up naming the file, the section and the key. Units: m, s, rad, N."""
from dataclasses import dataclass

from op3_manager.errors import ConfigError
from op3_manager.modules.config_params import strict_values, typed_values
from op3_manager.modules.ankle_zmp_control import AnkleZmpControlParams
from op3_manager.modules.dcm_stabilizer import DcmStabilizerParams
from op3_manager.modules.torso_levelling import TorsoLevellingParams
from op3_manager.modules.slip_observer import SlipObserverParams
from op3_manager.modules.step_adaptation import StepAdaptationParams
from op3_manager.modules.swing_counterweight import SwingCounterweightParams

MPC_STATES = ('prediction', 'measured', 'estimated')
FOOTSTEP_FEEDBACK = ('planned', 'measured')


@dataclass(frozen=True)
class ArmSwing:
    offset: float       # rad of shoulder pitch, arms back from their home while walking
    amplitude: float    # rad, at the gait frequency


@dataclass(frozen=True)
class GyroDampingParams:
    enabled: bool
    gains: dict         # joint kind (e.g. 'ank_pitch') -> rad of goal per rad/s


@dataclass(frozen=True)
class ObserverParams:
    """The disturbance observer of the step adaptation (disturbance_observer.py)."""
    lag_cycles: int              # cycles the measured CoM follows the command by
    velocity_filter: float       # low-pass factor of the measured CoM's velocity
    bias_time_constant: float    # s: the bias follows the disturbance this slowly


@dataclass(frozen=True)
class WalkingParams:
    lip_height: float               # m, the LIP's CoM height
    gravity: float                  # m/s^2
    horizon: int                    # MPC horizon in control cycles
    mpc_blocks: tuple               # control cycles of the ZMP blocks (move blocking), the last repeated
    mpc_warm_up: tuple              # straight walks solved at start-up: ({steps_in_place, steps_forward, v_x}, ...)
    beta: float                     # weight of the ZMP rate in the MPC's cost
    zmp_box: tuple                  # m, half sizes (x, y) of the ZMP box around the foot's centre
    mpc_state: str                  # prediction, measured or estimated
    measured_gain: float            # share of the estimate blended into the MPC's state
    measured_velocity_filter: float  # low-pass factor of the measured CoM's velocity
    bias_time_constant: float       # s, the estimate's bias against the prediction
    observer: ObserverParams
    step_adaptation: StepAdaptationParams
    slip_observer: SlipObserverParams
    dcm_stabilizer: DcmStabilizerParams
    ankle_zmp_control: AnkleZmpControlParams
    torso_levelling: TorsoLevellingParams
    swing_counterweight: SwingCounterweightParams
    gyro_damping: GyroDampingParams
    t_ss: float                     # s, single support
    t_ds: float                     # s, double support
    t_initial_ds: float             # s, before the first step
    t_final_ds: float               # s, after the last step
    v_x: float                      # m/s of the straight walk (its stride is v_x (t_ss + t_ds))
    steps_in_place: int             # the straight walk's steps on the spot
    steps_forward: int              # and forward
    closing_step: bool              # the straight walk ends with the feet side by side
    first_support: str              # 'left' or 'right'
    swing_height: float             # m
    swing_lead: float               # s, the swing's horizontal motion ends this much before touch-down
    mpc_max_iter: int               # proxsuite iterations (outer) per fallback solve
    mpc_max_iter_inner: int
    landing_measure_at: float       # share of the double support at which a landing is measured
    footstep_feedback: str          # planned or measured
    arm_swing: ArmSwing
    settle_time: float              # s of standing after the last step before the walk reports done

    @classmethod
    def from_config(cls, section, where='config/walking.yaml walking'):
        v = strict_values(cls, section, where)
        v['gyro_damping'] = GyroDampingParams(**strict_values(GyroDampingParams, v['gyro_damping'],
                                                              where + '.gyro_damping'))
        v['observer'] = ObserverParams(**typed_values(ObserverParams, v['observer'], where + '.observer'))
        v['step_adaptation'] = StepAdaptationParams(**typed_values(StepAdaptationParams, v['step_adaptation'],
                                                                   where + '.step_adaptation'))
        v['slip_observer'] = SlipObserverParams(**typed_values(SlipObserverParams, v['slip_observer'],
                                                               where + '.slip_observer'))
        v['dcm_stabilizer'] = DcmStabilizerParams(**typed_values(DcmStabilizerParams, v['dcm_stabilizer'],
                                                                 where + '.dcm_stabilizer'))
        v['ankle_zmp_control'] = AnkleZmpControlParams(**typed_values(AnkleZmpControlParams, v['ankle_zmp_control'],
                                                                      where + '.ankle_zmp_control'))
        v['torso_levelling'] = TorsoLevellingParams(**typed_values(TorsoLevellingParams, v['torso_levelling'],
                                                                   where + '.torso_levelling'))
        v['swing_counterweight'] = SwingCounterweightParams(**typed_values(
            SwingCounterweightParams, v['swing_counterweight'], where + '.swing_counterweight'))
        v['arm_swing'] = ArmSwing(**typed_values(ArmSwing, v['arm_swing'], where + '.arm_swing'))
        for name in ('lip_height', 'gravity', 'beta', 'measured_gain', 'measured_velocity_filter', 'bias_time_constant',
                     't_ss', 't_ds', 't_initial_ds', 't_final_ds', 'v_x', 'swing_height', 'swing_lead',
                     'landing_measure_at', 'settle_time'):
            v[name] = float(v[name])
        for name in ('horizon', 'steps_in_place', 'steps_forward', 'mpc_max_iter', 'mpc_max_iter_inner'):
            v[name] = int(v[name])
        v['closing_step'] = bool(v['closing_step'])
        v['zmp_box'] = tuple(float(x) for x in v['zmp_box'])
        v['mpc_blocks'] = tuple(int(x) for x in v['mpc_blocks'])
        keys = {'steps_in_place': int, 'steps_forward': int, 'v_x': float}
        for walk in v['mpc_warm_up']:
            if set(walk) != set(keys):
                raise ConfigError('%s.mpc_warm_up: each walk has %s, not %s' % (where, ', '.join(keys), sorted(walk)))
        v['mpc_warm_up'] = tuple({k: keys[k](walk[k]) for k in keys} for walk in v['mpc_warm_up'])
        for name, allowed in (('mpc_state', MPC_STATES), ('footstep_feedback', FOOTSTEP_FEEDBACK),
                              ('first_support', ('left', 'right'))):
            if v[name] not in allowed:
                raise ConfigError('%s.%s: %r is not one of %s' % (where, name, v[name], ', '.join(allowed)))
        return cls(**v)
