"""The op3_manager node: the manager loop with the simulated OP3, behind the ROBOTIS topics.

Private parameters (besides the YAML sections loaded by the launch file as ~manager, ~ros,
~hardware, ~robot): gui (bool), realtime (bool), control_cycle_ms (int), real_time_factor,
duration (s of manager time; 0 = until shutdown), summary_file (JSON written at the end).
Stamps are the manager's time: simulated time in lockstep (published on /clock); in real-time
mode the wall-clock time at which the cycle woke up (so stamps show the loop's own jitter).
"""
import gc
import json
import math
import os
import sys
import time

import numpy as np

import rospy
from geometry_msgs.msg import Quaternion, TransformStamped
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool, String
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage

from op3_manager import config as cfg
from op3_manager.framework.manager import Manager
from op3_manager.framework.module import STATUS_INFO
from op3_manager.framework.ownership import NONE
from op3_manager.hardware.factory import build_hardware, build_hardware_process, load_hardware_config
from op3_manager.modules.navigator import Abort
from op3_manager.msg import JointCtrlModule, StatusMsg, SyncWriteItem, WriteControlTable
from op3_manager.robot.kinematics import inverse_transform, quaternion_from_matrix
from op3_manager.robot.model import RobotModel
from op3_manager.ros import conversions as conv
from op3_manager.ros.navigation import NavigationInterface
from op3_manager.ros.params import load_section, private
from op3_manager.ros.publishers import listened, per_cycle_publisher, set_own_time, stop_reading_own_clock
from op3_manager.ros.simulation import SimulationInterface
from op3_manager.ros.truth_publisher import TruthPublisher
from op3_manager.ros.walking_interface import WalkingInterface
from op3_manager.srv import (GetJointModule, GetJointModuleResponse, LoadOffset, LoadOffsetResponse, SetJointModule,
                             SetJointModuleResponse, SetModule, SetModuleResponse)

LOG = {1: rospy.loginfo, 2: rospy.logwarn, 3: rospy.logerr}


class ManagerNode:
    def __init__(self):
        self.created = time.monotonic()  # start-up (the hardware process, PyBullet, ROS) counts apart
        self.manager_cfg = load_section('manager.yaml', 'manager', '~manager')
        self.ros_cfg = load_section('manager.yaml', 'ros', '~ros')
        for key in ('realtime', 'control_cycle_ms', 'real_time_factor'):
            if rospy.has_param('~' + key):
                self.manager_cfg[key] = rospy.get_param('~' + key)
        self.model = RobotModel.load(load_section('robot.yaml', 'robot', '~robot'))
        self.hardware = self._build_hardware()
        self.manager = Manager(self.model, self.hardware, self.manager_cfg)
        self.wall_start = None  # the first cycle's wall time: a run's real-time factor is the loop's
        self.controller = self.manager.controller
        self.lockstep = self.manager.clock.lockstep
        self.duration = float(private('duration', 0.0))
        self.summary_file = private('summary_file', '')
        topics = self.ros_cfg['topics']
        self.frame_id = self.ros_cfg['frame_id']
        self.imu_frame = self.ros_cfg['imu_frame_id']
        self.timeout = float(self.ros_cfg['command_timeout'])
        self._advertise(topics)
        self._subscribe(topics)
        self.results_dir = private('results_dir', '')
        self.truth = TruthPublisher(self, load_section('evaluation.yaml', 'evaluation', '~evaluation'))
        self.truth_every = cfg.positive_count(self.ros_cfg, 'ground_truth_every', 'config/manager.yaml ros')
        self.clock_every = cfg.positive_count(self.ros_cfg, 'clock_every', 'config/manager.yaml ros')
        self.navigation = NavigationInterface(self, self.ros_cfg['navigation'])
        self.simulation = SimulationInterface(self, self.ros_cfg['simulation'])
        names = (self.ros_cfg['navigation']['navigator'], self.ros_cfg['navigation']['walker'])
        self.walking = (WalkingInterface(self, topics, *names) if all(n in self.controller.modules for n in names)
                        else None)
        self._next_diagnostics = float(self.ros_cfg['diagnostics_period'])
        self._ini_pose = None         # (robot time, the joints' owners when it was scheduled)
        if self.manager_cfg.get('ini_pose_at_start'):
            self._schedule_ini_pose()
        self.hardware.wait_ready()   # the hardware process's first reply: it has loaded the robot
        asked, had = getattr(self.hardware, 'niceness', None) or (None, None)
        if asked != had:
            rospy.logwarn('the hardware process runs at niceness %d, not the %d asked (config/hardware.yaml '
                          'process: lowering it needs root or CAP_SYS_NICE); lockstep runs slower on a busy machine'
                          % (had, asked))
        self.report(STATUS_INFO, 'manager', 'op3_manager up: %s, %d ms cycle, modules %s'
                    % ('lockstep' if self.lockstep else 'real time', round(self.manager.period * 1000),
                       list(self.controller.modules)))

    def _build_hardware(self):
        """The simulated hardware (config/hardware.yaml, ~hardware over it), in a process of its
        own unless ``manager.hardware_process`` is false."""
        hw_cfg = load_hardware_config(rospy.get_param('~hardware', {}))
        hw_cfg['world']['gui'] = bool(private('gui', hw_cfg['world'].get('gui', False)))
        if not self.manager_cfg.get('hardware_process', True):
            return build_hardware(self.model, hw_cfg)
        if not self.manager_cfg.get('realtime', False):
            # lockstep: the physics sets the pace; the node's readers wait for it, not it for them
            process = hw_cfg.setdefault('process', {})
            process['nice'] = int(process.get('lockstep_nice', 0))
        # the process loads the robot (2 s) while this one builds its modules and topics (1 s)
        return build_hardware_process(self.model, hw_cfg, wait=False)

    def _advertise(self, topics):
        """The ROBOTIS topics the node publishes (and /clock in lockstep)."""
        self.pub = {
            'present': self._publisher(topics['present_joint_states'], JointState),
            'goal': self._publisher(topics['goal_joint_states'], JointState),
            'joint_states': self._publisher(topics['joint_states'], JointState),
            'modules': rospy.Publisher(topics['present_joint_ctrl_modules'], JointCtrlModule, queue_size=10,
                                       latch=True),
            'status': rospy.Publisher(topics['status'], StatusMsg, queue_size=100),
            'imu': self._publisher(topics['imu'], conv.Imu),
            'diagnostics': self._publisher(topics['diagnostics'], conv.DiagnosticArray),
            # tf2_ros' TransformBroadcaster is a queued publisher (a sender thread the loop yields
            # the GIL to): the odometry's transforms are sent as the other per-cycle topics are
            'tf': self._publisher(topics['tf'], TFMessage),
        }
        self.clock_pub = self._publisher(topics['clock'], Clock) if self.lockstep else None
        if self.lockstep:
            stop_reading_own_clock()

    # ----------------------------------------------------------------- interface
    def _publisher(self, topic, msg_type):
        return per_cycle_publisher(topic, msg_type, self.ros_cfg['publish_synchronously'])

    def _subscribe(self, topics):
        c = self.controller
        sub = rospy.Subscriber
        sub(topics['enable_ctrl_module'], String, lambda m: self.command(lambda: c.enable_module(m.data)))
        sub(topics['set_joint_ctrl_modules'], JointCtrlModule,
            lambda m: self.command(lambda: c.set_joint_modules(m.joint_name, m.module_name)))
        sub(topics['set_control_mode'], String, lambda m: self.command(lambda: c.set_control_mode(m.data)))
        sub(topics['set_joint_states'], JointState, self._on_set_joint_states)
        sub(topics['sync_write_item'], SyncWriteItem,
            lambda m: self.command(lambda: c.sync_write_item(m.item_name, list(m.joint_name), list(m.value))))
        sub(topics['write_control_table'], WriteControlTable,
            lambda m: self.command(lambda: c.write_control_table(m.joint_name, m.start_item_name, m.data_length,
                                                                 bytes(m.data))))
        sub(topics['enable_offset'], Bool, lambda m: self.command(lambda: c.enable_offsets(m.data)))
        sub(topics['ini_pose'], String, lambda m: self.command(lambda: self._base_pose(m.data)))
        sub(topics['posture_command'], String, lambda m: self.command(lambda: self._posture_command(m.data)))
        rospy.Service(topics['get_present_joint_ctrl_modules'], GetJointModule, self._srv_get_modules)
        rospy.Service(topics['set_present_joint_ctrl_modules'], SetJointModule,
                      lambda r: SetJointModuleResponse(
                          self.call(lambda: c.set_joint_modules(r.joint_name, r.module_name))))
        rospy.Service(topics['set_present_ctrl_modules'], SetModule,
                      lambda r: SetModuleResponse(self.call(lambda: c.enable_module(r.module_name))))
        rospy.Service(topics['load_offset'], LoadOffset,
                      lambda r: LoadOffsetResponse(self.call(lambda: c.load_offsets(r.file_path))))

    def command(self, fn):
        """A topic command: run in the loop, no answer to wait for."""
        self.manager.submit(fn)

    def call(self, fn):
        """A service request: run in the loop and wait for its (ok, reason)."""
        ok, _ = self.manager.submit(fn).wait(self.timeout)
        return bool(ok)

    def _on_set_joint_states(self, msg):
        if len(msg.position) != len(msg.name):
            self.command(lambda: self.controller.refuse('set_joint_states: %d names but %d positions'
                                                         % (len(msg.name), len(msg.position))))
            return
        self.command(lambda: self.controller.set_direct_goals(list(msg.name), list(msg.position)))

    def _srv_get_modules(self, req):
        names = list(req.joint_name) or list(self.controller.joint_names)
        owner = dict(self.controller.owner)
        unknown = [n for n in names if n not in owner]
        if unknown:
            self.command(lambda: self.controller.refuse('get_present_joint_ctrl_modules: unknown joints %s' % unknown))
        known = [n for n in names if n in owner]
        return GetJointModuleResponse(known, [owner[n] for n in known])

    def _base_pose(self, pose):
        """/robotis/base/ini_pose: the base module takes all joints and moves to the pose."""
        return self._command_and_enable(self.ros_cfg['modules']['base'], pose)

    def _posture_command(self, command):
        """/robotis/posture/command: stand or sit, by the stand_module or the sit_module."""
        target = self.ros_cfg['modules']['posture'].get(command)
        if target is None:
            return self.controller.refuse('posture command %r: stand or sit' % command)
        return self._command_and_enable(target, command)

    def _command_and_enable(self, target, command):
        """Pass the command to a module and, if it takes it, give the module its joints."""
        ok, reason = self.controller.send_command(target, command)
        if ok:
            self.controller.enable_module(target)
        return ok, reason

    def report(self, level, module, text):
        self.controller.report(level, module, text)

    # ----------------------------------------------------------------- loop
    def stamp(self):
        return rospy.Time.from_sec(self.manager.now if self.lockstep else self.manager.wake_wall)

    def publish(self, manager):
        stamp = self.stamp()
        if self.clock_pub is not None and manager.cycle_index % self.clock_every == 0:
            self.clock_pub.publish(Clock(clock=stamp))
            set_own_time(stamp)   # the node's rospy time: what the other nodes' is
        c = self.controller
        names = c.joint_names
        present = [c.dxls[n].present_position for n in names]
        velocity = [c.dxls[n].present_velocity for n in names]
        effort = [c.dxls[n].present_torque for n in names]
        pub = self.pub
        if listened(pub['present']):
            pub['present'].publish(conv.joint_state(stamp, names, present, velocity, effort, self.frame_id))
        if listened(pub['goal']):
            goal = [c.dxls[n].goal_position for n in names]
            pub['goal'].publish(conv.joint_state(stamp, names, goal, frame_id=self.frame_id))
        if listened(pub['joint_states']):
            pub['joint_states'].publish(conv.joint_state(stamp, names, present, velocity, effort))
        if manager.imu is not None and listened(pub['imu']):
            pub['imu'].publish(conv.imu_msg(stamp, manager.imu, self.imu_frame))
        if c.ownership_changed:
            joints, modules = c.present_modules()
            self.pub['modules'].publish(JointCtrlModule(joint_name=joints, module_name=modules))
            c.ownership_changed = False
        for level, module, text in c.drain_statuses():
            if text:
                self.pub['status'].publish(conv.status_msg(stamp, level, module, text))
                LOG.get(level, rospy.loginfo)('[%s] %s' % (module, text))
        truth = self.hardware.world.ground_truth()
        self.truth.record(manager.now, truth)
        if manager.cycle_index % self.truth_every == 0:
            self._publish_odometry(stamp, np.array(present), truth)
            if truth is not None:
                self.truth.publish(stamp, truth, manager.cycle_index, manager.last_stages.get('cycle', 0.0))
        if manager.now >= self._next_diagnostics:
            self._next_diagnostics += float(self.ros_cfg['diagnostics_period'])
            self.pub['diagnostics'].publish(conv.diagnostics_msg(
                stamp, manager.stats.window_summary(), extra=[conv.bus_loss_status(self.controller.loss_monitor)]))
            self.truth.publish_verdicts()

    def _transform(self, stamp, parent, child, pose):
        t = TransformStamped()
        t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
        translation = t.transform.translation
        translation.x, translation.y, translation.z = (float(v) for v in pose[:3, 3])
        t.transform.rotation = Quaternion(*quaternion_from_matrix(pose))
        return t

    def _publish_odometry(self, stamp, q, truth):
        """/odom and tf from the present joints q (rad, model order). odom -> body_link from the
        walking module's odometry (the encoders and the IMU: what the real robot has);
        world -> odom from the ground truth when there is one (what a perfect localization would
        publish: the odometry's drift), so that rviz in ``world`` shows the true pose and in
        ``odom`` the estimated one. Without a walking module, world -> body_link from the
        ground truth."""
        world = self.ros_cfg['world_frame_id']
        odom = self.ros_cfg['odom_frame_id']
        imu = None if self.manager.imu is None else self.manager.imu['orientation']
        odom_pose = self.navigation.odometry(stamp, q, imu)
        transforms = []
        if odom_pose is not None:
            transforms.append(self._transform(stamp, odom, self.frame_id, odom_pose))
        if truth is not None:
            pose = truth.torso_pose
            if odom_pose is not None:
                self.truth.world_from_odom = pose @ inverse_transform(odom_pose)
            transforms.append(self._transform(stamp, world, self.frame_id, pose) if odom_pose is None else
                              self._transform(stamp, world, odom, self.truth.world_from_odom))
        if transforms:
            self.pub['tf'].publish(TFMessage(transforms))

    def restart_episode(self):
        """After a simulation reset (in the loop): the goal under way ends, the odometry and the
        judge start again, and the base module brings the robot to its init pose, as at start-up
        (after ``ini_pose_delay``: the joints read in the reset's cycle are still the old pose's,
        and the base module moves from what it reads)."""
        navigation = self.ros_cfg['navigation']
        navigator = self.controller.modules.get(navigation['navigator'])
        if navigator is not None and navigator.is_running():
            self.controller.send_command(navigator.name, Abort('the world was reset'))
        walker = self.controller.modules.get(navigation['walker'])
        if walker is not None:
            walker.reset_odometry()
        self.truth.restart(self._schedule_ini_pose())   # the ground truth until then is the old pose's

    def _schedule_ini_pose(self):
        """The base module's ini_pose ``ini_pose_delay`` s of robot time from now (returned),
        as ROBOTIS' op3_manager publishes it once after start."""
        at = self.manager.now + float(self.manager_cfg.get('ini_pose_delay', 0.5))
        self._ini_pose = (at, self.controller.ownership.planned())
        return at

    def _scheduled_ini_pose(self, owners_then):
        """In the loop, when the scheduled ini_pose is due: the base module takes the joints,
        unless a command gave them to a module since it was scheduled (a goal or a stand sent at
        once after start or after a reset): that motion goes on, and the status says so."""
        owners_now = self.controller.ownership.planned()
        taken = sorted({owner for joint, owner in owners_now.items()
                        if owner != owners_then.get(joint) and owner != NONE})   # joints released do not count
        if taken:
            self.report(STATUS_INFO, 'manager', 'ini_pose skipped: %s took the joints first' % ', '.join(taken))
            return True, 'skipped'
        return self._base_pose('ini_pose')

    def spin(self):
        self.wall_start = time.monotonic()
        while not rospy.is_shutdown():
            if self.duration > 0 and self.manager.now >= self.duration:
                break
            if self._ini_pose is not None and self.manager.now >= self._ini_pose[0]:
                owners_then, self._ini_pose = self._ini_pose[1], None
                self.command(lambda: self._scheduled_ini_pose(owners_then))
            self.manager.step(self.publish)
        self.finish()

    def finish(self):
        summary = self.manager.stats.summary()
        rospy.loginfo('op3_manager timing over %d cycles: period mean %.3f ms (min %.3f, max %.3f, p99 %.3f), '
                      'jitter %.3f ms, deadline error p99 %.3f ms, overruns %d, skipped %d, bus %.2f ms/cycle, '
                      'cycle compute p50 %.3f ms p99 %.3f ms'
                      % (summary['cycles'], summary['period_ms']['mean'], summary['period_ms']['min'],
                         summary['period_ms']['max'], summary['period_ms']['p99'], summary['jitter_ms'],
                         summary['deadline_error_ms']['p99'], summary['overruns'], summary['skipped_cycles'],
                         summary['bus_time_ms']['mean'], summary['stages_ms'].get('cycle', {}).get('p50', math.nan),
                         summary['stages_ms'].get('cycle', {}).get('p99', math.nan)))
        for name, figures in sorted(summary['modules_ms'].items()):
            rospy.loginfo('  module %s: mean %.3f ms, p99 %.3f ms, max %.3f ms'
                          % (name, figures['mean'], figures['p99'], figures['max']))
        balance = self.truth.results()
        result = {'timing': summary, 'bus': vars(self.hardware.bus.stats), 'balance': balance,
                  'bus_loss': self.controller.loss_monitor.summary(),
                  'wall_seconds': time.monotonic() - self.wall_start, 'robot_seconds': self.manager.now,
                  'startup_seconds': self.wall_start - self.created}
        result['real_time_factor'] = result['robot_seconds'] / max(result['wall_seconds'], 1e-9)
        for path in [p for p in (self.summary_file,) if p]:
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            with open(path, 'w') as f:
                json.dump(result, f, indent=2, default=str)
        self.manager.close()


def main():
    rospy.init_node('op3_manager')
    # rospy's publisher threads share the GIL with the loop; Python's default 5 ms switch
    # interval would let one of them hold the loop past its deadline
    sys.setswitchinterval(float(rospy.get_param('~gil_switch_interval', 0.0005)))
    try:
        node = ManagerNode()
    except Exception as exc:
        rospy.logfatal('op3_manager cannot start: %s' % exc)
        raise
    rospy.on_shutdown(lambda: None)
    # what start-up built lives as long as the node: out of the garbage collector's way, so that
    # a full collection inside the loop walks only what the cycles allocate
    gc.freeze()
    node.spin()
    # the run's duration is over (or ROS shut down): end rospy's threads so the process exits
    rospy.signal_shutdown('op3_manager finished')
    # frozen objects are never collected, not even at exit: give them back to the collector
    gc.unfreeze()
    gc.collect()
