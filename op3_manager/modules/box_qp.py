"""A small convex QP with a constant Hessian, a few equalities and a box, solved by a primal-dual
active set (Hintermueller, Ito, Kunisch, SIAM J. Optim. 2003) on the Hessian's inverse:

    min 1/2 u' H u + g' u   s.t.   A u = b,   lo <= u <= hi

H (n x n, positive definite) and A (m x n) are fixed when the solver is made; g, b, lo, hi change
every solve. For a working set W of variables held at a bound d_W, the KKT system reduces, with
u0 = -H^-1 g, to the (m + |W|) system

    [ A H^-1 A'     (H^-1 A')_W' ] [nu]   [ A u0 - b  ]
    [ (H^-1 A')_W   (H^-1)_WW    ] [mu] = [ u0_W - d_W ],   u = u0 - H^-1 A' nu - (H^-1)_:W mu,

so u and the bounds' multipliers mu are one linear map of (g, b, d_W) that depends on W alone:
it is made the first time W is met and kept (a walk visits a few hundred working sets), stacked
with the map of v = mu + c u so that one product gives both. mu_i is the multiplier of a bound:
>= 0 at an upper bound, <= 0 at a lower one. The next working set is
{ i : mu_i + c (u_i - hi_i) > 0 } at the upper bounds and { i : mu_i + c (u_i - lo_i) < 0 } at the
lower ones, and a solve ends when the set repeats: then u is the exact minimiser. A solve starts
from the set that followed the last solve's set the last time that set was met (or that set
itself): a receding-horizon problem changes little from one solve to the next, and a walk meets
its sets in the same order step after step (along the seed's walk after the start-up walks, 55 %
of the solves settle at once, against 44 % starting from the last set and the rule applied to
the last solution and the new bounds). After a restart the first set is that rule's. When the
sets cycle or a working set makes the system singular (a box that cannot meet the equalities),
``solve`` returns None and the caller falls back on a general solver.

Several independent copies of one structure (the IS-MPC's x and y axes: the same H and A, their
own g, b and box) are solved together, each with its own working set, from one cache of maps that
the copies share (the two axes meet many of the same working sets).

The iterations run compiled (box_qp_kernel.py): the maps are made here, with numpy, the first time
a working set is met, and kept in one array that the kernel reads by the set's slot.
"""
import numpy as np

from op3_manager.modules import box_qp_kernel as kernel
from op3_manager.robot.kinematics_kernel import BlasBinding, same_bits


class BoxEqualityQp:
    """``copies`` independent problems with one structure (H, A). ``solve(g, b, lo, hi)``, each
    of shape (copies, n) (b: (copies, m)), returns u (copies, n) or None. n <= 63 (a working set
    is a key of two 64-bit words)."""

    def __init__(self, hessian, equality, copies=1, max_iterations=10, cache_size=1024):
        h = np.asarray(hessian, dtype=float)
        a = np.atleast_2d(np.asarray(equality, dtype=float))
        self.n, self.m, self.copies = h.shape[0], a.shape[0], int(copies)
        if self.n > 63:
            raise ValueError('BoxEqualityQp takes at most 63 variables (a working set is a key of two '
                             '64-bit words), not %d' % self.n)
        h_inv = np.linalg.inv(h)
        self.h_inv = 0.5 * (h_inv + h_inv.T)
        self.a = a
        self.h_inv_at = self.h_inv @ a.T                       # (n, m)
        self.schur = a @ self.h_inv_at                          # (m, m)
        self.penalty = float(np.mean(np.diag(h)))               # c of the working-set rule: H's scale
        self.max_iterations = int(max_iterations)
        self.cache_size = int(cache_size)
        self.width = 3 * self.n + self.m                        # one copy's data: (g, b, lo, hi)
        n, m = self.n, self.m
        # [A; I] H^-1 [A; I]': K of any working set is a submatrix
        self._kkt = np.block([[self.schur, self.h_inv_at.T], [self.h_inv_at, self.h_inv]])
        self._equality_index = np.arange(m)
        # the rows of the right-hand side as maps of the data: -(A H^-1 g + b) for the
        # equalities; -(H^-1 g)_i - lo_i (rows 0..n-1) or - hi_i (rows n..2n-1) for a bound
        self._equality_rows = np.hstack([-a @ self.h_inv, -np.eye(m), np.zeros((m, 2 * n))])
        self._bound_rows = np.vstack([np.hstack([-self.h_inv, np.zeros((n, m)), -np.eye(n), np.zeros((n, n))]),
                                      np.hstack([-self.h_inv, np.zeros((n, m)), np.zeros((n, n)), -np.eye(n)])])
        self._free_map = np.hstack([-self.h_inv, np.zeros((n, m + 2 * n))])   # u0 = -H^-1 g
        # the working sets met: their (u; v) maps (2n, 3n + m) by slot (pages touched as they fill),
        # a table of key -> slot, and one of key -> the set the next solve settled on, the last time
        cells = 1 << int(np.ceil(np.log2(2 * max(self.cache_size, 1))))
        self._maps = np.empty((self.cache_size, 2 * n, self.width))
        self._sets = np.full((cells, 3), kernel.EMPTY, dtype=np.int64)
        self._following = np.full((cells, 4), kernel.EMPTY, dtype=np.int64)
        self.working_sets = 0        # kept now (singular ones included)
        self._status = np.zeros(kernel.HEADER + kernel.PER_COPY * self.copies + 2, dtype=np.int64)
        self._status[kernel.MAX_ITERATIONS] = self.max_iterations
        self._status[kernel.FOLLOWING_CAPACITY] = self.cache_size
        self._data = np.empty((self.copies, self.width))
        blas = BlasBinding.of_numpy('dgemv')
        self._gemv, self._sizes = (blas['dgemv'], blas.sizes) if blas is not None else (np.uint64(0), np.zeros(5))
        if self._gemv and not self.product_matches():
            self._gemv = np.uint64(0)
        self.iterations = 0
        self._both = np.zeros((self.copies, 2 * n))
        self.restart()

    def product_matches(self, samples=4):
        """Whether the kernel's product through numpy's BLAS gives np.matmul's bits here (random
        maps and rows of this structure's sizes)."""
        rng = np.random.default_rng(0)
        maps = rng.normal(0.0, 1.0, (1, 2 * self.n, self.width))
        out = np.empty(2 * self.n)
        for _ in range(samples):
            maps[0] = rng.normal(0.0, 1.0, maps.shape[1:])
            row = rng.normal(0.0, 1.0, self.width)
            kernel.gemv_product(maps, 0, row, out, self._gemv, self._sizes)
            if not same_bits(out, np.matmul(maps[0], row)):
                return False
        return True

    def _add_map(self, key0, key1):
        """Makes and keeps the (u; v) map, v = mu + c u, of the working set (key0: the variables
        held at their upper bounds, key1: at their lower ones), or records it singular. A full
        cache is cleared first."""
        n, m = self.n, self.m
        if self.working_sets >= self.cache_size:
            self._sets[:, 0] = kernel.EMPTY
            self._following[:, 0] = kernel.EMPTY
            self._status[kernel.FOLLOWING_COUNT] = 0
            self.working_sets = 0
        bits = np.arange(n, dtype=np.uint64)
        upper = (np.uint64(key0) >> bits) & np.uint64(1) == 1
        lower = (np.uint64(key1) >> bits) & np.uint64(1) == 1
        working = np.flatnonzero(upper | lower)
        slot = kernel.SINGULAR
        # K is singular exactly when [A; E_W] loses rank: with A's rows dense, when the bounds
        # held leave fewer than m variables free
        if len(working) <= n - m:
            index = np.concatenate([self._equality_index, m + working])
            k = self._kkt[np.ix_(index, index)]
            # (nu, mu_W) = K^-1 ([A; E_W] u0 - [b; d_W]) with u0 = -H^-1 g, d_W each bound's lo or hi
            rhs = np.concatenate([self._equality_rows, self._bound_rows[working + n * upper[working]]])
            multipliers = np.linalg.solve(k, rhs)                           # (m + w, 3n + m)
            u_map = self._free_map - self._kkt[m:, index] @ multipliers
            v_map = self.penalty * u_map
            v_map[working] += multipliers[m:]
            slot = self.working_sets
            self._maps[slot, :n], self._maps[slot, n:] = u_map, v_map    # one product gives u and v
        kernel.add_set(self._sets, key0, key1, slot)
        self.working_sets += 1

    def pack(self, g, b, lo, hi):
        """The data (g, b, lo, hi), each (copies, n) (b: (copies, m)), in the layout
        ``solve_packed`` reads: one array (copies, 3n + m), the solver's own buffer (overwritten by
        the next ``pack``)."""
        n, m, data = self.n, self.m, self._data
        data[:, :n], data[:, n:n + m], data[:, n + m:2 * n + m], data[:, 2 * n + m:] = g, b, lo, hi
        return data

    def solve(self, g, b, lo, hi):
        """The minimisers (copies, n), or None when the working sets did not settle (cycling, a
        singular working set, or ``max_iterations``); then the next solve starts afresh."""
        return self.solve_packed(self.pack(g, b, lo, hi))

    def solve_packed(self, data, scaled=None):
        """``solve`` of the data packed by ``pack`` (copies, 3n + m), each row contiguous;
        ``scaled``: the bounds times the penalty c (copies, 2n: lo then hi), if the caller has
        them. A copy whose working set holds is settled and not computed again while the other's
        iterates; when the first guess holds for both, the solve is one product per copy and the
        check of its multipliers and bounds."""
        n, m = self.n, self.m
        if data.strides[-1] != data.itemsize:
            data = np.ascontiguousarray(data)
        if scaled is None:
            c = self.penalty
            scaled = np.hstack([c * data[:, n + m:2 * n + m], c * data[:, 2 * n + m:]])
        return self.solve_by(kernel.active_set_kernel, data, scaled[:, :n], scaled[:, n:])

    def solve_by(self, function, *arguments):
        """``solve_packed`` through ``function``, a compiled kernel that takes ``arguments``, then
        the active set's own (maps, sets, following, both, status, gemv, sizes), and ends as
        ``active_set_kernel`` ends (it may gather the data first, as lip_mpc_kernel's does; it is
        called again after each map it misses)."""
        status = self._status
        while True:
            result = function(*arguments, self._maps, self._sets, self._following, self._both, status, self._gemv,
                              self._sizes)
            if result != kernel.MISSING:
                break
            missing = kernel.HEADER + kernel.PER_COPY * self.copies
            self._add_map(int(status[missing]), int(status[missing + 1]))
        self.iterations = int(status[kernel.ITERATION])
        if result == kernel.SETTLED:
            return self._both[:, :self.n].copy()
        self.restart()
        return None

    def restart(self, u=None):
        """Forget the last solution (the next solve starts with no bound held), or start from ``u``
        (copies, n), a solution found otherwise, its multipliers taken as zero."""
        self._both[:] = 0.0                                  # (u, v) of each copy
        if u is not None:
            self._both[:, self.n:] = self.penalty * np.array(u, dtype=float).reshape(self.copies, self.n)
        # the next solve starts from the working sets of v
        self._status[kernel.PHASE], self._status[kernel.HAS_PREVIOUS] = kernel.START, 0
