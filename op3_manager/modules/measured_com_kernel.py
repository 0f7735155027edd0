"""state_estimation.measured_com's arithmetic compiled (numba, cached on disk), the same to the bit
as its numpy: some twenty numpy calls on 3-vectors and 3x3s each cycle, whose per-call cost was
most of the disturbance observer's time (145 us in the walking cycle in a slow hour).

The bits are kept as in robot/kinematics_kernel.py: elementwise steps in numpy's order, the
matrix-matrix products as OpenBLAS's fused multiply-add chains, the matrix-vector products and
the dot products through numpy's own cblas_dgemv and cblas_ddot with the arguments numpy passes.
state_estimation.py compares this kernel with its numpy at its first call and uses it only where
they agree, and only for the operand layouts that check covers.
Frames and units as state_estimation.measured_com: the support sole's frame, odom; metres.
"""
import numba
import numpy as np
from numba.core import types

from op3_manager.modules.torso_levelling import axis_angle_matrix
from op3_manager.native_calls import foreign_call
from op3_manager.robot.kinematics_kernel import COLUMN_MAJOR, BlasBinding, call_gemv, fma_product, same_bits

_call_double = foreign_call(types.float64)


@numba.njit(inline='always')
def _ddot(address, a, b, sizes):
    """a . b of two contiguous 3-vectors through cblas_ddot, as numpy's dot calls it."""
    sizes[0], sizes[1], sizes[2] = 3, 1, 1
    return _call_double(address, (sizes[0], a.ctypes.data, sizes[1], b.ctypes.data, sizes[2]))


@numba.njit(cache=True, nogil=True)
def measured_com_kernel(com_in_sole, torso_rotation, sole_pose, quaternion, use_imu, gemv, ddot, sizes):
    """The CoM in odom (3,): com_in_sole (3,) and torso_rotation (3, 3, its rows 4 or 3 apart in
    memory) in the sole's frame, sole_pose (4, 4) C-contiguous, the IMU's (x, y, z, w) if use_imu."""
    com = com_in_sole.copy()
    if use_imu:
        x, y, z, w = quaternion[0], quaternion[1], quaternion[2], quaternion[3]
        b = np.array([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)])   # the IMU's vertical
        a = np.array([torso_rotation[2, 0], torso_rotation[2, 1], torso_rotation[2, 2]])  # the chain's
        v = np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])
        c = _ddot(ddot, a, b, sizes)
        tilt = np.eye(3)
        if np.sqrt(_ddot(ddot, v, v, sizes)) >= 1e-12:
            k = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
            squared = np.empty((3, 3))
            fma_product(k, k, squared)
            for i in range(3):
                for j in range(3):
                    tilt[i, j] = (tilt[i, j] + k[i, j]) + squared[i, j] / (1.0 + c)
        turned = np.empty((3, 3))
        fma_product(torso_rotation, tilt, turned, True)
        back = np.empty((3, 3))
        fma_product(turned, torso_rotation, back, True)
        call_gemv(gemv, COLUMN_MAJOR, 3, 3, back.ctypes.data, 3, com_in_sole.ctypes.data, 1, com.ctypes.data, sizes)
    point = np.array([com[0], com[1], com[2], 1.0])
    out = np.empty(4)
    call_gemv(gemv, COLUMN_MAJOR, 4, 4, sole_pose.ctypes.data, 4, point.ctypes.data, 1, out.ctypes.data, sizes)
    return out[:3].copy()


class CompiledMeasuredCom:
    """The kernel bound to this process's BLAS; ``build`` gives None where it cannot be found."""

    def __init__(self, blas):
        self._gemv, self._ddot, self._sizes = blas['dgemv'], blas['ddot'], blas.sizes
        self._no_quaternion = np.zeros(4)

    @classmethod
    def build(cls):
        blas = BlasBinding.of_numpy('dgemv', 'ddot')
        return None if blas is None else cls(blas)

    @staticmethod
    def handles(com_in_sole, torso_rotation, sole_pose):
        """Whether the operands have the layouts ``matches`` checks (numpy's BLAS calls depend on them)."""
        return (com_in_sole.dtype == np.float64 and com_in_sole.shape == (3,) and com_in_sole.flags.c_contiguous
                and torso_rotation.dtype == np.float64 and torso_rotation.shape == (3, 3)
                and torso_rotation.strides in ((32, 8), (24, 8))
                and sole_pose.dtype == np.float64 and sole_pose.shape == (4, 4) and sole_pose.flags.c_contiguous)

    def measured_com(self, com_in_sole, torso_rotation, sole_pose, imu_quaternion):
        quaternion = self._no_quaternion if imu_quaternion is None else np.asarray(imu_quaternion, dtype=float)
        return measured_com_kernel(com_in_sole, torso_rotation, sole_pose, quaternion, imu_quaternion is not None,
                                   self._gemv, self._ddot, self._sizes)

    def matches(self, numpy_measured_com, samples=16):
        """Whether the kernel gives numpy_measured_com's (state_estimation's numpy) CoM to the bit,
        on random tilts and poses with the layouts ``handles`` admits, read-only or not, with and
        without the IMU (each a specialization numba loads: here, ahead of the loop)."""
        rng = np.random.default_rng(0)
        for k in range(samples):
            frame = np.eye(4)
            frame[:3, :3] = _random_rotation(rng, 0.3)
            com_in_sole = rng.normal([0.0, 0.0, 0.2], 0.03)
            if k % 4 < 2:     # read-only, as a kept support task's (numba compiles it apart)
                for value in (com_in_sole, frame):
                    value.flags.writeable = False
            torso_rotation = frame[:3, :3] if k % 2 else np.ascontiguousarray(frame[:3, :3])
            sole_pose = np.eye(4)
            sole_pose[:3, :3], sole_pose[:3, 3] = _random_rotation(rng, 3.0), rng.normal(0.0, 1.0, 3)
            axis = rng.normal(0.0, 1.0, 3)
            half = 0.5 * rng.normal(0.0, 0.1)
            imu = None if k % 4 == 3 else tuple(np.append(np.sin(half) * axis / np.linalg.norm(axis), np.cos(half)))
            compiled = self.measured_com(com_in_sole, torso_rotation, sole_pose, imu)
            if not same_bits(compiled, numpy_measured_com((com_in_sole, torso_rotation), sole_pose, imu)):
                return False
        return True


def _random_rotation(rng, scale):
    """A rotation of a random axis by an angle of about ``scale`` rad."""
    axis = rng.normal(0.0, 1.0, 3)
    return axis_angle_matrix(axis / np.linalg.norm(axis), rng.normal(0.0, scale))
