"""The slip observer (the support sole from the IMU's acceleration and the leg chain) on
synthetic data: a torso swaying over a sole at rest, a sole sliding after a push, a change of
support."""
import math

import numpy as np
import pytest

from op3_manager.modules.slip_observer import SlipObserver, SlipObserverParams

DT = 0.008
PARAMS = SlipObserverParams(enabled=True, acc_noise=0.05, slip_speed=0.05, slip_time=0.1, chain_noise=0.002,
                            window=0.8, tilt_trigger_deg=4.0)


def _sway(t):
    """The IMU's (x, y) over the sole (m), from rest: a 1.5 Hz sideways sway of 2 cm and a
    0.75 Hz forward one of 1 cm."""
    w = 2.0 * math.pi * 1.5
    return np.array([0.01 + 0.005 * (1.0 - math.cos(0.5 * w * t)), 0.01 * (1.0 - math.cos(w * t))])


def _slide(t, start=0.5, length=0.3, distance=(0.0, -0.015)):
    """A sole's displacement (m) sliding ``distance`` from ``start`` for ``length`` s (smooth:
    zero speed at both ends)."""
    s = min(max((t - start) / length, 0.0), 1.0)
    return np.asarray(distance) * (3 * s * s - 2 * s ** 3)


def _run(observer, seconds, slide=None, allow_at=None):
    """Feed the observer the IMU over a sole (that slides, with ``slide``) for ``seconds``: the
    acceleration the IMU sees (the sway's plus the slide's, which carries the torso), the chain's
    IMU-from-sole (the sway's alone). Returns the (true sole, estimate) over time."""
    sole0 = np.array([0.3, -0.1])
    observer.start('left', sole0, _sway(0.0))
    out = []
    for k in range(1, int(round(seconds / DT)) + 1):
        t = k * DT
        if allow_at is not None and abs(t - allow_at) < 0.5 * DT:
            observer.allow()
        relative = _sway(t)
        moved = _slide(t) if slide else np.zeros(2)
        # the accelerometer averages the cycle: the exact velocity change over it
        acc = (_velocity(t, slide) - _velocity(t - DT, slide)) / DT
        estimate = observer.step(acc, relative)
        out.append((sole0 + moved, estimate))
    return out


def _velocity(t, slide, h=1e-6):
    def position(u):
        return _sway(u) + (_slide(u) if slide else 0.0)
    return (position(t + h) - position(t - h)) / (2 * h)


def test_a_sole_at_rest_stays_where_it_is_while_the_torso_sways():
    for allow_at in (None, 0.2):
        trace = _run(SlipObserver(PARAMS, DT), 3.0, allow_at=allow_at)
        errors = [np.linalg.norm(estimate - truth) for truth, estimate in trace]
        assert max(errors) < 1e-4


def test_a_slide_after_a_push_is_followed():
    trace = _run(SlipObserver(PARAMS, DT), 1.5, slide=True, allow_at=0.45)
    truth, estimate = trace[-1]
    start = trace[0][0]
    assert np.linalg.norm(truth - start) == pytest.approx(0.015)
    assert np.linalg.norm(estimate - truth) < 0.001       # the 15 mm are seen


def test_without_a_push_a_sole_is_taken_to_be_at_rest():
    trace = _run(SlipObserver(PARAMS, DT), 1.5, slide=True)
    truth, estimate = trace[-1]
    start = trace[0][0]
    assert np.linalg.norm(estimate - start) < 0.003       # the slide is not believed
    assert np.linalg.norm(estimate - truth) > 0.012


def test_a_new_support_sole_is_placed_from_the_imu_at_rest():
    observer = SlipObserver(PARAMS, DT)
    observer.start('left', [0.0, 0.05], [0.01, -0.04])
    for _ in range(20):
        observer.step([0.0, 0.0], [0.01, -0.04])
    imu = observer.state[0].copy()
    placed = observer.switch('right', [-0.02, 0.035])
    assert placed == pytest.approx(imu - np.array([-0.02, 0.035]))
    assert observer.side == 'right'
    assert observer.state[3] == pytest.approx([0.0, 0.0])
    for _ in range(50):                                    # and stays there
        placed = observer.step([0.0, 0.0], [-0.02, 0.035])
    assert placed == pytest.approx(imu - np.array([-0.02, 0.035]), abs=1e-6)


def test_outside_a_slide_a_new_support_sole_starts_from_its_landing():
    observer = SlipObserver(PARAMS, DT)
    observer.start('left', [0.0, 0.05], [0.01, -0.04])
    for k in range(1, 30):                                 # the torso moving at 0.1 m/s forward
        observer.step([0.0, 0.0], [0.01 + 0.1 * k * DT, -0.04])
    velocity = observer.state[1].copy()
    observer.rebase('right', [0.06, -0.045], [-0.02, 0.045])
    assert observer.state[2] == pytest.approx([0.06, -0.045])
    assert observer.state[0] == pytest.approx([0.04, 0.0])
    assert observer.state[1] == pytest.approx(velocity)
    assert not observer.sliding()
