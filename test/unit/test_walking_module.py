"""The walking module and the navigator on the in-memory backend (rigid joints, no physics):
refusals with their reasons, a stop that shortens the plan, progress."""
import math

import numpy as np
import pytest

from op3_manager.errors import CommandRefused
from op3_manager.framework.controller import Controller
from op3_manager.hardware.factory import build_hardware, load_hardware_config
from op3_manager.modules.navigator import NavigationGoal, NavigatorModule
from op3_manager.modules.planner import WalkGoal
from op3_manager.modules.posture import StandModule
from op3_manager.modules.velocity_walk import VelocityCommand
from op3_manager.modules.walking import WalkingModule

CYCLE = 0.008


def rig(model):
    modules = [StandModule('stand_module'), WalkingModule('walking_module'), NavigatorModule('navigator')]
    hw = build_hardware(model, load_hardware_config(), backend='memory')
    ctl = Controller(model, hw.bus, hw.units, modules, [], CYCLE)
    return hw, ctl, {m.name: m for m in modules}


def run(hw, ctl, walker, cycles, until=None):
    for _ in range(int(cycles)):
        ctl.process({})
        hw.bus.cycle(CYCLE)
        q = np.array([ctl.dxls[n].present_position for n in walker.robot.joint_names])
        walker.odometry(q)
        if until is not None and until():
            return True
    return False


def stand(hw, ctl, m):
    ctl.send_command('stand_module', 'stand')
    ctl.enable_module('stand_module')
    assert run(hw, ctl, m['walking_module'], 1000, lambda: not m['stand_module'].is_running())


def test_the_walking_module_refuses_with_its_reasons(model):
    hw, ctl, m = rig(model)
    walker = m['walking_module']
    run(hw, ctl, walker, 1)
    with pytest.raises(CommandRefused, match='not walking'):
        walker.handle_command('stop')
    with pytest.raises(CommandRefused, match='unknown walking command'):
        walker.handle_command('moonwalk')
    with pytest.raises(CommandRefused, match='beyond'):
        walker.handle_command(WalkGoal(5.0, 0.0, 0.0))
    with pytest.raises(CommandRefused, match='not finite'):
        walker.handle_command(VelocityCommand(float('nan'), 0.0, 0.0))
    assert walker.handle_command(VelocityCommand(0.0, 0.0, 0.0)) == ''   # a zero command while standing: nothing
    assert not walker.is_running()


def test_a_stop_shortens_the_plan_and_closes_the_feet(model):
    hw, ctl, m = rig(model)
    walker = m['walking_module']
    stand(hw, ctl, m)
    ok, _ = ctl.send_command('walking_module', WalkGoal(0.6, 0.0, 0.0))
    assert ok
    ctl.enable_module('walking_module')
    assert run(hw, ctl, walker, 2000, lambda: walker.plan is not None and walker.progress()[0] >= 3)
    planned = walker.progress()[1]
    ctl.send_command('walking_module', 'stop')
    assert run(hw, ctl, walker, 2000, lambda: walker.plan is None)
    done, total = walker.progress()
    assert done == total and total <= 5 < planned          # the step under way, then one closing step
    plan = walker.finished_plan
    left, right = plan.final_left, plan.final_right
    c, s = math.cos(left.yaw), math.sin(left.yaw)
    along, across = c * (right.x - left.x) + s * (right.y - left.y), -s * (right.x - left.x) + c * (right.y - left.y)
    assert abs(along) < 1e-9 and across == pytest.approx(-walker.limits.foot_spacing)


def test_the_navigator_stands_walks_reports_progress_and_refuses(model):
    hw, ctl, m = rig(model)
    walker, navigator = m['walking_module'], m['navigator']
    run(hw, ctl, walker, 1)
    ok, reason = ctl.send_command('navigator', NavigationGoal(float('nan'), 0.0, 0.0))
    assert not ok and 'not a finite pose' in reason
    ok, reason = ctl.send_command('navigator', 'dance')
    assert not ok and 'unknown navigation command' in reason
    ok, _ = ctl.send_command('navigator', NavigationGoal(0.3, 0.0, 0.0, frame='stance'))
    assert ok and navigator.status().state == 'accepted'
    assert run(hw, ctl, walker, 1000, lambda: navigator.state == 'standing')     # it sat: it stands up first
    assert run(hw, ctl, walker, 2000, lambda: navigator.state == 'walking')
    ok, reason = ctl.send_command('navigator', NavigationGoal(0.1, 0.0, 0.0))
    assert not ok and 'still running' in reason
    assert run(hw, ctl, walker, 2000, lambda: navigator.status().steps_done >= 2)
    status = navigator.status()
    assert status.steps_remaining > 0 and status.distance_left < 0.3
    ok, _ = ctl.send_command('navigator', 'cancel')
    assert ok
    assert run(hw, ctl, walker, 2000, lambda: navigator.state == 'preempted')
    assert 'cancelled' in navigator.status().reason


def test_a_velocity_command_stands_a_sitting_robot_up_then_walks_and_a_zero_stops_it(model):
    hw, ctl, m = rig(model)
    walker, stand = m['walking_module'], m['stand_module']
    run(hw, ctl, walker, 1)
    stood_up = []

    def walking():
        stood_up.append(stand.is_running())
        return walker.plan is not None and walker.progress()[0] >= 3
    for _ in range(60):      # a stream of commands at 12.5 Hz while the robot stands up (3 s) and walks
        ctl.send_command('navigator', VelocityCommand(0.1, 0.0, 0.0))
        if run(hw, ctl, walker, 10, walking):
            break
    assert any(stood_up) and walker.velocity is not None and walker.progress()[0] >= 3
    done_at_zero = walker.progress()[0]
    ctl.send_command('navigator', VelocityCommand(0.0, 0.0, 0.0))
    assert run(hw, ctl, walker, 1000, lambda: walker.plan is None)
    done, total = walker.progress()
    assert done == total and total - done_at_zero <= 2     # the step under way, then a closing step


def stop_walk_at(model, command, stop_cycle):
    """Walk by ``command`` (a WalkGoal, or a VelocityCommand repeated every 10 cycles) and stop it
    at ``stop_cycle`` after the walk starts; the walking module's unsolved MPC count at the end."""
    hw, ctl, m = rig(model)
    walker = m['walking_module']
    stand(hw, ctl, m)
    velocity = isinstance(command, VelocityCommand)
    ctl.send_command('walking_module', command)
    ctl.enable_module('walking_module')
    cycle = [0]

    def step():
        cycle[0] += 1
        if velocity and cycle[0] < stop_cycle and cycle[0] % 10 == 0:
            ctl.send_command('walking_module', command)
        if cycle[0] == stop_cycle:
            ctl.send_command('walking_module', VelocityCommand(0.0, 0.0, 0.0) if velocity else 'stop')
        return walker.plan is None and cycle[0] > stop_cycle
    assert run(hw, ctl, walker, 4000, step)
    return walker.walk.unsolved


@pytest.mark.parametrize('command, cycles', [
    (VelocityCommand(0.15, 0.0, 0.0), range(205, 225, 2)),
    (WalkGoal(1.0, 0.0, 0.0), range(151, 161, 2)),
])
def test_a_stop_at_any_instant_leaves_a_state_the_mpc_captures(model, command, cycles):
    """The instants of a stride where coarser ZMP blocks (1 then 5s; 1, 1, 2, 3, 4, 5) left a
    state no blocked ZMP could capture (the MPC's own state, on the in-memory backend)."""
    assert [stop_walk_at(model, command, k) for k in cycles] == [0] * len(cycles)


def test_a_quiet_hold_lowers_the_legs_d_while_calm_and_restores_it_on_a_disturbance():
    """QuietHold (posture.py) on synthetic gyro readings: calm -> the quiet D; one reading over
    the threshold -> the configured gains for disturbed_time, counted from the last such
    reading; then quiet again; a restart is calm."""
    from op3_manager.modules.posture import QuietHold
    legs = {'p': 1600, 'i': 0, 'd': 3000}
    hold = QuietHold(legs, 0.008, d=2000, gyro_threshold=0.3, disturbed_time=0.04)

    def gyro(x, y=0.0, z=0.0):
        return {'gyro_x': x, 'gyro_y': y, 'gyro_z': z}
    assert hold.gains(gyro(0.1, 0.1, 0.1)) == {'p': 1600, 'i': 0, 'd': 2000}      # norm 0.17: calm
    assert hold.gains(gyro(0.2, 0.2, 0.2)) == legs                                # norm 0.35: disturbed
    assert all(hold.gains(gyro(0.0)) == legs for _ in range(4))                  # 5 cycles of 0.04 s in all
    assert hold.gains(gyro(0.0)) == {'p': 1600, 'i': 0, 'd': 2000}
    hold.gains(gyro(-0.5))
    hold.restart()
    assert hold.gains(gyro(0.0))['d'] == 2000
    assert hold.gains({}) == legs                 # no IMU: the configured gains


def test_the_walk_asks_its_own_leg_gains_over_the_legs_and_the_stand_keeps_the_legs(model):
    """``servo_gains.walking`` over ``servo_gains.legs`` for the walking module's leg servos; the
    stand module's hold asks ``legs`` once disturbed (its quiet D while calm)."""
    hw, ctl, m = rig(model)
    gains = {'legs': {'p': 1600, 'i': 0, 'd': 3000}, 'walking': {'d': 2000}}
    walker = WalkingModule('walking_module', overrides={'servo_gains': gains})
    walker.initialize(CYCLE * 1000, model)
    for name in model.leg_joints:
        state = walker.result[name]
        assert (state.position_p_gain, state.position_i_gain, state.position_d_gain) == (1600, 0, 2000), name
    stand_module = m['stand_module']
    assert stand_module.servo_gains['legs']['d'] == 3000
