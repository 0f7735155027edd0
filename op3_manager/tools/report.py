"""The report of a recorded run: PNG plots and a one-page summary from a bag.

  rosrun op3_manager report BAG [OUT_DIR]

Writes to OUT_DIR (default: beside the bag): zmp.png (ZMP x and y against time: the box centre,
its bounds, the MPC's ZMP and the ZMP measured from the contact forces), com.png (CoM reference
against the measured CoM), top_view.png (planned and landed footsteps, the CoM and ZMP paths),
cycle_time.png (the histogram of the manager's compute time per cycle, with the 8 ms deadline),
summary.png (one page), and report.json (what was plotted: counts and figures, so that tests
can check the plots against the bag). Everything is drawn in the walk frame (odom); the
measured quantities come from the world frame through the recorded world -> odom transform.
"""
import json
import math
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rosbag  # noqa: E402

from op3_manager import config as cfg  # noqa: E402
from op3_manager.robot.kinematics import inverse_transform, matrix_from_quaternion  # noqa: E402

TOPICS = ['/op3/walking/zmp_reference', '/op3/walking/zmp_command', '/op3/walking/com_reference',
          '/op3/ground_truth/zmp', '/op3/ground_truth/com', '/op3/walking/footsteps', '/op3/ground_truth/landings',
          '/op3/manager/cycle_time', '/tf', '/robotis/status']


def _quat_matrix(q):
    return matrix_from_quaternion((q.x, q.y, q.z, q.w))


def _pose(p):
    m = np.eye(4)
    m[:3, :3] = _quat_matrix(p.orientation)
    m[:3, 3] = (p.position.x, p.position.y, p.position.z)
    return m


def read_bag(path):
    """The series of a run: name -> (times, values)."""
    series = {k: ([], []) for k in ('zmp_ref', 'zmp_cmd', 'com_ref', 'zmp', 'com', 'cycle_ms')}
    data = {'footsteps': [], 'landings': [], 'world_from_odom': np.eye(4), 'status': []}
    names = {'/op3/walking/zmp_reference': 'zmp_ref', '/op3/walking/zmp_command': 'zmp_cmd',
             '/op3/walking/com_reference': 'com_ref', '/op3/ground_truth/zmp': 'zmp', '/op3/ground_truth/com': 'com'}
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages(topics=TOPICS):
            if topic in names:
                t, v = series[names[topic]]
                t.append(msg.header.stamp.to_sec())
                v.append((msg.point.x, msg.point.y, msg.point.z))
            elif topic == '/op3/manager/cycle_time':
                series['cycle_ms'][1].append(msg.data)
            elif topic == '/op3/walking/footsteps':
                data['footsteps'] = [_pose(p) for p in msg.poses]
            elif topic == '/op3/ground_truth/landings':
                data['landings'] = [_pose(p) for p in msg.poses]
            elif topic == '/robotis/status':
                data['status'].append((msg.header.stamp.to_sec(), msg.type, msg.module_name, msg.status_msg))
            elif topic == '/tf':
                for tr in msg.transforms:
                    if tr.header.frame_id == 'world' and tr.child_frame_id == 'odom':
                        m = np.eye(4)
                        m[:3, :3] = _quat_matrix(tr.transform.rotation)
                        v = tr.transform.translation
                        m[:3, 3] = (v.x, v.y, v.z)
                        data['world_from_odom'] = m
    out = {k: (np.asarray(t), np.asarray(v)) for k, (t, v) in series.items()}
    out.update(data)
    return out


def to_odom(points, world_from_odom):
    odom_from_world = inverse_transform(world_from_odom)
    if len(points) == 0:
        return points
    return points @ odom_from_world[:3, :3].T + odom_from_world[:3, 3]


def make_report(bag_path, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    run = read_bag(bag_path)
    box = cfg.load_yaml('walking.yaml')['walking']['zmp_box']
    sole = cfg.load_yaml('robot.yaml')['robot']['sole_size']
    w2o = run['world_from_odom']
    t_ref, zmp_ref = run['zmp_ref']
    t_cmd, zmp_cmd = run['zmp_cmd']
    t_meas, zmp_meas = run['zmp']
    zmp_meas = to_odom(zmp_meas, w2o)
    t_com_ref, com_ref = run['com_ref']
    t_com, com_meas = run['com']
    com_meas = to_odom(com_meas, w2o)
    walking = _within(t_meas, t_ref)
    files = {}

    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for axis, ax in enumerate(axes):
        if len(t_ref):
            ax.fill_between(t_ref, zmp_ref[:, axis] - box[axis], zmp_ref[:, axis] + box[axis], color='0.85',
                            label='support polygon (ZMP box)')
            ax.plot(t_ref, zmp_ref[:, axis], 'k--', lw=1, label='box centre (reference)')
            ax.plot(t_cmd, zmp_cmd[:, axis], color='tab:orange', lw=1.2, label='MPC ZMP')
        ax.plot(t_meas[walking], zmp_meas[walking, axis], color='tab:red', lw=0.8, label='measured (contact forces)')
    files['zmp'] = _finish_xy(fig, axes, 'ZMP', 'ZMP: reference, MPC and measured', out_dir, 'zmp.png')

    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    in_walk = _within(t_com, t_com_ref)
    for axis, ax in enumerate(axes):
        if len(t_com_ref):
            ax.plot(t_com_ref, com_ref[:, axis], 'k--', lw=1.2, label='CoM reference (LIP)')
        ax.plot(t_com[in_walk], com_meas[in_walk, axis], color='tab:blue', lw=1, label='CoM measured (PyBullet)')
    files['com'] = _finish_xy(fig, axes, 'CoM', 'CoM: reference against measured', out_dir, 'com.png')

    fig, ax = plt.subplots(figsize=(10, 5))
    for i, pose in enumerate(run['footsteps']):
        _sole(ax, pose, sole, 'tab:olive', 'planned footsteps' if i == 0 else None, fill=False)
    landed = [inverse_transform(w2o) @ p for p in run['landings']]
    for i, pose in enumerate(landed):
        ax.plot(pose[0, 3], pose[1, 3], 'c^', ms=7, label='landed (sole centre)' if i == 0 else None)
    if len(com_ref):
        ax.plot(com_ref[:, 0], com_ref[:, 1], 'k--', lw=1, label='CoM reference')
    ax.plot(com_meas[in_walk, 0], com_meas[in_walk, 1], color='tab:blue', lw=1, label='CoM measured')
    ax.plot(zmp_meas[walking, 0], zmp_meas[walking, 1], color='tab:red', lw=0.5, alpha=0.6, label='ZMP measured')
    ax.set_aspect('equal')
    ax.set_xlabel('x (m, odom)')
    ax.set_ylabel('y (m, odom)')
    ax.grid(alpha=0.3)
    ax.legend(loc='upper left', fontsize=8, ncol=2)
    ax.set_title('Top view: footsteps, CoM and ZMP paths')
    files['top_view'] = _save(fig, out_dir, 'top_view.png')

    cycle = run['cycle_ms'][1]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    if len(cycle):
        ax.hist(cycle, bins=60, color='tab:green')
    ax.axvline(8.0, color='tab:red', label='8 ms deadline')
    ax.set_xlabel('compute time per cycle (ms)')
    ax.set_ylabel('cycles')
    ax.set_yscale('log')
    ax.legend()
    ax.set_title('Manager cycle time')
    files['cycle_time'] = _save(fig, out_dir, 'cycle_time.png')

    figures = {
        'bag': os.path.abspath(bag_path),
        'planned_footsteps': len(run['footsteps']),
        'landed_footsteps': len(run['landings']),
        'zmp_reference_samples': int(len(t_ref)),
        'zmp_measured_samples_while_walking': int(walking.sum()),
        'cycles': int(len(cycle)),
        'cycle_ms_p50': float(np.percentile(cycle, 50)) if len(cycle) else None,
        'cycle_ms_p99': float(np.percentile(cycle, 99)) if len(cycle) else None,
        'cycles_over_deadline': int(np.sum(np.asarray(cycle) > 8.0)),
        'max_zmp_outside_box_m': _box_excursion(t_ref, zmp_ref, t_meas[walking], zmp_meas[walking], box),
        'com_tracking_rms_m': _rms_difference(t_com_ref, com_ref, t_com[in_walk], com_meas[in_walk]),
        'distance_walked_m': (float(np.linalg.norm(com_meas[in_walk][-1, :2] - com_meas[in_walk][0, :2]))
                              if in_walk.any() else None),
        'status_messages': len(run['status']),
    }
    files['summary'] = _summary_page(out_dir, figures, run['status'])
    figures['files'] = files
    with open(os.path.join(out_dir, 'report.json'), 'w') as f:
        json.dump(figures, f, indent=2)
    return figures


def _within(t, t_ref):
    """Which samples of times t lie inside the span of t_ref (none when t_ref is empty)."""
    if not len(t_ref):
        return np.zeros(len(t), bool)
    return (t >= t_ref[0]) & (t <= t_ref[-1])


def _finish_xy(fig, axes, quantity, title, out_dir, name):
    """Labels, grid, legend and title of an x-over-y pair of time plots; saves it."""
    for axis, ax in enumerate(axes):
        ax.set_ylabel('%s %s (m, odom)' % (quantity, 'xy'[axis]))
        ax.grid(alpha=0.3)
    axes[0].legend(loc='upper left', fontsize=8)
    axes[1].set_xlabel('time (s)')
    fig.suptitle(title)
    return _save(fig, out_dir, name)


def _box_excursion(t_ref, zmp_ref, t, zmp, box):
    if not len(t_ref) or not len(t):
        return None
    ref = np.column_stack([np.interp(t, t_ref, zmp_ref[:, a]) for a in range(2)])
    outside = np.maximum(np.abs(zmp[:, :2] - ref) - np.asarray(box), 0.0)
    return float(np.max(np.linalg.norm(outside, axis=1)))


def _rms_difference(t_ref, ref, t, meas):
    if not len(t_ref) or not len(t):
        return None
    r = np.column_stack([np.interp(t, t_ref, ref[:, a]) for a in range(2)])
    return float(math.sqrt(np.mean(np.sum((meas[:, :2] - r) ** 2, axis=1))))


def _sole(ax, pose, size, color, label, fill):
    corners = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1], [1, 1]]) * np.asarray(size) / 2.0
    pts = corners @ pose[:2, :2].T + pose[:2, 3]
    ax.fill(pts[:, 0], pts[:, 1], facecolor=color if fill else 'none', edgecolor=color, label=label)


def _save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _summary_page(out_dir, figures, status):
    fig = plt.figure(figsize=(8.27, 11.69))
    fig.text(0.06, 0.96, 'op3_manager: run report', fontsize=16, weight='bold')
    lines = [
        'bag: %s' % os.path.basename(figures['bag']),
        'footsteps: %d planned, %d landed' % (figures['planned_footsteps'], figures['landed_footsteps']),
        'distance walked (measured CoM): %s m' % _fmt(figures['distance_walked_m'], 3),
        'measured ZMP outside the ZMP box, worst: %s m' % _fmt(figures['max_zmp_outside_box_m'], 4),
        'CoM tracking (RMS, x-y): %s m' % _fmt(figures['com_tracking_rms_m'], 4),
        'cycles: %d; compute p50 %s ms, p99 %s ms; over the 8 ms deadline: %d'
        % (figures['cycles'], _fmt(figures['cycle_ms_p50']), _fmt(figures['cycle_ms_p99']),
           figures['cycles_over_deadline']),
        '', 'status messages (first 30):',
    ] + ['  %7.2f s  [%s] %s' % (t, m, text[:80]) for t, _, m, text in status[:30]]
    for i, line in enumerate(lines):
        fig.text(0.06, 0.92 - 0.022 * i, line, fontsize=9, family='monospace')
    return _save(fig, out_dir, 'summary.png')


def _fmt(v, digits=2):
    return 'n/a' if v is None else '%.*f' % (digits, v)


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    argv = [a for a in argv if not a.startswith('__')]  # roslaunch/rosrun remappings
    if not argv:
        print('usage: report BAG [OUT_DIR]')
        return 2
    bag = argv[0]
    out = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(bag)), 'report')
    figures = make_report(bag, out)
    print('report: %d planned and %d landed footsteps, %d cycles; PNGs in %s'
          % (figures['planned_footsteps'], figures['landed_footsteps'], figures['cycles'], out))
    return 0


if __name__ == '__main__':
    sys.exit(main())
