"""IS-MPC on the linear inverted pendulum, both axes (Scianca et al., T-RO 2020).

LIP: x'' = eta^2 (x - z), eta^2 = g / h, the ZMP z held constant over each control cycle delta.
Over the horizon of N cycles the ZMP is held constant over blocks of cycles (move blocking): the
first block is the cycle about to be applied, the next ones grow (the configured sizes, the last
repeated, the final block what is left), so N = 100 cycles (0.8 s) with sizes 1, 1, 1, 1, 2, 3,
4, 5 take 25 ZMP values per axis instead of 100 (four single cycles, 2, 3, 4, sixteen blocks of
5 and the 2 cycles left). The near blocks are short because the coming ZMP is what captures the
state: with coarser near blocks (1 then 5s; 1, 1, 2, 3, 4, 5), stopping a walk at some instants
left a state no blocked ZMP could capture (0.5 mm beyond the box) where the unblocked problem
still could (docs/design-notes.md).
The problem is the cycle-grid IS-MPC restricted to such ZMP sequences Z = B u, u the block values:
cost ||Z - Z_ref||^2 + beta ||dZ||^2 (dZ the cycle-to-cycle differences, the first taken from the
last applied ZMP), so B' H B and B' g; every cycle of a block inside its box, so the block's box is
the intersection of its cycles' boxes; the stability (boundedness) equality on the divergent
component x_u = x + x'/eta at the end of the horizon,
  x_u(N) = sum_i (1 - e^(-eta delta)) e^(-eta delta i) z_ref(N + i)   (the anticipative tail),
its row summed over each block. The two axes share H and A (box_qp.BoxEqualityQp solves them
together, exactly, by a primal-dual active set); a problem it does not settle goes to proxsuite
(warm-started, bounded iterations), and a state the box cannot capture (proxsuite: not solved) to
the box QP with the stability equality as a penalty, reported unsolved. A walk's references
are made once per plan (``references``: the blocks' sums and boxes of every start cycle as one
table, BlockedReferences), so that a cycle's problem is one gather and the state's two terms.
Units: metres, seconds.
"""
import numpy as np
import proxsuite

from op3_manager.modules.box_qp import BoxEqualityQp
from op3_manager.modules.lip_mpc_kernel import DECAY_N, ETA, RATE, cycle_kernel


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


def dense_qp(variables, equalities, eps, max_iter=None, max_iter_inner=None):
    """A proxsuite dense QP with a box on every variable, solved to ``eps`` (absolute), warm-started
    from its last result, within the given iteration bounds (None: proxsuite's own)."""
    qp = proxsuite.proxqp.dense.QP(variables, equalities, variables)
    settings = qp.settings
    settings.eps_abs = eps
    settings.eps_rel = 0.0
    settings.verbose = False
    if max_iter is not None:
        settings.max_iter = int(max_iter)
    if max_iter_inner is not None:
        settings.max_iter_in = int(max_iter_inner)
    settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
    return qp


def horizon_blocks(horizon, sizes):
    """The cycles of each ZMP block over ``horizon`` cycles: ``sizes`` in turn, the last one
    repeated, the final block what is left (the first size must be 1: the coming cycle)."""
    sizes = [int(size) for size in sizes]
    if not sizes or sizes[0] != 1 or min(sizes) < 1:
        raise ValueError('ZMP block sizes must start with 1 and be positive: %r' % (sizes,))
    blocks, i = [], 0
    while sum(blocks) < horizon:
        blocks.append(min(sizes[min(i, len(sizes) - 1)], horizon - sum(blocks)))
        i += 1
    return blocks


class LipMpc:
    """The IS-MPC of both axes with a blocked ZMP. ``solve(states, last_zmp, z_ref, half, tails)``
    (or ``solve_at(references, k, states, last_zmp)``) returns the block values u (2, blocks) (x
    then y; u[:, 0] is the ZMP of the coming cycle)."""

    def __init__(self, lip, horizon, block_sizes, beta, max_iter=200, max_iter_inner=50, solver_eps=1e-9):
        self.lip = lip
        self.n = int(horizon)
        self.sizes = horizon_blocks(self.n, block_sizes)
        self.blocks = len(self.sizes)
        self.starts = np.cumsum([0] + self.sizes[:-1])
        n, nb = self.n, self.blocks
        blocking = np.zeros((n, nb))
        for j, (start, size) in enumerate(zip(self.starts, self.sizes)):
            blocking[start:start + size, j] = 1.0
        self.blocking = blocking
        self.decay = decay = float(np.exp(-lip.eta * lip.delta))   # e^(-eta delta): the tails' discount
        # x_u(N) = e^{eta delta N} x_u(0) - (e^{eta delta} - 1) sum_j e^{eta delta (N-1-j)} z_j; divided by
        # e^{eta delta N} for conditioning: sum_j (1 - decay) decay^j z_j = x_u(0) - decay^N x_u(N)
        self.stability_row = ((1.0 - decay) * decay ** np.arange(n)) @ blocking
        self.decay_n = decay ** n
        diff = np.eye(n) - np.eye(n, k=-1)
        self.beta = float(beta)
        self.hessian = blocking.T @ (2.0 * (np.eye(n) + self.beta * diff.T @ diff)) @ blocking
        self.active_set = BoxEqualityQp(self.hessian, self.stability_row[None, :], copies=2)
        # a real-time bound on both: an infeasible problem (a state the box cannot capture) must
        # not run for seconds
        self._qp_settings = (solver_eps, max_iter, max_iter_inner)
        # a state the box cannot capture: the stability equality as a penalty of this weight
        # (per m^2 of x_u's miss, against the cost's O(1e3) per m^2 of ZMP), so that the ZMP
        # applied stays in its box and misses the stability constraint the least
        self.soft_weight = 1e7
        self._constants = np.zeros(3)
        self._constants[RATE], self._constants[DECAY_N], self._constants[ETA] = 2.0 * self.beta, self.decay_n, lip.eta
        self._row = np.empty((2, 5 * nb + 1))     # a cycle's packed data, then its scaled bounds
        self._start_afresh()

    def _start_afresh(self):
        """New fallback QPs (proxsuite, warm-started from nothing), no fallback counted."""
        self.fallback = dense_qp(2 * self.blocks, 2, *self._qp_settings)
        self.soft = dense_qp(2 * self.blocks, 0, *self._qp_settings)
        self._fallback_ready = self._soft_ready = False
        self.solved, self.status, self.fallbacks = True, 'solved', 0

    def references(self, samples, half, tails):
        """A sampled plan (box centres and half sizes (K, 2) on the cycle grid from its first
        cycle, tails (K, 2)) as ``solve_at`` reads it (BlockedReferences)."""
        return BlockedReferences(self, samples, half, tails)

    def _finish(self, data, states, last_zmp, tails):
        """Adds to a start cycle's packed data (2, 3 blocks + 1) what depends on the state: the
        last ZMP's rate term and the stability row's right-hand side."""
        rate, nb, decay_n = 2.0 * self.beta, self.blocks, self.decay_n
        for axis in range(2):   # scalars: two values an axis cost less than array operations
            data[axis, 0] -= rate * last_zmp[axis]
            data[axis, nb] = self.lip.divergent(states[axis]) - decay_n * tails[axis]
        return data

    def problem(self, states, last_zmp, z_ref, half, tails):
        """The blocked QP's data, per axis (rows x, y): g (2, blocks), b (2, 1), box (lo, hi)
        (2, blocks). ``z_ref``, ``half`` (N, 2): the cycles' box centres and half sizes;
        ``states``: (x, xdot) per axis; ``tails`` (2,): the anticipative tails at N."""
        nb = self.blocks
        data, _ = self._packed_problem(states, last_zmp, z_ref, half, tails)
        return data[:, :nb], data[:, nb:nb + 1], data[:, nb + 1:2 * nb + 1], data[:, 2 * nb + 1:]

    def _packed_problem(self, states, last_zmp, z_ref, half, tails):
        """``problem``'s data packed as box_qp's ``pack`` (2, 3 blocks + 1), and its bounds times
        the penalty (2, 2 blocks)."""
        data, scaled = BlockedReferences(self, z_ref, half, None).data(0)
        return self._finish(data, states, last_zmp, tails), scaled

    def _stability_rhs(self, states, tails):
        """Per axis, the stability row's right-hand side x_u(0) - decay^N tail (2,)."""
        return np.array([self.lip.divergent(states[axis]) - self.decay_n * tails[axis] for axis in range(2)])

    def solve(self, states, last_zmp, z_ref, half, tails):
        """The block values u (2, blocks) of the problem at ``z_ref``, ``half`` (N, 2) (for a
        whole walk, ``references`` once and ``solve_at`` each cycle cost less)."""
        return self._solve_packed(*self._packed_problem(states, last_zmp, z_ref, half, tails))

    def solve_at(self, references, k, states, last_zmp):
        """``solve`` at start cycle ``k`` of ``references`` (BlockedReferences): gathered and solved
        in one compiled call (lip_mpc_kernel.py)."""
        k = int(k)
        arguments = (references.table, references.index, k, states[0], states[1], last_zmp, references.tails,
                     k + self.n, self._constants, self._row)
        u = self.active_set.solve_by(cycle_kernel, *arguments)
        if u is None:   # once more from no bound held (a warm start far from this problem can cycle)
            u = self.active_set.solve_by(cycle_kernel, *arguments)
        return self._settled(u, self._row[:, :references.width])

    def _solve_packed(self, data, scaled=None):
        u = self.active_set.solve_packed(data, scaled)
        if u is None:   # once more from no bound held (a warm start far from this problem can cycle)
            u = self.active_set.solve_packed(data, scaled)
        return self._settled(u, data)

    def _settled(self, u, data):
        """u when the active set settled; otherwise the fallbacks' answer to ``data`` (packed)."""
        if u is not None:
            self.solved, self.status = True, 'solved'
            return u
        self.fallbacks += 1
        nb = self.blocks
        g, b, lo, hi = data[:, :nb], data[:, nb:nb + 1], data[:, nb + 1:2 * nb + 1], data[:, 2 * nb + 1:]
        if not self._fallback_ready:
            hessian = np.kron(np.eye(2), self.hessian)
            equality = np.kron(np.eye(2), self.stability_row[None, :])
            self.fallback.init(hessian, g.ravel(), equality, b.ravel(), np.eye(2 * nb), lo.ravel(), hi.ravel())
            self._fallback_ready = True
        else:
            self.fallback.update(g=g.ravel(), b=b.ravel(), l=lo.ravel(), u=hi.ravel())
        self.fallback.solve()
        u = np.array(self.fallback.results.x).reshape(2, nb)
        status = self.fallback.results.info.status
        self.solved = status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
        self.status = str(status).rsplit('.', 1)[-1]
        if not self.solved:
            u = self._soft_solve(g, b, lo, hi)
            self.status += ', the stability constraint relaxed'
        self.active_set.restart(u)
        return u

    def _soft_solve(self, g, b, lo, hi):
        """The box QP with the stability equality as a penalty: the ZMP inside its box that
        misses the equality the least (an uncapturable state's best answer)."""
        row, w = self.stability_row, self.soft_weight
        hessian = np.kron(np.eye(2), self.hessian + w * np.outer(row, row))
        g_soft = (g - w * b * row[None, :]).ravel()
        if not self._soft_ready:
            self.soft.init(hessian, g_soft, None, None, np.eye(2 * self.blocks), lo.ravel(), hi.ravel())
            self._soft_ready = True
        else:
            self.soft.update(g=g_soft, l=lo.ravel(), u=hi.ravel())
        self.soft.solve()
        return np.clip(np.array(self.soft.results.x).reshape(2, self.blocks), lo, hi)

    def warm_up(self, walks):
        """Solve whole walks (each (cycles, ZMP box centres (cycles + N, 2), half sizes, tails),
        from rest, the MPC's own prediction as its state) so that the working sets they meet are
        kept: the active set's map of a working set depends on that set alone (box_qp.py), so a
        walk afterwards gets the same solutions, to the bit, without computing those maps then.
        Then the solver starts afresh: no bound held, new fallback QPs, no fallback counted."""
        for cycles, samples, half, tails in walks:
            states, last = [np.zeros(2), np.zeros(2)], np.zeros(2)
            references = self.references(samples, half, tails)
            for k in range(cycles):
                u = self.solve_at(references, k, states, last)
                states = [self.lip.step(states[axis], u[axis, 0]) for axis in range(2)]
                last = u[:, 0].copy()
        self.active_set.restart()
        self._start_afresh()

    def zmp_sequence(self, u):
        """The cycle-grid ZMP (N, 2) of block values u (2, blocks)."""
        return self.blocking @ u.T

    def stability_residual(self, states, tails, u):
        """|x_u(N) - tail| per axis (scaled as the constraint) of block values u (2, blocks)."""
        return np.abs(u @ self.stability_row - self._stability_rhs(states, tails))

    def close(self):
        """Drop the fallback solver (a compiled object): a QP still referenced when the interpreter
        ends is reported as a leak by its bindings."""
        self.fallback = self.soft = None
        self._fallback_ready = self._soft_ready = False


class BlockedReferences:
    """A sampled plan's ZMP references as the MPC reads them each cycle: the box centres and half
    sizes (K, 2) on the cycle grid, the anticipative tails (K, 2), and a table from which one
    gather gives any start cycle's blocked QP data.

    For every cycle p and every block size L of the horizon, the table holds the window of the
    L cycles from p: -2 x the sum of their centres (numpy's reduceat order: the first cycle + the
    rest summed in order, so that every bit is as block by block), the intersection of their
    boxes (lo, hi; the reference leaving a block's first boxes before it ends: the span between)
    and both bounds times the active set's penalty. A block of size L starting s cycles into the
    horizon of start cycle k is the window (L, k + s). Made once per plan (58 us for 200 cycles,
    93 us for 1033, 278 us for 4400); per cycle, one gather of 2 x (3 blocks + 1 + 2 blocks) values.
    Frame: the MPC's (odom); units: m."""

    QUANTITIES = 5          # the sum term of g, lo, hi, penalty x lo, penalty x hi

    def __init__(self, mpc, samples, half, tails):
        self.samples, self.tails = samples, tails
        sizes = np.asarray(mpc.sizes)
        longest, span, nb = int(sizes.max()), len(samples), mpc.blocks
        table = np.zeros((2, self.QUANTITIES, longest, span))
        sums, lo, hi = table[:, 0], table[:, 1], table[:, 2]       # (2, longest, span) each
        centres = samples.T
        sums[:, 0] = centres
        np.subtract(centres, half.T, out=lo[:, 0])
        np.add(centres, half.T, out=hi[:, 0])
        rest = None
        for size in range(2, longest + 1):
            starts, later = span - size + 1, slice(size - 1, span)
            rest = centres[:, later] if rest is None else rest[:, :starts] + centres[:, later]
            np.add(centres[:, :starts], rest, out=sums[:, size - 1, :starts])
            np.maximum(lo[:, size - 2, :starts], lo[:, 0, later], out=lo[:, size - 1, :starts])
            np.minimum(hi[:, size - 2, :starts], hi[:, 0, later], out=hi[:, size - 1, :starts])
        sums *= -2.0
        low, high = np.minimum(lo, hi), np.maximum(lo, hi)
        lo[:], hi[:] = low, high
        np.multiply(lo, mpc.active_set.penalty, out=table[:, 3])
        np.multiply(hi, mpc.active_set.penalty, out=table[:, 4])
        self.table = table.ravel()
        # the packed row of start cycle 0: per axis (g, b, lo, hi, penalty lo, penalty hi), b a
        # placeholder (its value is the state's); start cycle k is k further in the table
        window = (sizes - 1) * span + np.asarray(mpc.starts)
        quantity = longest * span
        axis = (np.arange(2) * self.QUANTITIES * quantity)[:, None]
        row = np.concatenate([window, [0], quantity + window, 2 * quantity + window,
                              3 * quantity + window, 4 * quantity + window])
        self.index = axis + row[None, :]
        self.width = 3 * nb + 1

    def data(self, k):
        """Start cycle k's packed data (2, 3 blocks + 1) and its bounds times the penalty
        (2, 2 blocks), two views of one fresh array."""
        row = np.take(self.table, self.index + k)
        return row[:, :self.width], row[:, self.width:]


def anticipative_tail(z_ref_beyond, decay):
    """sum_i (1 - decay) decay^i z_ref(N + i) over the samples given, the last one held forever."""
    z = np.asarray(z_ref_beyond, dtype=float)
    weights = (1.0 - decay) * decay ** np.arange(len(z))
    return float(weights @ z + decay ** len(z) * z[-1])
