"""The CoM's disturbance: what the robot measures against what it was commanded, lag included.

On the OP3's compliant servos behind the bus's pipeline the measured CoM follows the commanded
one about ``lag_cycles`` cycles late (56 ms; measured: the difference's std in y drops from 4.2 mm
at no lag to 0.8 mm at 7 cycles while walking). A loop closed on the raw measurement chases that
lag (docs/design-notes.md, "Closed-loop balance"). This observer compares the measurement with
the command of ``lag_cycles`` ago instead: what is left is the disturbance (a push, the feet
rolling, the servos' give), less a slow bias (the servos' steady give under the body's weight).
Per horizontal axis (x, y); frame: odom; units: m, m/s, s.
"""
from collections import deque
from dataclasses import dataclass

import numpy as np

from op3_manager.modules.state_estimation import CoMEstimator


@dataclass(frozen=True)
class Disturbance:
    """The measured CoM's deviation from the command it follows (odom axes)."""
    position: np.ndarray   # (2,) m
    velocity: np.ndarray   # (2,) m/s
    dcm: np.ndarray        # (2,) m: position + velocity / omega


class DisturbanceObserver:
    def __init__(self, omega, dt, lag_cycles, velocity_filter, bias_time_constant):
        """``omega`` (1/s) the LIP's; ``dt`` (s) the cycle; ``velocity_filter`` in (0, 1] the
        low-pass factor of the measured CoM's cycle-to-cycle velocity; ``bias_time_constant`` (s)
        how slowly the bias follows the disturbance (0: no bias)."""
        self.omega = float(omega)
        self.dt = float(dt)
        self.lag = int(lag_cycles)
        self.velocity_filter = float(velocity_filter)
        self.bias_rate = 0.0 if bias_time_constant <= 0.0 else min(1.0, dt / float(bias_time_constant))
        self.reset()

    def reset(self):
        self.bias = np.zeros(2)
        self.offset = np.zeros(2)        # m: jumps of the measurement absorbed (a new root sole)
        # the measured CoM's filtered velocity (state_estimation's filter, without its bias)
        self._measured = CoMEstimator(self.omega, self.dt, self.velocity_filter, 0.0)
        self._commands = deque(maxlen=self.lag + 1)     # (position, velocity) as commanded

    def rebase(self, jump):
        """The measurement jumped by ``jump`` (m, (2,)) without the robot moving (the chain now
        rooted at the other sole): absorbed, so that the measured CoM stays continuous."""
        self.offset += np.asarray(jump, dtype=float)[:2]

    def update(self, measured, commanded_position, commanded_velocity):
        """This cycle's measured CoM (x, y) and the CoM the plan commands now (position, velocity);
        returns the Disturbance (zero until ``lag_cycles`` commands are known)."""
        measured, measured_velocity = self._measured.update(np.asarray(measured, dtype=float)[:2] - self.offset)
        self._commands.append((np.asarray(commanded_position, dtype=float)[:2].copy(),
                               np.asarray(commanded_velocity, dtype=float)[:2].copy()))
        if len(self._commands) <= self.lag:
            zero = np.zeros(2)
            return Disturbance(zero, zero.copy(), zero.copy())
        delayed_position, delayed_velocity = self._commands[0]
        raw = measured - delayed_position
        self.bias += self.bias_rate * (raw - self.bias)
        position = raw - self.bias
        velocity = measured_velocity - delayed_velocity
        return Disturbance(position, velocity, position + velocity / self.omega)
