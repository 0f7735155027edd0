"""A cycle's IS-MPC problem gathered from its plan's table and solved in one compiled call (numba,
cached on disk): what lip_mpc.LipMpc.solve_at does through BlockedReferences.data, LipMpc._finish
and the active set of box_qp_kernel.py, with the same bits (the gather copies, and the state's
two terms are the same scalar operations in the same order).
Units and frames as lip_mpc.py: metres, seconds, the MPC's frame (odom).
"""
import numba

from op3_manager.modules.box_qp_kernel import active_set_kernel

# constants: the rate term's factor 2 beta, decay^N, eta
RATE, DECAY_N, ETA = 0, 1, 2


@numba.njit(cache=True, nogil=True)
def cycle_kernel(table, index, k, state_x, state_y, last_zmp, tails, tail_row, constants, row,
                 maps, sets, following, both, status, gemv, sizes):
    """Start cycle ``k``'s packed data into ``row`` (2, 3 blocks + 1 + 2 blocks: g, b, lo, hi, then
    the bounds times the penalty; table[index + k] as BlockedReferences.data gathers it), its
    state's terms added (per axis: g[0] -= 2 beta last_zmp, b = x + xdot / eta - decay^N tail, the
    tail tails[tail_row]), then box_qp_kernel.active_set_kernel on it (the same result codes)."""
    copies, columns = index.shape
    for axis in range(copies):
        for j in range(columns):
            row[axis, j] = table[index[axis, j] + k]
    blocks = both.shape[1] // 2
    width = 3 * blocks + 1
    for axis in range(copies):
        state = state_x if axis == 0 else state_y
        row[axis, 0] -= constants[RATE] * last_zmp[axis]
        row[axis, blocks] = state[0] + state[1] / constants[ETA] - constants[DECAY_N] * tails[tail_row, axis]
    return active_set_kernel(row[:, :width], row[:, width:width + blocks], row[:, width + blocks:], maps, sets,
                             following, both, status, gemv, sizes)
