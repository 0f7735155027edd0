"""The ground truth's side of the node: the judge and the truth and walking topics.

Every cycle the judge (evaluation/balance.py) records the GroundTruth with what the robot is
doing (``activity``: from who owns the legs and whether it runs) and the walking module's
commanded ZMP placed in the world; every ``ground_truth_every`` cycles the truth (world frame)
and the walk's references (odom) are published; ``results()`` is the judge's summary against
the plans of every walk of the run. Topic names: ``ros.topics`` of config/manager.yaml; the
judge's names of modules and the leg joint that tells who drives the legs: ``ros.judge``.
"""
import json

import numpy as np
import rospy
from geometry_msgs.msg import Point, PointStamped, PoseArray, PoseStamped, Quaternion
from std_msgs.msg import Float64, String
from visualization_msgs.msg import MarkerArray

from op3_manager import config as cfg
from op3_manager.evaluation.balance import BalanceJudge
from op3_manager.robot.kinematics import quaternion_from_matrix
from op3_manager.ros.publishers import listened, per_cycle_publisher
from op3_manager.ros.visualization import pose_array, walk_markers


def point_msg(stamp, frame, x, y, z):
    msg = PointStamped()
    msg.header.stamp, msg.header.frame_id = stamp, frame
    msg.point.x, msg.point.y, msg.point.z = float(x), float(y), float(z)
    return msg


class TruthPublisher:
    def __init__(self, node, eval_cfg):
        ros = node.ros_cfg
        topics = ros['topics']
        sync = ros['publish_synchronously']
        self.node = node
        self.eval_cfg = eval_cfg
        self.judge = BalanceJudge(node.model.sole_size, eval_cfg)
        self.world, self.odom = ros['world_frame_id'], ros['odom_frame_id']
        judge = ros['judge']
        self.leg_joint = judge['leg_joint']
        self.activities = judge['activities']      # module -> (label while it runs, label once it stopped)
        self.walker_name = ros['navigation']['walker']
        self.truth_every = cfg.positive_count(ros, 'ground_truth_every', 'config/manager.yaml ros')
        self.markers_every = cfg.positive_count(ros, 'markers_every', 'config/manager.yaml ros')

        def latched(name, msg_type):
            return rospy.Publisher(topics[name], msg_type, queue_size=1, latch=True)
        self.pub = {
            'torso': per_cycle_publisher(topics['truth_torso_pose'], PoseStamped, sync),
            'zmp': per_cycle_publisher(topics['truth_zmp'], PointStamped, sync),
            'com': per_cycle_publisher(topics['truth_com'], PointStamped, sync),
            'soles': per_cycle_publisher(topics['truth_soles'], PoseArray, sync),
            'zmp_ref': per_cycle_publisher(topics['walking_zmp_reference'], PointStamped, sync),
            'zmp_mpc': per_cycle_publisher(topics['walking_zmp_command'], PointStamped, sync),
            'com_ref': per_cycle_publisher(topics['walking_com_reference'], PointStamped, sync),
            'phase': per_cycle_publisher(topics['walking_phase'], String, sync),
            'markers': per_cycle_publisher(topics['markers'], MarkerArray, sync),
            'cycle_time': per_cycle_publisher(topics['cycle_time'], Float64, sync),
            'footsteps': latched('walking_footsteps', PoseArray),
            'landings': latched('truth_landings', PoseArray),
            'balance': latched('truth_balance', String),
        }
        self._judge_again_at = None   # after a simulation reset: when the judge starts again (s)
        self._published_plan = None
        self._published_landings = 0
        self.world_from_odom = None   # 4x4: odom in the world, as tf has it (the ZMP tracking error uses it)
        self.walk_plans = {}          # walk id -> its (latest) plan, for the summary

    def _walker(self):
        return self.node.controller.modules.get(self.walker_name)

    def activity(self):
        """What the robot is doing, for the judge: from who owns the legs and whether it runs."""
        controller = self.node.controller
        owner = controller.owner.get(self.leg_joint, 'none')
        module = controller.modules.get(owner)
        if owner not in self.activities:
            return 'wait'
        running, stopped = self.activities[owner]
        return running if module is not None and module.is_running() else stopped

    def record(self, now, truth):
        """One cycle: the judge records the truth (``now``: s of manager time)."""
        if self._judge_again_at is not None and now >= self._judge_again_at:
            self._judge_again_at = None
            self.judge = BalanceJudge(self.node.model.sole_size, self.eval_cfg)
        if truth is None or self._judge_again_at is not None:
            return
        self.judge.record(now, truth, self.activity())
        walker = self._walker()
        if walker is not None and walker.plan is not None and walker.log and self.world_from_odom is not None:
            zmp = walker.log[-1].zmp_command
            self.judge.record_zmp_command((self.world_from_odom @ np.array([zmp[0], zmp[1], 0.0, 1.0]))[:2])

    def restart(self, at):
        """A simulation reset: the judge and the walks' plans start again from ``at`` (s)."""
        self.walk_plans = {}
        self._published_landings = 0
        self._judge_again_at = at

    def publish(self, stamp, truth, cycle_index, cycle_seconds):
        """The truth (world) and the walking references (odom); a topic nobody listens to is
        skipped (publishers.listened)."""
        world, odom, pub = self.world, self.odom, self.pub
        pose = truth.torso_pose
        if listened(pub['com']):
            pub['com'].publish(point_msg(stamp, world, *truth.com))
        if listened(pub['cycle_time']):
            pub['cycle_time'].publish(Float64(cycle_seconds * 1e3))
        walker = self._walker()
        plan = None if walker is None else walker.plan
        if plan is not None and plan is not self._published_plan:
            self._published_plan = plan
            self.walk_plans[walker.walk_id] = plan
            pub['footsteps'].publish(pose_array(odom, stamp, [s.pose() for s in plan.steps]))
        landings = self.judge.landed_poses()
        if len(landings) != self._published_landings:
            self._published_landings = len(landings)
            pub['landings'].publish(pose_array(world, stamp, landings))
        if cycle_index % (self.markers_every * self.truth_every) == 0 and listened(pub['markers']):
            pub['markers'].publish(walk_markers(stamp, truth, walker, self.node.model.sole_size, landings,
                                                self.judge.p['contact_on'], world, odom))
        if listened(pub['torso']):
            msg = PoseStamped()
            msg.header.stamp, msg.header.frame_id = stamp, world
            msg.pose.position = Point(*pose[:3, 3])
            msg.pose.orientation = Quaternion(*quaternion_from_matrix(pose))
            pub['torso'].publish(msg)
        if listened(pub['soles']):
            pub['soles'].publish(pose_array(world, stamp, [truth.sole_poses['left'], truth.sole_poses['right']]))
        if truth.zmp is not None and listened(pub['zmp']):
            pub['zmp'].publish(point_msg(stamp, world, truth.zmp[0], truth.zmp[1], 0.0))
        if plan is not None and walker.log:
            sample = walker.log[-1]
            zmp_ref, zmp = sample.zmp_reference, sample.zmp_command
            if listened(pub['zmp_ref']):
                pub['zmp_ref'].publish(point_msg(stamp, odom, zmp_ref[0], zmp_ref[1], 0.0))
            if listened(pub['zmp_mpc']):
                pub['zmp_mpc'].publish(point_msg(stamp, odom, zmp[0], zmp[1], 0.0))
            if listened(pub['com_ref']):
                pub['com_ref'].publish(point_msg(stamp, odom, *sample.com_reference))
            if listened(pub['phase']):
                pub['phase'].publish(String('%s %d' % (sample.phase, sample.step)))

    def publish_verdicts(self):
        """The judge's verdicts so far (JSON), for tests and dashboards while the run goes on."""
        self.pub['balance'].publish(String(json.dumps(self.results(), default=str)))

    def results(self):
        """The judge's summary against the plans of every walk of the run (footsteps in odom,
        which the judge places in the world by the feet's true poses when the first walk
        started), the planned distance from the first walk's start to the last one's end."""
        plans = [self.walk_plans[k] for k in sorted(self.walk_plans)]
        if not plans:
            return self.judge.summary()
        steps = [(s.side, s.x, s.y) for plan in plans for s in plan.steps]
        start = 0.5 * (plans[0].left.position + plans[0].right.position)
        end = 0.5 * (plans[-1].final_left.position + plans[-1].final_right.position)
        return self.judge.summary(steps, float(np.linalg.norm(end - start)))
