"""The deflection feed-forward's joint torques (kinematic_control.KinematicController.deflection)
compiled (numba, cached on disk), the same to the bit as its numpy: some twenty numpy calls on
(6, 3) arrays each cycle.

The bits are kept as in robot/kinematics_kernel.py: elementwise steps in numpy's order, the
matrix-vector products through numpy's own cblas_dgemv with the arguments numpy passes for the
operands' layouts. kinematic_control.py compares this kernel with its numpy when it is built
and uses it only where they agree.
Frames and units as the deflection: the base frame (body_link); N, m, N.m.
"""
import numba
import numpy as np

from op3_manager.robot.kinematics import cross
from op3_manager.robot.kinematics_kernel import COLUMN_MAJOR, BlasBinding, call_gemv, same_bits


@numba.njit(cache=True, nogil=True)
def leg_torques_kernel(frames, legs, axes, soles, support, support_weight, force, cop, use_cop, gemv, sizes):
    """(12,) the leg joints' torques (left leg then right) of the ground's push ``force`` (3,) shared
    between the soles: ``support`` (0 left, 1 right) carries ``support_weight`` of it at its centre,
    or at ``cop`` (3,) in its frame if use_cop and it carries all; legs (2, 6) the joints' links,
    axes (2, 6, 3) their axes in their links' frames, soles (2,) the soles' links."""
    torque = np.zeros(12)
    for turn in range(2):
        side = support if turn == 0 else 1 - support
        share = support_weight if turn == 0 else 1.0 - support_weight
        if share <= 1e-6:
            continue
        turned = np.empty((6, 3))       # frames[links, :3, :3] @ axis[links, :, None]
        rotation = np.empty((3, 3))     # (a fancy-indexed copy: rows 3 apart)
        for j in range(6):
            link = legs[side, j]
            for r in range(3):
                for c in range(3):
                    rotation[r, c] = frames[link, r, c]
            call_gemv(gemv, COLUMN_MAJOR, 3, 3, rotation.ctypes.data, 3, axes[side, j].ctypes.data, 1,
                      turned[j].ctypes.data, sizes)
        sole = soles[side]
        point = np.array([frames[sole, 0, 3], frames[sole, 1, 3], frames[sole, 2, 3]])
        if use_cop and turn == 0 and share >= 1.0 - 1e-6:
            at_cop = np.empty(3)        # sole[:3, :3] @ cop (a view: rows 4 apart)
            call_gemv(gemv, COLUMN_MAJOR, 3, 3, frames[sole].ctypes.data, 4, cop.ctypes.data, 1, at_cop.ctypes.data,
                      sizes)
            point = np.array([point[0] + at_cop[0], point[1] + at_cop[1], point[2] + at_cop[2]])
        moment_arms = np.empty((6, 3))  # -(axis x lever)
        for j in range(6):
            link = legs[side, j]
            a0, a1, a2 = turned[j, 0], turned[j, 1], turned[j, 2]
            b0, b1, b2 = point[0] - frames[link, 0, 3], point[1] - frames[link, 1, 3], point[2] - frames[link, 2, 3]
            moment_arms[j, 0] = -(a1 * b2 - a2 * b1)
            moment_arms[j, 1] = -(a2 * b0 - a0 * b2)
            moment_arms[j, 2] = -(a0 * b1 - a1 * b0)
        pushed = np.array([share * force[0], share * force[1], share * force[2]])
        side_torque = np.empty(6)
        call_gemv(gemv, COLUMN_MAJOR, 3, 6, moment_arms.ctypes.data, 3, pushed.ctypes.data, 1, side_torque.ctypes.data,
                  sizes)
        for j in range(6):
            torque[6 * side + j] = side_torque[j]
    return torque


class CompiledLegTorques:
    """The kernel bound to one Kinematics' legs and to this process's BLAS; ``build`` gives None
    where that BLAS cannot be found."""

    def __init__(self, kinematics, blas):
        kin = kinematics
        self._gemv, self._sizes = blas['dgemv'], blas.sizes
        self._legs = np.array([kin.leg_links['left'], kin.leg_links['right']])
        self._axes = np.ascontiguousarray(kin.axis[self._legs])
        self._soles = np.array([kin.sole_index['left'], kin.sole_index['right']])
        self._no_cop = np.zeros(3)

    @classmethod
    def build(cls, kinematics):
        blas = BlasBinding.of_numpy('dgemv')
        return None if blas is None else cls(kinematics, blas)

    def leg_torques(self, frames, support, support_weight, force, cop):
        """The 12 torques (N.m) of ``force`` (3,) shared from ``support`` ('left' or 'right'), at
        ``cop`` (3,) in the support sole's frame or None."""
        use_cop = cop is not None
        cop = self._no_cop if cop is None else np.ascontiguousarray(cop, dtype=float)
        return leg_torques_kernel(frames, self._legs, self._axes, self._soles, 0 if support == 'left' else 1,
                                  float(support_weight), np.ascontiguousarray(force, dtype=float), cop, use_cop,
                                  self._gemv, self._sizes)

    def matches(self, kinematics, numpy_leg_torques, samples=12):
        """Whether the kernel gives numpy_leg_torques' (kinematic_control's numpy) torques to the
        bit, on random joints, shares, forces and CoPs, on read-only frames (as Kinematics keeps
        them) and writeable ones."""
        rng = np.random.default_rng(0)
        model = kinematics.model
        for k in range(samples):
            q = model.init_pose() + rng.normal(0.0, 0.1, len(model.joint_names))
            frames = kinematics.frames(q) if k % 2 else kinematics._numpy_frames(q)
            support = 'left' if k % 4 < 2 else 'right'
            weight = (1.0, 0.0, 0.6, 1.0)[k % 4]
            force = rng.normal([0.0, 0.0, 30.0], 3.0)
            cop = rng.normal(0.0, 0.02, 3) if k % 3 else None
            if not same_bits(self.leg_torques(frames, support, weight, force, cop),
                             numpy_leg_torques(frames, support, weight, force, cop)):
                return False
        return True


def numpy_leg_torques(kinematics, frames, support, support_weight, force, cop):
    """leg_torques_kernel in numpy: the deflection's own arithmetic (its reference)."""
    torque = np.zeros(12)
    other = 'right' if support == 'left' else 'left'
    for side, share in ((support, support_weight), (other, 1.0 - support_weight)):
        if share <= 1e-6:
            continue
        cols = slice(0, 6) if side == 'left' else slice(6, 12)
        links = kinematics.leg_links[side]
        axes = (frames[links, :3, :3] @ kinematics.axis[links, :, None])[:, :, 0]
        sole = frames[kinematics.sole_index[side]]
        point = sole[:3, 3]
        if cop is not None and side == support and share >= 1.0 - 1e-6:
            point = point + sole[:3, :3] @ cop
        lever = point - frames[links, :3, 3]
        torque[cols] = -cross(axes, lever) @ (share * force)
    return torque
