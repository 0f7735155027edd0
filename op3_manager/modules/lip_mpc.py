"""IS-MPC on the linear inverted pendulum, one axis at a time (Scianca et al., T-RO 2020).

LIP: x'' = eta^2 (x - z), eta^2 = g / h, the ZMP z held constant over each sample delta.
Decision variables: the N ZMP samples Z of the horizon. Cost: ||Z - Z_ref||^2 + beta ||dZ||^2
(dZ the sample-to-sample differences, the first taken from the last applied ZMP). Constraints:
z_min <= Z <= z_max (the support polygon's box along this axis) and the stability
(boundedness) equality: the divergent component x_u = x + x'/eta at the end of the horizon
equals what the reference ZMP beyond the horizon would keep bounded (the anticipative tail),
  x_u(N) = sum_i (1 - e^(-eta delta)) e^(-eta delta i) z_ref(N + i),
which is the exact zero-order-hold form of eta delta sum_i e^(-eta delta i) z_ref(N + i).
One proxsuite dense QP per axis, built once and warm-started every cycle.
Units: metres, seconds.
"""
import numpy as np
import proxsuite


class LipModel:
    """Exact one-sample transition of the LIP with a zero-order-hold ZMP."""

    def __init__(self, height, gravity, delta):
        self.eta = float(np.sqrt(gravity / height))
        self.delta = float(delta)
        ch, sh = np.cosh(self.eta * delta), np.sinh(self.eta * delta)
        self.a = np.array([[ch, sh / self.eta], [self.eta * sh, ch]])
        self.b = np.array([1.0 - ch, -self.eta * sh])

    def step(self, state, zmp):
        """(x, xdot) one sample later under ZMP z."""
        return self.a @ state + self.b * zmp

    def divergent(self, state):
        return state[0] + state[1] / self.eta


class AxisMpc:
    """The QP of one axis. ``solve(state, last_zmp, z_ref, z_min, z_max, tail)`` returns Z."""

    def __init__(self, lip, horizon, beta, solver_eps=1e-9, max_iter=200, max_iter_inner=50):
        self.lip = lip
        self.n = int(horizon)
        n = self.n
        decay = np.exp(-lip.eta * lip.delta)
        # x_u(N) = e^{eta delta N} x_u(0) - (e^{eta delta} - 1) sum_j e^{eta delta (N-1-j)} z_j; divided by
        # e^{eta delta N} for conditioning: sum_j (1 - decay) decay^j z_j = x_u(0) - decay^N x_u(N)
        self.stability_row = (1.0 - decay) * decay ** np.arange(n)
        self.decay_n = decay ** n
        diff = np.eye(n) - np.eye(n, k=-1)
        self.beta = float(beta)
        self.hessian = 2.0 * (np.eye(n) + self.beta * diff.T @ diff)
        self.qp = proxsuite.proxqp.dense.QP(n, 1, n)
        self.qp.settings.eps_abs = solver_eps
        self.qp.settings.eps_rel = 0.0
        self.qp.settings.verbose = False
        # a real-time bound: an infeasible problem (a state the box cannot capture) must not
        # run for seconds; its best iterate is used and the status says so
        self.qp.settings.max_iter = int(max_iter)
        self.qp.settings.max_iter_in = int(max_iter_inner)
        self.qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        self._initialised = False
        self.last_solution = None

    def problem(self, state, last_zmp, z_ref, z_min, z_max, tail):
        """The QP's vectors: g, (A, b) of the stability constraint, box (l, u)."""
        g = -2.0 * np.asarray(z_ref, dtype=float)
        g[0] -= 2.0 * self.beta * last_zmp
        b = np.array([self.lip.divergent(state) - self.decay_n * tail])
        return g, self.stability_row[None, :], b, np.asarray(z_min, dtype=float), np.asarray(z_max, dtype=float)

    def solve(self, state, last_zmp, z_ref, z_min, z_max, tail):
        g, a, b, lo, hi = self.problem(state, last_zmp, z_ref, z_min, z_max, tail)
        if not self._initialised:
            self.qp.init(self.hessian, g, a, b, np.eye(self.n), lo, hi)
            self._initialised = True
        else:
            self.qp.update(g=g, b=b, l=lo, u=hi)
        self.qp.solve()
        self.last_solution = np.array(self.qp.results.x)
        self.status = self.qp.results.info.status
        self.solved = self.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
        return self.last_solution

    def close(self):
        """Drop the solver and the last status (both compiled objects): a QP still referenced
        when the interpreter ends is reported as a leak by its bindings."""
        self.qp = None
        self.status = None
        self._initialised = False

    def stability_residual(self, state, tail, zmp):
        """|x_u(N) - tail| (scaled as the constraint) for a ZMP sequence."""
        return abs(float(self.stability_row @ zmp) - (self.lip.divergent(state) - self.decay_n * tail))


def anticipative_tail(z_ref_beyond, decay):
    """sum_i (1 - decay) decay^i z_ref(N + i) over the samples given, the last one held forever."""
    z = np.asarray(z_ref_beyond, dtype=float)
    weights = (1.0 - decay) * decay ** np.arange(len(z))
    return float(weights @ z + decay ** len(z) * z[-1])
