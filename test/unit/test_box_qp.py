"""The primal-dual active-set solver of box_qp.py against an interior-point solver (PIQP)."""
import numpy as np
import piqp

from op3_manager.modules import box_qp_kernel as kernel
from op3_manager.modules.box_qp import BoxEqualityQp


def random_structure(rng, n=12, m=1):
    """A tridiagonal M-matrix Hessian (as the MPC's) and dense positive equality rows."""
    h = np.diag(rng.uniform(3.0, 5.0, n)) - np.diag(rng.uniform(0.5, 1.0, n - 1), 1)
    h = 0.5 * (h + h.T)
    return h, rng.uniform(0.1, 1.0, (m, n))


def reference(h, a, g, b, lo, hi):
    solver = piqp.DenseSolver()
    solver.settings.eps_abs = 1e-12
    solver.settings.eps_rel = 1e-13
    solver.setup(h, g, a, b, None, None, None, lo, hi)
    assert solver.solve() == piqp.PIQP_SOLVED
    return np.array(solver.result.x)


def assert_optimal(h, a, g, b, lo, hi, u, tol=1e-9):
    """The KKT conditions: feasible; on the free variables the gradient is a combination of the
    equality rows; at an upper bound the remaining gradient pushes up (multiplier >= 0), at a
    lower one down."""
    assert np.abs(a @ u - b).max() < tol and np.all(u >= lo - tol) and np.all(u <= hi + tol)
    gradient = h @ u + g
    at_upper, at_lower = u >= hi - 1e-12, u <= lo + 1e-12
    free = ~(at_upper | at_lower)
    nu = np.linalg.lstsq(a[:, free].T, -gradient[free], rcond=None)[0]
    assert np.abs(gradient[free] + a[:, free].T @ nu).max() < tol
    mu = -(gradient + a.T @ nu)
    assert np.all(mu[at_upper] >= -tol) and np.all(mu[at_lower] <= tol)


def test_random_problems_are_solved_exactly_match_piqp_and_warm_starts_take_one_iteration():
    rng = np.random.default_rng(7)
    h, a = random_structure(rng)
    qp = BoxEqualityQp(h, a, copies=2)
    active = 0
    for _ in range(60):
        g = rng.normal(0.0, 2.0, (2, 12))
        b = rng.uniform(-0.3, 0.3, (2, 1))
        lo, hi = np.full((2, 12), -0.4), np.full((2, 12), 0.4)
        u = qp.solve(g, b, lo, hi)
        assert u is not None
        for copy in range(2):
            assert_optimal(h, a, g[copy], b[copy], lo[copy], hi[copy], u[copy])
            expected = reference(h, a, g[copy], b[copy], lo[copy], hi[copy])
            assert np.abs(u[copy] - expected).max() < 1e-6     # the interior point's own accuracy
            active += int(np.sum((u[copy] >= hi[copy] - 1e-12) | (u[copy] <= lo[copy] + 1e-12)))
        # the same problem again: the working set found starts it, and holds
        again = qp.solve(g, b, lo, hi)
        assert qp.iterations == 1 and np.array_equal(again, u)
    assert active > 100   # the bounds did bind


def test_each_copy_is_its_own_problem():
    rng = np.random.default_rng(3)
    h, a = random_structure(rng, n=8)
    joint = BoxEqualityQp(h, a, copies=2)
    alone = BoxEqualityQp(h, a, copies=1)
    g = rng.normal(0.0, 2.0, (2, 8))
    b = np.array([[0.1], [-0.2]])
    lo, hi = np.full((2, 8), -0.3), np.full((2, 8), 0.3)
    both = joint.solve(g, b, lo, hi)
    for copy in range(2):
        single = alone.solve(g[copy:copy + 1], b[copy:copy + 1], lo[copy:copy + 1], hi[copy:copy + 1])
        assert np.abs(both[copy] - single[0]).max() < 1e-12


def test_a_box_that_cannot_meet_the_equality_is_not_solved():
    rng = np.random.default_rng(5)
    h, a = random_structure(rng, n=6)
    qp = BoxEqualityQp(h, a)
    lo, hi = np.full((1, 6), -0.1), np.full((1, 6), 0.1)
    b = np.array([[10.0 * a.sum()]])        # a u = b needs u far beyond the box
    assert qp.solve(np.zeros((1, 6)), b, lo, hi) is None
    # and it recovers on a feasible problem
    assert qp.solve(np.zeros((1, 6)), np.array([[0.0]]), lo, hi) is not None


def test_a_successor_whose_map_the_cache_forgot_is_not_used():
    """The cache is cleared when it is full, in the middle of a solve if it must: the successors
    that solve then records can name working sets whose maps are gone (a velocity walk met it).
    The next solve starts from its last sets instead, and finds the same minimisers."""
    rng = np.random.default_rng(9)
    h, a = random_structure(rng)
    g = rng.normal(0.0, 2.0, (2, 12))
    b, lo, hi = np.zeros((2, 1)), np.full((2, 12), -0.4), np.full((2, 12), 0.4)
    qp = BoxEqualityQp(h, a, copies=2)
    qp.solve(g, b, lo, hi)
    status, forgotten = qp._status, (np.int64(1) << 40, np.int64(0))     # a set never met
    assert kernel.slot_of(qp._sets, *forgotten) == kernel.EMPTY
    for copy in range(2):
        base = kernel.HEADER + kernel.PER_COPY * copy
        previous = status[base + 2], status[base + 3]
        cell = kernel.find(qp._following, *previous)
        qp._following[cell] = previous + forgotten
    u = qp.solve(g, b, lo, hi)
    assert u is not None and np.array_equal(u, BoxEqualityQp(h, a, copies=2).solve(g, b, lo, hi))


def test_a_full_cache_is_cleared_and_the_solutions_stay_the_same():
    """A cache of four working sets, cleared many times over (in the middle of solves too), gives
    the bits of one that keeps every set, and fails where it fails."""
    rng = np.random.default_rng(11)
    h, a = random_structure(rng)
    small, large = BoxEqualityQp(h, a, copies=2, cache_size=4), BoxEqualityQp(h, a, copies=2)
    clears = solved = 0
    for _ in range(80):
        g = rng.normal(0.0, 2.0, (2, 12))
        b, lo, hi = rng.uniform(-0.3, 0.3, (2, 1)), np.full((2, 12), -0.4), np.full((2, 12), 0.4)
        before = small.working_sets
        u, expected = small.solve(g, b, lo, hi), large.solve(g, b, lo, hi)
        clears += small.working_sets < before
        assert (u is None) == (expected is None)        # a few of these boxes cannot meet the equality
        if u is not None:
            solved += 1
            assert np.array_equal(u.view(np.int64), expected.view(np.int64))
    assert clears > 10 and solved > 60 and large.working_sets > 20


def test_the_compiled_product_has_numpys_bits_here():
    """The kernel multiplies through numpy's own BLAS (found on this machine) and gets np.matmul's
    bits; the plain sum it falls back on where no BLAS is found solves the same problems."""
    rng = np.random.default_rng(13)
    h, a = random_structure(rng)
    qp = BoxEqualityQp(h, a, copies=2)
    assert qp._gemv != 0 and qp.product_matches(samples=16)
    plain = BoxEqualityQp(h, a, copies=2)
    plain._gemv = np.uint64(0)
    for _ in range(20):
        g = rng.normal(0.0, 2.0, (2, 12))
        b, lo, hi = rng.uniform(-0.3, 0.3, (2, 1)), np.full((2, 12), -0.4), np.full((2, 12), 0.4)
        assert np.abs(qp.solve(g, b, lo, hi) - plain.solve(g, b, lo, hi)).max() < 1e-12
