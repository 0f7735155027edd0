"""The primal-dual active set of box_qp.py compiled (numba, cached on disk): the iterations of one
solve, from the working sets' first guess to the settled sets, over maps box_qp.py makes.

Why: a solve is a few products of a (2n, 3n + m) map by a data row and a comparison of 2n values,
and numpy's and Python's cost per call (1-2 us each, some twenty of them a solve) was most of it.

What the kernel keeps: the working sets are keys of two int64 words (word 0: the bits of the
variables held at their upper bounds, word 1: at their lower ones; n <= 63). Two hash tables of
keys (open addressing, linear probing, in int64 arrays): a working set's slot in the maps' array
(or SINGULAR: its KKT system is singular), and the set that followed it the last time it was met.
The kernel does not make maps: when a set has none, it stops with MISSING and the set's key,
box_qp.py makes the map and calls it again; the solve goes on where it stopped (its state is in
``status``). The product is numpy's own cblas_dgemv at its address, with the arguments numpy's
matmul passes for a C-ordered matrix by a vector, so that u has numpy's bits
(robot/kinematics_kernel.py; ``product_matches`` checks it), or a plain sum where no BLAS is found.
"""
import numba
import numpy as np

from op3_manager.robot.kinematics_kernel import COLUMN_MAJOR, call_gemv

EMPTY = -1                  # a free cell of a table (a key's word 0 never has its sign bit)
SINGULAR = -2               # the slot of a working set whose KKT system is singular
SETTLED, MISSING, FAILED = 0, 1, 2
START, ITERATING = 0, 1     # where a solve stands (status[PHASE])

# status: the solve's state between the kernel's calls (int64)
PHASE, ITERATION, HAS_PREVIOUS, MAX_ITERATIONS, FOLLOWING_COUNT, FOLLOWING_CAPACITY, HEADER = 0, 1, 2, 3, 4, 5, 6
# then, per copy: keys (2 words), previous keys (2 words), pending (1); then the missing key (2 words)
PER_COPY = 5


@numba.njit(inline='always')
def find(table, key0, key1):
    """The cell of key (key0, key1) in ``table`` (cells, >= 2 columns: the key's words), or the
    free cell where it would go. The table's size is a power of two, never full."""
    mask = table.shape[0] - 1
    mixed = np.uint64(key0) * np.uint64(0x9E3779B97F4A7C15) ^ np.uint64(key1) * np.uint64(0xC2B2AE3D27D4EB4F)
    cell = np.int64((mixed >> np.uint64(17)) & np.uint64(mask))
    while True:
        word = table[cell, 0]
        if word == EMPTY or (word == key0 and table[cell, 1] == key1):
            return cell
        cell = (cell + 1) & mask


@numba.njit(inline='always')
def slot_of(sets, key0, key1):
    """The maps' slot of a working set, SINGULAR, or EMPTY when it has none yet."""
    cell = find(sets, key0, key1)
    return EMPTY if sets[cell, 0] == EMPTY else sets[cell, 2]


@numba.njit(inline='always')
def product(maps, slot, row, out, gemv, sizes):
    """out = maps[slot] @ row: numpy's matmul of a C-ordered (rows, columns) matrix by a vector
    (cblas_dgemv column-major, transposed), or a plain sum from zero where ``gemv`` is 0."""
    rows, columns = maps.shape[1], maps.shape[2]
    if gemv != 0:
        call_gemv(gemv, COLUMN_MAJOR, columns, rows, maps[slot].ctypes.data, columns, row.ctypes.data, 1,
                  out.ctypes.data, sizes)
    else:
        for r in range(rows):
            acc = 0.0
            for c in range(columns):
                acc += maps[slot, r, c] * row[c]
            out[r] = acc


@numba.njit(inline='always')
def bound_key(v, c_lo, c_hi, copy, n):
    """The working set of ``copy``'s v: the variables with v above their scaled upper bound (word 0)
    and below their scaled lower bound (word 1)."""
    upper, lower = 0, 0
    for i in range(n):
        if v[copy, i] > c_hi[copy, i]:
            upper |= 1 << i
        if v[copy, i] < c_lo[copy, i]:
            lower |= 1 << i
    return upper, lower


@numba.njit(cache=True, nogil=True)
def active_set_kernel(data, c_lo, c_hi, maps, sets, following, both, status, gemv, sizes):
    """One solve's iterations, from where ``status`` stands, until the working sets settle
    (SETTLED: u is both[:, :n]), a set has no map yet (MISSING: its key in status's last two
    words; call again once it has one), or the solve fails (FAILED: a singular set, or
    max_iterations). data (copies, 3n + m), c_lo and c_hi (copies, n): the bounds times the
    penalty; maps (slots, 2n, 3n + m); sets (cells, 3): key, slot; following (cells, 4): key, the
    key that followed it; both (copies, 2n): (u, v) of each copy, v read at a start without a
    previous solve; status: see HEADER, PER_COPY."""
    copies, n = both.shape[0], both.shape[1] // 2
    v = both[:, n:]
    missing = HEADER + PER_COPY * copies
    if status[PHASE] == START:
        if status[HAS_PREVIOUS]:
            for i in range(copies):
                base = HEADER + PER_COPY * i
                if slot_of(sets, status[base + 2], status[base + 3]) == EMPTY:
                    status[HAS_PREVIOUS] = 0
        for i in range(copies):
            base = HEADER + PER_COPY * i
            if status[HAS_PREVIOUS]:
                # the set that followed the last one the last time it was met, while its map is kept
                key0, key1 = status[base + 2], status[base + 3]
                cell = find(following, key0, key1)
                if following[cell, 0] != EMPTY and slot_of(sets, following[cell, 2], following[cell, 3]) != EMPTY:
                    key0, key1 = following[cell, 2], following[cell, 3]
            else:               # after a restart: the working sets of the last v and these bounds
                key0, key1 = bound_key(v, c_lo, c_hi, i, n)
                if slot_of(sets, key0, key1) == EMPTY:
                    status[missing], status[missing + 1] = key0, key1
                    return MISSING
            status[base], status[base + 1], status[base + 4] = key0, key1, 1
        status[PHASE], status[ITERATION] = ITERATING, 0
    while True:
        # an iteration begins: every pending copy's set needs its map
        for i in range(copies):
            base = HEADER + PER_COPY * i
            if status[base + 4]:
                slot = slot_of(sets, status[base], status[base + 1])
                if slot == EMPTY:
                    status[missing], status[missing + 1] = status[base], status[base + 1]
                    return MISSING
                if slot == SINGULAR:
                    return FAILED
        if status[ITERATION] >= status[MAX_ITERATIONS]:
            return FAILED
        status[ITERATION] += 1
        for i in range(copies):
            base = HEADER + PER_COPY * i
            if status[base + 4]:
                product(maps, slot_of(sets, status[base], status[base + 1]), data[i], both[i], gemv, sizes)
        settled = True          # a copy whose set holds is settled: its u is this set's minimiser
        for i in range(copies):
            base = HEADER + PER_COPY * i
            if status[base + 4]:
                key0, key1 = bound_key(v, c_lo, c_hi, i, n)
                if key0 != status[base] or key1 != status[base + 1]:
                    status[base], status[base + 1] = key0, key1
                    settled = False
                else:
                    status[base + 4] = 0
        if settled:
            if status[HAS_PREVIOUS]:
                for i in range(copies):
                    base = HEADER + PER_COPY * i
                    cell = find(following, status[base + 2], status[base + 3])
                    if following[cell, 0] == EMPTY:
                        if status[FOLLOWING_COUNT] >= status[FOLLOWING_CAPACITY]:
                            following[:, 0] = EMPTY
                            status[FOLLOWING_COUNT] = 0
                            cell = find(following, status[base + 2], status[base + 3])
                        status[FOLLOWING_COUNT] += 1
                    following[cell, 0], following[cell, 1] = status[base + 2], status[base + 3]
                    following[cell, 2], following[cell, 3] = status[base], status[base + 1]
            for i in range(copies):
                base = HEADER + PER_COPY * i
                status[base + 2], status[base + 3] = status[base], status[base + 1]
            status[HAS_PREVIOUS], status[PHASE] = 1, START
            return SETTLED


@numba.njit(cache=True, nogil=True)
def add_set(sets, key0, key1, slot):
    """Records a working set's slot (or SINGULAR)."""
    cell = find(sets, key0, key1)
    sets[cell, 0], sets[cell, 1], sets[cell, 2] = key0, key1, slot


@numba.njit(cache=True, nogil=True)
def gemv_product(maps, slot, row, out, gemv, sizes):
    """``product`` called from Python (its check)."""
    product(maps, slot, row, out, gemv, sizes)
