"""Messages from manager state: JointState, Imu, StatusMsg, DiagnosticArray."""
import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import Imu

from op3_manager.msg import StatusMsg
from op3_manager.ros.packed_joint_state import PackedJointState


def joint_state(stamp, names, positions, velocities=None, efforts=None, frame_id=''):
    """A JointState for the per-cycle topics (PackedJointState: genpy's bytes, its names packed once)."""
    msg = PackedJointState()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.name = names
    msg.position = positions
    msg.velocity = velocities or []
    msg.effort = efforts or []
    return msg


def imu_msg(stamp, imu, frame_id):
    msg = Imu()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    q = imu['orientation']
    msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = (float(v) for v in q)
    g, a = imu['gyro'], imu['acc']
    msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = (float(v) for v in g)
    msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z = (float(v) for v in a)
    return msg


def status_msg(stamp, level, module, text):
    return StatusMsg(header=rospy.Header(stamp=stamp), type=level, module_name=module, status_msg=text)


def bus_loss_status(monitor, hardware_id='op3_manager'):
    """The bus's lost status packets (framework/bus_health.py): the last closed window and in all."""
    window = monitor.last_window
    values = [KeyValue(key='lost status packets (last window)', value=str(window.lost)),
              KeyValue(key='expected status packets (last window)', value=str(window.expected)),
              KeyValue(key='loss rate (%)', value='%.2f' % (100.0 * window.rate)),
              KeyValue(key='servos not answering', value=', '.join(window.silent)),
              KeyValue(key='lost status packets (in all)', value=str(monitor.total_lost))]
    for joint, count in sorted(window.by_joint.items()):
        values.append(KeyValue(key='lost from %s (last window)' % joint, value=str(count)))
    return DiagnosticStatus(level=DiagnosticStatus.WARN if window.lost else DiagnosticStatus.OK,
                            name='op3_manager: bus', hardware_id=hardware_id,
                            message='%.1f %% of status packets lost' % (100.0 * window.rate), values=values)


def diagnostics_msg(stamp, summary, name='op3_manager: timing', hardware_id='op3_manager', extra=()):
    """One DiagnosticStatus with the loop's timing figures (milliseconds), then ``extra``
    statuses (DiagnosticStatus) such as the bus's."""
    values = []

    def add(key, value):
        values.append(KeyValue(key=key, value='%.4f' % value if isinstance(value, float) else str(value)))
    add('cycles', summary['cycles'])
    for key in ('mean', 'min', 'max', 'p99'):
        add('period %s (ms)' % key, summary['period_ms'][key])
    add('jitter (ms)', summary['jitter_ms'])
    add('deadline error p99 (ms)', summary['deadline_error_ms']['p99'])
    add('deadline error max (ms)', summary['deadline_error_ms']['max'])
    add('bus time mean (ms)', summary['bus_time_ms']['mean'])
    add('overruns', summary['overruns'])
    add('skipped cycles', summary['skipped_cycles'])
    physics, wall = summary['stages_ms'].get('physics'), summary['stages_ms'].get('wall_period')
    if physics and wall and physics['mean'] > 0.0:
        # how far a cycle is from the simulator's floor: the wall time from one cycle's start to
        # the next over PyBullet's own eight steps (in lockstep, 1 would be a cycle that costs
        # nothing but the physics)
        add('floor ratio (wall period / physics)', wall['mean'] / physics['mean'])
    for kind in ('stages_ms', 'modules_ms'):
        label = 'stage' if kind == 'stages_ms' else 'module'
        for name_, figures in sorted(summary[kind].items()):
            for key in ('mean', 'p99', 'max'):
                add('%s %s %s (ms)' % (label, name_, key), figures[key])
    status = DiagnosticStatus(level=DiagnosticStatus.WARN if summary['overruns'] else DiagnosticStatus.OK,
                              name=name, hardware_id=hardware_id,
                              message='%d cycles, period %.3f ms mean'
                              % (summary['cycles'], summary['period_ms']['mean']),
                              values=values)
    return DiagnosticArray(header=rospy.Header(stamp=stamp), status=[status] + list(extra))
