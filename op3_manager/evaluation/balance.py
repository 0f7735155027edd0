"""Judging a run on PyBullet's ground truth: falls, the measured ZMP against the support
polygon, foot landings against the plan, the distance walked.

Inputs are GroundTruth snapshots (hardware/ground_truth.py; the ZMP is the cycle's: the
contact forces averaged over its physics substeps) in the world frame, with
a label of what the robot was doing ('stand', 'standing', 'walk', 'sit', or anything else);
the plan's footsteps are in the walk frame, placed in the world by the feet's true poses when
the walk started (origin between the soles, x along the left sole). Units: m, s, N, degrees.
"""
import math

import numpy as np

from op3_manager.robot.kinematics import yaw_of
from op3_manager.robot.support import signed_distance, support_polygon


def tilt_deg(pose):
    """The angle (deg) between a 4x4 pose's z axis and the vertical."""
    return math.degrees(math.acos(max(-1.0, min(1.0, pose[2, 2]))))


def walk_frame_in_world(left_pose, right_pose):
    """The walk frame's world pose from the two soles' world poses at the walk's start."""
    yaw = yaw_of(left_pose)
    m = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    m[:2, :2] = [[c, -s], [s, c]]
    m[:2, 3] = 0.5 * (left_pose[:2, 3] + right_pose[:2, 3])
    return m


class BalanceJudge:
    def __init__(self, sole_size, params):
        self.sole_size = tuple(sole_size)
        self.p = dict(params)
        self.samples = 0
        self.zmp_inside = 0
        self.zmp_worst = -np.inf   # over the samples with a ZMP and a sole in contact
        self.samples_without_zmp = 0  # no ZMP or no sole in contact: counted as outside
        self.max_tilt = 0.0
        self.min_height_standing = np.inf
        self.max_sole_tilt = {}
        self.non_sole_contacts = set()
        self.in_contact = {'left': True, 'right': True}
        self.peak_height = {'left': 0.0, 'right': 0.0}   # the sole's highest since it lost contact
        self.contact_flickers = 0   # contact lost and regained without the sole rising: not a step
        self.pending_landing = {}
        self.landings = {'left': [], 'right': []}
        self.walk_start = None
        self.start_middle = None
        self.last_walk_middle = None
        self.labels = set()
        self._last_zmp = None        # this cycle's measured ZMP (world x, y), for the tracking error
        self.zmp_errors = []         # m: |measured ZMP - the MPC's first ZMP| of each walking cycle

    def record(self, t, truth, label):
        """One cycle's ground truth while the robot does ``label``."""
        self.labels.add(label)
        torso = truth.torso_pose
        self.max_tilt = max(self.max_tilt, tilt_deg(torso))
        if label in ('standing', 'walk'):
            self.min_height_standing = min(self.min_height_standing, torso[2, 3])
        self.non_sole_contacts.update(truth.non_sole_contacts)
        soles = truth.sole_poses
        contact = []
        for side in ('left', 'right'):
            force = truth.feet[side].normal_force
            if self.in_contact[side] and force < self.p['contact_off']:
                self.in_contact[side] = False
                self.peak_height[side] = soles[side][2, 3]
            elif not self.in_contact[side] and force > self.p['contact_on']:
                self.in_contact[side] = True
                if label == 'walk' and self.peak_height[side] >= self.p['min_step_height']:
                    self.pending_landing[side] = t + self.p['landing_settle']
                elif label == 'walk':
                    self.contact_flickers += 1
            elif not self.in_contact[side]:
                self.peak_height[side] = max(self.peak_height[side], soles[side][2, 3])
            if side in self.pending_landing and t >= self.pending_landing[side]:
                del self.pending_landing[side]
                self.landings[side].append(soles[side][:2, 3].copy())
            if force > self.p['contact_on']:
                self.max_sole_tilt[label] = max(self.max_sole_tilt.get(label, 0.0), tilt_deg(soles[side]))
            # the ZMP is the cycle's (the ground's push averaged over its substeps): its support
            # polygon holds every sole that carried weight during the cycle
            if truth.feet[side].cycle_normal_force > self.p['contact_off']:
                contact.append(soles[side])
        if label == 'walk' and self.walk_start is None:
            self.walk_start = walk_frame_in_world(soles['left'], soles['right'])
            self.start_middle = 0.5 * (soles['left'][:2, 3] + soles['right'][:2, 3])
        if label == 'walk':
            self.last_walk_middle = 0.5 * (soles['left'][:2, 3] + soles['right'][:2, 3])
        self.samples += 1
        zmp = truth.zmp
        self._last_zmp = zmp if label == 'walk' else None
        if zmp is None or not contact:
            distance = np.inf
        else:
            distance = signed_distance(support_polygon(contact, self.sole_size), zmp)
        if np.isfinite(distance):
            self.zmp_worst = max(self.zmp_worst, distance)
        else:
            self.samples_without_zmp += 1
        if distance <= self.p['zmp_tolerance']:
            self.zmp_inside += 1

    def record_zmp_command(self, zmp_world):
        """The MPC's first ZMP of this cycle (world x, y; the controller's odom frame placed in the
        world at the true torso): its distance to the measured ZMP joins the tracking error."""
        if self._last_zmp is not None and zmp_world is not None and len(self.zmp_errors) < 200000:
            self.zmp_errors.append(float(np.hypot(*(np.asarray(self._last_zmp) - np.asarray(zmp_world)[:2]))))

    def landed_poses(self):
        """Every landing so far as a flat 4x4 world pose at the sole's position (both feet, in
        the order they happened per foot: left ones first)."""
        out = []
        for side in ('left', 'right'):
            for p in self.landings[side]:
                m = np.eye(4)
                m[:2, 3] = p
                out.append(m)
        return out

    def summary(self, planned_steps=(), planned_distance=None):
        """The verdicts and figures; planned_steps are (side, x, y) in the walk frame."""
        out = {
            'samples': self.samples,
            'zmp_inside_ratio': self.zmp_inside / self.samples if self.samples else 0.0,
            'zmp_worst_excursion_m': float(max(self.zmp_worst, 0.0)) if np.isfinite(self.zmp_worst) else None,
            'samples_without_zmp': self.samples_without_zmp,
            'max_torso_tilt_deg': self.max_tilt,
            'min_torso_height_standing_m': (float(self.min_height_standing) if np.isfinite(self.min_height_standing)
                                            else None),
            'max_sole_tilt_in_contact_deg': dict(self.max_sole_tilt),
            'non_sole_ground_contacts': sorted(self.non_sole_contacts),
        }
        if self.zmp_errors:
            errors = np.asarray(self.zmp_errors)
            out['zmp_tracking_error_m'] = {'mean': float(errors.mean()), 'p95': float(np.percentile(errors, 95)),
                                           'max': float(errors.max()), 'samples': int(errors.size)}
        lowest = out['min_torso_height_standing_m']
        fell = bool(self.non_sole_contacts) or self.max_tilt > self.p['max_tilt_deg'] or (
            lowest is not None and lowest < self.p['min_torso_height'])
        out['fell'] = fell
        landings = []
        if self.walk_start is not None:
            per_side = {'left': 0, 'right': 0}
            for side, x, y in planned_steps:
                planned = (self.walk_start @ np.array([x, y, 0.0, 1.0]))[:2]
                i = per_side[side]
                per_side[side] += 1
                actual = self.landings[side][i] if i < len(self.landings[side]) else None
                landings.append({'side': side, 'planned': planned.tolist(),
                                 'landed': None if actual is None else actual.tolist(),
                                 'error_m': None if actual is None else float(np.linalg.norm(actual - planned))})
            out['distance_walked_m'] = float(np.linalg.norm(self.last_walk_middle - self.start_middle))
        out['landings'] = landings
        out['steps_taken'] = sum(1 for landing in landings if landing['landed'] is not None)
        errors = [landing['error_m'] for landing in landings if landing['error_m'] is not None]
        out['max_landing_error_m'] = max(errors) if errors else None
        out['extra_touchdowns'] = sum(len(v) for v in self.landings.values()) - out['steps_taken']
        out['contact_flickers'] = self.contact_flickers
        if planned_distance is not None:
            out['planned_distance_m'] = planned_distance
        verdicts = {
            'no_fall': not fell,
            'zmp_inside': out['zmp_inside_ratio'] >= self.p['zmp_inside_ratio'],
            'landings': bool(landings) and all(
                landing['error_m'] is not None and landing['error_m'] <= self.p['landing_tolerance']
                for landing in landings),
            'distance': planned_distance is not None and 'distance_walked_m' in out and
            abs(out['distance_walked_m'] - planned_distance) <= self.p['distance_tolerance'],
        }
        out['verdicts'] = verdicts
        return out
