"""What the simulator knows and the robot does not: one cycle's ground truth, world frame.

The judge (evaluation/) and the node's ground-truth topics read it; the controller never does.
The world takes a ``TruthSample`` (PyBullet's figures as plain floats and tuples; the hardware
process sends it packed, ``pack_truth_sample``) and ``TruthModel`` turns it into a
``GroundTruth`` wherever it is read; in the hardware process's set-up that is the manager's
side, off the simulation's critical path. Units: m, s, N, rad.
"""
from array import array
from dataclasses import dataclass
from itertools import chain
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


@dataclass(frozen=True)
class TruthSample:
    """A cycle's ground truth as PyBullet gives it (world frame). A frame is (position (3,),
    rotation matrix (9,) row by row); a contact is (link name, row) with the row (15,): normal
    force, the normal on the plane toward the robot (3,), the two friction forces each followed
    by its direction (3,), and the point on the robot (3,)."""
    time: float                       # s of simulated time
    base: tuple                       # the base link's inertial frame (PyBullet's base pose)
    base_twist: tuple                 # ((3,) m/s of the base's CoM, (3,) rad/s), world
    link_coms: tuple                  # (3,) every link's CoM, the base's first, in PyBullet's link order
    soles: dict                       # side -> the sole link's frame
    contacts: tuple                   # the last substep's robot-ground contacts
    cycle_pressure: Optional[tuple]   # (sum fz N, sum fz x, sum fz y N.m) over the last cycle's substeps
    cycle_foot_force: dict            # side -> mean normal force (N) over the last cycle's substeps


CONTACT_ROW = 15      # floats of a TruthSample contact's row


def pack_truth_sample(sample):
    """A TruthSample as one buffer of float64 and what is not a float (the contacts' link names,
    the links' count, whether the cycle had any pressure, the feet's mean forces): what the
    hardware process sends, a fraction of the pickling of its tuples. ``unpack_truth_sample``
    gives the same values back, to the bit."""
    (base_position, base_rotation), (linear, angular) = sample.base, sample.base_twist
    left, right = sample.soles['left'], sample.soles['right']
    floats = array('d', chain((sample.time,), base_position, base_rotation, linear, angular,
                              chain.from_iterable(sample.link_coms), left[0], left[1], right[0], right[1],
                              chain.from_iterable(row for _, row in sample.contacts), sample.cycle_pressure or ()))
    return (floats.tobytes(), tuple(name for name, _ in sample.contacts), len(sample.link_coms),
            sample.cycle_pressure is not None, sample.cycle_foot_force)


def unpack_truth_sample(packed):
    """The TruthSample of ``pack_truth_sample``'s output (its floats as Python floats)."""
    buffer, names, links, pressure, foot_force = packed
    v = array('d', buffer).tolist()
    i = 1 + 12 + 6
    coms = tuple(tuple(v[k:k + 3]) for k in range(i, i + 3 * links, 3))
    i += 3 * links
    soles = {}
    for side in ('left', 'right'):
        soles[side] = (tuple(v[i:i + 3]), tuple(v[i + 3:i + 12]))
        i += 12
    contacts = tuple((name, tuple(v[i + CONTACT_ROW * k:i + CONTACT_ROW * (k + 1)])) for k, name in enumerate(names))
    i += CONTACT_ROW * len(names)
    return TruthSample(v[0], (tuple(v[1:4]), tuple(v[4:13])), (tuple(v[13:16]), tuple(v[16:19])), coms, soles,
                       contacts, v[i:i + 3] if pressure else None, foot_force)


def frame_matrix(frame):
    """The 4x4 pose of a (position, row-major rotation) frame."""
    p, r = frame
    return np.array((r[0], r[1], r[2], p[0], r[3], r[4], r[5], p[1], r[6], r[7], r[8], p[2],
                     0.0, 0.0, 0.0, 1.0)).reshape(4, 4)


class TruthModel:
    """The world's constants that turn a TruthSample into a GroundTruth: the links' masses (kg,
    the base's first, as the sample's link_coms), the base link frame in its inertial frame (4x4)
    and the feet's link names (side -> name)."""

    def __init__(self, masses, base_from_inertial, foot_links):
        self.masses = np.asarray(masses, dtype=float)
        self.total_mass = self.masses.sum()
        self.base_from_inertial = np.asarray(base_from_inertial, dtype=float)
        self.foot_links = dict(foot_links)
        self._feet = set(self.foot_links.values())

    def truth(self, sample):
        """The GroundTruth of a TruthSample."""
        names, points, normal, forces = self.contact_arrays(sample.contacts)
        wrenches = self.foot_wrenches(names, points, normal, forces)
        feet = {side: FootTruth(w['force'], w['normal_force'], w['cop'], float(sample.cycle_foot_force[side]))
                for side, w in wrenches.items()}
        com = self.masses @ np.array(sample.link_coms) / self.total_mass
        linear, angular = sample.base_twist
        return GroundTruth(sample.time, frame_matrix(sample.base) @ self.base_from_inertial,
                           (np.asarray(linear), np.asarray(angular)),
                           {side: frame_matrix(sample.soles[side]) for side in ('left', 'right')}, feet,
                           cycle_zmp(sample.cycle_pressure), contact_zmp(points, normal), self.non_sole(names),
                           float(normal.sum()), com)

    @staticmethod
    def contact_arrays(contacts):
        """Link names, points (n, 3) on the robot, normal forces (n,) and force vectors (n, 3) on
        the robot, world frame, of a sample's contacts."""
        if not contacts:
            return [], np.zeros((0, 3)), np.zeros(0), np.zeros((0, 3))
        rows = np.array([row for _, row in contacts])
        forces = rows[:, 0:1] * rows[:, 1:4] + rows[:, 4:5] * rows[:, 5:8] + rows[:, 8:9] * rows[:, 9:12]
        return [name for name, _ in contacts], rows[:, 12:15], rows[:, 0], forces

    def foot_wrenches(self, names, points, normal, forces):
        """Per foot: total force (N, world), normal force (N), centre of pressure (world) or None."""
        out = {}
        for side, link in self.foot_links.items():
            mine = [i for i, name in enumerate(names) if name == link]
            if mine and mine[-1] - mine[0] + 1 == len(mine):   # PyBullet lists a link's contacts together:
                mine = slice(mine[0], mine[-1] + 1)             # views of the same values, no copies
            fz = float(normal[mine].sum())
            # (the product on fresh arrays, as fancy indexing made them: BLAS sums an offset view
            # in another order, a last bit apart)
            cop = normal[mine].copy() @ points[mine].copy() / fz if fz > 1e-9 else None
            out[side] = {'force': forces[mine].sum(axis=0), 'normal_force': fz, 'cop': cop}
        return out

    def non_sole(self, names):
        """Names of links other than the feet among ``names``, sorted, each once."""
        return sorted({name for name in names if name not in self._feet})


def cycle_zmp(pressure):
    """The ZMP (world x, y) of the ground's push summed over a cycle's substeps, or None in the air."""
    if pressure is None or pressure[0] <= 1e-9:
        return None
    fz, mx, my = pressure
    return np.array([mx / fz, my / fz])


def contact_zmp(points, normal):
    """The ZMP (world x, y) of contact points (n, 3) and their normal forces (n,), or None."""
    fz = normal.sum()
    if fz <= 1e-9:
        return None
    return (normal @ points)[:2] / fz
