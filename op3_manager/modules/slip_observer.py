"""Where the support sole really is when it slides: a Kalman filter on the IMU and the leg chain.

Leg odometry places each sole through the leg chain from the sole on the ground, which it
takes to be fixed. A push that tips the robot onto a sole's edge, or a foot that lands carrying
the body's sideways speed, slides that sole over the floor by a centimetre or two; the chain
cannot see it, and the walk ends that far from where odometry has it. The IMU can: its
accelerometer, turned into odom axes by its orientation, tells how the torso moved, and the
chain how far the torso is from the sole.

Per horizontal axis of odom (x and y, the same model for both) the state is the IMU's position
p, its velocity v, the support sole's position f and its sliding speed s:

* prediction, each cycle: p += v dt + a dt^2 / 2, v += a dt, with a the accelerometer's
  specific force in odom axes (gravity is vertical: the horizontal axes need no correction,
  but a tilt the IMU gets wrong leaks gravity into them); f += s dt; s decays (a sole comes to
  rest: a first-order process of time constant ``slip_time`` and standard deviation
  ``slip_speed``), so that a sole slides for a moment but does not drift with the torso. A sole
  slides only for ``window`` s after the walk saw a push (``allow``: the step adaptation moved a
  landing, a swing sole came down early, or the IMU tilted beyond ``tilt_trigger_deg``, which an
  undisturbed walk stays under: 2.8 deg at most); otherwise it is at rest, and the filter is leg
  odometry with the IMU's velocity (the accelerometer and the chain agree to about 0.002 m/s^2
  on average while walking, which a sole free to slide at any time would integrate into drift);
* measurement, each cycle: z = p - f, the IMU less the sole from the measured joints, in odom
  axes by the IMU's orientation;
* a change of the support sole (a landing carried to the next single support): within the
  window f becomes the new sole measured from p through the chain, at rest; outside it the new
  sole is where leg odometry placed it at its landing (the filter then changes nothing that
  odometry measures without it).

Noise (config/walking.yaml ``slip_observer``): ``acc_noise`` (m/s^2 a cycle, the accelerometer
and its tilt's leak of gravity), ``slip_speed`` (m/s) and ``slip_time`` (s), ``chain_noise``
(m: the leg chain's error against the sole). Units: m, m/s, s.
"""
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SlipObserverParams:
    enabled: bool
    acc_noise: float       # m/s^2, standard deviation of the acceleration each cycle
    slip_speed: float      # m/s, standard deviation of a sole's sliding speed
    slip_time: float       # s, time constant of a slide's end
    chain_noise: float     # m, standard deviation of the leg chain's IMU-to-sole vector
    window: float          # s after a push during which a sole may slide
    tilt_trigger_deg: float  # a torso tilted this far (IMU) is a push too


class SlipObserver:
    """The support sole's (x, y) in odom from the IMU's acceleration and the leg chain."""

    def __init__(self, params: SlipObserverParams, dt: float):
        dt = float(dt)
        decay = float(np.exp(-dt / float(params.slip_time)))
        self.transition = np.array([[1.0, dt, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, dt],
                                    [0.0, 0.0, 0.0, decay]])
        self.input = np.array([0.5 * dt * dt, dt, 0.0, 0.0])
        self.process = float(params.acc_noise) ** 2 * np.outer(self.input, self.input)
        self.slip_var = float(params.slip_speed) ** 2
        self.slide_process = self.slip_var * (1.0 - decay * decay)
        self.window_cycles = int(round(float(params.window) / dt))
        self.open_cycles = 0       # cycles left in which a sole may slide
        self.tilt_trigger = float(np.cos(np.radians(float(params.tilt_trigger_deg))))   # of the torso's z
        self.chain_var = float(params.chain_noise) ** 2
        self.measure = np.array([1.0, 0.0, -1.0, 0.0])     # z = p - f
        self.state = None          # (4, 2): rows p, v, f, s; columns x, y (odom)
        self.covariance = None     # (4, 4), the same for both axes
        self.side = None           # the support sole's side

    def allow(self):
        """A push was seen: a sole may slide for the next ``window`` s."""
        self.open_cycles = self.window_cycles

    def start(self, side, sole_xy, imu_from_sole_xy):
        """A walk starts, the robot at rest: the sole ``side`` at ``sole_xy`` (odom, m), the IMU
        ``imu_from_sole_xy`` from it (the chain, odom axes)."""
        self._place(side, sole_xy, imu_from_sole_xy, np.zeros(2), 0.0)
        self.open_cycles = 0

    def restart(self):
        """A new walk: the filter starts again (``start``) at its first cycle."""
        self.side = None

    def watch_tilt(self, torso_z_up):
        """A push seen by the IMU: the vertical component of the torso's z axis (odom) below
        that of ``tilt_trigger_deg`` opens the window."""
        if torso_z_up < self.tilt_trigger:
            self.allow()

    def step(self, acceleration_xy, imu_from_sole_xy):
        """One cycle: the horizontal acceleration (odom axes, m/s^2) and the chain's IMU less
        sole (odom axes, m). Returns the sole's (x, y) estimate."""
        a = self.transition
        x = a @ self.state + np.outer(self.input, np.asarray(acceleration_xy, dtype=float))
        cov = a @ self.covariance @ a.T + self.process
        if self.open_cycles > 0:
            self.open_cycles -= 1
            cov[3, 3] += self.slide_process
        h = self.measure
        innovation = np.asarray(imu_from_sole_xy, dtype=float) - h @ x
        ph = cov @ h
        gain = ph / (h @ ph + self.chain_var)
        self.state = x + np.outer(gain, innovation)
        cov = cov - np.outer(gain, ph)
        self.covariance = 0.5 * (cov + cov.T)
        return self.state[2].copy()

    def switch(self, side, imu_from_sole_xy):
        """The support passes to the sole ``side``, the IMU ``imu_from_sole_xy`` from it (the
        chain, odom axes): that sole is placed from the IMU's estimate, at rest. Returns its
        (x, y)."""
        x, cov = self.state.copy(), self.covariance.copy()
        x[2] = x[0] - np.asarray(imu_from_sole_xy, dtype=float)
        x[3] = 0.0
        cov[2, :] = cov[0, :]
        cov[:, 2] = cov[:, 0]
        cov[2, 2] = cov[0, 0] + self.chain_var
        cov[3, :] = cov[:, 3] = 0.0
        cov[3, 3] = self.slip_var
        self.state, self.covariance, self.side = x, cov, side
        return self.state[2].copy()

    def sliding(self):
        """Whether a sole may slide now (the window after a push is open)."""
        return self.open_cycles > 0

    def rebase(self, side, sole_xy, imu_from_sole_xy):
        """The support passes to the sole ``side`` at ``sole_xy`` (odom, m: where leg odometry
        placed it at its landing), the IMU ``imu_from_sole_xy`` from it: the positions start
        again from the chain, the velocity is kept."""
        self._place(side, sole_xy, imu_from_sole_xy, self.state[1].copy(), self.covariance[1, 1])

    def _place(self, side, sole_xy, imu_from_sole_xy, velocity, velocity_var):
        """The sole ``side`` at ``sole_xy``, at rest; the IMU the chain's ``imu_from_sole_xy``
        from it (to the chain's accuracy) with ``velocity`` (m/s, its variance ``velocity_var``)."""
        sole = np.asarray(sole_xy, dtype=float)
        self.state = np.array([sole + np.asarray(imu_from_sole_xy, dtype=float), velocity, sole, np.zeros(2)])
        self.covariance = np.zeros((4, 4))
        self.covariance[0, 0] = self.chain_var
        self.covariance[1, 1] = velocity_var
        self.side = side
