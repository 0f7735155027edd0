"""Gyro damping (ROBOTIS' walking balance feedback, in the model's own axes).

Each leg joint named in the gains gets a goal offset against the torso's measured angular
velocity (the IMU's gyro, turned into body_link axes): with the foot on the ground, turning the
joint by dq turns the torso by -dq about the joint's axis, so the offset
dq = gain (axis . omega) turns the torso against its rotation (the servo's stiffness makes the
offset a damping torque). ROBOTIS' op3_walking_module does this with its own direction table
on hip roll, knee, ankle pitch and ankle roll (gain 0.05 x its balance_*_gain parameters).
Gains in rad of goal per rad/s, by joint kind (the joint's name without its l_/r_ prefix).
"""
import numpy as np


class GyroDamping:
    def __init__(self, kinematics, gains):
        """``kinematics``: robot/kinematics.Kinematics; ``gains``: {joint kind: rad per rad/s}."""
        self.kin = kinematics
        self.gains = {kind: float(value) for kind, value in gains.items()}
        legs = kinematics.model.legs
        self.joints = []          # (joint name, link index, gain)
        for side, names in legs.items():
            for name, link in zip(names, kinematics.leg_links[side]):
                kind = name.split('_', 1)[1]
                if self.gains.get(kind, 0.0) != 0.0:
                    self.joints.append((name, int(link), self.gains[kind]))

    def offsets(self, q, gyro_body):
        """{joint name: goal offset (rad)} for the joints q (rad) and the torso's angular
        velocity (rad/s, body_link axes)."""
        frames = self.kin.frames(q)
        omega = np.asarray(gyro_body, dtype=float)
        out = {}
        for name, link, gain in self.joints:
            axis = frames[link, :3, :3] @ self.kin.axis[link]
            out[name] = gain * float(axis @ omega)
        return out
