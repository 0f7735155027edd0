"""The kinematics' per-cycle arithmetic compiled (numba, cached on disk): every link's frame, the
support-rooted task with its 12x12 Jacobian, and the damped least-squares step's usual case, each
the same to the bit as the numpy of kinematics.py and dls.py.

Why: those arrays hold 3 to 27 elements, and numpy's cost per call (1-2 us) was most of the
cycle's kinematics (p50 about 100 us on a quick hour of this machine, 225 us on a slow one).

How the bits stay the same: every elementwise operation is numpy's, in numpy's order. The
products numpy hands its BLAS are computed as that BLAS computes them:
- matrix by matrix (dgemm, and dsyrk for J J^T): each element a fused multiply-add chain over
  the inner index, from zero (the OpenBLAS kernels' accumulation on a CPU with FMA);
- matrix by vector: numpy's own cblas_dgemv, called at its address with the arguments numpy
  passes it for the operands' layout (whose kernels sum in their own order);
- the linear solve: LAPACK's dgesv, through scipy's cython_lapack (the library scipy.linalg's
  dgesv calls).
Whether this holds on a machine (another BLAS, a CPU without FMA) is not assumed:
``CompiledKinematics.matches`` compares both paths, to the bit, on joints drawn at random, and
kinematics.py uses this one only when they agree.

Frames and units as kinematics.py: the base frame (body_link), the support sole's frame for the
task; metres, radians, kilograms; joints in RobotModel.joint_names order.
"""
import ctypes
import functools
import os

import numba
import numpy as np
from numba.core import types

from op3_manager.native_calls import foreign_call, fused_multiply_add as fma

_call_void = foreign_call(types.void)

# CBLAS's enums (cblas.h)
ROW_MAJOR, COLUMN_MAJOR, TRANSPOSED = 101, 102, 112

# the names numpy's BLAS may export a cblas routine under, with its integers' width
BLAS_SYMBOLS = (('scipy_cblas_%s64_', np.int64), ('cblas_%s64_', np.int64), ('scipy_cblas_%s', np.int32),
                ('cblas_%s', np.int32))

# the kernels' results besides their arrays
SOLVED, LIMIT_IN_REACH, SINGULAR = 0, 1, 2


@functools.lru_cache(maxsize=None)
def numpy_blas(routine):
    """(address, integer type) of cblas_<routine> (e.g. 'dgemv') in a BLAS library this process
    has loaded, numpy's own first (the libraries shipped in the directory beside numpy's), or None.
    Looked up once a process (the process's memory map read, each library opened)."""
    try:
        with open('/proc/self/maps') as maps:
            paths = {line.split()[-1] for line in maps if '.so' in line and 'blas' in line.lower()}
    except OSError:
        return None
    numpy_libs = os.path.dirname(os.path.dirname(np.__file__))
    for path in sorted(paths, key=lambda p: not p.startswith(numpy_libs)):
        try:
            library = ctypes.CDLL(path)
        except OSError:
            continue
        for pattern, integer in BLAS_SYMBOLS:
            if hasattr(library, pattern % routine):
                return ctypes.cast(getattr(library, pattern % routine), ctypes.c_void_p).value, integer
    return None


class BlasBinding:
    """numpy's BLAS routines a kernel calls: their addresses (uint64, by routine name, e.g.
    ``binding['dgemv']``) and ``sizes``, the array of the BLAS's integer type that the kernel's
    calls fill with their integer arguments."""

    def __init__(self, addresses, blas_integer):
        self._addresses = {routine: np.uint64(address) for routine, address in addresses.items()}
        self.sizes = np.zeros(5, dtype=blas_integer)

    def __getitem__(self, routine):
        return self._addresses[routine]

    @classmethod
    def of_numpy(cls, *routines):
        """The binding of cblas_<routine> for each routine, or None where one cannot be found or
        their integer widths differ."""
        found = [numpy_blas(routine) for routine in routines]
        if any(f is None for f in found) or len({f[1] for f in found}) != 1:
            return None
        return cls({routine: f[0] for routine, f in zip(routines, found)}, found[0][1])


def scipy_gesv():
    """The address of LAPACK's dgesv that scipy.linalg.lapack's dgesv calls, or None."""
    try:
        from scipy.linalg import cython_lapack
    except ImportError:
        return None
    capsule = cython_lapack.__pyx_capi__.get('dgesv')
    if capsule is None:
        return None
    name = ctypes.pythonapi.PyCapsule_GetName
    name.restype, name.argtypes = ctypes.c_char_p, [ctypes.py_object]
    pointer = ctypes.pythonapi.PyCapsule_GetPointer
    pointer.restype, pointer.argtypes = ctypes.c_void_p, [ctypes.py_object, ctypes.c_char_p]
    return pointer(capsule, name(capsule))


@numba.njit(inline='always')
def call_gemv(address, order, rows, columns, a, lda, x, incx, y, sizes):
    """y = A^T x through cblas_dgemv(order, CblasTrans, ...), alpha 1 and beta 0, as numpy's
    matmul calls it; ``sizes`` is an array of the BLAS's integer type, its entries the integer
    arguments (0: rows, 1: columns, 2: lda, 3: incx, 4: incy) are written here."""
    sizes[0], sizes[1], sizes[2], sizes[3], sizes[4] = rows, columns, lda, incx, 1
    _call_void(address, (np.int32(order), np.int32(TRANSPOSED), sizes[0], sizes[1], 1.0, a, sizes[2], x, sizes[3],
                         0.0, y, sizes[4]))


@numba.njit(inline='always')
def fma_product(a, b, out, b_transposed=False):
    """out = a @ b (a @ b.T with ``b_transposed``) as OpenBLAS's dgemm computes it: each element a
    fused multiply-add chain over the inner index, from zero. 2-D arrays or views."""
    for i in range(out.shape[0]):
        for j in range(out.shape[1]):
            acc = 0.0
            for k in range(a.shape[1]):
                acc = fma(a[i, k], b[j, k] if b_transposed else b[k, j], acc)
            out[i, j] = acc


@numba.njit(cache=True, nogil=True)
def frames_kernel(q, revolute, revolute_q, k1, k2, origin, jump_links, jump_pointers, jump_starts):
    """kinematics.Kinematics._compute_frames: (n_links, 4, 4) every link's frame in the base frame."""
    rel = origin.copy()
    rot = np.empty((3, 3))
    for r in range(revolute.shape[0]):
        link = revolute[r]
        s = np.sin(q[revolute_q[r]])
        c = 1.0 - np.cos(q[revolute_q[r]])
        for i in range(3):
            for j in range(3):
                rot[i, j] = ((1.0 if i == j else 0.0) + s * k1[r, i, j]) + c * k2[r, i, j]
        fma_product(origin[link, :3, :3], rot, rel[link, :3, :3])
    for jump in range(jump_starts.shape[0] - 1):   # a round's products all read the previous round's
        first, last = jump_starts[jump], jump_starts[jump + 1]
        products = np.empty((last - first, 4, 4))
        for t in range(first, last):
            fma_product(rel[jump_pointers[t]], rel[jump_links[t]], products[t - first])
        for t in range(first, last):
            rel[jump_links[t]] = products[t - first]
    return rel


@numba.njit(cache=True, nogil=True)
def support_task_kernel(frames, cog, mass, total_mass, distal_cols, axis_cols, cols, is_support, moving_mass,
                        axis_sign, support_index, swing_index, gemv, sizes):
    """kinematics.Kinematics._compute_support_task's arithmetic: (com (3,), sole_from_base (4, 4),
    swing_pose (4, 4), jacobian (12, 12)) in the support sole's frame."""
    n, m = frames.shape[0], cols.shape[0]
    link_coms = np.empty((n, 3))
    for k in range(n):    # frames[k, :3, :] @ cog[k]
        call_gemv(gemv, COLUMN_MAJOR, 4, 3, frames[k].ctypes.data, 4, cog[k].ctypes.data, 1, link_coms[k].ctypes.data,
                  sizes)
    weighted = np.empty((n, 3))
    for k in range(n):
        for i in range(3):
            weighted[k, i] = mass[k] * link_coms[k, i]
    total_moment = weighted[0].copy()
    for k in range(1, n):
        for i in range(3):
            total_moment[i] = total_moment[i] + weighted[k, i]
    sub_moment = np.empty((m, 3))
    fma_product(distal_cols, weighted, sub_moment)
    col_frames = np.empty((m, 4, 4))
    turned_axes = np.empty((m, 3))
    for c in range(m):
        col_frames[c] = frames[cols[c]]
        call_gemv(gemv, COLUMN_MAJOR, 3, 3, col_frames[c].ctypes.data, 4, axis_cols[c].ctypes.data, 1,
                  turned_axes[c].ctypes.data, sizes)
    swing_sole = frames[swing_index]
    jac_base = np.empty((4, 3, m))
    for c in range(m):
        sign = axis_sign[c]
        a0, a1, a2 = sign * turned_axes[c, 0], sign * turned_axes[c, 1], sign * turned_axes[c, 2]
        p0, p1, p2 = col_frames[c, 0, 3], col_frames[c, 1, 3], col_frames[c, 2, 3]
        if is_support[c]:
            mm0, mm1, mm2 = (total_moment[0] - sub_moment[c, 0], total_moment[1] - sub_moment[c, 1],
                             total_moment[2] - sub_moment[c, 2])
        else:
            mm0, mm1, mm2 = sub_moment[c, 0], sub_moment[c, 1], sub_moment[c, 2]
        b0, b1, b2 = mm0 - moving_mass[c] * p0, mm1 - moving_mass[c] * p1, mm2 - moving_mass[c] * p2
        jac_base[0, 0, c] = (a1 * b2 - a2 * b1) / total_mass
        jac_base[0, 1, c] = (a2 * b0 - a0 * b2) / total_mass
        jac_base[0, 2, c] = (a0 * b1 - a1 * b0) / total_mass
        b0, b1, b2 = swing_sole[0, 3] - p0, swing_sole[1, 3] - p1, swing_sole[2, 3] - p2
        jac_base[2, 0, c] = a1 * b2 - a2 * b1
        jac_base[2, 1, c] = a2 * b0 - a0 * b2
        jac_base[2, 2, c] = a0 * b1 - a1 * b0
        jac_base[1, 0, c], jac_base[1, 1, c], jac_base[1, 2, c] = (a0, a1, a2) if is_support[c] else (0.0, 0.0, 0.0)
        jac_base[3, 0, c], jac_base[3, 1, c], jac_base[3, 2, c] = a0, a1, a2
    # sole_from_base: the support sole's inverse; -R^T as numpy lays it out (column-major), its
    # memory the rows of -R
    support_pose = frames[support_index]
    sole_from_base = np.eye(4)
    negated = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            sole_from_base[i, j] = support_pose[j, i]
            negated[j, i] = -support_pose[j, i]
    position = np.empty(3)
    call_gemv(gemv, ROW_MAJOR, 3, 3, negated.ctypes.data, 3, support_pose[:, 3].ctypes.data, 4, position.ctypes.data,
              sizes)
    sole_from_base[0, 3], sole_from_base[1, 3], sole_from_base[2, 3] = position[0], position[1], position[2]
    jacobian = np.empty((12, m))
    for block in range(4):
        fma_product(sole_from_base[:3, :3], jac_base[block], jacobian[3 * block:3 * block + 3])
    com_base = np.empty(3)
    for i in range(3):
        com_base[i] = total_moment[i] / total_mass
    com = np.empty(3)
    call_gemv(gemv, COLUMN_MAJOR, 3, 3, sole_from_base.ctypes.data, 4, com_base.ctypes.data, 1, com.ctypes.data, sizes)
    for i in range(3):
        com[i] = com[i] + sole_from_base[i, 3]
    swing_pose = np.empty((4, 4))
    fma_product(sole_from_base, swing_sole, swing_pose)
    return com, sole_from_base, swing_pose, jacobian


@numba.njit(cache=True, nogil=True)
def dls_kernel(jacobian, v_ref, error, gains, q, lower, upper, dt, sigma, max_rate, gemv, sizes, gesv):
    """dls.dls_step's usual case, no joint limit within the step: (qdot (n,), SOLVED); or
    (unset, LIMIT_IN_REACH) or (unset, SINGULAR), for which the caller runs dls.py's own path.
    max_rate: (n,) joint-speed bound (rad/s), or an empty array for none."""
    m, n = jacobian.shape
    task_rate = np.empty(m)
    for i in range(m):
        task_rate[i] = v_ref[i] + gains[i] * error[i]
    system = np.empty((m, m))     # J J^T + sigma I, symmetric: its rows are its columns
    fma_product(jacobian, jacobian, system, True)
    for i in range(m):
        system[i, i] = system[i, i] + sigma
    solution = task_rate.copy()
    pivots = np.empty(m, dtype=np.int32)
    order, columns, info = np.array([m], dtype=np.int32), np.array([1], dtype=np.int32), np.zeros(1, dtype=np.int32)
    _call_void(gesv, (order.ctypes.data, columns.ctypes.data, system.ctypes.data, order.ctypes.data,
                      pivots.ctypes.data, solution.ctypes.data, order.ctypes.data, info.ctypes.data))
    qdot = np.empty(n)
    if info[0] != 0:
        return qdot, SINGULAR
    call_gemv(gemv, ROW_MAJOR, m, n, jacobian.ctypes.data, n, solution.ctypes.data, 1, qdot.ctypes.data, sizes)
    for j in range(n):
        q_next = q[j] + dt * qdot[j]
        if not (q_next <= upper[j] and q_next >= lower[j]):
            return qdot, LIMIT_IN_REACH
    if max_rate.shape[0] > 0:
        peak = np.max(np.abs(qdot) / max_rate)
        if peak > 1.0:
            qdot = qdot / peak
    return qdot, SOLVED


class CompiledKinematics:
    """The frame and task kernels bound to one Kinematics' constants (its tree, masses and columns)
    and to this process's BLAS. ``build`` gives None where that BLAS cannot be found; kinematics.py
    checks ``matches`` before using it."""

    def __init__(self, kinematics, blas):
        kin = kinematics
        self._gemv, self._sizes = blas['dgemv'], blas.sizes
        self._frames_args = (kin.revolute, kin._revolute_q, kin._k1_revolute, kin._k2_revolute, kin.origin,
                             np.concatenate([links for links, _ in kin._jumps]),
                             np.concatenate([pointers for _, pointers in kin._jumps]),
                             np.cumsum([0] + [len(links) for links, _ in kin._jumps]))
        self._per_support = {
            support: (kin._support_columns[support][:, 0].copy(), kin._moving_mass[support][:, 0].copy(),
                      kin._axis_sign[support][:, 0].copy(), kin.sole_index[support],
                      kin.sole_index['right' if support == 'left' else 'left'])
            for support in ('left', 'right')}
        self._task_args = (np.ascontiguousarray(kin.cog), kin.mass, kin.total_mass,
                           np.ascontiguousarray(kin._distal_cols), np.ascontiguousarray(kin._axis_cols[:, :, 0]),
                           kin.leg_cols)

    @classmethod
    def build(cls, kinematics):
        blas = BlasBinding.of_numpy('dgemv')
        return None if blas is None else cls(kinematics, blas)

    def frames(self, q):
        """(n_links, 4, 4) every link's frame in the base frame for joints q (rad, float64)."""
        return frames_kernel(np.ascontiguousarray(q), *self._frames_args)

    def support_task(self, frames, support):
        """(com, sole_from_base, swing_pose, jacobian) in the ``support`` sole's frame."""
        is_support, moving_mass, axis_sign, support_index, swing_index = self._per_support[support]
        return support_task_kernel(frames, *self._task_args, is_support, moving_mass, axis_sign, support_index,
                                   swing_index, self._gemv, self._sizes)

    def matches(self, kinematics, numpy_frames, numpy_task, samples=8):
        """Whether the kernels give numpy's results to the bit here, on ``samples`` joint vectors
        drawn around the model's init pose (both supports); numpy_frames(q) and
        numpy_task(q, support, frames) are kinematics.py's own numpy."""
        rng = np.random.default_rng(0)
        model = kinematics.model
        for _ in range(samples):
            q = model.init_pose() + rng.normal(0.0, 0.2, len(model.joint_names))
            frames = numpy_frames(q)
            if not same_bits(frames, self.frames(q)):
                return False
            kept = frames.copy()
            kept.flags.writeable = False       # as Kinematics keeps them: numba compiles read-only
            for support in ('left', 'right'):  # arrays apart, so the check loads both, ahead of the loop
                task = numpy_task(q, support, frames)
                com, sole_from_base, swing_pose, jacobian = self.support_task(kept if support == 'left' else frames,
                                                                              support)
                if not (same_bits(task.com, com) and same_bits(task.torso_rotation, sole_from_base[:3, :3])
                        and same_bits(task.torso_position, sole_from_base[:3, 3])
                        and same_bits(task.swing_pose, swing_pose) and same_bits(task.jacobian, jacobian)):
                    return False
        return True


class CompiledDls:
    """The damped least-squares kernel bound to this process's BLAS and LAPACK; ``build`` gives
    None where they cannot be found, dls.py checks ``matches`` before using it."""

    def __init__(self, blas, gesv):
        self._gemv, self._sizes, self._gesv = blas['dgemv'], blas.sizes, np.uint64(gesv)
        self._no_rate_bound = np.zeros(0)

    @classmethod
    def build(cls):
        blas, gesv = BlasBinding.of_numpy('dgemv'), scipy_gesv()
        return None if blas is None or gesv is None else cls(blas, gesv)

    def step(self, jacobian, v_ref, error, gains, q, lower, upper, dt, sigma, max_rate):
        """(qdot, status) of dls.dls_step's usual case: jacobian (m, n); v_ref, error, gains (m,);
        q, lower, upper (n,); max_rate (n,) or None; all float64."""
        rates = self._no_rate_bound if max_rate is None else max_rate
        return dls_kernel(jacobian, v_ref, error, gains, q, lower, upper, dt, sigma, rates, self._gemv, self._sizes,
                          self._gesv)

    def matches(self, numpy_step, samples=8):
        """Whether the kernel gives numpy_step's (dls.py's own numpy) qdot to the bit here, on
        random 12x12 Jacobians with no joint limit in reach, with and without a rate bound,
        read-only or not (each a specialization numba loads: here, ahead of the loop)."""
        rng = np.random.default_rng(0)
        lower, upper = np.full(12, -np.inf), np.full(12, np.inf)
        for k in range(samples):
            jacobian = rng.normal(0.0, 0.1, (12, 12))
            jacobian.flags.writeable = k % 4 < 2     # the kept tasks' Jacobians are read-only
            v_ref, error, gains = rng.normal(0.0, 0.1, 12), rng.normal(0.0, 0.01, 12), np.full(12, 50.0)
            max_rate = np.full(12, 0.5) if k % 2 else None
            qdot, status = self.step(jacobian, v_ref, error, gains, np.zeros(12), lower, upper, 0.008, 1e-3, max_rate)
            reference = numpy_step(jacobian, v_ref, error, gains, np.zeros(12), lower, upper, 0.008, 1e-3, max_rate)
            if status != SOLVED or not same_bits(qdot, reference):
                return False
        return True


def same_bits(a, b):
    """Whether two float64 arrays are equal to the bit (the signs of zeros included)."""
    a, b = np.ascontiguousarray(a, dtype=np.float64), np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))
