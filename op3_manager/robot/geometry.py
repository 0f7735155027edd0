"""Planar pose helpers: rotations about z and 4x4 poses from a position and a yaw (m, rad)."""
import numpy as np


def yaw_matrix(yaw):
    """The 3x3 rotation of ``yaw`` (rad) about z."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def pose_matrix(xyz, yaw):
    """The 4x4 pose at position ``xyz`` (m) turned ``yaw`` (rad) about z."""
    m = np.eye(4)
    m[:3, :3] = yaw_matrix(yaw)
    m[:3, 3] = xyz
    return m
