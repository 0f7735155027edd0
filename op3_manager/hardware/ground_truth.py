"""What the simulator knows and the robot does not: one cycle's ground truth, world frame.

The judge (evaluation/) and the node's ground-truth topics read it; the controller never does.
Units: m, s, N, rad.
"""
from dataclasses import dataclass
from typing import Dict, Optional, Tuple

import numpy as np


@dataclass(frozen=True)
class FootTruth:
    """The ground's push on one foot."""
    force: np.ndarray            # (3,) N, world axes, the last physics substep's contact forces
    normal_force: float          # N, the last substep's
    cop: Optional[np.ndarray]    # (3,) world, the last substep's centre of pressure; None without contact
    cycle_normal_force: float    # N, the mean over the cycle's substeps


@dataclass(frozen=True)
class GroundTruth:
    time: float                          # s of simulated time
    torso_pose: np.ndarray               # 4x4 world pose of body_link
    torso_twist: Tuple[np.ndarray, np.ndarray]   # (linear m/s of the torso's CoM, angular rad/s), world
    sole_poses: Dict[str, np.ndarray]    # 'left' / 'right' -> 4x4 world pose of the sole frame
    feet: Dict[str, FootTruth]           # 'left' / 'right'
    zmp: Optional[np.ndarray]            # (2,) the cycle's ZMP (contact forces over its substeps); None in the air
    zmp_last_substep: Optional[np.ndarray]   # (2,) the last substep's contact ZMP alone
    non_sole_contacts: list              # names of links other than the feet touching the ground
    normal_force: float                  # N, the last substep's total
    com: np.ndarray                      # (3,) the whole-body CoM, world
