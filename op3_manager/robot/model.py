"""The OP3 robot model: its joint table and link inertias, read from the URDF and config.

Units: radians, metres, kilograms. Knows nothing of ROS or PyBullet.
"""
import math
from dataclasses import dataclass

import numpy as np
from urdf_parser_py.urdf import URDF

from op3_manager import config as cfg


@dataclass(frozen=True)
class JointInfo:
    """One actuated joint: its Dynamixel id, limits (rad, N.m, rad/s) and init-pose angle (rad)."""
    name: str
    dxl_id: int
    lower: float
    upper: float
    effort: float
    velocity: float
    init: float

    def clamp(self, position):
        """The position (rad) clipped into [lower, upper]."""
        return min(max(position, self.lower), self.upper)


class RobotModel:
    """The parsed URDF plus the joint table, ordered by Dynamixel id."""

    def __init__(self, urdf_xml, robot_config):
        self.config = robot_config
        self.urdf = _parse_quietly(urdf_xml)
        self.urdf_xml = urdf_xml
        ids = robot_config['joint_ids']
        init = robot_config['init_pose_deg']
        by_name = {j.name: j for j in self.urdf.joints}
        joints = []
        for name, dxl_id in sorted(ids.items(), key=lambda kv: kv[1]):
            if name not in by_name:
                raise ValueError('joint %r of the config is not in the URDF' % name)
            lim = by_name[name].limit
            joints.append(JointInfo(name, int(dxl_id), float(lim.lower), float(lim.upper),
                                    float(lim.effort), float(lim.velocity),
                                    math.radians(float(init.get(name, 0.0)))))
        self.joints = joints
        self.joint_names = [j.name for j in joints]
        self.joint_index = {n: i for i, n in enumerate(self.joint_names)}
        self.by_name = {j.name: j for j in joints}
        self.base_link = robot_config['base_link']
        self.sole_links = dict(robot_config['soles'])
        # the link that carries each sole (its collision box is the sole)
        self.foot_links = {side: self.urdf.parent_map[link][1] for side, link in self.sole_links.items()}
        self.sole_size = tuple(float(v) for v in robot_config['sole_size'])
        self.legs = {side: list(names) for side, names in robot_config['legs'].items()}
        self.leg_joints = self.legs['left'] + self.legs['right']

    @classmethod
    def load(cls, robot_config=None):
        """The OP3 from config/robot.yaml and urdf/op3.urdf."""
        robot_config = robot_config or cfg.load_yaml('robot.yaml')['robot']
        with open(cfg.package_path(robot_config['urdf'])) as f:
            return cls(f.read(), robot_config)

    @property
    def total_mass(self):
        """Sum of all link masses (kg)."""
        return sum(link.inertial.mass for link in self.urdf.links if link.inertial is not None)

    def init_pose(self):
        """The init pose as an array in joint-table order (rad)."""
        return np.array([j.init for j in self.joints])

    def lower_limits(self, names=None):
        return np.array([self.by_name[n].lower for n in (names or self.joint_names)])

    def upper_limits(self, names=None):
        return np.array([self.by_name[n].upper for n in (names or self.joint_names)])


def _parse_quietly(urdf_xml):
    """urdf_parser_py prints a line per unknown tag; our URDF has none, but stay quiet anyway."""
    import contextlib
    import io
    with contextlib.redirect_stderr(io.StringIO()):
        return URDF.from_xml_string(urdf_xml)
