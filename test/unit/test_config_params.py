"""One source of parameters: each section parsed once, strictly, from the YAML."""
import copy

import pytest

from op3_manager import config as cfg
from op3_manager.errors import ConfigError
from op3_manager.modules.planner import StepLimits
from op3_manager.modules.velocity_walk import VelocityWalkParams
from op3_manager.modules.walking_params import WalkingParams

WALKING = cfg.load_yaml('walking.yaml')


def test_the_walking_section_parses_into_frozen_values():
    p = WalkingParams.from_config(WALKING['walking'])
    assert p.t_ss == 0.40 and p.horizon == 100 and p.arm_swing.amplitude == 0.15 and p.gyro_damping.enabled
    with pytest.raises(Exception):
        p.t_ss = 1.0


@pytest.mark.parametrize('change, words', [
    (lambda w: w.pop('swing_height'), 'walking: missing swing_height'),
    (lambda w: w.update(swing_hieght=0.03), 'walking: unknown swing_hieght'),
    (lambda w: w['arm_swing'].pop('offset'), 'arm_swing: missing offset'),
    (lambda w: w.update(mpc_state='guessed'), "mpc_state: 'guessed' is not one of"),
])
def test_a_missing_or_unknown_key_names_the_file_and_the_key(change, words):
    section = copy.deepcopy(WALKING['walking'])
    change(section)
    with pytest.raises(ConfigError) as exc:
        WalkingParams.from_config(section)
    assert 'config/walking.yaml' in str(exc.value) and words in str(exc.value)


def test_the_step_limits_take_their_shape_from_the_yaml_only():
    assert StepLimits.from_config(WALKING['planner']).step_shape == 'ellipsoid'
    planner = dict(WALKING['planner'])
    del planner['step_shape']
    with pytest.raises(ConfigError, match='planner: missing step_shape'):
        StepLimits.from_config(planner)


def test_the_velocity_walking_section_is_strict_too():
    section = copy.deepcopy(WALKING['velocity_walking'])
    section['limits']['forwards'] = 0.1
    with pytest.raises(ConfigError, match='velocity_walking.limits: unknown forwards'):
        VelocityWalkParams.from_config(section, WALKING['planner'])


@pytest.mark.parametrize('value', [0, -2, 1.5, '2', True, None])
def test_a_count_of_cycles_is_a_whole_number_of_at_least_one(value):
    assert cfg.positive_count({'clock_every': 3}, 'clock_every', 'config/manager.yaml ros') == 3
    with pytest.raises(ConfigError, match=r'config/manager.yaml ros.clock_every: .* is not a whole number'):
        cfg.positive_count({'clock_every': value}, 'clock_every', 'config/manager.yaml ros')
