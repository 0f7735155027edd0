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
"""
import numpy as np


class BoxEqualityQp:
    """``copies`` independent problems with one structure (H, A). ``solve(g, b, lo, hi)``, each
    of shape (copies, n) (b: (copies, m)), returns u (copies, n) or None."""

    def __init__(self, hessian, equality, copies=1, max_iterations=10, cache_size=1024):
        h = np.asarray(hessian, dtype=float)
        a = np.atleast_2d(np.asarray(equality, dtype=float))
        self.n, self.m, self.copies = h.shape[0], a.shape[0], int(copies)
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
        self._single = {}       # a copy's working set (bytes) -> its (u; v) map (2n, 3n + m), or None
        self._following = {}    # a working set -> the one the next solve settled on, the last time
        self._data = np.empty((self.copies, self.width))
        self.iterations = 0
        self.restart()

    def _single_map(self, key, upper, lower):
        """For one copy's working set (``upper``, ``lower``: bool masks of n), the map of its
        data (g, b, lo, hi) to (u; v), v = mu + c u, (2n, 3n + m); None when the working set's
        KKT system is singular."""
        if key in self._single:
            return self._single[key]
        n, m = self.n, self.m
        working = np.flatnonzero(upper | lower)
        result = None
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
            result = np.vstack([u_map, v_map])         # one product gives u and v
        if len(self._single) >= self.cache_size:
            self._single.clear()
            self._following.clear()
        self._single[key] = result
        return result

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
        """``solve`` of the data packed by ``pack`` (copies, 3n + m); ``scaled``: the bounds times
        the penalty c (copies, 2n: lo then hi), if the caller has them. A copy whose working set
        holds is settled and not computed again while the other's iterates; when the first guess
        holds for both, the solve is one product per copy and the check of its multipliers and
        bounds."""
        n, m, c, copies = self.n, self.m, self.penalty, self.copies
        if scaled is None:
            scaled = np.hstack([c * data[:, n + m:2 * n + m], c * data[:, 2 * n + m:]])
        c_lo, c_hi = scaled[:, :n], scaled[:, n:]
        both = self._both
        v = both[:, n:]
        single, following = self._single, self._following
        previous = self._keys
        if previous is not None and all(key in single for key in previous):
            # the set that followed the last one the last time it was met, or itself; a cache
            # cleared in the middle of a solve forgets maps the successors it then recorded name
            keys = [after if after in single else before
                    for before, after in ((key, following.get(key, key)) for key in previous)]
            maps = [single[key] for key in keys]
        else:                   # after a restart: the working sets of the last v and these bounds
            previous = None
            upper, lower = v > c_hi, v < c_lo
            keys = [upper[i].tobytes() + lower[i].tobytes() for i in range(copies)]
            maps = [self._single_map(keys[i], upper[i], lower[i]) for i in range(copies)]
        iteration, pending = 0, range(copies)
        for iteration in range(1, self.max_iterations + 1):
            if any(maps[i] is None for i in pending):
                break
            for i in pending:
                np.matmul(maps[i], data[i], out=both[i])
            upper, lower = v > c_hi, v < c_lo
            changed = []        # a copy whose set holds is settled: its u is this set's minimiser
            for i in pending:
                key = upper[i].tobytes() + lower[i].tobytes()
                if key != keys[i]:
                    keys[i] = key
                    changed.append(i)
                    found = single.get(key)
                    maps[i] = found if found is not None else self._single_map(key, upper[i], lower[i])
            pending = changed
            if not pending:
                self.iterations = iteration
                if previous is not None:
                    for before, after in zip(previous, keys):
                        following[before] = after
                self._keys = keys
                return both[:, :n].copy()
        self.iterations = iteration
        self.restart()
        return None

    def restart(self, u=None):
        """Forget the last solution (the next solve starts with no bound held), or start from ``u``
        (copies, n), a solution found otherwise, its multipliers taken as zero."""
        self._both = np.zeros((self.copies, 2 * self.n))     # (u, v) of each copy
        if u is not None:
            self._both[:, self.n:] = self.penalty * np.array(u, dtype=float).reshape(self.copies, self.n)
        self._keys = None     # the next solve starts from the working sets of _v
